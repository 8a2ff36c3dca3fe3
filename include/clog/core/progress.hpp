#pragma once
/// @file
/// Progress of long runs on stderr: simulated time, steps per second and the estimated time left.

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace clog {

/// When stderr is a terminal, one line rewritten in place (at most 10 times a second); otherwise a
/// plain line every `plain_interval_s` of wall time, so logs of batch jobs stay short. Mode::off
/// prints nothing.
class ProgressReporter {
 public:
  enum class Mode { automatic, off };

  ProgressReporter(double end_time, Mode mode = Mode::automatic, double plain_interval_s = 30.0,
                   std::FILE* out = stderr);
  /// Reports (if due) that the run is at simulated time t after `step` steps.
  void update(double t, std::uint64_t step);
  /// Prints the final line (elapsed wall time) and ends an in-place line with a newline.
  void finish(double t, std::uint64_t step);
  bool enabled() const { return enabled_; }
  std::FILE* stream() const { return out_; }

 private:
  void print(double t, std::uint64_t step, bool final);

  double end_time_;
  bool enabled_, terminal_;
  double interval_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_;
  std::uint64_t first_step_ = 0;
  bool started_ = false;
  double start_time_ = 0.0;
};

}  // namespace clog
