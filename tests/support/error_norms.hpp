#pragma once
// Error norms of the accuracy tests: ‖a − b‖₂ / ‖b‖₂ over all entries (vectors or scalars).

#include <cmath>
#include <vector>

#include <clog/core/vec3.hpp>

namespace clog::testing {

inline double squared(const Vec3& v) { return v.squaredNorm(); }
inline double squared(double v) { return v * v; }

/// Relative L2 error of `a` against the reference `b`.
template <class T>
double relative_l2_error(const std::vector<T>& a, const std::vector<T>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += squared(a[i] - b[i]);
    den += squared(b[i]);
  }
  return std::sqrt(num / den);
}

}  // namespace clog::testing
