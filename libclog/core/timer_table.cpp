#include "clog/core/timer_table.hpp"

#include <fmt/format.h>

namespace clog {

double TimerTable::total_seconds() const {
  double t = 0.0;
  for (const auto& e : entries_) t += e.seconds;
  return t;
}

std::string TimerTable::format() const {
  const double total = total_seconds();
  std::string s = fmt::format("{:<36} {:>12} {:>12} {:>14} {:>7}\n", "stage", "calls", "wall [s]",
                              "per call [s]", "share");
  for (const auto& e : entries_)
    s += fmt::format("{:<36} {:>12} {:>12.4f} {:>14.3e} {:>6.1f}%\n", e.name, e.calls, e.seconds,
                     e.calls ? e.seconds / double(e.calls) : 0.0,
                     total > 0 ? 100.0 * e.seconds / total : 0.0);
  s += fmt::format("{:<36} {:>12} {:>12.4f}\n", "total", "", total);
  return s;
}

void TimerTable::print(std::FILE* out) const { fmt::print(out, "{}", format()); }

}  // namespace clog
