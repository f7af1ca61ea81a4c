# LAMMPS integration: bond_style bondlaw in a driver executable that links
# Debian's liblammps (no PLUGIN package there), its tests and benchmark.
find_package(LAMMPS QUIET CONFIG)
find_package(MPI QUIET COMPONENTS CXX)
if(NOT LAMMPS_FOUND OR NOT MPI_FOUND)
  message(STATUS "bondlaw: LAMMPS or MPI not found (Debian: liblammps-dev libfmt-dev libopenmpi-dev openmpi-bin): "
                 "skipping the LAMMPS integration")
  return()
endif()
find_program(BONDLAW_MPIEXEC NAMES mpirun mpiexec)

add_executable(lmp_bondlaw lmp_bondlaw.cpp bond_bondlaw.cpp cement_bondlaw.cpp deck_bondlaw.cpp fix_bondlaw.cpp
                           state_bondlaw.cpp)
# LAMMPS's headers are not -Wpedantic/-Wshadow clean: they come in as system headers.
target_link_libraries(lmp_bondlaw PRIVATE bondlaw::bondlaw LAMMPS::lammps MPI::MPI_CXX)
target_compile_options(lmp_bondlaw PRIVATE -Wall -Wextra $<$<BOOL:${BONDLAW_WARNINGS_AS_ERRORS}>:-Werror>)
# The bond style's own code generation (LAMMPS itself is Debian's baseline
# build). native: this machine's vector units, where the batched bond step
# vectorizes (the driver is built where it runs); empty: the compiler's default
# (x86-64 baseline, where GCC leaves the batch scalar: ~2x slower per bond).
set(BONDLAW_LAMMPS_ARCH "${bondlaw_native_arch_default}" CACHE STRING
    "-march for bond_style bondlaw (native: this machine; empty: compiler default)")
# GCC's basic-block (SLP) vectorizer costs the inlined bond step ~100 of its
# instructions here (docs/contact-law.md): off for the bond style.
target_compile_options(lmp_bondlaw PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)
# As for the library's own targets: sqrt without errno (a branch per call), so
# that the batch's kinematics loop vectorizes.
target_compile_options(lmp_bondlaw PRIVATE -fno-math-errno)
# GCC if-converts the batch's floating-point selects only where they cannot
# trap: without AVX-512's masked operations (an AVX2 or baseline target) the
# batched bond step stays scalar unless it may assume no traps. Changes no
# rounding (docs/performance.md).
target_compile_options(lmp_bondlaw PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-trapping-math>)
if(BONDLAW_LAMMPS_ARCH)
  target_compile_options(lmp_bondlaw PRIVATE -march=${BONDLAW_LAMMPS_ARCH})
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The default target: the batch loop cloned for AVX2 as well, picked at load time (bond_bondlaw.cpp).
  target_compile_definitions(lmp_bondlaw PRIVATE BONDLAW_LAMMPS_TARGET_CLONES)
endif()
# bondlaw/cement computes gaps and bond contents as the reference integrator
# does, to the last bit (the same bonds and Db as make_sample): no FMA contraction.
set_source_files_properties(cement_bondlaw.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The state file's converter to the library's checkpoint and back (tools/, no LAMMPS).
bondlaw_program(lammps_state ${PROJECT_SOURCE_DIR}/tools/lammps_state.cpp)

# The sample generator uses only the library and the reference integrator.
find_package(OpenMP COMPONENTS CXX)
bondlaw_program(make_sample make_sample.cpp)
bondlaw_integrator_flags(make_sample)
if(OpenMP_CXX_FOUND)
  target_link_libraries(make_sample PRIVATE OpenMP::OpenMP_CXX)
endif()

if(BONDLAW_BUILD_TESTS)
  set_directory_properties(PROPERTIES LABELS lammps)  # ctest -L lammps
  set(deck_dir ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME lammps_unbonded_pair
           COMMAND bash ${deck_dir}/tests/unbonded_pair.sh $<TARGET_FILE:lmp_bondlaw> ${deck_dir}/in.unbonded_pair
                   ${CMAKE_CURRENT_BINARY_DIR}/test_unbonded_pair)
  if(TARGET bonded_pair)
    add_test(NAME lammps_bonded_pair
             COMMAND bash ${deck_dir}/tests/bonded_pair.sh $<TARGET_FILE:lmp_bondlaw> $<TARGET_FILE:bonded_pair>
                     ${deck_dir}/in.bonded_pair ${CMAKE_CURRENT_BINARY_DIR}/test_bonded_pair)
  endif()
  if(BONDLAW_MPIEXEC)
    add_test(NAME lammps_sample_ranks
             COMMAND bash ${deck_dir}/tests/sample_ranks.sh $<TARGET_FILE:lmp_bondlaw> $<TARGET_FILE:make_sample>
                     ${deck_dir}/in.cemented_sample ${BONDLAW_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/test_sample_ranks)
    set_tests_properties(lammps_sample_ranks PROPERTIES TIMEOUT 300)
    add_test(NAME lammps_fix_order
             COMMAND bash ${deck_dir}/tests/fix_order.sh $<TARGET_FILE:lmp_bondlaw> ${BONDLAW_MPIEXEC}
                     ${CMAKE_CURRENT_BINARY_DIR}/test_fix_order)
    # Real use: several runs, restarts, bad input and failed writes, the outputs LAMMPS users expect.
    foreach(name IN ITEMS runs restart cement)
      add_test(NAME lammps_${name}
               COMMAND bash ${deck_dir}/tests/${name}.sh $<TARGET_FILE:lmp_bondlaw> $<TARGET_FILE:make_sample>
                       ${deck_dir}/in.cemented_sample ${BONDLAW_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/test_${name})
      set_tests_properties(lammps_${name} PROPERTIES TIMEOUT 300)
    endforeach()
    if(TARGET cemented_triaxial)
      add_test(NAME lammps_triaxial
               COMMAND bash ${deck_dir}/tests/triaxial.sh $<TARGET_FILE:lmp_bondlaw> $<TARGET_FILE:cemented_triaxial>
                       ${deck_dir}/in.cemented_triaxial ${BONDLAW_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/test_triaxial)
      set_tests_properties(lammps_triaxial PROPERTIES TIMEOUT 300)
      # The triaxial deck's records across a crash and on a full disk, and the input it refuses.
      foreach(name IN ITEMS continuation full_disk input)
        add_test(NAME lammps_triaxial_${name}
                 COMMAND bash ${deck_dir}/tests/triaxial_${name}.sh $<TARGET_FILE:lmp_bondlaw>
                         $<TARGET_FILE:cemented_triaxial> ${deck_dir}/in.cemented_triaxial ${BONDLAW_MPIEXEC}
                         ${CMAKE_CURRENT_BINARY_DIR}/test_triaxial_${name})
      endforeach()
      # Continued from a data file and its state file, against a restart file.
      add_test(NAME lammps_state_triaxial
               COMMAND bash ${deck_dir}/tests/state_triaxial.sh $<TARGET_FILE:lmp_bondlaw>
                       $<TARGET_FILE:cemented_triaxial> ${deck_dir}/in.cemented_triaxial ${BONDLAW_MPIEXEC}
                       ${CMAKE_CURRENT_BINARY_DIR}/test_state_triaxial)
    endif()
    # The bonds' state through data files and state files (write_data, bondlaw/read_state), the converter.
    add_test(NAME lammps_state
             COMMAND bash ${deck_dir}/tests/state.sh $<TARGET_FILE:lmp_bondlaw> $<TARGET_FILE:make_sample>
                     ${deck_dir}/in.cemented_sample ${BONDLAW_MPIEXEC} $<TARGET_FILE:lammps_state>
                     ${CMAKE_CURRENT_BINARY_DIR}/test_state)
    set_tests_properties(lammps_state PROPERTIES TIMEOUT 300)
    add_test(NAME lammps_input_errors
             COMMAND bash ${deck_dir}/tests/input_errors.sh $<TARGET_FILE:lmp_bondlaw> ${BONDLAW_MPIEXEC}
                     ${CMAKE_CURRENT_BINARY_DIR}/test_input_errors)
    add_test(NAME lammps_outputs
             COMMAND bash ${deck_dir}/tests/outputs.sh $<TARGET_FILE:lmp_bondlaw> ${deck_dir}/in.bonded_pair
                     ${BONDLAW_MPIEXEC} ${CMAKE_CURRENT_BINARY_DIR}/test_outputs)
  else()
    message(STATUS "bondlaw: no mpirun found: skipping the LAMMPS MPI test")
  endif()
endif()
