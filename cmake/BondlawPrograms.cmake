# Helpers for the project's own programs and the tests that run them.

# An executable of the project: bondlaw plus the project's warning/sanitizer
# flags; it includes the shared program helpers as "cli/options.hpp",
# "cli/output.hpp" and the reference integrator as "dem/dem.hpp".
function(bondlaw_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bondlaw::bondlaw bondlaw_project_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
endfunction()

# A test that runs `program` and passes when its output matches `regex`.
function(bondlaw_output_test name program regex)
  if(BONDLAW_BUILD_TESTS)
    add_test(NAME ${name} COMMAND ${program})
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
  endif()
endfunction()

# A doctest program (tests/<source>) that runs `program`, whose path it gets as
# the string macro `macro`; registered as test `name`.
function(bondlaw_program_test name source program macro)
  if(BONDLAW_BUILD_TESTS)
    set(exe test_${name})
    add_executable(${exe} ${PROJECT_SOURCE_DIR}/tests/${source})
    target_link_libraries(${exe} PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest bondlaw_project_flags)
    target_compile_definitions(${exe} PRIVATE ${macro}="$<TARGET_FILE:${program}>")
    add_dependencies(${exe} ${program})
    add_test(NAME ${name} COMMAND ${exe})
  endif()
endfunction()

# The reference integrator's programs (cemented_triaxial, make_sample) step
# their contacts with the batched pass, which vectorizes only for AVX2 or
# wider; compiled for this machine by default. Without FMA contraction their
# results do not depend on the target (the same bits as the x86-64 baseline).
# The default -march of such programs: native where the compiler takes it
# (they are built where they run), else the compiler's default.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native BONDLAW_HAVE_MARCH_NATIVE)
if(BONDLAW_HAVE_MARCH_NATIVE)
  set(bondlaw_native_arch_default native)
else()
  set(bondlaw_native_arch_default "")
endif()
set(BONDLAW_INTEGRATOR_ARCH "${bondlaw_native_arch_default}" CACHE STRING
    "-march for the reference integrator's programs (empty: the compiler's default target)")
function(bondlaw_integrator_flags name)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  if(BONDLAW_INTEGRATOR_ARCH)
    target_compile_options(${name} PRIVATE -march=${BONDLAW_INTEGRATOR_ARCH})
  endif()
endfunction()
