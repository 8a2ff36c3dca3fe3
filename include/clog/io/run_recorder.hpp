#pragma once
/// @file
/// What a long run writes as it goes, and how it ends (examples 01 and 08): ParaView frames of the
/// particles (and of the gas) at equal intervals of simulated time, a CSV series row by row, a
/// checkpoint every so many minutes of wall time holding the driver's own state beside the
/// particles and the gas, a progress line, and a clean stop on SIGINT or SIGTERM with a
/// checkpoint and the command that resumes it. The driver composes the physics and says what a
/// row holds; the recorder does the bookkeeping every driver would repeat.
///
/// A run's life:
///   RunRecorder recorder(params, sim, &gas, {tag, save, load});
///   if (restarting) recorder.restart(file);          // particles, gas, driver state; series and frames continue
///   if (!recorder.restarted()) recorder.add_row(...); // the row of t = 0 (a restart has its row)
///   recorder.begin();                                 // the first frame, the progress line, the clocks
///   ... after every step or fluid step: recorder.add_row(...); if (!recorder.advance()) stop;
///   if (recorder.stop_requested()) return recorder.stop();  // checkpoint, resume command, 128 + signal
///   recorder.finish();                                // the last frame, the series, the checkpoint

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "clog/core/progress.hpp"
#include "clog/core/run_schedule.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/simulation.hpp"
#include "clog/core/stop_request.hpp"
#include "clog/fluid/gas_solver.hpp"
#include "clog/io/csv_series.hpp"
#include "clog/io/vtk_grid.hpp"
#include "clog/io/vtk_particles.hpp"

namespace clog::io {

struct RunRecorderParams {
  std::filesystem::path folder{};      ///< output folder (claim it first: claim_run_folder)
  std::string program{};               ///< the executable, named in the resume command after a stop
  std::vector<std::string> columns{};  ///< series.csv's columns
  std::string comment{};               ///< series.csv's comment line(s)
  double end_time = 0.0;               ///< s, the run's end (> its start)
  int frames = 1;                      ///< one frame every end_time / frames from 0 (>= 1), and the end's
  double checkpoint_minutes = 0.0;     ///< wall time between checkpoints (0: at the end and on a stop only)
  double tolerance = 0.0;              ///< s, a frame is due this early (half a time step)
  bool quiet = false;                  ///< no progress line
  /// How the stop message states the time: `time_name` = t / time_unit (e.g. "t~" and r_f/U0).
  std::string time_name = "t (s)";
  double time_unit = 1.0;
};

/// The driver's measurements in the checkpoint (ClogMonitor, counters, …: whatever the run must
/// restore to continue exactly), after a tag that a restart checks. Empty `save`: none.
struct DriverState {
  std::string tag{};
  std::function<void(BinaryWriter&)> save{};
  std::function<void(BinaryReader&)> load{};
};

/// Writes <folder>/particles.pvd (+ particles_*.vtp), with a gas <folder>/gas.pvd (+ gas_*.vti),
/// <folder>/series.csv and <folder>/final.ckpt (io::write_checkpoint with the gas and the driver
/// state; without a gas, the particles' checkpoint and no driver state). Every file is written
/// atomically or row by row (CsvSeries), so an interruption at any moment loses nothing. A driver
/// state needs the coupled checkpoint, hence a gas (clog::Error otherwise).
/// From begin() to finish() or stop(), SIGINT and SIGTERM only request a stop (StopRequest: one
/// run at a time per process).
class RunRecorder {
 public:
  /// `gas` may be null (a particles-only run); `simulation` and `gas` must outlive the recorder.
  RunRecorder(RunRecorderParams params, Simulation& simulation, fluid::GasSolver* gas, DriverState state = {});

  /// Restores particles, gas and the driver state from `checkpoint` (io::read_checkpoint; clog::Error
  /// naming the file if it holds no state of this driver's tag), and continues the series and the
  /// frames from its instant. Before begin().
  void restart(const std::filesystem::path& checkpoint);
  bool restarted() const { return restarted_; }

  /// The frame of the start (after a restart, the frame of the grid at or after its instant, as
  /// the uninterrupted run writes it: RunSchedule); starts the progress line, the checkpoint clock
  /// and the stop request.
  void begin();
  /// Appends a row of the series (as many values as columns).
  void add_row(const std::vector<double>& values);
  /// After a step: the progress line, a frame if one is due, a checkpoint if one is due. Returns
  /// false when a stop was requested (the loop should end; then stop()).
  bool advance();
  /// Whether advance() at the current time will write a frame (for a driver that records its
  /// rows at the frames only).
  bool frame_due() const;
  bool stop_requested() const { return stop_ && stop_->requested(); }
  /// After a requested stop: the checkpoint, the progress line's end, and on stderr the time and
  /// the command that resumes the run. Returns the exit status (128 + the signal).
  int stop();
  /// At the end (t_end reached, or the driver's own early end): the last frame, the series
  /// flushed, the checkpoint.
  void finish();
  /// What was written, for the run's summary: "wrote <particles.pvd> (n frames), <gas.pvd>, …".
  std::string summary() const;

  void write_checkpoint() const;
  const std::filesystem::path& checkpoint_path() const { return checkpoint_; }

 private:
  void write_frames();
  RunRecorderParams params_;
  Simulation& sim_;
  fluid::GasSolver* gas_;
  DriverState state_;
  std::filesystem::path checkpoint_;
  ParticleSeriesWriter particle_frames_;
  std::optional<GasSeriesWriter> gas_frames_;  // with a gas
  CsvSeries series_;
  std::optional<RunSchedule> schedule_;        // from begin()
  std::optional<ProgressReporter> progress_;
  std::optional<StopRequest> stop_;  // from begin() to finish() or stop()
  bool restarted_ = false;
};

}  // namespace clog::io
