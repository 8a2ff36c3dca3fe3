#include "clog/core/run_schedule.hpp"

#include <algorithm>
#include <cmath>

#include "clog/core/error.hpp"

namespace clog {

RunSchedule::RunSchedule(double start_time, const Params& params)
    : params_(params), interval_(0.0), last_checkpoint_(std::chrono::steady_clock::now()) {
  if (!(std::isfinite(params.end_time) && params.end_time > start_time))
    throw_out_of_range("RunSchedule", "end_time", params.end_time, "finite, after the start time");
  if (params.frames < 1) throw_out_of_range("RunSchedule", "frames", params.frames, ">= 1");
  if (!(params.checkpoint_minutes >= 0.0 && std::isfinite(params.checkpoint_minutes)))
    throw_out_of_range("RunSchedule", "checkpoint_minutes", params.checkpoint_minutes, ">= 0 (0: none)");
  if (!(params.tolerance >= 0.0)) throw_out_of_range("RunSchedule", "tolerance", params.tolerance, ">= 0");
  interval_ = params.end_time / params.frames;
  // the first frame of the grid k · interval at or after the start (a restart's instant included)
  next_index_ = std::max(0.0, std::ceil((start_time - params.tolerance) / interval_));
}

bool RunSchedule::frame_due(double t) const {
  return t >= next_index_ * interval_ - params_.tolerance && t < params_.end_time - params_.tolerance;
}

bool RunSchedule::checkpoint_due() {
  if (params_.checkpoint_minutes == 0.0) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_checkpoint_ <= std::chrono::duration<double>(60.0 * params_.checkpoint_minutes)) return false;
  last_checkpoint_ = now;
  return true;
}

}  // namespace clog
