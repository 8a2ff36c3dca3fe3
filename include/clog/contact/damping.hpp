#pragma once
/// @file
/// Normal dissipation of the contact: F_nd = −η_N v_n with η_N = α √(2 m* k_N) (the paper's Eq. 6).

#include <cmath>

namespace clog::contact {

/// α(e), the sixth-order fit of Tsuji, Tanaka & Ishida (1992), Powder Technol. 71, 239, as used by
/// Marshall (2009) Eq. 16: α = 1.2728 − 4.2783 e + 11.087 e² − 22.348 e³ + 27.467 e⁴ − 18.022 e⁵
/// + 4.8218 e⁶, for 0 < e <= 1 (α(1) ≈ 0).
inline double damping_ratio_from_restitution(double e) {
  return 1.2728 + e * (-4.2783 + e * (11.087 + e * (-22.348 + e * (27.467 + e * (-18.022 + e * 4.8218)))));
}

/// η_N = α √(2 m* k_N), kg/s.
///
/// The mass convention: the fit was made for the collision of two equal spheres of mass m with
/// η = α √(m k), that is, with twice the reduced mass of the pair (m = 2 m*). Written with the
/// reduced mass, which is what the relative motion m* δ̈ = −F_ne − η δ̇ depends on, the factor 2
/// must stay: with √(m* k_N) a Hertz impact with target e = 0.7 rebounds with e ≈ 0.78 (measured
/// in tests/contact/test_impacts.cpp). The same form is right for a sphere on a wall (m* = m).
template <class V>
V normal_damping_coefficient(V alpha, V reduced_mass, V k_normal) {
  using std::sqrt;  // V: double, or the contact kernel's lanes (found by argument-dependent lookup)
  return alpha * sqrt(2.0 * reduced_mass * k_normal);
}

}  // namespace clog::contact
