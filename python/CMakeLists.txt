# The Python module (pybind11 and numpy from Debian): bondlaw._core and the
# package around it, usable from the build tree (PYTHONPATH=<build>/python)
# and installed into Debian's python3 by `cmake --install`.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy and pybind11 the module is built against
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "bondlaw: Python 3 development files or pybind11 not found (Debian: python3-dev pybind11-dev "
                 "python3-numpy): no Python module")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE bondlaw_numpy_missing
                OUTPUT_QUIET ERROR_QUIET)
if(bondlaw_numpy_missing)
  message(STATUS "bondlaw: numpy not found for ${Python_EXECUTABLE} (Debian: python3-numpy): no Python module")
  return()
endif()

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/bondlaw)
# No LTO (pybind11's default in Release: a serial link of minutes on small machines, nothing gained here).
pybind11_add_module(bondlaw_python_core NO_EXTRAS module.cpp)
set_target_properties(bondlaw_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(bondlaw_python_core PRIVATE bondlaw::bondlaw)
# The library's recommended flags (sqrt without errno: the batched pass vectorizes); warnings as the project's.
target_compile_options(bondlaw_python_core PRIVATE -fno-math-errno -Wall -Wextra
                       $<$<BOOL:${BONDLAW_WARNINGS_AS_ERRORS}>:-Werror>)
option(BONDLAW_PYTHON_NATIVE "Build the Python module for this machine's vector units (-march=native)" OFF)
if(BONDLAW_PYTHON_NATIVE)
  target_compile_options(bondlaw_python_core PRIVATE -march=native)
endif()

# The pure-Python part, copied next to the module at build time.
file(GLOB bondlaw_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bondlaw/*.py)
set(bondlaw_python_copies "")
foreach(source IN LISTS bondlaw_python_sources)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${source} ${package_dir}/${name}
                     DEPENDS ${source})
  list(APPEND bondlaw_python_copies ${package_dir}/${name})
endforeach()
# Where the example programs are (the test runners call them).
set(bondlaw_examples_dir "")
if(BONDLAW_BUILD_EXAMPLES)
  set(bondlaw_examples_dir ${PROJECT_BINARY_DIR}/examples)
endif()
file(GENERATE OUTPUT ${package_dir}/_paths.py CONTENT "examples_dir = \"${bondlaw_examples_dir}\"\n")
add_custom_target(bondlaw_python ALL DEPENDS ${bondlaw_python_copies})
add_dependencies(bondlaw_python_core bondlaw_python)

# Debian: /usr/local/lib/python3.X/dist-packages for the default prefix, on Debian's sys.path
# (scripts/python.sh gives the chosen interpreter's site-packages, an absolute path).
set(BONDLAW_PYTHON_INSTALL_DIR "lib/python3.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
    "Where cmake --install puts the bondlaw package, relative to the prefix or absolute")
install(TARGETS bondlaw_python_core LIBRARY DESTINATION ${BONDLAW_PYTHON_INSTALL_DIR}/bondlaw)
install(FILES ${bondlaw_python_sources} DESTINATION ${BONDLAW_PYTHON_INSTALL_DIR}/bondlaw)
# The installed package finds the example programs beside it (bondlaw/programs), not in a build tree.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/installed_paths.py CONTENT "examples_dir = \"\"\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed_paths.py DESTINATION ${BONDLAW_PYTHON_INSTALL_DIR}/bondlaw
        RENAME _paths.py)

if(BONDLAW_BUILD_TESTS)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;BONDLAW_FORMULA_REFERENCE=$<TARGET_FILE:python_formula_reference>")
  # The formulas as a C++ host computes them (same flags as the module): the bit-for-bit reference.
  add_executable(python_formula_reference tests/formula_reference.cpp)
  target_link_libraries(python_formula_reference PRIVATE bondlaw::bondlaw)
  target_compile_options(python_formula_reference PRIVATE -fno-math-errno)
endif()
