#include "clog/core/integrator.hpp"

#include <cmath>

#include "clog/core/parallel.hpp"

namespace clog {

namespace {
// particles: these loops are a few ns per particle, so from a few thousand two threads gain over a
// parallel region's ~1-2 us (the contact cake of 1e4: 4.6 -> 5.0 M particle-steps/s on two threads)
constexpr std::size_t min_parallel = 4096;
}

void kick(ParticleStore& particles, double h) {
  const std::size_t n = particles.size();
  auto v = particles.velocity();
  const auto f = particles.force();
  const auto m = particles.mass();
  parallel_for(n, min_parallel, [&](std::size_t i) { v[i] += (h / m[i]) * f[i]; });
  if (!particles.has(OptionalField::torque)) return;
  auto w = particles.angular_velocity();
  const auto t = particles.torque();
  const auto I = particles.inertia();
  parallel_for(n, min_parallel, [&](std::size_t i) { w[i] += (h / I[i]) * t[i]; });
}

void drift(ParticleStore& particles, const Domain& domain, double dt) {
  const std::size_t n = particles.size();
  auto x = particles.position();
  const auto v = particles.velocity();
  parallel_for(n, min_parallel, [&](std::size_t i) {
    x[i] += dt * v[i];
    domain.wrap(x[i]);
  });
  if (!particles.has(OptionalField::orientation)) return;
  auto q = particles.orientation();
  const auto w = particles.angular_velocity();
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = w[i].norm() * dt;
    if (angle == 0.0) continue;
    q[i] = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w[i].normalized())) * q[i]).normalized();
  }
}

}  // namespace clog
