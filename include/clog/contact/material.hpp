#pragma once
/// @file
/// Elastic and surface properties of a particle or wall material, and their pair combinations.

#include <string_view>

namespace clog::contact {

/// Material of a particle or a wall (SI). Table I of Chen, Liu & Li (2016) gives the paper's values:
/// E = 2e8 Pa, ν = 0.33, e = 0.7, τ_f = 0.3, γ = 1–30 mJ/m².
struct Material {
  double youngs_modulus = 2e8;      ///< E, Pa (> 0)
  double poisson_ratio = 0.33;      ///< ν, in (−1, 0.5)
  double restitution = 0.7;         ///< e of a non-adhesive impact, in (0, 1]
  double friction = 0.3;            ///< sliding friction coefficient τ_f (>= 0)
  double surface_energy = 10e-3;    ///< γ, J/m² (>= 0; 0 gives Hertz contact)
  double rolling_angle = 0.01;      ///< critical rolling angle θ_crit, rad (>= 0)

  /// Shear modulus G = E / (2 (1 + ν)), Pa.
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  /// clog::Error naming the parameter if any value is out of range.
  void validate(std::string_view who = "Material") const;
};

/// Properties of one contact between two bodies, combined as in Marshall (2009), J. Comput. Phys.
/// 228, 1541. A wall is a body of infinite radius (plane) or the fiber's radius, and infinite mass.
struct PairProperties {
  double radius;           ///< R = (1/r_i + 1/r_j)^−1, m
  double mass;             ///< m* = (1/m_i + 1/m_j)^−1, kg
  double elastic_modulus;  ///< E* from 1/E* = (1 − ν_i²)/E_i + (1 − ν_j²)/E_j, Pa
  double shear_modulus;    ///< G* from 1/G* = (2 − ν_i)/G_i + (2 − ν_j)/G_j, Pa
  double surface_energy;   ///< γ (mean of the two surfaces), J/m²
  double restitution;      ///< e (mean of the two materials)
  double friction;         ///< τ_f (mean)
  double rolling_angle;    ///< θ_crit (mean)
};

/// Combines two materials for bodies of radii r_i, r_j (m; infinity for a plane) and masses m_i,
/// m_j (kg; infinity for a wall).
PairProperties combine(const Material& a, double radius_a, double mass_a, const Material& b,
                       double radius_b, double mass_b);

}  // namespace clog::contact
