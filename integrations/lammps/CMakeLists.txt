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

add_executable(lmp_bondlaw lmp_bondlaw.cpp bond_bondlaw.cpp)
# LAMMPS's headers are not -Wpedantic/-Wshadow clean: they come in as system headers.
target_link_libraries(lmp_bondlaw PRIVATE bondlaw::bondlaw LAMMPS::lammps MPI::MPI_CXX)
target_compile_options(lmp_bondlaw PRIVATE -Wall -Wextra $<$<BOOL:${BONDLAW_WARNINGS_AS_ERRORS}>:-Werror>)
