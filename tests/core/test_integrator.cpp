// Velocity Verlet against closed-form motion: free flight, the harmonic oscillator (second-order
// energy error, measured) and rotation under a constant torque.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

#include "test_effects.hpp"

using namespace clog;
using Approx = Catch::Detail::Approx;

namespace {

Domain big_box() { return Domain(Vec3(-10, -10, -10), Vec3(10, 10, 10), {false, false, false}); }

NewParticle particle(const Vec3& x, const Vec3& v) {
  NewParticle p;
  p.position = x;
  p.velocity = v;
  p.radius = 0.1;
  p.density = 2500.0;
  return p;
}

// Largest relative energy error over one run of duration T of a unit-frequency-ish oscillator.
double oscillator_energy_error(double dt) {
  const double k = 3.0;
  Simulation sim(big_box(), {.time_step = dt});
  sim.add_particle(particle(Vec3(1.0, 0, 0), Vec3(0, 0.5, 0)));
  sim.add_effect<testing::HarmonicTrap>(k, Vec3::Zero());
  const double m = sim.particles().mass()[0];
  auto energy = [&] {
    const Vec3 x = sim.particles().position()[0], v = sim.particles().velocity()[0];
    return 0.5 * m * v.squaredNorm() + 0.5 * k * x.squaredNorm();
  };
  const double e0 = energy();
  const double period = 2 * units::pi * std::sqrt(m / k);
  double worst = 0.0;
  while (sim.time() < 3.0 * period - 0.5 * dt) {
    sim.step();
    worst = std::max(worst, std::abs(energy() - e0) / e0);
  }
  return worst;
}

}  // namespace

TEST_CASE("free flight is exact") {
  Simulation sim(big_box(), {.time_step = 1e-3});
  const Vec3 x0(-9, 1, 2), v(3.0, -0.5, 0.25);
  sim.add_particle(particle(x0, v));
  sim.run_until(5.0);
  CHECK(sim.step_count() == 5000);
  const Vec3 x = sim.particles().position()[0];
  // x0 + v t with t = 5 s; only round-off of 5000 additions (relative 1e-12 is ~1e4 ulps).
  for (int a = 0; a < 3; ++a) CHECK(x[a] == Approx(x0[a] + v[a] * 5.0).epsilon(1e-12));
  CHECK(sim.particles().velocity()[0] == v);
}

TEST_CASE("harmonic oscillator energy error converges at second order") {
  const double e1 = oscillator_energy_error(0.02);
  const double e2 = oscillator_energy_error(0.01);
  const double e3 = oscillator_energy_error(0.005);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  INFO("energy errors " << e1 << " " << e2 << " " << e3 << ", orders " << order12 << " " << order23);
  // Velocity Verlet's energy error is O(Δt²) (Hairer, Lubich & Wanner, Geometric Numerical
  // Integration, Sec. IX.8); the measured order must be 2 within 5%.
  CHECK(order12 == Approx(2.0).epsilon(0.05));
  CHECK(order23 == Approx(2.0).epsilon(0.05));
  CHECK(e1 < 1e-3);  // and bounded: no drift
}

TEST_CASE("rotation under a constant torque matches the analytic angle") {
  Simulation sim(big_box(), {.time_step = 1e-4});
  sim.add_particle(particle(Vec3::Zero(), Vec3::Zero()));
  const Vec3 torque = Vec3(0, 0, 1.0);  // N·m on a 10 kg sphere
  sim.add_effect<testing::ConstantTorque>(torque);
  const double I = sim.particles().inertia()[0];
  CHECK(I == Approx(0.4 * sim.particles().mass()[0] * 0.01));  // solid sphere, 2/5 m r²
  const double T = 1.0;
  sim.run_until(T);
  // Ω(t) = τ t / I and θ(t) = τ t² / (2 I); the half-step rotation rate makes θ exact for constant τ.
  const double omega = torque[2] * T / I;
  const double theta = 0.5 * torque[2] * T * T / I;
  CHECK(sim.particles().angular_velocity()[0][2] == Approx(omega).epsilon(1e-12));
  const Eigen::AngleAxisd aa(sim.particles().orientation()[0]);
  const double angle = std::remainder(aa.angle() * aa.axis()[2], 2 * units::pi);
  CHECK(angle == Approx(std::remainder(theta, 2 * units::pi)).margin(1e-9));
  CHECK(theta > 2 * units::pi);  // several turns, so the check is not trivially small
}
