#pragma once
/// @file
/// Multi-rate particle stepping (DESIGN.md, "One coupled step"; the particle and collision rates of
/// Marshall, J. Comput. Phys. 228, 1541 (2009)): each particle is advanced at the rate its forces
/// need, not all at the contact-resolving step.
///
/// One particle step Δt_p (SimulationParams::time_step) from t to t + Δt_p:
///  - a *free* particle (nothing within reach of it) takes one velocity-Verlet step of Δt_p under
///    the slow forces (the effects of rate EffectRate::particle: drag, Coulomb);
///  - a *colliding* particle (touching, or close enough to touch within the step) takes
///    n_c = Δt_p/Δt_c velocity-Verlet sub-steps of Δt_c under the contact forces (rate
///    EffectRate::collision), re-evaluated at each sub-step, plus its slow forces held at their
///    value of time t;
///  - a particle *at rest* in a deposit (flag_at_rest) is not moved; it stays a contact partner
///    and a source of slow forces (its drag loads the gas, its charge acts), and its slow load is
///    evaluated at every particle step to decide whether it must wake.
/// Every particle's slow force is evaluated once per particle step, at the end, on every particle.
/// The single-rate scheme (MultiRateParams::enabled = false) is the reference it is checked against.
///
/// The rules (each parameter below names its own):
///  - *About to touch*: particle i is colliding when some neighbour j (or a wall) has a surface gap
///    g < approach_factor · (|v_i| + |v_j|) · Δt_p + contact_pad, or i holds a contact. The
///    neighbour list's skin must exceed the largest such reach (checked).
///  - *Rest*: a colliding particle that touches something, moves slower than rest_speed (|v| and
///    |ω| r) and carries a net force below rest_force (|F| and |M|/r), for rest_steps particle steps
///    in a row, comes to rest: v = ω = 0, and its slow load (F, M) at that moment is recorded.
///  - *Wake*: a resting particle wakes when (a) it is struck: a neighbour that is not at rest and
///    moves faster than rest_speed is within reach of it; (b) its load changes: its slow force
///    differs from the recorded load by more than rest_force (or its torque by rest_force · r); or
///    (c) the periodic check: every check_every particle steps, staggered by id, so that a load
///    that creeps below the tolerance is still followed (the cake's compression by the flow).
///  - *Sub-step*: with adaptive_collision_step, each particle step takes n_c = ⌈Δt_p / Δt⌉ sub-steps
///    (at most Δt_p / collision_step), Δt the shortest Effect::collision_step of the collision-rate
///    effects on the colliding set: a settled cluster is sub-stepped at its oscillation period, an
///    impact at its own speed rather than at the fastest the scene could produce.
///  - *Missed contact*: a free particle found overlapping something at the end of a step means the
///    reach was too short; it is counted in MultiRateStats::missed_contacts (tests assert none).

#include <cstdint>

namespace clog {

/// Settings of multi-rate stepping (see the file comment for the rules they set).
struct MultiRateParams {
  bool enabled = false;
  /// Δt_c, s: the collision sub-step; SimulationParams::time_step (Δt_p) must be a whole multiple.
  /// With adaptive_collision_step it is the shortest sub-step ever taken.
  double collision_step = 0.0;
  /// Choose the sub-step at each particle step from the colliding pairs' own speeds
  /// (Effect::collision_step: for contacts, the collision time at each pair's normal speed), never
  /// shorter than collision_step; false: always collision_step.
  bool adaptive_collision_step = true;
  /// Reach of the about-to-touch test: how many steps' travel at the current speeds (>= 1).
  double approach_factor = 2.0;
  /// Absolute part of the reach, m (>= 0; 0 picks 0.02 × the smallest radius at the first step):
  /// covers the adhesive neck's range and a change of speed within the step.
  double contact_pad = 0.0;
  /// Let calm particles in contact rest (false: every particle is integrated, free or colliding).
  bool resting = true;
  double rest_speed = 0.0;  ///< m/s; required (> 0) when resting
  double rest_force = 0.0;  ///< N; required (> 0) when resting
  int rest_steps = 5;       ///< calm particle steps in a row before a particle rests (>= 1)
  int check_every = 1000;   ///< particle steps between periodic wakes of each resting particle (0: never)
};

/// What multi-rate stepping did: the last step's population, and totals since the start.
struct MultiRateStats {
  std::size_t free = 0, colliding = 0, resting = 0;  ///< in the last step
  std::uint64_t collision_substeps = 0;  ///< Σ over steps of (colliding particles × sub-steps)
  std::uint64_t substeps = 0;            ///< Σ over steps of the sub-steps taken
  std::uint64_t steps_with_collisions = 0;  ///< particle steps that had colliding particles
  std::uint64_t rested = 0;              ///< particles that came to rest
  std::uint64_t woken_struck = 0, woken_load = 0, woken_check = 0;
  std::uint64_t missed_contacts = 0;     ///< free particles found overlapping at the end of a step
};

}  // namespace clog
