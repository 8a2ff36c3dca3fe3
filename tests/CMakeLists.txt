# Catch2 (v2) tests, one executable per module, each TEST_CASE discovered as its own ctest test.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(clog_test_main OBJECT support/catch_main.cpp)
target_link_libraries(clog_test_main PUBLIC Catch2::Catch2)

set(CLOG_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# A suite that links a module switched off (CLOG_BUILD_<MODULE>=OFF) is left out, with a message.
function(clog_add_test_suite module)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  clog_modules_missing(missing ${ARG_LIBS})
  if(missing)
    message(STATUS "tests/${module} left out: it needs ${missing}")
    return()
  endif()
  set(target clog_tests_${module})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE clog_test_main ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${CLOG_TESTS_DIR}/support)
  target_compile_definitions(${target} PRIVATE
    CLOG_TEST_SOURCE_DIR="${CLOG_TESTS_DIR}")
  clog_set_warnings(${target})
  catch_discover_tests(${target} TEST_PREFIX "${module}/" PROPERTIES LABELS ${module})
endfunction()

add_subdirectory(core)
add_subdirectory(contact)
add_subdirectory(electrostatics)
add_subdirectory(drag)
add_subdirectory(fluid)
add_subdirectory(coupling)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(package)

# Every repository path the docs and headers mention exists.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "docs: every path the docs name exists"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_doc_paths.py ${PROJECT_SOURCE_DIR})
  set_tests_properties("docs: every path the docs name exists" PROPERTIES LABELS docs)
endif()
