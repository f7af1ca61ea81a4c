cmake_minimum_required(VERSION 3.20)
project(bondlaw VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only 3D bonded contact law (Shen, Jiang & Thornton 2016) for DEM codes")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/BondlawPrograms.cmake)

set(BONDLAW_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(BONDLAW_IS_TOP_LEVEL ON)
endif()

# A top-level build builds everything (tests, benchmarks, examples, figure
# tools, the LAMMPS driver when LAMMPS is found), a subproject nothing;
# BONDLAW_LIBRARY_ONLY=ON builds nothing either (to install the headers and
# the package: README), each BONDLAW_BUILD_* can still be set on its own.
option(BONDLAW_LIBRARY_ONLY "Only the library: every BONDLAW_BUILD_* defaults to OFF" OFF)
set(bondlaw_build_default ${BONDLAW_IS_TOP_LEVEL})
if(BONDLAW_LIBRARY_ONLY)
  set(bondlaw_build_default OFF)
endif()
option(BONDLAW_BUILD_TESTS "Build the doctest unit tests" ${bondlaw_build_default})
option(BONDLAW_BUILD_BENCHMARKS "Build the Google Benchmark executable bondlaw_bench" ${bondlaw_build_default})
option(BONDLAW_BUILD_EXAMPLES "Build the examples" ${bondlaw_build_default})
option(BONDLAW_BUILD_TOOLS "Build the programs that generate the documentation figures" ${bondlaw_build_default})
option(BONDLAW_BUILD_LAMMPS "Build the LAMMPS driver lmp_bondlaw (bond_style bondlaw) when LAMMPS is found"
       ${bondlaw_build_default})
option(BONDLAW_BUILD_FUZZERS "Build the libFuzzer target fuzz_step (clang)" OFF)
option(BONDLAW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(BONDLAW_SANITIZE "Build tests with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# The core headers need nothing but C++20; only the host adapters of
# <bondlaw/eigen.hpp> need Eigen: target bondlaw::eigen, made when Eigen is found.
add_library(bondlaw INTERFACE)
add_library(bondlaw::bondlaw ALIAS bondlaw)
target_compile_features(bondlaw INTERFACE cxx_std_20)
target_include_directories(bondlaw INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# The flags the library's hot paths want in a host's translation units
# (docs/contact-law.md): -fno-math-errno (sqrt without an errno branch, so
# loops vectorize) and, with GCC, -fno-tree-slp-vectorize (the scalar step's
# 3-vectors without shuffles). Opt-in: link bondlaw::recommended_flags.
add_library(bondlaw_recommended_flags INTERFACE)
add_library(bondlaw::recommended_flags ALIAS bondlaw_recommended_flags)
set_target_properties(bondlaw_recommended_flags PROPERTIES EXPORT_NAME recommended_flags)
target_compile_options(bondlaw_recommended_flags INTERFACE -fno-math-errno
                       $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)

find_package(Eigen3 3.3 QUIET NO_MODULE)
set(bondlaw_exported_targets bondlaw bondlaw_recommended_flags)
if(Eigen3_FOUND)
  add_library(bondlaw_eigen INTERFACE)
  add_library(bondlaw::eigen ALIAS bondlaw_eigen)
  set_target_properties(bondlaw_eigen PROPERTIES EXPORT_NAME eigen)
  target_link_libraries(bondlaw_eigen INTERFACE bondlaw Eigen3::Eigen)
else()
  message(STATUS "bondlaw: Eigen3 not found (Debian: libeigen3-dev): no bondlaw::eigen adapter target")
endif()

# Flags for the project's own programs (never exported to consumers).
add_library(bondlaw_project_flags INTERFACE)
target_compile_options(bondlaw_project_flags INTERFACE -fno-math-errno -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${BONDLAW_WARNINGS_AS_ERRORS}>:-Werror>)
if(BONDLAW_SANITIZE)
  target_compile_options(bondlaw_project_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(bondlaw_project_flags INTERFACE -fsanitize=address,undefined)
endif()

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${bondlaw_exported_targets} EXPORT bondlawTargets)
install(EXPORT bondlawTargets NAMESPACE bondlaw:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bondlaw)
# The Eigen adapter target in its own file: the package needs Eigen only
# where a consumer has it (bondlawConfig.cmake looks for it quietly).
if(Eigen3_FOUND)
  install(TARGETS bondlaw_eigen EXPORT bondlawEigenTargets)
  install(EXPORT bondlawEigenTargets NAMESPACE bondlaw:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bondlaw)
endif()
configure_package_config_file(cmake/bondlawConfig.cmake.in ${PROJECT_BINARY_DIR}/bondlawConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bondlaw)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bondlawConfigVersion.cmake COMPATIBILITY SameMinorVersion
                                 ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/bondlawConfig.cmake ${PROJECT_BINARY_DIR}/bondlawConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bondlaw)

if(BONDLAW_BUILD_TESTS)
  enable_testing()
  find_package(doctest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(BONDLAW_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(BONDLAW_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BONDLAW_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(BONDLAW_BUILD_LAMMPS AND NOT BONDLAW_SANITIZE)
  add_subdirectory(integrations/lammps)
endif()
# The Python module: on when pybind11, Python and numpy are found (not under
# the sanitizers: an instrumented module cannot load into the interpreter).
option(BONDLAW_BUILD_PYTHON "Build the Python module bondlaw (pybind11, numpy) when they are found"
       ${bondlaw_build_default})
if(BONDLAW_BUILD_PYTHON AND NOT BONDLAW_SANITIZE)
  add_subdirectory(python)
endif()
# The example programs the Python package calls, installed inside it (bondlaw/programs).
if(TARGET bondlaw_python_core AND TARGET cemented_triaxial AND TARGET bonded_pair)
  install(TARGETS cemented_triaxial bonded_pair RUNTIME DESTINATION ${BONDLAW_PYTHON_INSTALL_DIR}/bondlaw/programs)
endif()
# The demo's numbers: the docs' (README.md, docs/validation.md) are those of
# the committed runs in docs/demo (tools/demo_report.py, standard library),
# and this build's demo run falls in their range (GCC: the demo's default
# compiler, that of the committed runs).
find_program(BONDLAW_PYTHON3 python3)
if(BONDLAW_BUILD_TESTS AND BONDLAW_PYTHON3)
  add_test(NAME demo_ranges_current COMMAND ${BONDLAW_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/demo_report.py ranges --check)
  add_test(NAME demo_docs_current COMMAND ${BONDLAW_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/demo_report.py docs --check)
  if(BONDLAW_BUILD_EXAMPLES AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT BONDLAW_SANITIZE)
    add_test(NAME demo_in_range
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/demo_in_range.sh $<TARGET_FILE:cemented_triaxial>
                     ${BONDLAW_PYTHON3} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_demo_in_range)
    # One thread (the results do not depend on it): beside ctest's other tests, two would oversubscribe the cores.
    set_tests_properties(demo_in_range PROPERTIES LABELS slow TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endif()
# The programs' command lines and outputs as a user meets them (after every
# subdirectory: make_sample comes with the LAMMPS integration).
if(BONDLAW_BUILD_TESTS AND BONDLAW_BUILD_EXAMPLES)
  set(bondlaw_make_sample "")
  if(TARGET make_sample)
    set(bondlaw_make_sample $<TARGET_FILE:make_sample>)
  endif()
  add_test(NAME program_command_lines
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/command_lines.sh $<TARGET_FILE:bonded_pair>
                   $<TARGET_FILE:cemented_triaxial> $<TARGET_FILE:bond_properties> ${bondlaw_make_sample}
                   ${PROJECT_BINARY_DIR}/test_command_lines)
  set_tests_properties(program_command_lines PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endif()
