#pragma once
/// @file
/// The drag Effect: the paper's Eq. (5) on every particle, with the gas sampled at the particles
/// through a GasSampler and the friction factor from a DragClosure.

#include <memory>
#include <vector>

#include "clog/core/effect.hpp"
#include "clog/drag/drag_closure.hpp"
#include "clog/drag/drag_law.hpp"
#include "clog/drag/gas_sampler.hpp"

namespace clog::drag {

/// Options of a DragEffect.
struct DragOptions {
  /// Apply the rotational drag M = −π μ_f d³ (Ω − ω_f/2) too (allocates the torque field).
  bool rotational = true;
  /// Leave particles flagged `flag_deposited` without drag (the frozen-deposit rule of example 01);
  /// the paper applies drag to every particle, so the default is false.
  bool skip_deposited = false;
  /// Reuse of the gas samples, m (>= 0): a particle keeps the sample of an earlier evaluation while
  /// the sampler's revision (GasSampler::revision) is the same and the particle has moved at most
  /// this far since it was sampled. 0: only a particle that has not moved at all (a resting one)
  /// keeps its sample, which is then exactly the one it would take anew. A sample kept over a
  /// distance d is off by about |∇v_f| d (benchmarks/README.md, "Drag samples").
  double resample_distance = 0.0;
};

/// F_i = −3π μ_f d_i (v_i − v_f(x_i)) f(Re_p,i, φ_f(x_i)) and M_i = −π μ_f d_i³ (Ω_i − ω_f(x_i)/2)
/// (Eq. 5), with Re_p,i = ρ_f φ_f |v_f − v_i| d_i / μ_f.
///
/// The gas is sampled once per evaluation for the particles whose sample cannot be reused
/// (GasSampler::sample; DragOptions::resample_distance), then the loop over particles runs in
/// parallel from 256 particles. clog::Error when the sampler returns a
/// gas fraction outside (0, 1] (naming the particle id) or the gas properties are invalid.
///
/// Stable time step: explicit drag needs Δt < 2 τ with τ the shorter of τ_p = m/(3π μ d f) and
/// τ_Ω = I/(π μ d³); f is the largest friction factor of the last evaluation (1 before the first).
class DragEffect final : public Effect {
 public:
  /// `gas` and `closure` must not be null (clog::Error).
  DragEffect(const GasProperties& gas, std::shared_ptr<const GasSampler> sampler,
             std::unique_ptr<DragClosure> closure, const DragOptions& options = {});

  std::string name() const override { return "drag (" + closure_->name() + ")"; }
  FieldSet required_fields() const override;
  std::optional<double> stable_time_step(const ParticleStore& particles) const override;
  void add_forces(const StepContext& context, const ParticleStore& particles,
                  ForceSink sink) override;

  const DragClosure& closure() const { return *closure_; }
  const GasProperties& gas() const { return gas_; }
  /// Largest friction factor met in the last evaluation (1 before the first).
  double max_friction_factor() const { return max_f_; }
  /// The translational drag F_i of the last evaluation, N, in the store's index order of that
  /// evaluation (zero for skipped deposited particles): what clog::coupling deposits on the grid as
  /// the drag reaction I_fp (Eq. 3), −F_i per particle.
  std::span<const Vec3> last_drag_forces() const { return forces_; }
  /// The friction factor f_i of the last evaluation, same order.
  std::span<const double> last_friction_factors() const { return friction_; }

 private:
  GasProperties gas_;
  std::shared_ptr<const GasSampler> sampler_;
  std::unique_ptr<DragClosure> closure_;
  DragOptions options_;
  // Drops the samples of the previous evaluation that cannot be reused and takes them anew.
  void sample_gas(const ParticleStore& p);

  std::vector<GasSample> samples_;  // per particle: the gas at sampled_at_
  std::vector<Vec3> sampled_at_;    // per particle: where its sample was taken
  std::vector<std::uint64_t> sampled_id_;          // per particle: whose sample it is
  std::optional<std::uint64_t> sampled_revision_;  // the sampler's revision of samples_
  std::vector<std::uint32_t> stale_;               // scratch: the particles to sample anew
  std::vector<Vec3> stale_at_;
  std::vector<GasSample> stale_samples_;
  std::vector<double> friction_;    // f of the last evaluation
  std::vector<Vec3> forces_;        // F of the last evaluation
  double max_f_ = 1.0;
};

}  // namespace clog::drag
