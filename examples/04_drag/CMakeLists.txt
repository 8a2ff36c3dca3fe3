# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/04_drag -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_drag LANGUAGES CXX)
endif()
if(NOT TARGET clog::drag)
  find_package(clog REQUIRED COMPONENTS drag io)
endif()

# The library target is clog_drag already; the program is named clog_drag by OUTPUT_NAME.
add_executable(clog_example_drag drag.cpp)
set_target_properties(clog_example_drag PROPERTIES OUTPUT_NAME clog_drag)
target_link_libraries(clog_example_drag PRIVATE clog::drag clog::io)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_example_drag)
endif()
