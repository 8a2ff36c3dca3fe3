#pragma once
/// @file
/// A scene composed of particles, a domain, walls, effects and an inlet, advanced in time.

#include <memory>
#include <optional>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/effect.hpp"
#include "clog/core/effect_scheduler.hpp"
#include "clog/core/inlet_injector.hpp"
#include "clog/core/multi_rate.hpp"
#include "clog/core/neighbor_list.hpp"
#include "clog/core/outlet.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/progress.hpp"
#include "clog/core/timer_table.hpp"
#include "clog/core/wall.hpp"

namespace clog {

/// What a Simulation does when its time step exceeds the stable step of an effect.
enum class TimeStepCheck {
  warn,   ///< one warning on stderr naming the effect and both steps (the default)
  error,  ///< clog::Error
  off,    ///< nothing
};

/// Numerical settings of a Simulation.
struct SimulationParams {
  /// Particle time step Δt_p, s (> 0); 0: chosen from the effects by Simulation::choose_time_steps
  /// before the first step (with multi_rate, collision_step is then chosen too).
  double time_step = 0.0;
  /// Verlet skin of the neighbour list, m; 0 picks 0.2 × the largest radius at the first build.
  double neighbor_skin = 0.0;
  /// Re-sort the store by neighbour cell every k-th neighbour build (0: never). Sorting makes the
  /// pair loops cache-friendly; indices change, ids do not.
  int sort_every_builds = 10;
  /// Checked at the first step and every 1000 steps (the particle set may change).
  TimeStepCheck time_step_check = TimeStepCheck::warn;
  /// Per-particle rates (clog/core/multi_rate.hpp); off by default: every particle at time_step.
  MultiRateParams multi_rate{};
};

/// How Simulation::choose_time_steps picks the steps from the registered effects' stable steps
/// (DESIGN.md, "One coupled step").
struct TimeStepRules {
  /// Δt_c (single-rate: the one step) = this × the shortest stable step of the collision-rate
  /// effects (contacts), or of every effect when none has the collision rate.
  double collision_fraction = 0.9;
  /// Multi-rate: Δt_p = n Δt_c, n the largest whole number with Δt_p ≤ particle_fraction × the
  /// shortest stable step of the particle-rate effects (drag: 2 τ_p, so 0.025 is τ_p / 20) and
  /// Δt_p ≤ travel / speed (the skin travel; each limit where given, n ≥ 1).
  double particle_fraction = 0.025;
  double travel = 0.0;  ///< m (0: no travel limit)
  double speed = 0.0;   ///< m/s, the fastest speed expected
  int substeps = 0;     ///< n imposed (0: from the limits above)
};

/// The particle side of a scene (DESIGN.md "One coupled step", step 2): particles in a domain with
/// walls, a set of effects, an optional inlet; each step() is one velocity-Verlet step
/// (clog/core/integrator.hpp) with injection at the inlet and removal at open faces. With
/// SimulationParams::multi_rate enabled, a step is one particle step Δt_p in which each particle
/// moves at its own rate (clog/core/multi_rate.hpp); the store's force() and torque() then hold the
/// slow forces only.
///
/// Only what the scene registers exists: no neighbour list unless an effect needs neighbours, no
/// inlet unless set_inlet() was called, one timer line per registered effect.
///
/// Usage: construct, add particles / walls / effects / an inlet, then step() or run_until().
class Simulation {
 public:
  Simulation(const Domain& domain, const SimulationParams& params);

  /// Adds a particle; clog::Error if it lies outside the domain along an open axis or is invalid.
  std::uint64_t add_particle(const NewParticle& p);
  /// Adds a wall after checking it fits the domain. The Simulation shares its ownership, so the
  /// caller may keep the pointer and hand the same wall to the gas (fluid::GasSolver's obstacles):
  /// one fiber for particles and gas, alive as long as either holder. A std::unique_ptr converts.
  const Wall& add_wall(std::shared_ptr<const Wall> wall);
  /// Registers an effect (see clog::Effect); returns a reference to it.
  Effect& add_effect(std::unique_ptr<Effect> effect);
  template <class E, class... Args>
  E& add_effect(Args&&... args) {
    return static_cast<E&>(add_effect(std::make_unique<E>(std::forward<Args>(args)...)));
  }
  /// Chooses the time steps from the registered effects for particles like `typical` (TimeStepRules)
  /// and returns Δt_p. Call it after the effects are added and before the first step, in place of
  /// giving SimulationParams::time_step (and multi_rate.collision_step); clog::Error if no effect
  /// has a stable step.
  double choose_time_steps(const NewParticle& typical, const TimeStepRules& rules = {});
  /// Multi-rate: Δt_p / Δt_c (1 in single-rate stepping).
  int substeps() const { return substeps_; }
  /// Installs an inlet; it injects every `every_steps` steps the particles of that interval.
  void set_inlet(const InletParams& params, int every_steps = 1);

  /// Advances one time step.
  void step();
  /// Steps until time() >= end_time (at most one step past it). With a progress reporter, reports
  /// progress and prints the timing table at the end (on the reporter's stream).
  void run_until(double end_time, ProgressReporter* progress = nullptr);

  double time() const { return time_; }
  std::uint64_t step_count() const { return step_; }
  /// The particle step: Δt_p (multi-rate), or the one step of every particle.
  double time_step() const { return params_.time_step; }
  /// The collision sub-step Δt_c of multi-rate stepping; time_step() in single-rate stepping.
  double collision_step() const { return multi_rate() ? params_.multi_rate.collision_step : params_.time_step; }
  bool multi_rate() const { return params_.multi_rate.enabled; }
  /// What multi-rate stepping did (zeros in single-rate stepping).
  const MultiRateStats& multi_rate_stats() const { return stats_; }
  /// Smallest stable step the effects ask for (nullopt if none limits it).
  std::optional<double> stable_time_step() const { return effects_.stable_time_step(particles_); }

  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  const Domain& domain() const { return domain_; }
  std::span<const std::shared_ptr<const Wall>> walls() const { return walls_; }
  const EffectScheduler& effects() const { return effects_; }
  const NeighborList* neighbors() const { return neighbors_ ? &*neighbors_ : nullptr; }
  const InletInjector* inlet() const { return inlet_ ? &*inlet_ : nullptr; }
  const OutletCounter& outlet() const { return outlet_; }
  const TimerTable& timers() const { return timers_; }
  TimerTable& timers() { return timers_; }

  /// The complete dynamic state (time, particles, forces, neighbour list, inlet, effects): what a
  /// checkpoint holds. load() expects a Simulation composed the same way (same domain, effects).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  void update_neighbors();
  void check_time_step();
  // Validates the steps (Δt_p and, multi-rate, Δt_c) and derives substeps_.
  void set_time_steps(double time_step, double collision_step);
  void compute_forces(double t, std::uint64_t step);
  // clog::Error naming the first particle whose position or velocity is not finite.
  void require_finite_state() const;
  void step_multi_rate();
  // Multi-rate half-kicks: the free particles under the slow forces; the colliding ones under
  // their contact forces plus the held slow forces.
  void kick_free(double h);
  void kick_colliding(double h);
  // v += h F / m (and ω += h M / I) on the colliding particles, from a collision-force buffer,
  // plus the held slow forces when `held`; in parallel from 1 024 members (fused with the drift it
  // was slower on the scene, benchmarks/README.md).
  void kick_members(double h, std::span<const Vec3> force, std::span<const Vec3> torque, bool held,
                    std::span<const std::uint32_t> who);
  void drift_members(double h, std::span<const std::uint32_t> who);  // their drift over h
  // Two levels: fine_zone_ (the fine group and the members sharing a neighbour-list pair with
  // it, the only ones the fine pairs move) and coarse_only_ (the other members), from fine_.
  void split_fine_zone();
  // Multi-rate: the sub-steps of this particle step from the members' needs (the file comment of
  // multi_rate.hpp, "Sub-step" and "Two levels"); marks fine_ when it splits into two levels.
  struct SubstepPlan {
    int coarse = 1, fine_per_coarse = 1;  // m coarse sub-steps, n fine sub-steps in each
    std::size_t fine_group = 0;           // particles in the fine group (0: one level)
  };
  SubstepPlan plan_substeps(double dt);
  void substep_one_level(double dt, int substeps, const CollisionSet& set);
  void substep_two_levels(double dt, const SubstepPlan& plan);
  // Multi-rate: the slow forces of every particle into force()/torque(); the contact forces of the
  // members of `set` into collision_force()/collision_torque() (dt = 0: evaluated without
  // advancing the contact history).
  void compute_slow_forces(double t, std::uint64_t step);
  void compute_fast_forces(const CollisionSet& set, double t, std::uint64_t step, double dt);
  void compute_fast_forces(const CollisionSet& set, double t, std::uint64_t step, double dt, ForceSink sink);
  // Multi-rate: after the sub-steps, colliding particles that have been calm long enough rest.
  void rest_calm_particles();
  // Multi-rate: wakes resting particles and picks the colliding ones for the next step.
  void classify();
  void evaluate_joined_contacts(double t, std::uint64_t step);

  Domain domain_;
  SimulationParams params_;
  ParticleStore particles_;
  std::vector<std::shared_ptr<const Wall>> walls_;
  EffectScheduler effects_;
  std::optional<NeighborList> neighbors_;
  std::optional<InletInjector> inlet_;
  int inlet_every_ = 1;
  OutletCounter outlet_;
  TimerTable timers_;
  std::size_t timer_integrate_, timer_neighbors_ = 0, timer_inlet_ = 0;
  double time_ = 0.0;
  std::uint64_t step_ = 0;
  std::uint64_t builds_since_sort_ = 0;
  bool forces_current_ = false;  // force() holds the forces of the current state
  bool time_step_warned_ = false;
  // Multi-rate stepping (clog/core/multi_rate.hpp).
  int substeps_ = 1;
  double contact_pad_ = 0.0;
  std::vector<std::uint32_t> members_, joined_;
  std::vector<std::uint8_t> member_, joined_flag_, near_, struck_, moving_;
  std::vector<double> speed_;  // classify: |v| per particle
  std::vector<double> wall_gap_;  // classify: per particle, the least distance − r to the walls (StepContext::wall_gaps)
  std::uint64_t member_version_ = 0;  // + 0: the members, + 1: those that joined, + 2: the two levels
  std::vector<double> need_;          // per particle: the sub-step it needs (members only)
  std::vector<std::uint8_t> fine_;    // per particle: in the fine group of a two-level step
  std::vector<std::uint8_t> in_fine_zone_;              // per particle, split_fine_zone
  std::vector<std::uint32_t> fine_zone_, coarse_only_;  // members, ascending
  std::vector<Vec3> coarse_force_, coarse_torque_;  // two levels: the coarse pairs' contact forces
  MultiRateStats stats_;
  std::size_t timer_classify_ = 0;
  bool reach_warned_ = false;
};

}  // namespace clog
