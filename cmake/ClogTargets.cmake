# Helpers shared by every libclog target: warnings, standard, and the module-library recipe.

# Target-scoped warning and language flags (never global CMAKE_CXX_FLAGS).
function(clog_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
  if(CLOG_NATIVE)
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
  endif()
endfunction()

# clog_add_module(<name> SOURCES ... DEPENDS ...): library libclog_<name>, alias clog::<name>,
# exported as clog::<name>; public headers live in include/clog/<name>/.
function(clog_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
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
  install(TARGETS clog_${name} EXPORT clogTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
