# An outside project that needs only clog::core and clog::contact: find_package must not look for
# FFTW (electrostatics), SUNDIALS or voro++ (analysis). tests/package/reduced_build.cmake
# configures it with CMAKE_DISABLE_FIND_PACKAGE_<Package> for those three, which makes any
# find_dependency on them fail, against an install built without electrostatics and analysis.
cmake_minimum_required(VERSION 3.25)
project(clog_consumer_core_contact LANGUAGES CXX)

# The REQUIRED components (default core contact) and the optional ones (default analysis, which
# the install lacks, so clog_analysis_FOUND must come back FALSE).
set(CLOG_CONSUMER_COMPONENTS core contact CACHE STRING "components required")
set(CLOG_CONSUMER_OPTIONAL analysis CACHE STRING "components asked for as optional")
find_package(clog 0.1 REQUIRED COMPONENTS ${CLOG_CONSUMER_COMPONENTS}
             OPTIONAL_COMPONENTS ${CLOG_CONSUMER_OPTIONAL})
if(clog_analysis_FOUND OR TARGET clog::analysis)
  message(FATAL_ERROR "clog_analysis_FOUND is TRUE for an install built with CLOG_BUILD_ANALYSIS=OFF")
endif()
foreach(pkg FFTW3 SUNDIALS VoroPP)
  if(${pkg}_FOUND)
    message(FATAL_ERROR "find_package(clog COMPONENTS core contact) looked for ${pkg}")
  endif()
endforeach()
message(STATUS "clog modules loaded: core ${clog_core_FOUND}, contact ${clog_contact_FOUND}, "
               "analysis ${clog_analysis_FOUND}")

add_executable(clog_consumer_core_contact main.cpp)
target_link_libraries(clog_consumer_core_contact PRIVATE clog::contact)
