#pragma once
/// @file
/// The DMT normal contact as pure functions of scalars (Derjaguin, Muller & Toporov 1975,
/// J. Colloid Interface Sci. 53, 314): a Hertz contact plus a constant adhesive pull.
///
/// With R the pair's radius, E the effective modulus and γ the surface energy of jkr.hpp (the
/// work of adhesion is w = 2γ, so JKR's pull-off (3/2)π w R is 3πγR there):
///   F_C  = 4 π γ R  (= 2 π w R)          pull-off force
///   a    = √(R δ)                          contact radius, Hertz's
///   F_ne = (4/3) E a³ / R − F_C            elastic normal force, > 0 repulsive
///   k_N  = (4/3) E a                       normal stiffness used by the damping (as Hertz)
///
/// The choices made here, which are those of LAMMPS's `dmt` normal model (pair granular,
/// GranSubModNormalDMT: F = (4/3) E* a δ − 4π γ R with γ in the same convention as its `jkr`,
/// whose pull-off is 3π γ R):
///   * the adhesive force is constant while in contact: DMT's attraction outside the contact
///     ring is lumped into the pull-off force, which the theory gives at zero contact radius;
///   * the contact forms at touch (δ = 0) and breaks as soon as δ < 0: there is no neck and no
///     hysteresis, so the largest tension, F_C, is reached at δ = 0 and undamped impacts are
///     elastic (no capture without dissipation);
///   * with γ = 0 the force is Hertz's, bit for bit.
/// DMT is the limit of stiff, small spheres (Tabor parameter μ = (R w² / (E² z_0³))^{1/3} ≲ 0.1)
/// and JKR that of soft, large ones (μ ≳ 5; Johnson & Greenwood 1997, J. Colloid Interface Sci.
/// 192, 326). The paper's particles (R = 0.5 μm, w = 20 mJ/m², E = 1.1e8 Pa, z_0 = 0.4 nm) have
/// μ ≈ 6: JKR is their model, and DMT a bound on how much the neck matters.
///
/// Rolling resistance is not defined for DMT here (ContactLaws refuses rolling = marshall with
/// it, contact_laws.hpp); sliding and twisting use the critical force τ_f |F_ne + 2 F_C| as for
/// JKR (LAMMPS's choice too).

#include <cmath>

#include "clog/contact/jkr.hpp"

namespace clog::contact {

/// F_C = 4πγR, N: the DMT pull-off force (Derjaguin, Muller & Toporov 1975; 2π w R with w = 2γ).
inline double dmt_pull_off_force(double surface_energy, double radius) {
  return 4.0 * pi * surface_energy * radius;
}

/// F_ne = (4/3) E a³ / R − F_C, N: Hertz's force less the constant DMT pull (DMT 1975).
template <class V>
V dmt_normal_force(V a, V radius, V modulus, V pull_off) {
  return hertz_normal_force(a, radius, modulus) - pull_off;
}

/// δ_0 = (3 F_C / (4 E √R))^{2/3}, m: the overlap at which the DMT force vanishes (Hertz = F_C).
inline double dmt_equilibrium_overlap(double pull_off, double radius, double modulus) {
  return std::pow(3.0 * pull_off / (4.0 * modulus * std::sqrt(radius)), 2.0 / 3.0);
}

/// dF_ne/dδ = 2 E √(R δ), N/m: the DMT (and Hertz) contact stiffness at overlap δ.
inline double dmt_contact_stiffness(double overlap, double radius, double modulus) {
  return 2.0 * modulus * std::sqrt(radius * overlap);
}

}  // namespace clog::contact
