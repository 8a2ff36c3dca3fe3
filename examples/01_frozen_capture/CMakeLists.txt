# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/01_frozen_capture -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_frozen_capture LANGUAGES CXX)
endif()
if(NOT TARGET clog::clog)
  find_package(clog REQUIRED COMPONENTS core coupling drag fluid io)  # clog::clog: these modules
endif()

add_executable(clog_frozen_capture frozen_capture.cpp)
target_link_libraries(clog_frozen_capture PRIVATE clog::clog)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_frozen_capture)
endif()

# A restart from the checkpoint continues the run bit for bit (about 20 s).
if(CLOG_BUILD_TESTS AND TARGET clog_frozen_capture AND NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  add_test(NAME examples/frozen_capture_restart
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:clog_frozen_capture>
                   ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  set_tests_properties(examples/frozen_capture_restart PROPERTIES LABELS examples TIMEOUT 300)
endif()
