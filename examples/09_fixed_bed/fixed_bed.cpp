// =================================================================================================
// Example 09 — a fixed bed: the pressure drop of the two-way coupled gas against the drag closure
// =================================================================================================
//
// What this example shows
// -----------------------
// libclog's gas equation carries the whole pressure gradient, −∇P (the paper's Eq. 1, MFIX's
// "model B"), and its particles feel no pressure-gradient force (Eq. 4). The two only balance if
// the drag on a particle is the *total* fluid force on it, and that is the convention the closures
// of clog::drag follow (include/clog/drag/friction_factor.hpp). This program checks it end to end:
//   1. a homogeneous bed of spheres, held at rest, fills a triply periodic box;
//   2. a body force G (a mean pressure gradient −dP/dx) drives the gas through it;
//   3. the library's coupling (deposition of φ and of the drag reaction, implicit drag) runs the gas
//      to steady state, and the program measures the superficial velocity U_s = ⟨φ_f v_x⟩;
//   4. it prints G / (n 3π μ_f d_p U_s), the total force on one particle over the Stokes drag at the
//      superficial velocity — Hill, Koch & Ladd's F — beside the closure's own f/φ_f at that Re_p.
// In steady state G = n F_total exactly, so the ratio is 1 when gas and closure agree (a closure
// written in the other convention, model A, would give φ_f).
//
// Builds on: 04_drag (the closures). Expected output: README.md beside this file.
//
// Run: build/bin/clog_fixed_bed --closure benyahia|wen-yu|di-felice|stokes --solid-fraction S
//                               [--reynolds R]      (R = Re_p = ρ_f U_s d_p / μ_f, default 0.01)
// Output: CSV header solid_fraction,reynolds,force_over_stokes_superficial,closure_F,ratio and one
//         row.
// =================================================================================================

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <clog/core.hpp>      // Domain, Simulation, clog::Error
#include <clog/coupling.hpp>  // GasSolver, GridGasSampler, DragEffect, TwoWayCoupling
#include <clog/io.hpp>        // CommandLine

using namespace clog;

// -------------------------------------------------------------------------------------------------
// Step 1: the command line. Every value is checked; a bad one is refused with a clog::Error naming
// the option, the value and the valid range.
// -------------------------------------------------------------------------------------------------
struct Options {
  std::string closure = "benyahia";
  double solid_fraction = -1.0;  // required
  double reynolds = 0.01;        // Re_p ≪ 1: the creeping regime of the paper and of HKL's F_0
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  io::CommandLine cli("clog_fixed_bed", "A fixed bed of spheres in a periodic box driven by a mean pressure gradient: "
                                        "the coupling's drag against the closure's (Hill, Koch & Ladd's F).");
  cli.add("--closure", o.closure, "drag closure").choices(drag::drag_closure_names());
  // 0.01 … 0.6: the range HKL's fits cover; the coupling clamps φ_f at 0.3 beyond it anyway.
  cli.add("--solid-fraction", o.solid_fraction, "solid volume fraction S of the bed").range(0.01, 0.6).required();
  // Re_p up to 10: beyond it the gas's own inertia (off here) would matter in a real bed.
  cli.add("--reynolds", o.reynolds, "particle Reynolds number Re_p = rho_f U_s d_p / mu_f").range(0.0, 10.0).above(0.0);
  help = !cli.parse(argc, argv);
  return o;
}

// -------------------------------------------------------------------------------------------------
// Step 2: the bed. 4³ gas cells of side h, 2³ particles per cell on a regular lattice of spacing
// h/2, deposition kernel of half-width w = h. The raised-cosine kernel is a partition of unity at
// spacing w, so the deposited solid fraction is uniform to round-off: a homogeneous bed for the
// mean-field gas (its microstructure — random in HKL's simulations — lives in the closure's F).
// The particle radius follows from S = 8 · (4/3) π r³ / h³.
// -------------------------------------------------------------------------------------------------
struct Bed {
  static constexpr int cells = 4, per_cell = 2;
  static constexpr double h = 4e-6;  // m
  double radius = 0.0;               // m
  double number_density = 0.0;       // n, 1/m³
};

// -------------------------------------------------------------------------------------------------
// Step 3: the coupled gas to steady state, and the measurement.
// -------------------------------------------------------------------------------------------------
int run(const Options& o) {
  Bed bed;
  const double a = Bed::h / Bed::per_cell;
  bed.radius = a * std::cbrt(3.0 * o.solid_fraction / (4.0 * std::numbers::pi));
  const double d = 2.0 * bed.radius;
  const int N = Bed::cells * Bed::per_cell;  // particles per axis
  const double L = Bed::cells * Bed::h;
  bed.number_density = double(N) * N * N / (L * L * L);
  const GasProperties air{};  // ρ_f = 1.25 kg/m³, μ_f = 1.79e-5 Pa s (paper Table I)
  const double mu = air.viscosity;
  const double stokes_per_velocity = bed.number_density * 3.0 * std::numbers::pi * mu * d;  // n 3π μ d

  // The drive: G = n 3π μ d U_s F with F the closure's own total force at the requested Re_p, so
  // that the measured Re_p lands near it (the measurement does not rely on this guess).
  const auto closure = drag::make_drag_closure(o.closure);
  const double phi_f = 1.0 - o.solid_fraction;
  const double U_target = o.reynolds * mu / (air.density * d);
  const double G = stokes_per_velocity * U_target * closure->friction_factor(o.reynolds, phi_f) / phi_f;

  Domain domain({0, 0, 0}, {L, L, L}, {true, true, true});
  fluid::GasSolver gas(domain, air, fluid::FlowBoundaries{}, {},
                       {.spacing = Bed::h, .velocity_tolerance = 1e-12, .pressure_tolerance = 1e-12,
                        .advection = false, .body_force = Vec3(G, 0, 0)});
  Simulation sim(domain, {.time_step = 1e-6});  // never stepped: the particles are held
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k)
        sim.add_particle({.position = Vec3((i + 0.3) * a, (j + 0.6) * a, (k + 0.45) * a),
                          .velocity = Vec3::Zero(), .radius = bed.radius, .density = 2500});
  auto sampler = std::make_shared<coupling::GridGasSampler>(gas);
  auto& drag_effect = sim.add_effect<drag::DragEffect>(GasProperties{.viscosity = mu, .density = air.density}, sampler,
                                                       drag::make_drag_closure(o.closure));
  coupling::TwoWayCoupling coupling(gas, sim, sampler, drag_effect,
                                    {.kernel_half_width = Bed::h, .min_gas_fraction = 0.3});
  coupling.update_gas_fraction();

  // With the implicit drag and a fluid step far longer than ρ_f φ_f / B, each step is a Newton step
  // on the drag balance: a handful of steps converge.
  auto mean = [](std::span<const double> v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / double(v.size());
  };
  double vx = 0.0, previous = 0.0;
  bool converged = false;
  for (int step = 0; step < 200 && !converged; ++step) {
    coupling.advance_with_particles_held(1e-3);
    vx = mean(gas.velocity()[0]);
    converged = step > 2 && std::abs(vx - previous) <= 1e-12 * std::abs(vx);
    previous = vx;
  }
  if (!converged) throw Error("clog_fixed_bed: the gas did not reach a steady state in 200 steps");

  const double phi_f_mean = mean(gas.gas_fraction());  // uniform (the lattice/kernel argument)
  const double U_s = phi_f_mean * vx;                  // ⟨φ_f v_x⟩, m/s
  const double reynolds = air.density * U_s * d / mu;
  const double measured = G / (stokes_per_velocity * U_s);
  const double closure_F = closure->friction_factor(reynolds, phi_f_mean) / phi_f_mean;
  fmt::print("solid_fraction,reynolds,force_over_stokes_superficial,closure_F,ratio\n");
  fmt::print("{:.6g},{:.6g},{:.8g},{:.8g},{:.8f}\n", 1.0 - phi_f_mean, reynolds, measured, closure_F,
             measured / closure_F);
  return 0;
}

int main(int argc, char** argv) try {
  bool help = false;
  const Options o = parse(argc, argv, help);
  return help ? 0 : run(o);
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
