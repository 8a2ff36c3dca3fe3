#pragma once
/// @file
/// The bookkeeping a long run's loop repeats (examples 01 and 08): ParaView frames at equal
/// intervals of simulated time, and a checkpoint every so many minutes of wall time. The loop
/// asks; the driver writes. (A stop on SIGINT or SIGTERM is StopRequest's.)

#include <chrono>

namespace clog {

class RunSchedule {
 public:
  struct Params {
    double end_time = 0.0;             ///< s, the run's end (> the start)
    int frames = 1;                    ///< frames over [0, end_time]: one every end_time / frames (≥ 1)
    double checkpoint_minutes = 0.0;   ///< wall time between checkpoints (0: none by the clock)
    double tolerance = 0.0;            ///< s, a frame is due this early (half a time step)
  };
  /// Frames are due at k · end_time / frames, k = 0 … frames − 1: the first at or after
  /// `start_time` (0, or a restart's instant, so that a restarted run writes the frames of the
  /// uninterrupted one: the frame at its own instant only when that is on the grid).
  RunSchedule(double start_time, const Params& params);
  /// Whether a frame is due at simulated time t: at or after the next frame's instant, and
  /// before the end (the end's frame is the driver's final write). Call frame_written() after it.
  bool frame_due(double t) const;
  void frame_written() { next_index_ += 1.0; }
  /// Whether checkpoint_minutes of wall time have passed since the start or the last checkpoint
  /// it announced (the clock then restarts).
  bool checkpoint_due();

 private:
  Params params_;
  double interval_;
  double next_index_;  // k of the next frame
  std::chrono::steady_clock::time_point last_checkpoint_;
};

}  // namespace clog
