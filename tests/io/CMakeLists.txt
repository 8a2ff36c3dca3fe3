clog_add_test_suite(io
  SOURCES
    test_atomic_csv.cpp
    test_checkpoint.cpp
    test_command_line.cpp
    test_csv_table.cpp
    test_deposit_snapshots.cpp
    test_run_folder.cpp
    test_run_recorder.cpp
    test_vtk.cpp
  LIBS clog::io)
