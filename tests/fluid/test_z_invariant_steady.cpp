// The steady clean flow past a fiber along z, reached by solve_steady_z_invariant (a z slab two
// cells thick, extruded into the 3-D grid and polished there), is the steady state of the direct
// 3-D solve, and it is uniform in z as the flow past a fiber along z must be.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "clog/fluid/gas_solver.hpp"
#include "clog/fluid/z_invariant_steady.hpp"

using namespace clog;
using namespace clog::fluid;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double kRp = 1e-6;  // particle radius, m (the paper's length unit)
constexpr double kU0 = 0.1;   // inlet velocity, m/s (Table I)
constexpr double kH = 2 * kRp;  // cell side: the paper's scene's grid (example 08)
constexpr double kViscosity = 1.79e-5, kDensity = 1.25;  // air, Pa s and kg/m³ (Table I)

/// The paper's pore (Sec. II A) shortened to X = 60 r_p, Z = 8 r_p (4 cells): the fiber r_f = 10 r_p
/// and its image in y, uniform inlet U0, outflow. Linear solves to 1e-11, well below the steady
/// tolerances below, so that the pseudo-time stopping rule sets the error.
GasSolver pore(const Domain& domain, const Wall& fiber) {
  return GasSolver(domain, {.viscosity = kViscosity, .density = kDensity}, FlowBoundaries::inlet_outlet_x(kU0), {&fiber},
                   {.spacing = kH, .velocity_tolerance = 1e-11, .pressure_tolerance = 1e-11});
}

const Domain kPore({0, 0, 0}, {60 * kRp, 30 * kRp, 8 * kRp}, {false, true, true});
const CylinderWall kFiber(Vec3(30 * kRp, 0, 0), Vec3(0, 0, 1), 10 * kRp);

/// max over the faces of |a − b|, m/s.
double largest_difference(const FaceField& a, const FaceField& b) {
  double diff = 0.0;
  for (int d = 0; d < 3; ++d)
    for (std::size_t f = 0; f < a[d].size(); ++f) diff = std::max(diff, std::abs(a[d][f] - b[d][f]));
  return diff;
}

/// max over the faces of |v(i, j, k) − v(i, j, 0)|: how far the velocity is from uniform in z, m/s.
double z_variation(const GasSolver& gas) {
  const StaggeredGrid& g = gas.grid();
  double diff = 0.0;
  for (int d = 0; d < 3; ++d)
    for (std::size_t f = 0; f < g.face_count(d); ++f) {
      const Index3 F = g.face_coords(d, f);
      diff = std::max(diff, std::abs(gas.velocity()[d][f] - gas.velocity()[d][g.face_index(d, F[0], F[1], 0)]));
    }
  return diff;
}

}  // namespace

TEST_CASE("The extruded slab steady state is the direct 3-D steady state and uniform in z", "[fluid][steady]") {
  constexpr double tolerance = 1e-8;  // of every steady solve: the relative velocity change per step
  GasSolver direct = pore(kPore, kFiber);
  for (int d = 0; d < 3; ++d)  // from rest: every computed face at v = 0 (the inlet keeps U0)
    for (std::size_t f = 0; f < direct.grid().face_count(d); ++f)
      if (direct.stencil(d).unknown(f) >= 0) direct.velocity()[d][f] = 0.0;
  const SteadyReport direct_report = direct.solve_steady(tolerance, 5000);
  REQUIRE(direct_report.converged);
  GasSolver extruded = pore(kPore, kFiber);
  const SteadyReport extruded_report =
      solve_steady_z_invariant(extruded, {.slab_tolerance = tolerance, .tolerance = tolerance, .max_steps = 5000});
  REQUIRE(extruded_report.converged);

  // Uniform in z: the extruded state stays so to round-off (every layer's equations are the same
  // and start the same); the direct one, started uniform (at rest), too, to the same
  // 1e-12 U0 (double round-off through a few thousand linear solves); w vanishes in both.
  CHECK(z_variation(extruded) <= 1e-12 * kU0);
  CHECK(z_variation(direct) <= 1e-12 * kU0);
  for (const GasSolver* gas : {&direct, &extruded})
    for (double w : gas->velocity()[2]) CHECK(std::abs(w) <= 1e-12 * kU0);

  // The error left by stopping a pseudo-time iteration that contracts by ρ per step when its change
  // falls below τ is at most τ ρ/(1 − ρ) of max |v|; each state carries it, so they differ by at
  // most twice that. ρ: the ratio of the changes of two further steps of the direct solve, at
  // solve_steady's pseudo step ρ_f ℓ²/μ (ℓ = Y, the smallest length spanning more than 4 cells).
  const double diff = largest_difference(direct.velocity(), extruded.velocity());
  const double dp_direct = direct.pressure_drop(0), dp_extruded = extruded.pressure_drop(0);
  const double vmax = std::max(std::ranges::max(direct.velocity()[0]), std::ranges::max(direct.velocity()[1]));
  const double dt = kDensity * (30 * kRp) * (30 * kRp) / kViscosity;
  const double change_1 = direct.step(dt).velocity_change, change_2 = direct.step(dt).velocity_change;
  const double rho = change_2 / change_1;
  REQUIRE(rho < 1.0);
  const double bound = 2 * tolerance * rho / (1 - rho);
  INFO("direct: " << direct_report.steps << " steps, extruded: " << extruded_report.steps
                  << " steps (slab and polish); contraction per step rho = " << rho << "; max |v_direct - v_extruded| = "
                  << diff << " m/s, bound " << bound * vmax << " m/s; dP " << dp_direct << " vs " << dp_extruded << " Pa");
  CHECK(diff <= bound * vmax);
  // ΔP within the same relative bound (it is linear in the velocity at Re << 1).
  CHECK(dp_extruded == Approx(dp_direct).epsilon(bound));

  // The extrusion itself: with one polish step only (tolerance 1 stops it there), the copied slab
  // is already the 3-D steady state within the same bound; one step of an iteration contracting by
  // ρ would remove only 1 − ρ of a wrong start's error.
  GasSolver copied = pore(kPore, kFiber);
  solve_steady_z_invariant(copied, {.slab_tolerance = tolerance, .tolerance = 1.0, .max_steps = 5000});
  CHECK(largest_difference(direct.velocity(), copied.velocity()) <= bound * vmax);
}

TEST_CASE("solve_steady_z_invariant refuses a scene that is not uniform in z", "[fluid][steady][errors]") {
  SECTION("a domain bounded along z") {
    const Domain bounded({0, 0, 0}, {60 * kRp, 30 * kRp, 8 * kRp}, {false, true, false});
    GasSolver gas = pore(bounded, kFiber);
    CHECK_THROWS_WITH(solve_steady_z_invariant(gas), Catch::Contains("periodic along z"));
  }
  SECTION("a fiber across z") {
    const Domain deep({0, 0, 0}, {60 * kRp, 30 * kRp, 16 * kRp}, {false, true, true});
    const CylinderWall across(Vec3(30 * kRp, 0, 8 * kRp), Vec3(0, 1, 0), 5 * kRp);
    GasSolver gas = pore(deep, across);
    CHECK_THROWS_WITH(solve_steady_z_invariant(gas), Catch::Contains("not invariant along z"));
  }
  SECTION("a gas holding particles") {
    GasSolver gas = pore(kPore, kFiber);
    std::vector<double> phi(gas.grid().cell_count(), 1.0);
    phi[gas.grid().cell_index(5, 7, 1)] = 0.9;
    gas.set_gas_fraction(phi);
    CHECK_THROWS_WITH(solve_steady_z_invariant(gas), Catch::Contains("gas fraction"));
  }
  SECTION("a slab that does not converge in max_steps") {
    GasSolver gas = pore(kPore, kFiber);
    CHECK_THROWS_WITH(solve_steady_z_invariant(gas, {.max_steps = 3}), Catch::Contains("did not reach a steady state"));
  }
}
