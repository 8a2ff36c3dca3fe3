#pragma once
/// @file
/// @defgroup io clog::io
/// Input, output and restart: the command line and the CSV reader of every tool, VTK XML for
/// ParaView, CSV time series, checkpoint/restart. Every file is written to a temporary name and
/// renamed, so none is ever left half-written.

#include "clog/io/atomic_file.hpp"
#include "clog/io/checkpoint.hpp"
#include "clog/io/command_line.hpp"
#include "clog/io/deposit_snapshots.hpp"
#include "clog/io/pvd_collection.hpp"
#include "clog/io/run_folder.hpp"
#include "clog/io/run_recorder.hpp"
#include "clog/io/csv_series.hpp"
#include "clog/io/csv_table.hpp"
#include "clog/io/vtk_grid.hpp"
#include "clog/io/vtk_particles.hpp"
