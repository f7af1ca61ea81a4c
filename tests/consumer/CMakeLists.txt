cmake_minimum_required(VERSION 3.20)
project(bondlaw_consumer LANGUAGES CXX)
find_package(bondlaw 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bondlaw::bondlaw bondlaw::recommended_flags)
# run.cmake hides Eigen from this project: the package must not need it.
if(CMAKE_DISABLE_FIND_PACKAGE_Eigen3 AND TARGET bondlaw::eigen)
  message(FATAL_ERROR "bondlaw::eigen defined although Eigen3 is hidden")
endif()
