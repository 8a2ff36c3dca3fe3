// A sphere held on a plane wall by adhesion alone (no gravity), loaded by a tangential force, a
// rolling torque or a twisting torque: it holds below the critical limits of Eq. 8 and slides,
// rolls or spins irreversibly above them.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>

#include "test_effects.hpp"

using namespace clog;
using namespace clog::contact;

namespace {

constexpr double r = 1e-6, rho = 2500.0;

struct Held {
  double pull_off;      // F_C of the sphere–wall pair, N
  double a_hat;         // contact radius ratio at rest (F_ne = 0: â = 1)
  double a0;            // m
};

struct Motion {
  Vec3 early, late;  // displacement of the centre after T and after 2T, m
  Vec3 omega;        // angular velocity at 2T, rad/s
  double creep() const { return (late - early).norm(); }  // motion during the second half
};

// Sphere resting on the wall z = 0 at the zero-load overlap, with a load applied by `load`.
template <class Load>
Motion run_loaded(const Material& m, Load&& add_load, double duration) {
  const Domain d(Vec3(-20 * r, -20 * r, -r), Vec3(20 * r, 20 * r, 10 * r), {false, false, false});
  ContactParams params;
  params.particles = params.walls = m;
  params.max_impact_speed = 0.01;
  const ContactEffect probe(params);
  Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 20, .neighbor_skin = 0.2 * r});
  sim.add_wall(std::make_unique<PlaneWall>(Vec3::Zero(), Vec3(0, 0, 1)));
  // Zero-load overlap δ_0 = (2/3)·6^{1/3} δ_C: the sphere starts at rest in equilibrium.
  const auto c = contact_constants(combine(m, r, 1.0, m, INFINITY, INFINITY), ContactLaws{});
  const double delta0 = 2.0 / 3.0 * cbrt6 * c.critical_overlap;
  sim.add_particle({.position = Vec3(0, 0, r - delta0), .radius = r, .density = rho});
  sim.add_effect<ContactEffect>(params);
  add_load(sim, c);
  const Vec3 x0 = sim.particles().position()[0];
  sim.run_until(duration);
  const Vec3 early = sim.particles().position()[0] - x0;
  sim.run_until(2 * duration);
  REQUIRE(sim.particles().position()[0].allFinite());
  return {early, sim.particles().position()[0] - x0, sim.particles().angular_velocity()[0]};
}

}  // namespace

TEST_CASE("tangential force: sticks below F_S,crit = τ_f |F_ne + 2 F_C|, slides above") {
  Material m;
  m.rolling_angle = 10.0;  // rolling held far beyond the sliding limit, to isolate sliding
  for (double ratio : {0.8, 1.2}) {
    double limit = 0.0;
    const Motion mo = run_loaded(m, [&](Simulation& sim, const ContactConstants& c) {
      limit = m.friction * 2.0 * c.pull_off_force;  // F_ne = 0 at rest
      sim.add_effect<testing::ConstantForce>(Vec3(ratio * limit, 0, 0));
    }, 2e-5);
    INFO("F_t / F_S,crit = " << ratio << ", displacement " << mo.late.transpose());
    // Held: after the elastic deflection of the springs (a fraction of r) the sphere stops.
    // (the rolling spring has no dashpot: a residual oscillation of ~1e-3 r remains)
    if (ratio < 1.0) CHECK(mo.creep() < 1e-2 * r);
    else CHECK(mo.late[0] > 10 * r);  // slid: (F − F_crit)/m t²/2 ≫ r
  }
}

TEST_CASE("rolling torque: holds below M_R,crit = 4 F_C â^{3/2} θ_crit R, rolls above") {
  Material m;  // θ_crit = 0.01
  for (double ratio : {0.8, 1.2}) {
    const Motion mo = run_loaded(m, [&](Simulation& sim, const ContactConstants& c) {
      const double limit = 4.0 * c.pull_off_force * m.rolling_angle * c.radius;  // â = 1 at rest
      sim.add_effect<testing::ConstantTorque>(Vec3(0, ratio * limit, 0));
    }, 2e-5);
    INFO("M / M_R,crit = " << ratio << ", Ω = " << mo.omega.transpose() << ", displacement "
                           << mo.late.transpose());
    if (ratio < 1.0) CHECK(mo.creep() < 1e-2 * r);      // held after an elastic roll of ~θ_crit R
    else CHECK(std::abs(mo.late[0]) > 2 * r);           // rolled irreversibly along x
  }
}

TEST_CASE("twisting torque: holds below M_T,crit = 3π a F_S,crit / 16, spins above") {
  Material m;
  for (double ratio : {0.8, 1.2}) {
    const Motion mo = run_loaded(m, [&](Simulation& sim, const ContactConstants& c) {
      const double limit = 3.0 * pi * c.a0 * (m.friction * 2.0 * c.pull_off_force) / 16.0;
      sim.add_effect<testing::ConstantTorque>(Vec3(0, 0, ratio * limit));
    }, 2e-5);
    INFO("M / M_T,crit = " << ratio << ", Ω = " << mo.omega.transpose());
    if (ratio < 1.0) CHECK(std::abs(mo.omega[2]) < 1e3);  // held (residual oscillation), rad/s
    else CHECK(mo.omega[2] > 1e5);  // spinning up: (M − M_crit)/I ≈ 1e11 rad/s²
  }
}
