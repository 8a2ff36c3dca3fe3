#pragma once
/// @file
/// The translational and rotational drag laws of the paper's Eq. (5) and the numbers built from
/// them (particle Reynolds number, relaxation times). SI units; pure functions.

#include "clog/core/gas_properties.hpp"
#include "clog/core/units.hpp"
#include "clog/core/vec3.hpp"

namespace clog::drag {

using clog::GasProperties;  // μ_f, ρ_f (ρ_f only enters Re_p here)

/// Re_p = ρ_f φ_f |v_f − v| d_p / μ_f (issue 5: diameter-based, superficial slip).
inline double particle_reynolds(const GasProperties& gas, double gas_fraction, double slip_speed,
                                double diameter) {
  return gas.density * gas_fraction * slip_speed * diameter / gas.viscosity;
}

/// Eq. (5): F = −3π μ_f d_p (v − v_f) f, N.
inline Vec3 translational_drag(double viscosity, double diameter, const Vec3& velocity,
                               const Vec3& gas_velocity, double friction_factor) {
  return (-3.0 * units::pi * viscosity * diameter * friction_factor) * (velocity - gas_velocity);
}

/// Eq. (5): M = −π μ_f d_p³ (Ω − ω_f/2), N·m (ω_f the gas vorticity, Ω the particle spin).
inline Vec3 rotational_drag(double viscosity, double diameter, const Vec3& angular_velocity,
                            const Vec3& gas_vorticity) {
  return (-units::pi * viscosity * diameter * diameter * diameter) *
         (angular_velocity - 0.5 * gas_vorticity);
}

/// Translational relaxation time τ_p = m / (3π μ_f d_p f), s: v − v_f decays as exp(−t/τ_p) in a
/// uniform gas (Eq. 5 with constant f).
inline double translational_relaxation_time(double mass, double viscosity, double diameter,
                                            double friction_factor = 1.0) {
  return mass / (3.0 * units::pi * viscosity * diameter * friction_factor);
}

/// Rotational relaxation time τ_Ω = I / (π μ_f d_p³), s (for a solid sphere I = m d²/10, so
/// τ_Ω = τ_p(f = 1) · 3/10).
inline double rotational_relaxation_time(double inertia, double viscosity, double diameter) {
  return inertia / (units::pi * viscosity * diameter * diameter * diameter);
}

}  // namespace clog::drag
