#pragma once
/// @file
/// The JKR normal contact as pure functions of scalars (Johnson, Kendall & Roberts 1971, in the
/// form of Marshall 2009, J. Comput. Phys. 228, 1541, Eqs. 11–14; the paper's Eq. 6).
///
/// With R the pair's radius, E the effective modulus (1/E = Σ (1 − ν²)/E_k) and γ the surface
/// energy:
///   F_C  = 3 π γ R                      pull-off (critical) force
///   a_0  = (9 π γ R² / E)^{1/3}         contact radius at zero load
///   δ_C  = a_0² / (2 · 6^{1/3} R)       overlap at which the neck breaks (δ = −δ_C)
///   δ/δ_C = 6^{1/3} [2 â² − (4/3) â^{1/2}],   â = a / a_0
///   F_ne = 4 F_C (â³ − â^{3/2})         elastic normal force, > 0 repulsive
///   k_N  = (4/3) E a                    normal stiffness used by the damping
/// The contact forms when the surfaces touch (δ = 0): the neck snaps to â = (2/3)^{2/3} with
/// F_ne = −(8/9) F_C; the force vanishes at â = 1 (δ = (2/3)·6^{1/3} δ_C). Once formed, the contact
/// holds under tension until δ = −δ_C (â = 6^{−2/3}, F_ne = −(5/9) F_C); on the way the tension
/// peaks at F_ne = −F_C (â = 2^{−2/3}): under load control that is the pull-off force.
/// With γ = 0 every expression reduces to Hertz: a = √(R δ), F = (4/3) E a³ / R.

#include <cmath>

#include "clog/core/units.hpp"

namespace clog::contact {

using units::pi;  // the one π of the library
/// 6^{1/3}
inline constexpr double cbrt6 = 1.8171205928321397;
/// â at the end of the tensile branch, 6^{−2/3}, where δ = −δ_C.
inline constexpr double contact_radius_ratio_at_break = 0.30285343213869;

/// F_C = 3πγR, N (Marshall 2009 Eq. 12; the paper's pull-off force).
inline double pull_off_force(double surface_energy, double radius) {
  return 3.0 * pi * surface_energy * radius;
}

/// a_0 = (9πγR²/E)^{1/3}, m: the contact radius at which elastic repulsion balances adhesion.
inline double equilibrium_contact_radius(double surface_energy, double radius, double modulus) {
  return std::cbrt(9.0 * pi * surface_energy * radius * radius / modulus);
}

/// δ_C = a_0² / (2·6^{1/3} R), m: the largest tensile separation the neck sustains.
inline double critical_overlap(double a0, double radius) {
  return a0 * a0 / (2.0 * cbrt6 * radius);
}

/// δ/δ_C as a function of â = a/a_0 (Marshall 2009 Eq. 13).
inline double overlap_ratio(double a_hat) {
  return cbrt6 * (2.0 * a_hat * a_hat - (4.0 / 3.0) * std::sqrt(a_hat));
}

/// â = a/a_0 on the stable JKR branch for δ/δ_C >= −1 (the inverse of overlap_ratio).
///
/// With s = â^{1/2}, δ/δ_C = 6^{1/3}(2s⁴ − (4/3)s), i.e. f(s) = s⁴ − (2/3)s − c/2 = 0 with
/// c = (δ/δ_C)/6^{1/3}. f is convex and increasing for s >= s_b = 6^{−1/3} (the break point), so
/// Newton's iteration from a point right of the root decreases monotonically onto it:
/// quadratically, or linearly (halving the error) next to the break point, where the root is double
/// at δ = −δ_C. Converges to round-off in at most a few dozen steps (typically 4–6). Inputs below
/// −1 are clamped to −1. (The solve is the contact kernel's, libclog/contact/contact_kernel.hpp.)
double contact_radius_ratio(double overlap_ratio);

/// The same root as s = â^{1/2}, starting Newton from `guess_root` (the contact's s of the
/// previous step): one or two iterations instead of five. A guess left of the root overshoots to
/// its right (f is convex) and then converges monotonically; a guess near the break point, where
/// f' → 0, falls back to the cold start. Same root as contact_radius_ratio to round-off.
double contact_radius_root(double overlap_ratio, double guess_root);

/// F_ne/F_C = 4(â³ − â^{3/2}) (Marshall 2009 Eq. 11; the paper's Eq. 6 with the opposite sign
/// convention: here positive means repulsion).
inline double jkr_normal_force_ratio(double a_hat) {
  return 4.0 * (a_hat * a_hat * a_hat - a_hat * std::sqrt(a_hat));
}

/// Hertz contact radius a = √(R δ) for δ >= 0 (the γ → 0 limit of JKR), m.
inline double hertz_contact_radius(double overlap, double radius) {
  return overlap > 0.0 ? std::sqrt(radius * overlap) : 0.0;
}

/// Hertz force F = (4/3) E a³ / R, N (V: double, or the contact kernel's lanes).
template <class V>
V hertz_normal_force(V a, V radius, V modulus) {
  return 4.0 / 3.0 * modulus * a * a * a / radius;
}

/// k_N = (4/3) E a, N/m: the stiffness that sets the normal damping (Marshall 2009 Eq. 15).
template <class V>
V normal_stiffness(V a, V modulus) {
  return 4.0 / 3.0 * modulus * a;
}

}  // namespace clog::contact
