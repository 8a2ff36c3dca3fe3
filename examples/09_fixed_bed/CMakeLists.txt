# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/09_fixed_bed -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_fixed_bed LANGUAGES CXX)
endif()
if(NOT TARGET clog::coupling)
  find_package(clog REQUIRED COMPONENTS coupling io)
endif()

add_executable(clog_fixed_bed fixed_bed.cpp)
target_link_libraries(clog_fixed_bed PRIVATE clog::coupling clog::io)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_fixed_bed)
endif()

# A smoke test (well under a second): one bed through the tool, its ratio ≈ 1, bad input refused.
if(CLOG_BUILD_TESTS AND TARGET clog_fixed_bed AND NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  add_test(NAME examples/fixed_bed_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:clog_fixed_bed>)
  set_tests_properties(examples/fixed_bed_smoke PROPERTIES LABELS examples TIMEOUT 60)
endif()
