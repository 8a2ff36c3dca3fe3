#include "clog/core/inlet_injector.hpp"

#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/units.hpp"

namespace clog {

namespace {
constexpr int max_attempts_per_particle = 1000;
}

InletInjector::InletInjector(const InletParams& p, const Domain& domain)
    : params_(p), rng_(p.seed) {
  constexpr const char* who = "InletInjector";
  if (p.flow_axis < 0 || p.flow_axis > 2)
    throw_out_of_range(who, "flow_axis", p.flow_axis, "0 (x), 1 (y) or 2 (z)");
  const int a = p.flow_axis;
  if (domain.periodic(a))
    throw_out_of_range(who, "flow_axis", a, "an axis on which the domain is not periodic");
  require_in_range(who, "plane", p.plane, domain.lo()[a], domain.hi()[a]);
  if (!(p.volume_fraction > 0.0 && p.volume_fraction <= 0.3))
    throw_out_of_range(who, "volume_fraction", p.volume_fraction, "0 < volume_fraction <= 0.3");
  for (int k = 0; k < 3; ++k) require_finite(who, "velocity", p.velocity[k]);
  if (!(p.velocity[a] > 0.0))
    throw_out_of_range(who, "velocity along flow_axis", p.velocity[a], "> 0 m/s");
  require_positive(who, "radius_min", p.radius_min);
  require_positive(who, "radius_max", p.radius_max);
  if (p.radius_max < p.radius_min)
    throw_out_of_range(who, "radius_max", p.radius_max, fmt::format(">= radius_min = {}", p.radius_min));
  require_positive(who, "density", p.density);
  require_finite(who, "charge", p.charge);
  area_ = 1.0;
  for (int k = 0; k < 3; ++k)
    if (k != a) {
      const double width = domain.length()[k] - (domain.periodic(k) ? 0.0 : 2.0 * p.radius_max);
      if (!(width > 0.0))
        throw_out_of_range(who, "radius_max", p.radius_max, "smaller than half the inlet's width");
      area_ *= domain.length()[k];
    }
}

bool InletInjector::overlaps(const Vec3& x, double r, const ParticleStore& particles,
                             const Domain& domain) const {
  const auto px = particles.position();
  const auto pr = particles.radius();
  for (std::uint32_t j : nearby_) {
    const double contact = r + pr[j];
    if (domain.displacement(x, px[j]).squaredNorm() < contact * contact) return true;
  }
  return false;
}

std::size_t InletInjector::inject(ParticleStore& particles, const Domain& domain, double dt) {
  require_positive("InletInjector::inject", "dt", dt);
  const int a = params_.flow_axis;
  const double thickness = params_.velocity[a] * dt;
  carry_volume_ += params_.volume_fraction * area_ * thickness;

  // Candidates for overlap: existing particles that reach into the slab.
  const double slab_lo = params_.plane, slab_hi = params_.plane + thickness;
  const double reach = 2.0 * std::max(params_.radius_max, particles.max_radius());
  nearby_.clear();
  const auto px = particles.position();
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (px[i][a] > slab_lo - reach && px[i][a] < slab_hi + reach)
      nearby_.push_back(std::uint32_t(i));

  std::size_t added = 0;
  for (;;) {
    const double r = params_.radius_min == params_.radius_max
                         ? params_.radius_min
                         : rng_.uniform(params_.radius_min, params_.radius_max);
    const double volume = 4.0 / 3.0 * units::pi * r * r * r;
    // Add while that brings the injected volume closer to the target (carry stays in ±V/2).
    if (carry_volume_ < 0.5 * volume) break;
    Vec3 x;
    int attempt = 0;
    do {
      if (++attempt > max_attempts_per_particle)
        throw Error(fmt::format(
            "InletInjector: could not place a particle of radius {} m without overlap after {} "
            "tries; volume_fraction = {} is too high for this inlet (lower it or the time step)",
            r, max_attempts_per_particle, params_.volume_fraction));
      for (int k = 0; k < 3; ++k) {
        const double lo = domain.lo()[k], hi = domain.hi()[k];
        x[k] = k == a ? rng_.uniform(slab_lo, slab_hi)
                      : (domain.periodic(k) ? rng_.uniform(lo, hi) : rng_.uniform(lo + r, hi - r));
      }
    } while (overlaps(x, r, particles, domain));
    NewParticle p;
    p.position = x;
    p.velocity = params_.velocity;
    p.radius = r;
    p.density = params_.density;
    p.charge = params_.charge;
    particles.add(p);
    nearby_.push_back(std::uint32_t(particles.size() - 1));
    carry_volume_ -= volume;
    injected_volume_ += volume;
    ++injected_count_;
    ++added;
  }
  return added;
}

void InletInjector::save(BinaryWriter& out) const {
  out.write_tag("inlet");
  out.write(carry_volume_);
  out.write(injected_volume_);
  out.write(injected_count_);
  out.write(rng_.state());
}

void InletInjector::load(BinaryReader& in) {
  in.expect_tag("inlet");
  carry_volume_ = in.read<double>();
  injected_volume_ = in.read<double>();
  injected_count_ = in.read<std::uint64_t>();
  rng_.set_state(in.read<std::array<std::uint64_t, 4>>());
}

}  // namespace clog
