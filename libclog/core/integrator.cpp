#include "clog/core/integrator.hpp"

#include <cmath>

namespace clog {

void kick(ParticleStore& particles, double h) {
  const std::size_t n = particles.size();
  auto v = particles.velocity();
  const auto f = particles.force();
  const auto m = particles.mass();
#pragma omp parallel for schedule(static) if (n > 20000)
  for (std::size_t i = 0; i < n; ++i) v[i] += (h / m[i]) * f[i];
  if (!particles.has(OptionalField::torque)) return;
  auto w = particles.angular_velocity();
  const auto t = particles.torque();
  const auto I = particles.inertia();
#pragma omp parallel for schedule(static) if (n > 20000)
  for (std::size_t i = 0; i < n; ++i) w[i] += (h / I[i]) * t[i];
}

void drift(ParticleStore& particles, const Domain& domain, double dt) {
  const std::size_t n = particles.size();
  auto x = particles.position();
  const auto v = particles.velocity();
#pragma omp parallel for schedule(static) if (n > 20000)
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += dt * v[i];
    domain.wrap(x[i]);
  }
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
