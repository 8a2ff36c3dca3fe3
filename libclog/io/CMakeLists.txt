clog_add_module(io
  SOURCES
    atomic_file.cpp
    checkpoint.cpp
    command_line.cpp
    csv_series.cpp
    csv_table.cpp
    deposit_snapshots.cpp
    pvd_collection.cpp
    run_recorder.cpp
    run_folder.cpp
    vtk_grid.cpp
    vtk_particles.cpp
  PUBLIC_DEPENDS clog::core clog::fluid)
