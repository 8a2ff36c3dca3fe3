#pragma once
/// @file
/// clog::Error and the input checks that produce it (DESIGN.md principle 5).

#include <stdexcept>
#include <string>
#include <string_view>

namespace clog {

/// The one exception type of libclog. Its message names who complained, the parameter, its value
/// and the valid range, e.g. "InletInjector: volume_fraction = 0.5 is out of range (valid: 0 <
/// volume_fraction <= 0.3)".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Error("<where>: <parameter> = <value> is out of range (valid: <valid_range>)").
[[noreturn]] void throw_out_of_range(std::string_view where, std::string_view parameter,
                                     double value, std::string_view valid_range);

/// Checks 0 < value < inf.
void require_positive(std::string_view where, std::string_view parameter, double value);
/// Checks 0 <= value < inf.
void require_non_negative(std::string_view where, std::string_view parameter, double value);
/// Checks that value is finite.
void require_finite(std::string_view where, std::string_view parameter, double value);
/// Checks lo <= value <= hi (both finite).
void require_in_range(std::string_view where, std::string_view parameter, double value, double lo,
                      double hi);

}  // namespace clog
