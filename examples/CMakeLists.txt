# Literate example drivers; each folder also builds on its own against an installed libclog.
# Each with the modules its sources include; one that needs a module switched off is left out.
function(clog_add_example folder)
  list(TRANSFORM ARGN PREPEND clog:: OUTPUT_VARIABLE libraries)
  clog_modules_missing(missing ${libraries})
  if(missing)
    message(STATUS "examples/${folder} left out: it needs ${missing}")
    return()
  endif()
  add_subdirectory(${folder})
endfunction()

clog_add_example(01_frozen_capture core coupling drag fluid io)
clog_add_example(02_collision core contact io)
clog_add_example(03_field core electrostatics io)
clog_add_example(04_drag core drag io)
clog_add_example(05_voronoi core analysis io)
clog_add_example(06_capture core analysis coupling drag fluid io)
clog_add_example(07_cylinder_array core fluid io)
clog_add_example(08_clogging core contact electrostatics drag fluid coupling analysis io)
clog_add_example(09_fixed_bed core coupling io)

# Every tool with bad and extreme input (issue 15): clear refusals, quickly, and --help everywhere.
if(CLOG_BUILD_TESTS)
  set(_clog_tools clog_frozen_capture clog_collision clog_field clog_example_drag clog_voronoi clog_capture
                  clog_cylinder_array clog_clogging clog_fixed_bed)
  set(_clog_have_tools TRUE)
  foreach(_tool IN LISTS _clog_tools)
    if(NOT TARGET ${_tool})
      set(_clog_have_tools FALSE)
    endif()
  endforeach()
  if(_clog_have_tools)
    add_test(NAME examples/input_errors
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_errors_test.sh $<TARGET_FILE_DIR:clog_field>
                     ${CMAKE_CURRENT_BINARY_DIR}/input_errors)
    set_tests_properties(examples/input_errors PROPERTIES LABELS examples TIMEOUT 300)
  endif()
endif()

# The paper's campaign pipeline (examples/10_paper) end to end on tiny windows: runs, manifest,
# summaries, plots (about a minute).
if(CLOG_BUILD_TESTS AND TARGET clog_clogging AND TARGET clog_capture AND TARGET clog_voronoi)
  add_test(NAME examples/paper_pipeline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/10_paper/pipeline_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/paper_pipeline)
  set_tests_properties(examples/paper_pipeline PROPERTIES LABELS examples TIMEOUT 600)
endif()
# The paper's fits (Figs. 3b, 4, 9a) recover known parameters from synthetic data, with honest errors.
if(CLOG_BUILD_TESTS)
  add_test(NAME examples/paper_fits
           COMMAND bash -c "$(bash ${PROJECT_SOURCE_DIR}/scripts/python.sh) ${CMAKE_CURRENT_SOURCE_DIR}/10_paper/fits_test.py")
  set_tests_properties(examples/paper_fits PROPERTIES LABELS examples TIMEOUT 120)
endif()
