# Literate example drivers; each folder also builds on its own against an installed libclog.
add_subdirectory(01_frozen_capture)
add_subdirectory(02_collision)
add_subdirectory(03_field)
add_subdirectory(04_drag)
add_subdirectory(05_voronoi)
add_subdirectory(06_capture)
add_subdirectory(07_cylinder_array)
add_subdirectory(08_clogging)
add_subdirectory(09_fixed_bed)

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
if(CLOG_BUILD_TESTS AND TARGET clog_clogging)
  add_test(NAME examples/paper_pipeline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/10_paper/pipeline_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/paper_pipeline)
  set_tests_properties(examples/paper_pipeline PROPERTIES LABELS examples TIMEOUT 600)
endif()
