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
///    |ω| r) and carries a net force below rest_net_force (|F| and |M|/r; by default rest_force),
///    for rest_steps particle steps in a row, comes to rest: v = ω = 0, and its slow load (F, M)
///    at that moment is recorded. The net force of a settled particle swings with its contacts'
///    oscillation, by m ω v at a velocity amplitude v (ω = 2π / the contact's period): a
///    tolerance far below m ω rest_speed keeps particles sub-stepped that the speed test lets
///    rest, while a sustained net force F is already bounded by the speed test, which it would
///    fail after m rest_speed / F of acceleration.
///  - *Wake*: a resting particle wakes when (a) it is struck: a neighbour that is not at rest and
///    moves faster than rest_speed is within reach of it; (b) its load changes: its slow force
///    differs from the recorded load by more than rest_force (or its torque by rest_force · r); or
///    (c) the periodic check: every check_every particle steps, staggered by id, so that a load
///    that creeps below the tolerance is still followed (the cake's compression by the flow).
///  - *Sub-step*: with adaptive_collision_step, each colliding particle i needs a sub-step Δt_i
///    (Effect::limit_collision_steps: a settled contact its oscillation period, an impact its own
///    speed rather than the fastest the scene could produce), and the particle step takes
///    n_c = ⌈Δt_p / min Δt_i⌉ sub-steps (at most Δt_p / collision_step).
///  - *Two levels* (two_level_substeps): when a few particles need a much shorter sub-step than the
///    rest (an impact on a settled cake), the step is split as in r-RESPA (Tuckerman, Berne &
///    Martyna, J. Chem. Phys. 97, 1990 (1992)): m coarse sub-steps H = Δt_p / m, each of n fine
///    sub-steps h = H / n (m n ≥ n_c). The fine group, the particles with Δt_i < H, and every pair
///    and wall contact they take part in, are evaluated at every h; the pairs among the others at
///    every H, their force applied as half-kicks of H/2 around the n fine steps. The fine group
///    and the members it shares a neighbour-list pair with (the fine zone) drift at h; the other
///    members, whose velocity no fine kick changes, drift H at once (the same to round-off; a
///    tenth of the integration's work on a settled Ad = 32 cake). n = 2, 4, 8, ... is chosen to
///    minimise the pair evaluations, m (number of colliding particles) + 2 m n (number in the fine
///    group), against n_c × the number of colliding particles in one level.
///  - *Missed contact*: a free particle found overlapping something at the end of a step means the
///    reach was too short; it is counted in MultiRateStats::missed_contacts (tests assert none).

#include <cstdint>
#include <string>

namespace clog {

/// Settings of multi-rate stepping (see the file comment for the rules they set).
struct MultiRateParams {
  bool enabled = false;
  /// Δt_c, s: the collision sub-step; SimulationParams::time_step (Δt_p) must be a whole multiple.
  /// With adaptive_collision_step it is the shortest sub-step ever taken. Both may be left 0 and
  /// chosen from the effects by Simulation::choose_time_steps.
  double collision_step = 0.0;
  /// Choose the sub-step at each particle step from the colliding pairs' own speeds
  /// (Effect::limit_collision_steps: for contacts, the collision time at each pair's normal speed), never
  /// shorter than collision_step; false: always collision_step.
  bool adaptive_collision_step = true;
  /// With adaptive_collision_step: split a particle step into a fine and a coarse sub-step group
  /// when that evaluates fewer pairs (the file comment's "Two levels"); false: one level. Off by
  /// default here (example 08 turns it on, checked against one level on the scene:
  /// docs/reproduction.md, "Stepping"): the coarse pairs resolve their own oscillation but not
  /// the pulse an impact sends through them (tests/contact/test_multi_rate.cpp, "two-level sub-steps converge ...": the
  /// rearrangement of a struck layer is off by about itself at 20 sub-steps per oscillation, and
  /// converges as the coarse step's square); the clogging scene's k/k0 moved by 5e-7 in 2 t̃ for
  /// 26 % less contact time (benchmarks/README.md, "Collision sub-steps").
  bool two_level_substeps = false;
  /// Reach of the about-to-touch test: how many steps' travel at the current speeds (>= 1).
  double approach_factor = 2.0;
  /// Absolute part of the reach, m (>= 0; 0 picks 0.02 × the smallest radius at the first step):
  /// covers the adhesive neck's range and a change of speed within the step.
  double contact_pad = 0.0;
  /// Let calm particles in contact rest (false: every particle is integrated, free or colliding).
  bool resting = true;
  double rest_speed = 0.0;  ///< m/s; required (> 0) when resting
  double rest_force = 0.0;  ///< N; the load change that wakes a resting particle; required (> 0) when resting
  /// N; the net force (contacts and slow forces) a calm particle may carry and rest (>= 0; 0: rest_force)
  double rest_net_force = 0.0;
  int rest_steps = 5;       ///< calm particle steps in a row before a particle rests (>= 1)
  int check_every = 1000;   ///< particle steps between periodic wakes of each resting particle (0: never)
};

/// What multi-rate stepping did: the last step's population, and totals since the start.
struct MultiRateStats {
  std::size_t free = 0, colliding = 0, resting = 0;  ///< in the last step
  /// Σ over steps of the particle sub-steps evaluated: colliding particles × sub-steps (one level),
  /// colliding particles × coarse sub-steps + fine group × fine sub-steps (two levels)
  std::uint64_t collision_substeps = 0;
  std::uint64_t substeps = 0;            ///< Σ over steps of the (fine) sub-steps taken
  std::uint64_t coarse_substeps = 0;     ///< Σ over steps of the coarse sub-steps (one level: the sub-steps)
  std::uint64_t two_level_steps = 0;     ///< particle steps split into two levels
  std::uint64_t steps_with_collisions = 0;  ///< particle steps that had colliding particles
  std::uint64_t rested = 0;              ///< particles that came to rest
  std::uint64_t woken_struck = 0, woken_load = 0, woken_check = 0;
  std::uint64_t missed_contacts = 0;     ///< free particles found overlapping at the end of a step
};

/// One line for a run's summary: the sub-steps (per particle step that had colliding particles,
/// coarse ones, steps in two levels), the particle sub-steps evaluated, the last step's population
/// and the rests and wakes.
std::string describe(const MultiRateStats& stats);

}  // namespace clog
