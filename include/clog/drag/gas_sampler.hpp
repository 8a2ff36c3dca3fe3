#pragma once
/// @file
/// What the drag law needs to know about the gas at a particle: its velocity, vorticity and gas
/// fraction. An interface, so that the drag effect does not depend on how the gas is computed:
/// clog::coupling implements it by interpolating the fluid grid; UniformGas serves tests,
/// examples and analytic scenes.

#include <cstdint>
#include <optional>
#include <span>

#include "clog/core/vec3.hpp"

namespace clog::drag {

/// The gas seen by one particle.
struct GasSample {
  Vec3 velocity = Vec3::Zero();   ///< v_f, m/s (interstitial gas velocity)
  Vec3 vorticity = Vec3::Zero();  ///< ω_f = ∇ × v_f, 1/s
  double gas_fraction = 1.0;      ///< φ_f = 1 − φ, in (0, 1]
};

/// Samples the gas at points (SI). Implementations must be safe to call concurrently from several
/// threads (the analysis integrates test particles in parallel).
class GasSampler {
 public:
  virtual ~GasSampler() = default;
  /// The gas at one point x, m.
  virtual GasSample sample_at(const Vec3& x) const = 0;
  /// The gas at every point; `out` has the size of `positions`. The default calls sample_at();
  /// grid implementations override it to batch the interpolation.
  virtual void sample(std::span<const Vec3> positions, std::span<GasSample> out) const {
    for (std::size_t i = 0; i < positions.size(); ++i) out[i] = sample_at(positions[i]);
  }
  /// A number that changes whenever the gas this sampler reads may have changed, so that a sample
  /// taken at the same revision and point can be reused (DragOptions::resample_distance); nullopt
  /// (the default): no such promise, every sample is taken anew.
  virtual std::optional<std::uint64_t> revision() const { return std::nullopt; }
};

/// A gas in uniform motion: the same velocity, vorticity and gas fraction everywhere.
class UniformGas final : public GasSampler {
 public:
  /// clog::Error unless the vectors are finite and 0 < gas_fraction <= 1.
  explicit UniformGas(const Vec3& velocity, double gas_fraction = 1.0,
                      const Vec3& vorticity = Vec3::Zero());
  GasSample sample_at(const Vec3&) const override { return sample_; }
  std::optional<std::uint64_t> revision() const override { return 0; }  // never changes

 private:
  GasSample sample_;
};

}  // namespace clog::drag
