#include "clog/contact/jkr.hpp"

#include <algorithm>

namespace clog::contact {

namespace {

// Newton on f(s) = s⁴ − (2/3)s − c/2 from a start s right of the root (see jkr.hpp).
double newton_from_right(double s, double c) {
  for (int iteration = 0; iteration < 80; ++iteration) {
    const double fs = s * s * s * s - (2.0 / 3.0) * s - 0.5 * c;
    if (fs <= 0.0) break;  // on the root to round-off
    const double step = fs / (4.0 * s * s * s - 2.0 / 3.0);
    s -= step;
    // Quadratic convergence: after a step of 1e-9 s the error left is ~1e-18 s. (Next to the
    // break point, where convergence is linear, the root is only defined to ~1e-8 anyway.)
    if (step <= 1e-9 * s) break;
  }
  return s;
}

constexpr double s_break = 0.5503212081491045;  // 6^{−1/3}, where f' = 0

}  // namespace

double contact_radius_ratio(double overlap_ratio_value) {
  const double c = std::max(overlap_ratio_value, -1.0) / cbrt6;
  // f(s) = s⁴ − (2/3)s − c/2 is convex and increasing for s >= 6^{−1/3}, where the root lies.
  // Start right of the root (for s >= 1, f(s) >= s⁴/3 − c/2) and Newton decreases monotonically
  // onto it: quadratically, or linearly (halving the error) next to the double root at δ = −δ_C.
  const double s = newton_from_right(std::max(1.0, std::sqrt(std::sqrt(std::max(1.5 * c, 0.0)))), c);
  return s * s;
}

double contact_radius_root(double overlap_ratio_value, double guess_root) {
  const double c = std::max(overlap_ratio_value, -1.0) / cbrt6;
  double s = guess_root;
  if (!(s > 1.05 * s_break)) return std::sqrt(contact_radius_ratio(overlap_ratio_value));
  const double fs = s * s * s * s - (2.0 / 3.0) * s - 0.5 * c;
  if (fs < 0.0) s -= fs / (4.0 * s * s * s - 2.0 / 3.0);  // left of the root: overshoot right
  return newton_from_right(s, c);
}

}  // namespace clog::contact
