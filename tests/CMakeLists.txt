add_library(bondlaw_test_main OBJECT main.cpp)
target_link_libraries(bondlaw_test_main PUBLIC doctest::doctest bondlaw_project_flags)

# One test program per header (tests mirror include/bondlaw/).
set(BONDLAW_UNIT_TESTS reference geometry stiffness strength failure parameters contact features timestep batch)
foreach(name IN LISTS BONDLAW_UNIT_TESTS)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE bondlaw::bondlaw bondlaw_test_main doctest::doctest bondlaw_project_flags)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND test_${name})
endforeach()

# A consumer project builds against the installed package (find_package).
if(NOT BONDLAW_SANITIZE)
  add_test(NAME install_and_consume
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
