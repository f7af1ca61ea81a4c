find_package(benchmark REQUIRED)
add_executable(bondlaw_bench bench_formulas.cpp bench_step.cpp)
target_link_libraries(bondlaw_bench PRIVATE bondlaw::bondlaw benchmark::benchmark benchmark::benchmark_main
                      bondlaw_project_flags)
set(BONDLAW_BENCH_ARCH "native" CACHE STRING "-march for bondlaw_bench (native: this machine's vector units)")
target_compile_options(bondlaw_bench PRIVATE -march=${BONDLAW_BENCH_ARCH})
add_executable(accuracy_study accuracy_study.cpp)
target_link_libraries(accuracy_study PRIVATE bondlaw::bondlaw bondlaw_project_flags)
target_include_directories(accuracy_study PRIVATE ${PROJECT_SOURCE_DIR}/examples)

# Instruction counts need code valgrind can run: no AVX-512.
add_executable(step_instructions step_instructions.cpp)
target_link_libraries(step_instructions PRIVATE bondlaw::bondlaw bondlaw_project_flags)
target_compile_options(step_instructions PRIVATE -march=x86-64-v3)

if(BONDLAW_BUILD_TESTS)
  # Proves the benchmarks run (one short repetition); timings come from bondlaw_bench itself.
  add_test(NAME bench_smoke COMMAND bondlaw_bench --benchmark_min_time=0.001 --benchmark_filter=/1000$|formulas)
endif()
if(BONDLAW_BUILD_TESTS)
  add_executable(test_accuracy ${PROJECT_SOURCE_DIR}/tests/test_accuracy.cpp)
  target_link_libraries(test_accuracy PRIVATE bondlaw_test_main doctest::doctest bondlaw_project_flags)
  target_compile_definitions(test_accuracy PRIVATE ACCURACY_STUDY_EXE="$<TARGET_FILE:accuracy_study>")
  add_dependencies(test_accuracy accuracy_study)
  add_test(NAME accuracy_study COMMAND test_accuracy)
endif()
