add_library(bondlaw_test_main OBJECT main.cpp)
target_link_libraries(bondlaw_test_main PUBLIC doctest::doctest bondlaw_project_flags)

# One test program per header (tests mirror include/bondlaw/): a header
# without its test_<header>.cpp stops the configuration. The rest test across
# headers: the quadrature reference, stability and extremes.
file(GLOB bondlaw_headers RELATIVE ${PROJECT_SOURCE_DIR}/include/bondlaw ${PROJECT_SOURCE_DIR}/include/bondlaw/*.hpp)
set(BONDLAW_UNIT_TESTS reference stability extremes)
foreach(header IN LISTS bondlaw_headers)
  string(REGEX REPLACE "\\.hpp$" "" name ${header})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.cpp)
    message(FATAL_ERROR "include/bondlaw/${header} has no test: write tests/test_${name}.cpp")
  endif()
  if(name STREQUAL "eigen" AND NOT TARGET bondlaw::eigen)
    continue()
  endif()
  list(APPEND BONDLAW_UNIT_TESTS ${name})
endforeach()
foreach(name IN LISTS BONDLAW_UNIT_TESTS)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest bondlaw_project_flags)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME ${name} COMMAND test_${name})
endforeach()
if(TARGET test_eigen)
  target_link_libraries(test_eigen PRIVATE bondlaw::eigen)
endif()
target_compile_definitions(test_config PRIVATE BONDLAW_PROJECT_VERSION="${PROJECT_VERSION}")

# The batched pass against the scalar step for every feature set the library
# admits (104), in four programs; at the x86-64 baseline (no FMA to contract
# into) both paths round alike: bit for bit. Their compilation is the
# suite's largest (~10 minutes each under the sanitizers); scripts/test.sh
# builds them with gcc only (clang and the sanitizers run the named sets of
# test_batch).
option(BONDLAW_TEST_ALL_FEATURE_SETS "Build the batched-against-scalar tests for all 104 feature sets" ON)
set(bondlaw_feature_set_parts 0 1 2 3)
if(NOT BONDLAW_TEST_ALL_FEATURE_SETS)
  set(bondlaw_feature_set_parts)
endif()
foreach(part IN LISTS bondlaw_feature_set_parts)
  add_executable(test_batch_features_${part} test_batch_features_${part}.cpp)
  target_link_libraries(test_batch_features_${part} PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest
                        bondlaw_project_flags)
  target_compile_options(test_batch_features_${part} PRIVATE -ffp-contract=off)
  add_test(NAME batch_features_${part} COMMAND test_batch_features_${part})
endforeach()

# The batched pass again, compiled for this machine's vector units (the
# benchmarks' setting: the AVX-512 or AVX2 code must agree with the scalar
# step too). Without contraction both paths do the same operations: bit for
# bit; with it, as a host builds, each path contracts a * b + c into FMAs
# where it likes and the histories drift apart by a few ulps a step (64 eps
# of each value's scale after the 200 steps of the test).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native BONDLAW_HAVE_MARCH_NATIVE)
if(BONDLAW_HAVE_MARCH_NATIVE)
  foreach(variant IN ITEMS native native_fma)
    add_executable(test_batch_${variant} test_batch.cpp)
    target_link_libraries(test_batch_${variant} PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest
                          bondlaw_project_flags)
    target_compile_options(test_batch_${variant} PRIVATE -march=native)
    add_test(NAME batch_${variant} COMMAND test_batch_${variant})
  endforeach()
  target_compile_options(test_batch_native PRIVATE -ffp-contract=off)
  target_compile_definitions(test_batch_native_fma PRIVATE BONDLAW_TEST_BATCH_EPS=64)
  # The contact tests once more for this machine: with AVX the parallel
  # bond's four vectors turn 4-wide in double too (without it, as a pair and
  # two single turns), and the frame-turn test holds the 4-wide set to the
  # single turn. Without contraction, as the bit-for-bit checks (pure and
  # in-place steps) need: GCC may contract a * b + c into FMAs differently
  # where the same step is inlined into different code.
  add_executable(test_contact_native test_contact.cpp)
  target_link_libraries(test_contact_native PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest
                        bondlaw_project_flags)
  target_include_directories(test_contact_native PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_compile_options(test_contact_native PRIVATE -march=native -ffp-contract=off)
  add_test(NAME contact_native COMMAND test_contact_native)
endif()
# And with pass 1 cloned for x86-64-v4, v3, AVX2 and the baseline (GCC's
# target_clones), as a host built for the baseline target clones it: the
# clone the loader picks here must match the scalar step bit for bit too.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT BONDLAW_SANITIZE)
  add_executable(test_batch_clones test_batch_clones.cpp)
  target_link_libraries(test_batch_clones PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest
                        bondlaw_project_flags)
  target_compile_options(test_batch_clones PRIVATE -ffp-contract=off -fno-trapping-math)
  add_test(NAME batch_clones COMMAND test_batch_clones)
endif()

# The batched pass once more for AVX2 without AVX-512, where its bin index
# comes from the bits (FailureFit::wide_bin_of) and GCC needs
# -fno-trapping-math to vectorize (docs/performance.md); only where this
# machine runs AVX2 code.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo bondlaw_cpuinfo)
  check_cxx_compiler_flag(-march=x86-64-v3 BONDLAW_HAVE_MARCH_X86_64_V3)
  if(BONDLAW_HAVE_MARCH_X86_64_V3 AND bondlaw_cpuinfo MATCHES " avx2 " AND bondlaw_cpuinfo MATCHES " fma ")
    add_executable(test_batch_avx2 test_batch.cpp)
    target_link_libraries(test_batch_avx2 PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest
                          bondlaw_project_flags)
    target_compile_options(test_batch_avx2 PRIVATE -march=x86-64-v3 -fno-trapping-math -ffp-contract=off)
    add_test(NAME batch_avx2 COMMAND test_batch_avx2)
  endif()
endif()

# The README's C++ snippet, compiled and run as it stands.
add_test(NAME readme_snippet COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/programs/readme_snippet.sh ${CMAKE_CXX_COMPILER}
                                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/readme_snippet)
# A consumer project builds against the installed package (find_package).
if(NOT BONDLAW_SANITIZE)
  add_test(NAME install_and_consume
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()

# Compiler messages name a feature set by its switches (features.hpp): a
# misuse is compiled and its diagnostic searched (GCC; Clang prints values only).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME compile_message_feature_names
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
                   ${CMAKE_CURRENT_SOURCE_DIR}/compile_messages/feature_names.cpp)
  set_tests_properties(compile_message_feature_names PROPERTIES
                       PASS_REGULAR_EXPRESSION "ContactLaw<double, bondlaw::Features{bondlaw::feature::rolling{true}, bondlaw::feature::twisting{true}, bondlaw::feature::bonds{false}")
endif()

# The batched pass stays vectorized (GCC's report, AVX2; a conditional in the
# step once made it scalar, 5x slower, and no test noticed).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND BONDLAW_HAVE_MARCH_X86_64_V3)
  add_test(NAME compile_batch_vectorized
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/vectorized_work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_messages/vectorized.cmake)
endif()

# Device compilation of the step (CUDA): built and run when nvcc is found.
# Without a GPU the program only reports that it compiled.
option(BONDLAW_BUILD_CUDA_TEST "Compile the CUDA kernel test when nvcc is found" ON)
if(BONDLAW_BUILD_CUDA_TEST AND NOT BONDLAW_SANITIZE)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    enable_language(CUDA)
    # cpu_batch.cpp: the CPU batched path the GPU is timed against, built by the host compiler.
    add_executable(test_cuda_step cuda/step_kernel.cu cuda/cpu_batch.cpp)
    set_target_properties(test_cuda_step PROPERTIES CUDA_STANDARD 20 CUDA_ARCHITECTURES 90)
    # (CMake 3.25 does not know how to ask nvcc 13 for C++20, so say it here.)
    target_compile_options(test_cuda_step PRIVATE
                           $<$<COMPILE_LANGUAGE:CUDA>:-std=c++20 --expt-relaxed-constexpr -Werror=all-warnings>)
    target_link_libraries(test_cuda_step PRIVATE bondlaw::bondlaw)
    set_source_files_properties(cuda/cpu_batch.cpp PROPERTIES COMPILE_OPTIONS
                                "$<$<BOOL:${BONDLAW_HAVE_MARCH_NATIVE}>:-march=native>;-fno-math-errno;-Wall;-Wextra;-Wpedantic;$<$<BOOL:${BONDLAW_WARNINGS_AS_ERRORS}>:-Werror>")
    add_test(NAME cuda_step COMMAND test_cuda_step)
  else()
    message(STATUS "bondlaw: nvcc not found, CUDA compile test skipped")
  endif()
endif()

# docs/reference.md: generated from the headers (python3, standard library
# only) and current; its examples compiled with warnings as errors and run.
add_test(NAME reference_current COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/programs/reference_current.sh
                                        ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/reference_current)
foreach(example IN ITEMS scalar_step batch_step host_arrays checkpoint cementation)
  add_executable(reference_example_${example} programs/reference/${example}.cpp)
  target_link_libraries(reference_example_${example} PRIVATE bondlaw::bondlaw bondlaw_project_flags)
  target_compile_options(reference_example_${example} PRIVATE -Werror)
  add_test(NAME reference_example_${example} COMMAND reference_example_${example})
endforeach()
