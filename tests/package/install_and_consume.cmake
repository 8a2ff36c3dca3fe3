# cmake -P script: install the built libclog into a scratch prefix, then configure, build and run
# the consumer project against it.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

include(${CMAKE_CURRENT_LIST_DIR}/run_command.cmake)

run(${CMAKE_COMMAND} --install ${CLOG_BINARY_DIR} --prefix ${prefix})
# A sanitized libclog needs a consumer built with the same sanitizers (their runtime and checks).
set(flags "")
if(CLOG_SANITIZE)
  set(flags "-fsanitize=${CLOG_SANITIZE} -fno-sanitize-recover=all")
endif()
# The consumer asks for core and io: the config must not look for FFTW (electrostatics), SUNDIALS
# or voro++ (analysis), which CMAKE_DISABLE_FIND_PACKAGE_<Package> makes fail if it did.
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_DISABLE_FIND_PACKAGE_FFTW3=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_VoroPP=ON
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${flags}" "-DCMAKE_EXE_LINKER_FLAGS=${flags}")
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
run(${WORK_DIR}/build/clog_consumer ${WORK_DIR}/out)
