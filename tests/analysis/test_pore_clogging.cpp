// The measurements of one clogging run kept together (PoreClogging): N* and k/k0 against counts
// and Darcy's law in closed form, the refusal of an unphysical pressure drop, and the outcome line
// that example 08 prints and the campaign parses.
#include <catch2/catch.hpp>
#include <clog/analysis/pore_clogging.hpp>
#include <clog/core/error.hpp>

#include <memory>

using namespace clog;
using namespace clog::analysis;
using Approx = Catch::Detail::Approx;

namespace {
// The paper's pore at r_p = 1 μm with its fiber (r_f = 10 r_p at x = 50 r_p on the y = 0 seam).
constexpr double rp = 1e-6, xf = 50e-6, mu = 1.79e-5, U0 = 0.1, dp0 = 8.8;

Simulation make_pore() {
  Simulation sim(Domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true}),
                 SimulationParams{.time_step = 1e-7});
  sim.add_wall(std::make_shared<const CylinderWall>(Vec3(xf, 0, 0), Vec3(0, 0, 1), 10 * rp));
  return sim;
}
}  // namespace

TEST_CASE("PoreClogging counts N* and gives k/k0 = dP0/dP, and names an unphysical pressure drop") {
  Simulation sim = make_pore();
  // Three free particles in the gap (10 < y < 20 r_p), two of them past the fiber's plane.
  for (double x : {40.0, 60.0, 70.0}) sim.add_particle({.position = Vec3(x * rp, 15 * rp, 20 * rp), .radius = rp, .density = 2500});
  const double window = 1e-4;
  PoreClogging measured(sim, {.constriction_x = xf, .clean_pressure_drop = dp0, .gas_viscosity = mu,
                              .inlet_velocity = U0, .clog_window = window, .deposit_speed = 0.01 * U0});
  measured.observe(sim);
  CHECK(measured.passed() == 2);
  CHECK(measured.deposited() == 0);  // no neighbour list before the first step: nothing marked
  // Darcy: k = μ U0 X / ΔP, so k/k0 = ΔP0 / ΔP exactly (to round-off).
  measured.record(sim, 4 * dp0);
  CHECK(measured.monitor().permeability_ratio() == Approx(0.25).epsilon(1e-14));
  CHECK(measured.describe(sim, 1e-4, "t~") ==
        "injected 0, deposited 0, through the gap N* = 2, passed the outlet 0, in the domain 3, k/k0 = 0.250, "
        "not clogged (clogged means: nothing through the gap for 1 t~)");

  for (double bad : {0.0, -1.0, std::nan("")})
    CHECK_THROWS_WITH(measured.record(sim, bad), Catch::Contains("the gas state is not physical") &&
                                                     Catch::Contains("(step 0)") &&
                                                     Catch::Contains("valid: finite and > 0"));
  CHECK_THROWS_WITH(PoreClogging(sim, {.constriction_x = xf, .clean_pressure_drop = 0.0, .gas_viscosity = mu,
                                       .inlet_velocity = U0, .clog_window = window}),
                    Catch::Contains("clean_pressure_drop = 0"));
}
