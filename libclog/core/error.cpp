#include "clog/core/error.hpp"

#include <cmath>

#include <fmt/format.h>

namespace clog {

void throw_out_of_range(std::string_view where, std::string_view parameter, double value,
                        std::string_view valid_range) {
  throw Error(fmt::format("{}: {} = {} is out of range (valid: {})", where, parameter, value,
                          valid_range));
}

void require_positive(std::string_view where, std::string_view parameter, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw_out_of_range(where, parameter, value, fmt::format("0 < {} < inf", parameter));
}

void require_non_negative(std::string_view where, std::string_view parameter, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw_out_of_range(where, parameter, value, fmt::format("0 <= {} < inf", parameter));
}

void require_finite(std::string_view where, std::string_view parameter, double value) {
  if (!std::isfinite(value)) throw_out_of_range(where, parameter, value, "a finite number");
}

void require_in_range(std::string_view where, std::string_view parameter, double value, double lo,
                      double hi) {
  if (!(value >= lo && value <= hi))
    throw_out_of_range(where, parameter, value, fmt::format("{} <= {} <= {}", lo, parameter, hi));
}

}  // namespace clog
