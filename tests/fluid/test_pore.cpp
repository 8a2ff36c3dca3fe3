// The paper's clean pore (Sec. II A): a fiber of radius r_f = 10 r_p and its periodic image in y
// leave a gap of 10 r_p; uniform inlet U0 at x = 0, outflow at x = X. The clean-pore pressure drop
// converges under refinement, the flow rate is conserved through every plane and the velocity field
// is divergence-free to the solver tolerance.
#include <catch2/catch.hpp>
#include <cmath>

#include "clog/fluid/gas_solver.hpp"

using namespace clog;
using namespace clog::fluid;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kRp = 1e-6;  // particle radius, m (the paper's length unit)
constexpr double kU0 = 0.1;   // inlet velocity, m/s (Table I)

/// The pore shortened to X = 60 r_p and Z = 2 cells: in Stokes flow with periodic y and z the
/// uniform stream far from the fiber carries no pressure gradient, and the clean flow is uniform
/// in z, so neither shortening changes ΔP.
GasSolver clean_pore(double h) {
  Domain domain({0, 0, 0}, {60 * kRp, 30 * kRp, 2 * h}, {false, true, true});
  static CylinderWall fiber(Vec3(30 * kRp, 0, 0), Vec3(0, 0, 1), 10 * kRp);
  GasSolverSettings s{.spacing = h, .velocity_tolerance = 1e-11, .pressure_tolerance = 1e-11};
  return GasSolver(domain, {.viscosity = 1.79e-5, .density = 1.25}, FlowBoundaries::inlet_outlet_x(kU0), {&fiber}, s);
}

}  // namespace

TEST_CASE("Clean-pore pressure drop converges under refinement", "[fluid][pore]") {
  double dp[3];
  const double spacing[3] = {2 * kRp, 1 * kRp, 0.5 * kRp};
  for (int i = 0; i < 3; ++i) {
    GasSolver gas = clean_pore(spacing[i]);
    const SteadyReport r = gas.solve_steady(1e-7, 4000);
    REQUIRE(r.converged);
    dp[i] = gas.pressure_drop(0);
    // P0* = ΔP r_f / (μ U0) of the paper's Fig. 4 axis, here for the shortened pore.
    INFO("h = " << spacing[i] / kRp << " r_p: dP = " << dp[i] << " Pa, steps " << r.steps);
    CHECK(dp[i] > 0);
    // Mass: the same flux through the inlet, the fiber plane and the outlet, to 1e-8.
    const double q_in = gas.flow_rate(0, 0);
    CHECK(q_in == Approx(kU0 * 30 * kRp * 2 * spacing[i]).epsilon(1e-12));
    CHECK(gas.flow_rate(0, gas.grid().cells(0) / 2) == Approx(q_in).epsilon(1e-8));
    CHECK(gas.flow_rate(0, gas.grid().cells(0)) == Approx(q_in).epsilon(1e-8));
    CHECK(r.last.continuity_residual < 1e-8);
  }
  INFO("dP = " << dp[0] << ", " << dp[1] << ", " << dp[2] << " Pa");
  // Converges: successive differences shrink by at least 2 (first order or better), and the
  // finest two agree within 3%.
  CHECK(std::abs(dp[2] - dp[1]) < 0.5 * std::abs(dp[1] - dp[0]));
  CHECK(dp[2] == Approx(dp[1]).epsilon(0.03));
}

TEST_CASE("Bad fluid input gives clog::Error naming the parameter", "[fluid][errors]") {
  Domain domain({0, 0, 0}, {60 * kRp, 30 * kRp, 4 * kRp}, {false, true, true});
  CylinderWall fiber(Vec3(30 * kRp, 0, 0), Vec3(0, 0, 1), 10 * kRp);
  const auto bc = FlowBoundaries::inlet_outlet_x(kU0);
  auto make = [&](GasProperties gas, double h, std::vector<const Wall*> walls) {
    return GasSolver(domain, gas, bc, std::move(walls), {.spacing = h});
  };
  CHECK_THROWS_WITH(make({.viscosity = -1e-5, .density = 1.25}, kRp, {&fiber}), Catch::Contains("viscosity"));
  CHECK_THROWS_WITH(make({.viscosity = 1.79e-5, .density = 0.0}, kRp, {&fiber}), Catch::Contains("density"));
  CHECK_THROWS_WITH(make({.viscosity = 1.79e-5, .density = 1.25}, 0.7 * kRp, {&fiber}), Catch::Contains("spacing"));
  CylinderWall thin(Vec3(30 * kRp, 15 * kRp, 0), Vec3(0, 0, 1), 1.5 * kRp);
  CHECK_THROWS_WITH(make({.viscosity = 1.79e-5, .density = 1.25}, kRp, {&thin}), Catch::Contains("too coarse") && Catch::Contains("radius"));
  CylinderWall far_away(Vec3(500 * kRp, 15 * kRp, 0), Vec3(0, 0, 1), 10 * kRp);
  CHECK_THROWS_WITH(make({.viscosity = 1.79e-5, .density = 1.25}, 0.5 * kRp, {&far_away}), Catch::Contains("outside the domain"));
  GasSolver gas = make({.viscosity = 1.79e-5, .density = 1.25}, 2 * kRp, {});
  std::vector<double> phi(gas.grid().cell_count(), 1.0);
  phi[3] = 1.2;
  CHECK_THROWS_WITH(gas.set_gas_fraction(phi), Catch::Contains("gas fraction") && Catch::Contains("(0, 1]"));
  phi[3] = 0.0;
  CHECK_THROWS_WITH(gas.set_gas_fraction(phi), Catch::Contains("gas fraction"));
  CHECK_THROWS_WITH(gas.step(-1.0), Catch::Contains("dt"));
}
