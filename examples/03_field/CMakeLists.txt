# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/03_field -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_field LANGUAGES CXX)
endif()
if(NOT TARGET clog::clog)
  find_package(clog REQUIRED COMPONENTS core electrostatics io)  # clog::clog: these modules
endif()

add_executable(clog_field field.cpp)
target_link_libraries(clog_field PRIVATE clog::clog)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_field)
endif()
