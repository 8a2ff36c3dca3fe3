cmake_minimum_required(VERSION 3.25)
project(clog
  VERSION 0.1.0
  DESCRIPTION "CFD-DEM components for pore clogging by charged, adhesive microparticles"
  LANGUAGES CXX)

# Release unless the user chose otherwise (single-config generators only).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLOG_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(CLOG_BUILD_EXAMPLES "Build the example drivers" ${PROJECT_IS_TOP_LEVEL})
option(CLOG_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(CLOG_NATIVE "Tune for the build machine (-march=native); off for portable packages" OFF)
set(CLOG_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize takes them (e.g. address,undefined); empty: none")
if(CLOG_SANITIZE)
  # Any finding stops the program (no recovery), so ctest sees it as a failure.
  add_compile_options(-fsanitize=${CLOG_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${CLOG_SANITIZE})
endif()

# One option per module; a module needs the modules it links (libclog/<module>/CMakeLists.txt) and
# configuring one whose module is off stops with an error naming both. Each module looks for its
# third-party packages itself (clog_add_module PACKAGES): FFTW only with electrostatics, SUNDIALS
# and voro++ only with analysis. In dependency order, as libclog/CMakeLists.txt adds them.
set(CLOG_ALL_MODULES core contact electrostatics drag fluid coupling analysis io)
set(CLOG_MODULES "")
foreach(module IN LISTS CLOG_ALL_MODULES)
  string(TOUPPER ${module} upper)
  option(CLOG_BUILD_${upper} "Build clog::${module}" ON)
  if(CLOG_BUILD_${upper})
    list(APPEND CLOG_MODULES ${module})
  endif()
endforeach()
if(NOT CLOG_MODULES)
  message(FATAL_ERROR "every CLOG_BUILD_<MODULE> option is OFF: nothing to build (clog::core at least)")
endif()

include(GNUInstallDirs)
set(CLOG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/clog)
include(cmake/ClogTargets.cmake)

# Every executable (examples, benchmarks, tools, tests) lands in build/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)  # FindFFTW3.cmake, FindVoroPP.cmake
add_subdirectory(libclog)

if(CLOG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLOG_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CLOG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# ---- CMake package: find_package(clog [COMPONENTS ...]) + clog::<module>, clog::clog ----------
# One export file per module (clog_<module>-targets.cmake, written by clog_add_module); the
# config loads those requested and the modules they link, and looks only for their packages.
include(CMakePackageConfigHelpers)
clog_config_module_table(CLOG_CONFIG_MODULE_TABLE)
configure_package_config_file(cmake/clogConfig.cmake.in
  ${PROJECT_BINARY_DIR}/clogConfig.cmake INSTALL_DESTINATION ${CLOG_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/clogConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/clogConfig.cmake ${PROJECT_BINARY_DIR}/clogConfigVersion.cmake
  cmake/FindFFTW3.cmake cmake/FindVoroPP.cmake DESTINATION ${CLOG_CMAKE_DIR})
