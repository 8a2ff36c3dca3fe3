// Inlet injection (volume fraction, no overlaps) and outlet removal with counts per face.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

using namespace clog;
using Approx = Catch::Detail::Approx;

namespace {

InletParams inlet(double phi) {
  InletParams p;
  p.flow_axis = axis_x;
  p.plane = 0.0;
  p.volume_fraction = phi;
  p.velocity = Vec3(0.1, 0, 0);
  p.radius_min = 1e-6;
  p.radius_max = 1.5e-6;
  p.density = 2500.0;
  p.seed = 12345;
  return p;
}

}  // namespace

TEST_CASE("injected suspension has the target volume fraction and no overlaps") {
  const double phi = GENERATE(0.005, 0.05);
  // Inlet face 30 × 40 μm (the paper's Y × Z for r_p = 1 μm), periodic; a long open x axis.
  const Domain d(Vec3::Zero(), Vec3(2e-3, 30e-6, 40e-6), {false, true, true});
  const double dt = 1e-5;
  Simulation sim(d, {.time_step = dt});
  sim.set_inlet(inlet(phi), 5);
  const double T = 0.01;  // particles travel U T = 1 mm: all stay inside
  sim.run_until(T);
  const auto& p = sim.particles();
  REQUIRE(sim.outlet().total() == 0);

  // Total: exact up to one particle volume by construction (the carried remainder).
  const double region = 0.1 * T * d.length()[1] * d.length()[2];
  double volume = 0.0;
  for (double r : p.radius()) volume += 4.0 / 3.0 * units::pi * r * r * r;
  const double v_max = 4.0 / 3.0 * units::pi * std::pow(1.5e-6, 3);
  CHECK(std::abs(volume - phi * region) <= v_max);

  // Spatially: each of 10 slabs along x holds a Poisson-like count; within 4 standard deviations.
  std::array<int, 10> count{};
  for (const auto& x : p.position()) ++count[std::min(9, int(x[0] / (0.1 * T) * 10))];
  const double expected = double(p.size()) / 10.0;
  for (int c : count) CHECK(std::abs(c - expected) <= 4.0 * std::sqrt(expected));

  // No two particles overlap (brute force over all pairs, minimum image).
  const auto overlaps = brute_force_pairs(p, d, 0.0);
  CHECK(overlaps.empty());
  CHECK(p.size() > 100);
}

TEST_CASE("particles leaving through open faces are removed and counted per face") {
  const Domain d(Vec3::Zero(), Vec3(1, 1, 1), {false, true, false});
  Simulation sim(d, {.time_step = 0.1});
  auto add = [&](Vec3 x, Vec3 v) {
    NewParticle q;
    q.position = x;
    q.velocity = v;
    q.radius = 0.01;
    q.density = 1.0;
    sim.add_particle(q);
  };
  add(Vec3(0.95, 0.5, 0.5), Vec3(1, 0, 0));   // leaves through x = hi
  add(Vec3(0.05, 0.5, 0.5), Vec3(-1, 0, 0));  // leaves through x = lo
  add(Vec3(0.5, 0.95, 0.5), Vec3(0, 1, 0));   // y is periodic: wraps, stays
  add(Vec3(0.5, 0.5, 0.02), Vec3(0, 0, -1));  // leaves through z = lo
  add(Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 0));    // stays
  sim.step();
  CHECK(sim.particles().size() == 2);
  CHECK(sim.outlet().count(axis_x, 1) == 1);
  CHECK(sim.outlet().count(axis_x, 0) == 1);
  CHECK(sim.outlet().count(axis_z, 0) == 1);
  CHECK(sim.outlet().total() == 3);
  CHECK(sim.particles().position()[0][1] == Approx(0.05));  // wrapped across the y seam
}

TEST_CASE("inlet parameters are validated") {
  const Domain d(Vec3::Zero(), Vec3(1e-3, 30e-6, 40e-6), {false, true, true});
  auto p = inlet(0.01);
  p.volume_fraction = 0.5;
  CHECK_THROWS_WITH(InletInjector(p, d), Catch::Contains("volume_fraction = 0.5"));
  p = inlet(0.01);
  p.velocity = Vec3(-0.1, 0, 0);
  CHECK_THROWS_WITH(InletInjector(p, d), Catch::Contains("velocity along flow_axis"));
  p = inlet(0.01);
  p.flow_axis = axis_y;
  CHECK_THROWS_WITH(InletInjector(p, d), Catch::Contains("flow_axis"));
  p = inlet(0.01);
  p.radius_max = 0.5e-6;
  CHECK_THROWS_WITH(InletInjector(p, d), Catch::Contains("radius_max"));
}
