#include "clog/core/progress.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace clog {

namespace {

std::string hms(double seconds) {
  if (!(seconds >= 0.0) || seconds > 1e8) return "--:--:--";
  const auto s = static_cast<long>(seconds + 0.5);
  return fmt::format("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
}

}  // namespace

ProgressReporter::ProgressReporter(double end_time, Mode mode, double plain_interval_s,
                                   std::FILE* out)
    : end_time_(end_time),
      enabled_(mode != Mode::off),
      terminal_(isatty(fileno(out)) != 0),
      interval_(terminal_ ? 0.1 : plain_interval_s),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressReporter::update(double t, std::uint64_t step) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    first_step_ = step;
    start_time_ = t;
    start_ = last_ = now;
    return;
  }
  if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  print(t, step, false);
}

void ProgressReporter::finish(double t, std::uint64_t step) {
  if (!enabled_) return;
  print(t, step, true);
}

void ProgressReporter::print(double t, std::uint64_t step, bool final) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = wall > 0 ? double(step - first_step_) / wall : 0.0;
  const double done = end_time_ > start_time_ ? (t - start_time_) / (end_time_ - start_time_) : 1.0;
  const double eta = done > 0 ? wall * (1.0 - done) / done : -1.0;
  const std::string line =
      fmt::format("t = {:.4e} s / {:.4e} s ({:5.1f}%), step {}, {:.3g} steps/s, {} {}", t,
                  end_time_, 100.0 * done, step, rate, final ? "elapsed" : "ETA",
                  final ? hms(wall) : hms(eta));
  if (terminal_) fmt::print(out_, "\r\033[K{}{}", line, final ? "\n" : "");
  else fmt::print(out_, "{}\n", line);
  std::fflush(out_);
}

}  // namespace clog
