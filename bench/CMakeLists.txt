find_package(benchmark REQUIRED)
add_executable(bondlaw_bench bench_formulas.cpp)
target_link_libraries(bondlaw_bench PRIVATE bondlaw::bondlaw benchmark::benchmark benchmark::benchmark_main
                      bondlaw_project_flags)
target_compile_options(bondlaw_bench PRIVATE -march=x86-64-v2)
if(BONDLAW_BUILD_TESTS)
  # Proves the benchmarks run (one short repetition); timings come from bondlaw_bench itself.
  add_test(NAME bench_smoke COMMAND bondlaw_bench --benchmark_min_time=0.001)
endif()
