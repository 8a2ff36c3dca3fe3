# The consumer project is configured, built and run against an installed libclog, exactly as a
# user's project would do it: a broken export, config file or header install fails this test.
# It asks for core and io only, with FFTW, SUNDIALS and voro++ made unfindable
# (CMAKE_DISABLE_FIND_PACKAGE_<Package>): the config must not look for the packages of modules
# not asked for.
clog_modules_missing(missing clog::core clog::io)
if(missing)
  message(STATUS "tests/package: the install-and-consume test left out: it needs ${missing}")
else()
  add_test(NAME "package: find_package(clog) from an installed prefix"
    COMMAND ${CMAKE_COMMAND}
      -DCLOG_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
      -DCLOG_SANITIZE=${CLOG_SANITIZE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
  set_tests_properties("package: find_package(clog) from an installed prefix" PROPERTIES
    LABELS package PASS_REGULAR_EXPRESSION "consumer ok: [1-9][0-9]* particles" TIMEOUT 600)
endif()

# A libclog of core and contact only, built and installed from these sources, and a consumer of
# those two components with FFTW, SUNDIALS and voro++ unfindable (reduced_build.cmake; about a
# minute on 2 cores). It builds its own tree without sanitizers whatever CLOG_SANITIZE says, so the
# sanitizer leg (scripts/run_sanitized_tests.sh) would only repeat it: it is left out there.
if(NOT CLOG_SANITIZE)
  add_test(NAME "package: a core+contact build, find_package(clog COMPONENTS core contact)"
    COMMAND ${CMAKE_COMMAND}
      -DCLOG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_core_contact
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/reduced_build
      -P ${CMAKE_CURRENT_SOURCE_DIR}/reduced_build.cmake)
  set_tests_properties("package: a core+contact build, find_package(clog COMPONENTS core contact)"
    PROPERTIES LABELS package TIMEOUT 900
    PASS_REGULAR_EXPRESSION "consumer ok: core and contact.*a consumer requiring analysis is refused")
endif()

# A module whose module is switched off stops the configure, naming both (a configure only, of
# the tree without tests, examples and benchmarks: seconds).
add_test(NAME "package: CLOG_BUILD_ANALYSIS without CLOG_BUILD_ELECTROSTATICS is refused"
  COMMAND ${CMAKE_COMMAND} --fresh -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/refused_build
    -DCLOG_BUILD_ELECTROSTATICS=OFF -DCLOG_BUILD_ANALYSIS=ON
    -DCLOG_BUILD_TESTS=OFF -DCLOG_BUILD_EXAMPLES=OFF -DCLOG_BUILD_BENCHMARKS=OFF)
set(refused "clog::analysis (CLOG_BUILD_ANALYSIS=ON) needs clog::electrostatics, which is off"
            "(CLOG_BUILD_ELECTROSTATICS=OFF)")
list(JOIN refused " " refused)
string(REGEX REPLACE "([()])" "\\\\\\1" refused "${refused}")
string(REPLACE " " "[ \n]+" refused "${refused}")  # CMake wraps the message's lines
set_tests_properties("package: CLOG_BUILD_ANALYSIS without CLOG_BUILD_ELECTROSTATICS is refused"
  PROPERTIES LABELS package TIMEOUT 120 PASS_REGULAR_EXPRESSION "${refused}")
