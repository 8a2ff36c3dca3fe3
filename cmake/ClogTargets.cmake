# Helpers shared by every libclog target: warnings, standard, and the module-library recipe.

# Target-scoped warning and language flags (never global CMAKE_CXX_FLAGS).
function(clog_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
  # No code of libclog reads or traps floating-point exceptions (no <cfenv>), so let the compiler
  # speculate floating-point operations: GCC then if-converts selects such as `d > 0 ? d : 1` and
  # vectorises the loops holding them (the multigrid's 7-point rows were scalar without it). It
  # changes no operation and no rounding (unlike -ffast-math); with FMA (CLOG_NATIVE) a vectorised
  # loop may fuse other multiply-adds than its scalar form, which moves results in the last bits.
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>)
  if(CLOG_NATIVE)
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
  endif()
endfunction()

# clog_add_module(<name> SOURCES ... PUBLIC_DEPENDS ... PRIVATE_DEPENDS ... PACKAGES ...): library
# libclog_<name>, alias clog::<name>, installed with its headers (include/clog/<name>/ and
# include/clog/<name>.hpp) and exported as clog::<name> in clog_<name>-targets.cmake.
# The clog::<module> entries of the DEPENDS lists are the modules it needs: each must be built
# (CLOG_BUILD_<MODULE>), else configuring stops naming both. PACKAGES are the third-party packages
# it needs, as find_package arguments ("Eigen3 3.4 NO_MODULE"): found here (REQUIRED, GLOBAL so
# that tests and examples see their targets) and looked for by the installed config only when a
# find_package(clog COMPONENTS ...) asks for this module or one that needs it.
function(clog_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS;PACKAGES" ${ARGN})
  string(TOUPPER ${name} upper)
  set(modules "")
  foreach(dep IN LISTS ARG_PUBLIC_DEPENDS ARG_PRIVATE_DEPENDS)
    if(dep MATCHES "^clog::(.+)$")
      set(module ${CMAKE_MATCH_1})
      string(TOUPPER ${module} dep_upper)
      if(NOT CLOG_BUILD_${dep_upper})
        message(FATAL_ERROR "clog::${name} (CLOG_BUILD_${upper}=ON) needs clog::${module}, which is off "
                            "(CLOG_BUILD_${dep_upper}=OFF): set -DCLOG_BUILD_${dep_upper}=ON, or "
                            "-DCLOG_BUILD_${upper}=OFF to leave clog::${name} out too")
      endif()
      # The modules it needs, and theirs (each module is added after those it needs).
      get_property(indirect GLOBAL PROPERTY CLOG_MODULE_NEEDS_${module})
      list(APPEND modules ${indirect} ${module})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES modules)
  set_property(GLOBAL PROPERTY CLOG_MODULE_NEEDS_${name} ${modules})
  set_property(GLOBAL PROPERTY CLOG_MODULE_PACKAGES_${name} "${ARG_PACKAGES}")
  foreach(package IN LISTS ARG_PACKAGES)
    separate_arguments(args UNIX_COMMAND "${package}")
    find_package(${args} REQUIRED GLOBAL)
  endforeach()

  add_library(clog_${name} ${ARG_SOURCES})
  add_library(clog::${name} ALIAS clog_${name})
  set_target_properties(clog_${name} PROPERTIES
    EXPORT_NAME ${name}
    OUTPUT_NAME clog_${name}
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_compile_features(clog_${name} PUBLIC cxx_std_20)
  target_include_directories(clog_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # GCC knows C99's complex clog() as a builtin and warns about the namespace clog; libclog's
  # users never call the C function, so the builtin is switched off for them too.
  target_compile_options(clog_${name} PUBLIC $<$<CXX_COMPILER_ID:GNU>:-fno-builtin-clog>)
  target_link_libraries(clog_${name} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  clog_set_warnings(clog_${name})
  install(TARGETS clog_${name} EXPORT clog_${name}_targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT clog_${name}_targets NAMESPACE clog:: FILE clog_${name}-targets.cmake
    DESTINATION ${CLOG_CMAKE_DIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/clog/${name} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clog)
  install(FILES ${PROJECT_SOURCE_DIR}/include/clog/${name}.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clog)
endfunction()

# clog_config_module_table(<variable>): CMake code for the installed config, one block per built
# module: the modules it needs (transitively) and the packages it needs (find_package arguments).
function(clog_config_module_table out)
  set(table "")
  foreach(module IN LISTS CLOG_MODULES)
    get_property(needs GLOBAL PROPERTY CLOG_MODULE_NEEDS_${module})
    get_property(packages GLOBAL PROPERTY CLOG_MODULE_PACKAGES_${module})
    list(JOIN needs " " needs)
    set(quoted "")
    foreach(package IN LISTS packages)
      string(APPEND quoted " \"${package}\"")
    endforeach()
    string(APPEND table "set(_clog_needs_${module} ${needs})\nset(_clog_packages_${module}${quoted})\n")
  endforeach()
  set(${out} "${table}" PARENT_SCOPE)
endfunction()

# clog_modules_missing(<variable> <library>...): the clog::<module> entries among the libraries
# whose module is not built, as "clog::<module> (CLOG_BUILD_<MODULE>=OFF)"; empty when all are.
# Tests, examples and benchmarks that need a module switched off are left out with it.
function(clog_modules_missing out)
  set(missing "")
  foreach(lib IN LISTS ARGN)
    if(lib MATCHES "^clog::(.+)$" AND NOT lib STREQUAL "clog::clog" AND NOT TARGET ${lib})
      string(TOUPPER ${CMAKE_MATCH_1} upper)
      list(APPEND missing "${lib} (CLOG_BUILD_${upper}=OFF)")
    endif()
  endforeach()
  list(JOIN missing ", " missing)
  set(${out} "${missing}" PARENT_SCOPE)
endfunction()
