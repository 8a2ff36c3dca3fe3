#pragma once
/// @file
/// Runs the registered effects, each at its own refresh period, times them and checks their output.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clog/core/effect.hpp"
#include "clog/core/timer_table.hpp"

namespace clog {

/// Owns the effects of a scene. Only registered effects allocate, run and appear in the timing
/// table. After each effect runs, what it added is checked: a non-finite force or torque throws
/// clog::Error naming the effect, the particle (index and id) and the value.
class EffectScheduler {
 public:
  /// Registers an effect; allocates the fields it needs in `particles` and calls Effect::bind.
  Effect& add(std::unique_ptr<Effect> effect, ParticleStore& particles, const Domain& domain,
              TimerTable& timers);

  /// Zeroes the store's force/torque accumulators and adds every effect's contribution; effects
  /// with refresh_period() = k > 1 are evaluated when step % k == 0, effects with
  /// refresh_displacement() = d > 0 when a particle has moved more than d since their last
  /// evaluation (either: or when particles were added or removed since), and their cached result
  /// is added otherwise.
  void compute_forces(const StepContext& context, ParticleStore& particles, TimerTable& timers);
  /// Adds the contributions of the effects of one rate into `sink` (not zeroed first), with the
  /// same refresh periods, timing and checks as compute_forces (multi-rate stepping).
  void add_forces(EffectRate rate, const StepContext& context, const ParticleStore& particles, ForceSink sink,
                  TimerTable& timers);
  /// Whether any registered effect has this rate.
  bool has_rate(EffectRate rate) const;

  bool needs_neighbors() const;
  /// Smallest stable time step over the effects (nullopt if none limits it).
  std::optional<double> stable_time_step(const ParticleStore& particles) const;

  std::size_t size() const { return slots_.size(); }
  Effect& operator[](std::size_t i) { return *slots_[i].effect; }
  const Effect& operator[](std::size_t i) const { return *slots_[i].effect; }

  void save(BinaryWriter& out) const;
  /// Restores caches and effect states; `particles` must already hold the checkpoint's particles.
  void load(BinaryReader& in, const ParticleStore& particles);

 private:
  struct Slot {
    std::unique_ptr<Effect> effect;
    std::size_t timer;
    int period;
    double displacement;  // refresh on motion (0: by period)
    // Cache of a slow effect (period > 1 or displacement > 0), indexed like the store at the last
    // refresh, and (refresh on motion) the positions it was evaluated at.
    std::vector<Vec3> cached_force, cached_torque, cached_position;
    std::uint64_t cached_layout = ~std::uint64_t{0};
  };
  // Whether a cached slot must be evaluated again at this step.
  static bool due(const Slot& slot, const StepContext& context, const ParticleStore& particles);
  void add_slot(Slot& slot, const StepContext& context, const ParticleStore& particles, ForceSink sink,
                TimerTable& timers);
  std::vector<Slot> slots_;
};

/// Throws clog::Error if a force/torque in `sink` is not finite, naming `who` and the particle:
/// every particle's, or only those of `members` when given (a collision set's evaluation writes
/// its members alone, and the rest of its buffer is not read).
void check_finite(const ForceSink& sink, const ParticleStore& particles, const std::string& who,
                  const CollisionSet* members = nullptr);

}  // namespace clog
