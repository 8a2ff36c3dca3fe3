#include "clog/electrostatics/field_solver.hpp"

#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::electrostatics {

void require_accuracy(std::string_view where, double accuracy) {
  require_in_range(where, "accuracy", accuracy, min_accuracy, max_accuracy);
}

void check_charge_set(std::string_view where, const ChargeSet& c, std::span<const Vec3> field,
                      std::span<const double> potential) {
  const std::size_t n = c.position.size();
  if (c.charge.size() != n || (!c.radius.empty() && c.radius.size() != n) || field.size() != n ||
      (!potential.empty() && potential.size() != n))
    throw Error(fmt::format("{}: {} positions but {} charges, {} radii, {} field and {} potential entries", where, n,
                            c.charge.size(), c.radius.size(), field.size(), potential.size()));
  static constexpr const char* axis[] = {"x", "y", "z"};
  // |x|, |q| <= 1e100: squared distances and q/r³ then stay far from overflow (1e300 in a
  // coordinate gave an all-NaN field).
  constexpr double bound = 1e100;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a)
      if (!(std::abs(c.position[i][a]) <= bound))
        throw Error(fmt::format("{}: charge {} has position {} = {} (valid: finite, at most 1e100 in size)", where, i, axis[a],
                                c.position[i][a]));
    if (!(std::abs(c.charge[i]) <= bound))
      throw Error(fmt::format("{}: charge {} has q = {} C (valid: finite, at most 1e100 in size)", where, i, c.charge[i]));
    if (!c.radius.empty() && !(c.radius[i] >= 0.0 && std::isfinite(c.radius[i])))
      throw Error(fmt::format("{}: charge {} has radius {} m (valid: finite, >= 0)", where, i, c.radius[i]));
  }
}

}  // namespace clog::electrostatics
