// Bad input gives clog::Error naming the parameter, its value and the valid range.
#include <limits>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

#include "test_effects.hpp"

using namespace clog;
using Catch::Contains;

namespace {
NewParticle good() {
  NewParticle p;
  p.position = Vec3(0.5, 0.5, 0.5);
  p.radius = 0.01;
  p.density = 2500;
  return p;
}
}  // namespace

TEST_CASE("clog::Error is a std::exception") {
  const Error e("x");
  const std::exception& base = e;
  CHECK(std::string(base.what()) == "x");
}

TEST_CASE("invalid particles are refused") {
  ParticleStore s;
  auto p = good();
  p.radius = 0.0;
  CHECK_THROWS_AS(s.add(p), Error);
  CHECK_THROWS_WITH(s.add(p), Contains("radius = 0") && Contains("0 < radius"));
  p.radius = -1e-6;
  CHECK_THROWS_WITH(s.add(p), Contains("radius = -1e-06"));
  p = good();
  p.density = -2500;
  CHECK_THROWS_WITH(s.add(p), Contains("density = -2500") && Contains("0 < density"));
  p = good();
  p.density = 0;
  CHECK_THROWS_WITH(s.add(p), Contains("density = 0"));
  p = good();
  p.position[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(s.add(p), Contains("position = nan"));
  p = good();
  p.velocity[2] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(s.add(p), Contains("velocity = inf"));
  CHECK(s.empty());  // nothing half-added
}

TEST_CASE("a particle outside a non-periodic domain is refused") {
  Simulation sim(Domain(Vec3::Zero(), Vec3(1, 1, 1), {false, true, true}), {.time_step = 1e-3});
  auto p = good();
  p.position = Vec3(1.5, 0.5, 0.5);
  CHECK_THROWS_WITH(sim.add_particle(p), Contains("position.x = 1.5") && Contains("0 <= position.x <= 1"));
  p.position = Vec3(0.5, 7.3, -2.0);  // periodic axes: wrapped into the box
  sim.add_particle(p);
  CHECK(sim.particles().position()[0][1] == Catch::Detail::Approx(0.3));
}

TEST_CASE("a periodic box smaller than two neighbour cells is refused at the first step") {
  Simulation sim(Domain(Vec3::Zero(), Vec3(1, 0.1, 1), {false, true, true}),
                 {.time_step = 1e-3, .neighbor_skin = 0.01});
  auto p = good();
  p.position = Vec3(0.5, 0.05, 0.5);
  p.radius = 0.03;  // cell edge 0.07 > 0.1 / 2
  sim.add_particle(p);
  sim.add_effect<testing::LinearRepulsion>(1.0);
  CHECK_THROWS_WITH(sim.step(), Contains("periodic length along y = 0.1"));
}

TEST_CASE("invalid domain and simulation settings are refused") {
  CHECK_THROWS_WITH(Domain(Vec3::Zero(), Vec3(1, -1, 1), {false, false, false}),
                    Contains("hi.y = -1") && Contains("hi.y > lo.y"));
  const Domain d(Vec3::Zero(), Vec3(1, 1, 1), {false, false, false});
  CHECK_THROWS_WITH(Simulation(d, {.time_step = -1e-3}), Contains("time_step = -0.001"));
  Simulation unstepped(d, {.time_step = 0.0});  // 0: chosen later by choose_time_steps()
  CHECK_THROWS_WITH(unstepped.step(), Contains("no time step") && Contains("choose_time_steps"));
  CHECK_THROWS_WITH(Simulation(d, {.time_step = 1e-3, .neighbor_skin = -1}),
                    Contains("neighbor_skin = -1"));
  CHECK_THROWS_WITH(NeighborList(0.0), Contains("skin = 0"));
  CHECK_THROWS_WITH(CylinderWall(Vec3::Zero(), Vec3(0, 0, 1), -2e-6), Contains("radius = -2e-06"));
  CHECK_THROWS_WITH(CylinderWall(Vec3::Zero(), Vec3::Zero(), 1e-6), Contains("|axis_direction| = 0"));
  CHECK_THROWS_WITH(PlaneWall(Vec3::Zero(), Vec3::Zero()), Contains("|normal| = 0"));
}
