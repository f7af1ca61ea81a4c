bondlaw_program(bond_properties bond_properties.cpp)
bondlaw_output_test(example_bond_properties bond_properties "Kn,b  = [0-9]")

bondlaw_program(host_loop host_loop.cpp)
bondlaw_output_test(example_host_loop host_loop "bond broke \\(tension\\)")

if(TARGET bondlaw::eigen)  # a host with raw arrays, through <bondlaw/eigen.hpp>
  bondlaw_program(raw_arrays raw_arrays.cpp)
  target_link_libraries(raw_arrays PRIVATE bondlaw::eigen)
  bondlaw_output_test(example_raw_arrays raw_arrays "contact 1 \\(spheres 1-2\\) broke by tension")
endif()

bondlaw_program(batched_host batched_host.cpp)  # the batched path on a host's own particle records
bondlaw_output_test(example_batched_host batched_host "first breakage at step [0-9]+, 16 bonds broken")

bondlaw_program(bonded_pair bonded_pair.cpp)
bondlaw_program_test(bonded_pair test_bonded_pair.cpp bonded_pair BONDED_PAIR_EXE)

find_package(OpenMP COMPONENTS CXX)
bondlaw_program(cemented_triaxial cemented_triaxial.cpp)
bondlaw_integrator_flags(cemented_triaxial)
if(OpenMP_CXX_FOUND)
  target_link_libraries(cemented_triaxial PRIVATE OpenMP::OpenMP_CXX)
endif()
bondlaw_program_test(triaxial_reduced test_triaxial.cpp cemented_triaxial CEMENTED_TRIAXIAL_EXE)
if(BONDLAW_BUILD_TESTS)
  # One OpenMP thread unless a case asks for two: beside another test (ctest
  # -j2 on two cores) two spinning threads took 244 s instead of 14 once.
  set_tests_properties(triaxial_reduced PROPERTIES LABELS slow TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
endif()
# The lateral walls within 1 % of the confining stress (the servo), ~15 s.
bondlaw_program_test(triaxial_servo test_triaxial_servo.cpp cemented_triaxial CEMENTED_TRIAXIAL_EXE)
if(BONDLAW_BUILD_TESTS)
  set_tests_properties(triaxial_servo PROPERTIES LABELS slow TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
endif()
