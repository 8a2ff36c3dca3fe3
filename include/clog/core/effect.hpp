#pragma once
/// @file
/// The effect interface: one force/torque contribution (drag, contact, Coulomb, wall, ...).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <memory>

#include "clog/core/domain.hpp"
#include "clog/core/particle_store.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;
class NeighborList;
class Wall;

/// Which pairs of a CollisionSet an evaluation covers (two-level sub-steps, multi_rate.hpp).
enum class PairGroup {
  all,     ///< every pair (and wall contact) with a member
  fine,    ///< the pairs with a member of the fine group, and the fine members' wall contacts
  coarse,  ///< the pairs with a member but none of the fine group, and the other members' wall contacts
};

/// Multi-rate stepping (clog/core/multi_rate.hpp): the particles sub-stepped at the collision step.
/// A collision-rate effect evaluated with a CollisionSet adds forces only on its members, and only
/// from pairs with at least one member; every other particle holds still during the sub-steps.
/// Under two-level sub-steps each pair belongs to one group, evaluated at that group's sub-step.
struct CollisionSet {
  std::span<const std::uint32_t> members;  ///< indices of the sub-stepped particles, ascending
  std::span<const std::uint8_t> member;    ///< per particle: 1 if sub-stepped
  std::uint64_t version = 0;               ///< changes whenever the members or the fine group change
  std::span<const std::uint8_t> fine = {}; ///< per particle: 1 if in the fine group (empty: none)
  PairGroup pairs = PairGroup::all;        ///< which pairs this evaluation covers
  /// The members this evaluation may add forces to, ascending (empty: every member): under two
  /// levels the fine group and the members it shares a neighbour-list pair with, since a
  /// collision-rate effect acts through the list's pairs and the walls. Only these entries of the
  /// sink are zeroed, written and checked.
  std::span<const std::uint32_t> targets = {};

  std::span<const std::uint32_t> receivers() const { return targets.empty() ? members : targets; }
};

/// What an effect may read while it evaluates (read-only scene state of the current step).
struct StepContext {
  const Domain& domain;
  const NeighborList* neighbors;  ///< null unless some registered effect asked for neighbours
  std::span<const std::shared_ptr<const Wall>> walls;
  double time;         ///< s, time at which the forces are evaluated
  double dt;           ///< s, the step of this effect's rate (Δt_p, or Δt_c inside the sub-steps)
  std::uint64_t step;  ///< index of the particle step being completed
  /// Null in single-rate stepping, and for particle-rate effects: every particle is evaluated.
  const CollisionSet* collision_set = nullptr;
  /// Multi-rate stepping: per particle, its least gap to the walls (distance − radius, m) at the
  /// particle step's start, found once there for every particle (empty: not known; an effect
  /// then asks the walls itself). A lower bound of each wall's gap, for skipping far particles.
  std::span<const double> wall_gaps = {};
};

/// The rate at which multi-rate stepping evaluates an effect (DESIGN.md, "One coupled step"):
/// slow forces (drag, Coulomb) once per particle step Δt_p and held over the sub-steps; contact
/// forces at every collision sub-step Δt_c, on the particles that touch or are about to.
/// Single-rate stepping evaluates every effect at every step.
enum class EffectRate {
  particle,   ///< evaluated once per particle step, on every particle
  collision,  ///< evaluated at every collision sub-step, on the CollisionSet
};

/// Where an effect adds its contribution. For an effect refreshed every step these are the
/// store's accumulators; for a slower one they are its private cache (see Effect::refresh_period).
struct ForceSink {
  std::span<Vec3> force;   ///< N, one per particle
  std::span<Vec3> torque;  ///< N·m; empty unless the store's torque field is enabled
};

/// One force/torque contribution. An effect declares what it needs; the scheduler runs only the
/// effects a scene registered, times each one, and checks what each one adds for non-finite values.
///
/// To write a new effect: override name() and add_forces(); override the other hooks only when the
/// effect needs them (see `SoftRepulsion` in examples/01_frozen_capture/frozen_capture.cpp for a complete one).
class Effect {
 public:
  virtual ~Effect() = default;

  /// Short name, used in the timing table and in diagnostics ("contact", "coulomb-fmm").
  virtual std::string name() const = 0;

  /// Optional particle fields the effect reads or writes (allocated when it is registered).
  virtual FieldSet required_fields() const { return {}; }
  /// Whether add_forces() reads StepContext::neighbors.
  virtual bool needs_neighbors() const { return false; }
  /// Evaluated every k-th particle step; its last result is reused (added again) in between.
  /// Slow long-range forces (Coulomb) use k > 1; the default is every step.
  virtual int refresh_period() const { return 1; }
  /// Refresh on motion, m (0: off): with d > 0 the effect is evaluated when some particle has
  /// moved more than d (minimum image) since its last evaluation, or when particles were added,
  /// removed or re-sorted, instead of every refresh_period() steps; its last result is reused in
  /// between. For a pair force ∝ 1/r², a source moved by d at distance r changes its field by
  /// about 2 d / r of itself.
  virtual double refresh_displacement() const { return 0.0; }
  /// Which step this effect is evaluated at under multi-rate stepping (see EffectRate); an effect
  /// of rate `collision` must honour StepContext::collision_set.
  virtual EffectRate rate() const { return EffectRate::particle; }
  /// Largest time step for which this effect is stable, s (nullopt: no limit); under multi-rate
  /// stepping it bounds the step of the effect's rate.
  virtual std::optional<double> stable_time_step(const ParticleStore&) const { return std::nullopt; }

  /// Multi-rate stepping with an adaptive collision step: lowers need[i], for each member i of
  /// context.collision_set, to the longest sub-step that resolves this collision-rate effect's
  /// forces on i at the particles' current speeds (context.dt is the particle step; need holds
  /// +inf, or another effect's limit, on entry). By default no limit beyond
  /// MultiRateParams::collision_step.
  virtual void limit_collision_steps(const StepContext&, const ParticleStore&, std::span<double> /*need*/) {}

  /// Called once when the effect is registered: validate against the scene, allocate.
  virtual void bind(const ParticleStore&, const Domain&) {}
  /// Adds this effect's force (and torque) on every particle into `sink`.
  virtual void add_forces(const StepContext& context, const ParticleStore& particles,
                          ForceSink sink) = 0;

  /// Internal state that a checkpoint must carry (contact history, ...); none by default.
  virtual void save_state(BinaryWriter&) const {}
  virtual void load_state(BinaryReader&) {}
};

}  // namespace clog
