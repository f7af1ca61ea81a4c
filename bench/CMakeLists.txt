find_package(benchmark REQUIRED)
add_executable(bondlaw_bench bench_formulas.cpp bench_step.cpp bench_storage.cpp)
target_link_libraries(bondlaw_bench PRIVATE bondlaw::bondlaw benchmark::benchmark benchmark::benchmark_main
                      bondlaw_project_flags)
set(BONDLAW_BENCH_ARCH "native" CACHE STRING "-march for bondlaw_bench (native: this machine's vector units)")
target_compile_options(bondlaw_bench PRIVATE -march=${BONDLAW_BENCH_ARCH})
# GCC's basic-block (SLP) vectorizer packs the scalar step's 3-vectors with
# shuffles and spills: without it the scalar float step is ~1.6x faster and
# the double one the same or faster; loops still vectorize. The flag
# docs/contact-law.md recommends to hosts; the instruction counter uses it too.
set(bondlaw_scalar_step_flags $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)
target_compile_options(bondlaw_bench PRIVATE ${bondlaw_scalar_step_flags})
bondlaw_program(accuracy_study accuracy_study.cpp)
target_include_directories(accuracy_study PRIVATE ${PROJECT_SOURCE_DIR}/examples)

# Instruction counts need code valgrind can run: no AVX-512.
bondlaw_program(step_instructions step_instructions.cpp)
target_compile_options(step_instructions PRIVATE -march=x86-64-v3 ${bondlaw_scalar_step_flags})

if(BONDLAW_BUILD_TESTS)
  # Proves the benchmarks run (one short repetition); timings come from bondlaw_bench itself.
  add_test(NAME bench_smoke COMMAND bondlaw_bench --benchmark_min_time=0.001 --benchmark_filter=/1000$|formulas)
endif()
bondlaw_program_test(accuracy_study test_accuracy.cpp accuracy_study ACCURACY_STUDY_EXE)
