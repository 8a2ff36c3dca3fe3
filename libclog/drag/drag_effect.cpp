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
  require_non_negative("DragEffect", "resample_distance", options.resample_distance);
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

void DragEffect::sample_gas(const ParticleStore& p) {
  const std::size_t n = p.size();
  const auto x = p.position();
  const auto id = p.id();
  const std::optional<std::uint64_t> revision = sampler_->revision();
  // Kept by index and checked by id: particles injected since (appended) or moved in the store
  // (removals, sorting) are sampled anew.
  const std::size_t kept = revision && sampled_revision_ == revision ? std::min(n, samples_.size()) : 0;
  samples_.resize(n);
  sampled_at_.resize(n);
  sampled_id_.resize(n);
  stale_.clear();
  const double d2 = options_.resample_distance * options_.resample_distance;
  for (std::size_t i = 0; i < n; ++i)
    if (i >= kept || sampled_id_[i] != id[i] ||
        (d2 == 0.0 ? x[i] != sampled_at_[i] : (x[i] - sampled_at_[i]).squaredNorm() > d2))
      stale_.push_back(static_cast<std::uint32_t>(i));
  const std::size_t m = stale_.size();
  stale_at_.resize(m);
  stale_samples_.resize(m);
  for (std::size_t s = 0; s < m; ++s) stale_at_[s] = x[stale_[s]];
  // The sampler is safe to call concurrently (GasSampler): each thread samples its own range.
  parallel_region(thread_count(m, min_parallel), [&](int t, int threads) {
    const std::size_t begin = m * std::size_t(t) / std::size_t(threads), end = m * std::size_t(t + 1) / std::size_t(threads);
    sampler_->sample(std::span<const Vec3>(stale_at_).subspan(begin, end - begin),
                     std::span<GasSample>(stale_samples_).subspan(begin, end - begin));
  });
  for (std::size_t s = 0; s < m; ++s) {
    samples_[stale_[s]] = stale_samples_[s];
    sampled_at_[stale_[s]] = stale_at_[s];
    sampled_id_[stale_[s]] = id[stale_[s]];
  }
  sampled_revision_ = revision;
}

void DragEffect::add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) {
  const std::size_t n = p.size();
  friction_.resize(n);
  forces_.resize(n);
  sample_gas(p);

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
