// Plane Poiseuille flow between two no-slip walls, driven by a uniform body force (a mean pressure
// gradient): the exact profile u(y) = G y (H − y) / (2μ), and second-order convergence of the
// staggered discretisation.
#include <catch2/catch.hpp>
#include <cmath>

#include "clog/fluid/gas_solver.hpp"

using namespace clog;
using namespace clog::fluid;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kHeight = 1e-4;        // m, channel gap
constexpr double kViscosity = 1.79e-5;  // Pa s
constexpr double kDensity = 1.25;       // kg/m³
constexpr double kGradient = 100.0;     // N/m³, the driving pressure gradient

/// Largest |u − u_exact| / u_max over the cell centres for ny cells across the channel.
double poiseuille_error(int ny) {
  const double h = kHeight / ny;
  Domain domain({0, 0, 0}, {4 * h, kHeight, 2 * h}, {true, false, true});
  GasSolverSettings s{.spacing = h, .body_force = Vec3(kGradient, 0, 0)};
  GasSolver gas(domain, {.viscosity = kViscosity, .density = kDensity}, FlowBoundaries{}, {}, s);
  const SteadyReport r = gas.solve_steady(1e-12, 200);
  REQUIRE(r.converged);
  const double umax = kGradient * kHeight * kHeight / (8 * kViscosity);
  double err = 0.0;
  const auto& g = gas.grid();
  for (std::size_t f = 0; f < g.face_count(0); ++f) {
    const double y = g.face_center(0, g.face_coords(0, f))[1];
    const double exact = kGradient * y * (kHeight - y) / (2 * kViscosity);
    err = std::max(err, std::abs(gas.velocity()[0][f] - exact) / umax);
  }
  // No cross-flow and no pressure gradient along the channel.
  for (int d = 1; d < 3; ++d)
    for (double v : gas.velocity()[d]) CHECK(std::abs(v) < 1e-9 * umax);
  return err;
}

}  // namespace

TEST_CASE("Poiseuille flow converges to the exact profile at second order", "[fluid][channel]") {
  const double e8 = poiseuille_error(8), e16 = poiseuille_error(16), e32 = poiseuille_error(32);
  INFO("errors " << e8 << " " << e16 << " " << e32);
  // The mirror ghost at the wall is second order: each halving of h divides the error by 4;
  // orders within 0.1 of 2 (the asymptotic regime is reached from 8 cells).
  CHECK(std::log2(e8 / e16) == Approx(2.0).margin(0.1));
  CHECK(std::log2(e16 / e32) == Approx(2.0).margin(0.1));
  CHECK(e32 < 2e-3);
}

TEST_CASE("GasStepTally sums the steps' solves for a run's summary", "[fluid]") {
  // Two steps' reports, one of them with a pressure solve that missed its tolerance: the means per
  // step, the count of such steps and the largest residual are the reports' own numbers.
  GasStepReport a, b;
  a.momentum = {SolveReport{9, 1e-7, true}, SolveReport{8, 1e-7, true}, SolveReport{11, 1e-7, true}};
  a.pressure = {15, 1e-7, true};
  a.continuity_residual = 2e-9;
  b.momentum = {SolveReport{10, 1e-7, true}, SolveReport{9, 1e-7, true}, SolveReport{12, 1e-7, true}};
  b.pressure = {5000, 3e-6, false};
  b.continuity_residual = 5e-9;
  GasStepTally tally;
  tally.add(a);
  tally.add(b);
  CHECK(tally.steps == 2);
  CHECK(tally.momentum_iterations == 59);
  CHECK(tally.pressure_iterations == 5015);
  CHECK(tally.unconverged == 1);
  CHECK(tally.max_continuity_residual == 5e-9);
  const std::string line = tally.describe(1e-6);
  CHECK_THAT(line, Catch::Contains("2 steps") && Catch::Contains("29.5 momentum + 2507.5 pressure") &&
                       Catch::Contains("to 1e-06") && Catch::Contains("(1 steps missed it)"));
}
