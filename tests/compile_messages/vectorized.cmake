# cmake -DCXX=... -DSOURCE_DIR=... -DWORK_DIR=... -P vectorized.cmake
# Compiles batch_vectorized.cpp for AVX2 (x86-64-v3) with GCC's vectorizer
# report and requires pass 1's loop (the loop after BONDLAW_VECTORIZE in
# batch_kernel.hpp) reported vectorized once per instantiation (2).
set(kernel ${SOURCE_DIR}/include/bondlaw/batch_kernel.hpp)
file(STRINGS ${kernel} lines)
set(number 0)
set(loop_line "")
set(marked FALSE)
foreach(line IN LISTS lines)
  math(EXPR number "${number} + 1")
  if(marked AND line MATCHES "^ *for \\(")
    set(loop_line ${number})
    break()
  endif()
  if(line MATCHES "^ *BONDLAW_VECTORIZE *$")
    set(marked TRUE)
  endif()
endforeach()
if(loop_line STREQUAL "")
  message(FATAL_ERROR "no loop after BONDLAW_VECTORIZE in ${kernel}")
endif()
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${CXX} -std=c++20 -O3 -march=x86-64-v3 -fno-math-errno -fno-trapping-math -ffp-contract=off
                        -fopt-info-vec-optimized -I${SOURCE_DIR}/include -c
                        ${SOURCE_DIR}/tests/compile_messages/batch_vectorized.cpp -o ${WORK_DIR}/batch_vectorized.o
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE report)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "compilation failed:\n${report}")
endif()
string(REGEX MATCHALL "batch_kernel.hpp:${loop_line}:[0-9]+: optimized: loop vectorized using 32 byte vectors" found
       "${report}")
list(LENGTH found count)
if(NOT count EQUAL 2)
  message(FATAL_ERROR "pass 1's loop (batch_kernel.hpp:${loop_line}) vectorized in ${count} of 2 instantiations "
                      "(double full_model, full_model_with_energy); GCC's report:\n${report}")
endif()
message(STATUS "pass 1's loop (batch_kernel.hpp:${loop_line}) vectorized in both instantiations")
