#pragma once
/// @file
/// Lanes: the contact kernel written once for a value type V that is either `double` (one
/// contact) or `Lanes` (std::experimental::native_simd<double>: four contacts per AVX2 register,
/// eight with AVX-512, two with SSE2). A branch of the scalar code becomes a mask and a select
/// (`choose`); `any` lets a lane group skip work no lane needs (a slip, a turned normal).
/// Private to the contact module: nothing of it is in the installed headers.

#include <cmath>
#include <cstddef>
#include <experimental/simd>

// The lane functions are small and called in the innermost loop, where a call passes its registers
// through memory: GCC left some of them uninlined at -O3 (25 % of the kernel's time), hence the
// attribute.
#define CLOG_LANES_INLINE [[gnu::always_inline]] inline

namespace clog::contact {

namespace stdx = std::experimental;

/// Several contacts' doubles in one register (the widest the target has).
using Lanes = stdx::native_simd<double>;
/// The mask of a comparison of V: bool for double, a simd_mask for Lanes.
template <class V>
using Mask = decltype(V{} < V{});

CLOG_LANES_INLINE bool any(bool m) {
  return m;
}
CLOG_LANES_INLINE bool all(bool m) {
  return m;
}
template <class T, class Abi>
CLOG_LANES_INLINE bool any(const stdx::simd_mask<T, Abi>& m) {
  return stdx::any_of(m);
}
template <class T, class Abi>
CLOG_LANES_INLINE bool all(const stdx::simd_mask<T, Abi>& m) {
  return stdx::all_of(m);
}

/// m ? a : b, lane by lane.
CLOG_LANES_INLINE double choose(bool m, double a, double b) {
  return m ? a : b;
}
template <class T, class Abi>
CLOG_LANES_INLINE stdx::simd<T, Abi> choose(const stdx::simd_mask<T, Abi>& m,
                                            const stdx::simd<T, Abi>& a, stdx::simd<T, Abi> b) {
  stdx::where(m, b) = a;
  return b;
}

/// A 3-vector of lanes (Vec3 when V = double): the arithmetic the contact kernel needs.
template <class V>
struct LaneVec {
  V x, y, z;
  CLOG_LANES_INLINE friend LaneVec operator+(const LaneVec& a, const LaneVec& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  CLOG_LANES_INLINE friend LaneVec operator-(const LaneVec& a, const LaneVec& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  CLOG_LANES_INLINE friend LaneVec operator-(const LaneVec& a) { return {-a.x, -a.y, -a.z}; }
  CLOG_LANES_INLINE friend LaneVec operator*(const V& s, const LaneVec& a) {
    return {s * a.x, s * a.y, s * a.z};
  }
  CLOG_LANES_INLINE friend LaneVec operator*(const LaneVec& a, const V& s) { return s * a; }
  CLOG_LANES_INLINE friend LaneVec operator/(const LaneVec& a, const V& s) {
    return {a.x / s, a.y / s, a.z / s};
  }
  CLOG_LANES_INLINE LaneVec& operator+=(const LaneVec& b) { return *this = *this + b; }
  CLOG_LANES_INLINE LaneVec& operator-=(const LaneVec& b) { return *this = *this - b; }
  CLOG_LANES_INLINE static LaneVec zero() { return {V(0.0), V(0.0), V(0.0)}; }
};

template <class V>
CLOG_LANES_INLINE V dot(const LaneVec<V>& a, const LaneVec<V>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class V>
CLOG_LANES_INLINE V squared_norm(const LaneVec<V>& a) {
  return dot(a, a);
}
template <class V>
CLOG_LANES_INLINE LaneVec<V> cross(const LaneVec<V>& a, const LaneVec<V>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class V>
CLOG_LANES_INLINE LaneVec<V> choose(const Mask<V>& m, const LaneVec<V>& a, const LaneVec<V>& b) {
  return {choose(m, a.x, b.x), choose(m, a.y, b.y), choose(m, a.z, b.z)};
}

}  // namespace clog::contact
