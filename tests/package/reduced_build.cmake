# cmake -P script: configures, builds and installs a libclog of clog::core and clog::contact only
# (CLOG_BUILD_<MODULE>=OFF for the rest, electrostatics and analysis among them) into a scratch
# prefix, then builds and runs consumer_core_contact/ against it. FFTW, SUNDIALS and voro++ are
# made unfindable (CMAKE_DISABLE_FIND_PACKAGE_<Package>) on both sides, so neither libclog's
# configure nor the installed config may look for them. Then a consumer that requires analysis
# must be refused with a message naming the switched-off module.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(no_packages -DCMAKE_DISABLE_FIND_PACKAGE_FFTW3=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON
                -DCMAKE_DISABLE_FIND_PACKAGE_VoroPP=ON)

include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)

# Unoptimised, without debug information: this test is about the build system, and -O0 halves
# the compile time of the two modules.
set(off "")
foreach(module electrostatics drag fluid coupling analysis io)
  string(TOUPPER ${module} upper)
  list(APPEND off -DCLOG_BUILD_${upper}=OFF)
endforeach()
run(${CMAKE_COMMAND} -S ${CLOG_SOURCE_DIR} -B ${WORK_DIR}/clog ${off} ${no_packages}
    -DCLOG_BUILD_TESTS=OFF -DCLOG_BUILD_EXAMPLES=OFF -DCLOG_BUILD_BENCHMARKS=OFF
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/clog -j 2)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/clog --prefix ${prefix})

# The install holds the two modules' headers and export files, and nothing of the others.
file(GLOB exports RELATIVE ${prefix} ${prefix}/lib*/cmake/clog/clog_*-targets.cmake)
list(SORT exports)
list(TRANSFORM exports REPLACE "^.*/" "")
if(NOT exports STREQUAL "clog_contact-targets.cmake;clog_core-targets.cmake")
  message(FATAL_ERROR "the install's module export files are \"${exports}\", not core and contact's")
endif()
foreach(absent include/clog/analysis include/clog/electrostatics.hpp include/clog/io)
  if(EXISTS ${prefix}/${absent})
    message(FATAL_ERROR "the install holds ${absent}, of a module switched off")
  endif()
endforeach()

run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/consumer -DCMAKE_PREFIX_PATH=${prefix}
    ${no_packages} -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer -j 2)
run(${WORK_DIR}/consumer/clog_consumer_core_contact)

# Requiring a module the install lacks: not found, and the message says why.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/consumer_analysis
                        -DCMAKE_PREFIX_PATH=${prefix} "-DCLOG_CONSUMER_COMPONENTS=core;analysis"
                        -DCLOG_CONSUMER_OPTIONAL=
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(clog REQUIRED COMPONENTS analysis) succeeded on an install without it")
endif()
string(REGEX REPLACE "[ \n]+" " " err "${err}")  # CMake wraps long messages
if(NOT err MATCHES "clog::analysis was not built \\(CLOG_BUILD_ANALYSIS=OFF\\)")
  message(FATAL_ERROR "find_package(clog REQUIRED COMPONENTS analysis) failed without naming the module:\n${err}")
endif()
message("a consumer requiring analysis is refused: clog::analysis was not built (CLOG_BUILD_ANALYSIS=OFF)")
