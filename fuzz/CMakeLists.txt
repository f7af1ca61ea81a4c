# The corpus replay runs in every test build; the libFuzzer target needs clang.
file(GLOB BONDLAW_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*)
bondlaw_program(fuzz_replay replay.cpp fuzz_step.cpp)
add_test(NAME fuzz_corpus_replay COMMAND fuzz_replay ${BONDLAW_FUZZ_CORPUS})

if(BONDLAW_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BONDLAW_BUILD_FUZZERS needs clang (libFuzzer)")
  endif()
  add_executable(fuzz_step fuzz_step.cpp)
  target_link_libraries(fuzz_step PRIVATE bondlaw::bondlaw bondlaw_project_flags)
  target_compile_options(fuzz_step PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g)
  target_link_options(fuzz_step PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
