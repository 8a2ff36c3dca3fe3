# One library per physics module (DESIGN.md "Layout"), those switched on by CLOG_BUILD_<MODULE>
# (CLOG_MODULES, in dependency order); the umbrella clog::clog links the modules built.
foreach(module IN LISTS CLOG_MODULES)
  add_subdirectory(${module})
endforeach()

# In the tree only: the installed config makes its own clog::clog of the modules it loads.
add_library(clog_clog INTERFACE)
add_library(clog::clog ALIAS clog_clog)
list(TRANSFORM CLOG_MODULES PREPEND clog:: OUTPUT_VARIABLE module_targets)
target_link_libraries(clog_clog INTERFACE ${module_targets})
