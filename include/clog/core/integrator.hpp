#pragma once
/// @file
/// Velocity Verlet (kick–drift–kick) for translation and rotation of spheres.
///
/// One step of length Δt:
///   v ← v + (Δt/2) F/m,   Ω ← Ω + (Δt/2) M/I          (kick, forces at t)
///   x ← x + Δt v,         q ← exp(Δt Ω/2) ∘ q          (drift; q only if orientations are stored)
///   forces at t + Δt
///   v ← v + (Δt/2) F/m,   Ω ← Ω + (Δt/2) M/I          (kick, forces at t + Δt)
/// Second order and symplectic for position-dependent forces. Velocity-dependent forces (damping,
/// drag) are evaluated with the half-step velocity, as in LAMMPS fix nve/sphere; for them the
/// scheme is first order in the damping term. Spheres have isotropic inertia, so the rotation
/// update is exact for constant Ω over the step.

#include "clog/core/domain.hpp"
#include "clog/core/particle_store.hpp"

namespace clog {

/// v += h F/m and, if torques are stored, Ω += h M/I, for every particle.
void kick(ParticleStore& particles, double h);
/// x += Δt v (wrapped on periodic axes) and, if orientations are stored, q ← exp(Δt Ω/2) q.
void drift(ParticleStore& particles, const Domain& domain, double dt);

}  // namespace clog
