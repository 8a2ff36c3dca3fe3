#include "clog/drag/drag_effect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"

namespace clog::drag {

namespace {
// particles: sampling the gas (four interpolation stencils) and the closure cost ~0.5 μs per
// particle, so from a few hundred particles two threads gain (the clogging scene's 900 … 3 500)
constexpr std::size_t min_parallel = 256;
}

DragEffect::DragEffect(const GasProperties& gas, std::shared_ptr<const GasSampler> sampler,
                       std::unique_ptr<DragClosure> closure, const DragOptions& options)
    : gas_(gas), sampler_(std::move(sampler)), closure_(std::move(closure)), options_(options) {
  require_positive("DragEffect", "viscosity", gas.viscosity);
  require_non_negative("DragEffect", "density", gas.density);
  if (!sampler_) throw Error("DragEffect: sampler is null (valid: a GasSampler)");
  if (!closure_) throw Error("DragEffect: closure is null (valid: a DragClosure)");
}

FieldSet DragEffect::required_fields() const {
  return options_.rotational ? FieldSet(OptionalField::torque) : FieldSet();
}

std::optional<double> DragEffect::stable_time_step(const ParticleStore& p) const {
  double tau = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = 2.0 * p.radius()[i];
    tau = std::min(tau, translational_relaxation_time(p.mass()[i], gas_.viscosity, d, max_f_));
    if (options_.rotational)
      tau = std::min(tau, rotational_relaxation_time(p.inertia()[i], gas_.viscosity, d));
  }
  if (!std::isfinite(tau)) return std::nullopt;
  return 2.0 * tau;
}

void DragEffect::add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) {
  const std::size_t n = p.size();
  samples_.resize(n);
  friction_.resize(n);
  forces_.resize(n);
  // The sampler is safe to call concurrently (GasSampler): each thread samples its own range.
  parallel_region(thread_count(n, min_parallel), [&](int t, int threads) {
    const std::size_t begin = n * std::size_t(t) / std::size_t(threads), end = n * std::size_t(t + 1) / std::size_t(threads);
    sampler_->sample(p.position().subspan(begin, end - begin), std::span<GasSample>(samples_).subspan(begin, end - begin));
  });

  const auto v = p.velocity();
  const auto r = p.radius();
  const auto flags = p.flags();
  // Validate (serially: no exception may leave a parallel region) and evaluate f.
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = samples_[i].gas_fraction;
    if (!(phi > 0.0 && phi <= 1.0))
      throw_out_of_range(fmt::format("DragEffect (particle id {})", p.id()[i]), "gas_fraction",
                         phi, "0 < gas_fraction <= 1");
  }
  parallel_for(n, min_parallel, [&](std::size_t i) {
    const GasSample& g = samples_[i];
    const double d = 2.0 * r[i];
    const double re = particle_reynolds(gas_, g.gas_fraction, (g.velocity - v[i]).norm(), d);
    friction_[i] = closure_->friction_factor(std::isfinite(re) ? re : 0.0, g.gas_fraction);
  });

  const bool rotate = options_.rotational && !sink.torque.empty();
  const auto w = p.angular_velocity();
  parallel_for(n, min_parallel, [&](std::size_t i) {
    if (options_.skip_deposited && (flags[i] & flag_deposited)) {
      forces_[i] = Vec3::Zero();
      return;
    }
    const GasSample& g = samples_[i];
    const double d = 2.0 * r[i];
    forces_[i] = translational_drag(gas_.viscosity, d, v[i], g.velocity, friction_[i]);
    sink.force[i] += forces_[i];
    if (rotate) sink.torque[i] += rotational_drag(gas_.viscosity, d, w[i], g.vorticity);
  });
  max_f_ = n ? *std::max_element(friction_.begin(), friction_.end()) : 1.0;
}

}  // namespace clog::drag
