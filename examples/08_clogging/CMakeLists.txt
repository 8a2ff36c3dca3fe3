# Builds in the libclog tree, or on its own against an installed libclog:
#   cmake -S examples/08_clogging -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)  # standalone build
  project(clog_example_clogging LANGUAGES CXX)
endif()
if(NOT TARGET clog::clog)
  find_package(clog REQUIRED COMPONENTS core contact electrostatics drag fluid coupling analysis io)  # clog::clog: these modules
endif()

add_executable(clog_clogging clogging.cpp)
target_link_libraries(clog_clogging PRIVATE clog::clog)
if(COMMAND clog_set_warnings)
  clog_set_warnings(clog_clogging)
endif()

# A smoke test of the full scene (about 20 s): outputs, k/k0 ≈ 1, a restart equal to the straight
# run, the folder guard, SIGINT, a capture measurement on the run's own snapshot (example 06), bad input.
if(CLOG_BUILD_TESTS AND TARGET clog_clogging AND TARGET clog_capture
   AND NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  add_test(NAME examples/clogging_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:clog_clogging>
                   ${CMAKE_CURRENT_BINARY_DIR}/smoke $<TARGET_FILE:clog_capture>)
  set_tests_properties(examples/clogging_smoke PROPERTIES LABELS examples TIMEOUT 300)
endif()

# What is bit-reproducible (about a minute: five short runs): two runs on one thread and two on
# two threads, byte for byte, and one against two threads within the solver tolerance, on the
# default 45 000-cell grid where the gas runs threaded (docs/architecture.md, "Reproducibility").
# Not in the sanitizer leg: it would take minutes there, and the smoke test already runs the same
# code under the sanitizers.
if(CLOG_BUILD_TESTS AND TARGET clog_clogging AND NOT CLOG_SANITIZE
   AND NOT CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  add_test(NAME examples/clogging_threads
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/threads_test.sh $<TARGET_FILE:clog_clogging>
                   ${CMAKE_CURRENT_BINARY_DIR}/threads)
  set_tests_properties(examples/clogging_threads PROPERTIES LABELS examples TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "thread reproducibility test passed")
endif()
