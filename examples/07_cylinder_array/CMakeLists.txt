# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/07_cylinder_array -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_cylinder_array LANGUAGES CXX)
endif()
if(NOT TARGET clog::fluid)
  find_package(clog REQUIRED COMPONENTS fluid io)
endif()

add_executable(clog_cylinder_array cylinder_array.cpp)
target_link_libraries(clog_cylinder_array PRIVATE clog::fluid clog::io)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_cylinder_array)
endif()
