#pragma once
/// @file
/// The simulation box: bounds, periodicity per axis and minimum-image helpers.

#include <array>
#include <cmath>

#include "clog/core/vec3.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;

/// An axis-aligned box [lo, hi) with a periodic flag per axis. On a periodic axis positions are
/// kept in [lo, hi) and displacements are taken to their minimum image; on an open axis the faces
/// at lo and hi are where particles leave the domain.
class Domain {
 public:
  /// clog::Error unless lo < hi componentwise and both are finite.
  Domain(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic);

  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }
  const Vec3& length() const { return length_; }
  bool periodic(int axis) const { return periodic_[axis]; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  double volume() const { return length_.prod(); }

  /// The displacement d reduced to its nearest periodic image (|d_a| <= L_a/2 on periodic axes).
  Vec3 minimum_image(Vec3 d) const {
    // Most displacements need no image: test first, round only when needed (nearbyint is a
    // library call on baseline x86-64).
    for (int a = 0; a < 3; ++a)
      if (periodic_[a] && std::abs(d[a]) > 0.5 * length_[a])
        d[a] -= length_[a] * std::nearbyint(d[a] * inv_length_[a]);
    return d;
  }
  /// Minimum-image displacement from b to a.
  Vec3 displacement(const Vec3& a, const Vec3& b) const { return minimum_image(a - b); }

  /// Maps x into [lo, hi) along every periodic axis.
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (periodic_[a]) {
        x[a] -= length_[a] * std::floor((x[a] - lo_[a]) * inv_length_[a]);
        if (x[a] >= hi_[a]) x[a] = lo_[a];  // guards the round-off case x = hi
      }
  }
  /// True when x lies inside the box along every open axis (periodic axes always contain x).
  bool contains(const Vec3& x) const {
    for (int a = 0; a < 3; ++a)
      if (!periodic_[a] && (x[a] < lo_[a] || x[a] > hi_[a])) return false;
    return true;
  }

  void save(BinaryWriter& out) const;
  /// Reads a domain and checks it equals this one (a checkpoint must match the scene).
  void check_matches(BinaryReader& in) const;

 private:
  Vec3 lo_, hi_, length_, inv_length_;
  std::array<bool, 3> periodic_;
};

}  // namespace clog
