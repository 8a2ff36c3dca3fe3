// The drag convention through the library's real coupling path: a fixed, homogeneous bed of spheres
// in a triply periodic box, driven by a mean pressure gradient G (GasSolverSettings::body_force),
// run to steady state at Re_p ≪ 1 with the particles held (TwoWayCoupling::
// advance_with_particles_held: deposition of φ and of the drag reaction, implicit drag in the gas).
// The gas equation carries −∇P (model B), so in steady state G = n F_total, and
// G / (n 3π μ d U_s) must be the closure's total force over the Stokes drag at the superficial
// velocity: HKL's F for Benyahia (Hill, Koch & Ladd 2001 define F so), Richardson–Zaki's
// φ_f^{−4.65} for Wen–Yu, Di Felice's own φ_f^{−(χ+1)} for Di Felice.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "clog/coupling.hpp"

using namespace clog;
using namespace clog::coupling;
using Approx = Catch::Detail::Approx;

namespace {

struct FixedBedResult {
  double solid_fraction;           // mean deposited φ_s
  double solid_fraction_spread;    // (max − min) / mean of the deposited φ_s over the cells
  double reynolds;                 // Re_p = ρ U_s d / μ
  double force_over_stokes;        // G / (n 3π μ d U_s)
  int steps;
};

// A bed of m³ spheres per cell on a regular lattice of spacing h/m, kernel half-width w = h. The
// raised-cosine kernel is a partition of unity at spacing w, so Σ_lattice k(s − j h/m) = m for
// every s: the deposited φ_s (and every deposited drag component) is uniform to round-off, which
// is what a homogeneous bed means to a mean-field gas. A random bed would give the same mean but
// add kernel-sampling noise of ~1/√(particles per kernel volume); the microstructure (random or
// ordered) is invisible to the two-fluid model, whose closure F carries it.
FixedBedResult run_fixed_bed(const std::string& closure, double solid_fraction, double reynolds_target) {
  constexpr int cells = 4, per_cell = 2;  // 4³ cells, 8 particles per cell
  constexpr double h = 4e-6;              // cell side, m
  const double L = cells * h;
  const double a = h / per_cell;  // lattice spacing
  const double radius = a * std::cbrt(3.0 * solid_fraction / (4.0 * std::numbers::pi));
  const double d = 2.0 * radius;
  const GasProperties air{};  // ρ_f = 1.25 kg/m³, μ_f = 1.79e-5 Pa s (paper Table I)
  const double mu = air.viscosity;
  const int N = cells * per_cell;
  const double n = double(N) * N * N / (L * L * L);  // number density, 1/m³
  // Drive: G from the closure's own F at the target Re_p, so that Re_p ≈ target (the measurement
  // below does not use this value).
  const auto law = drag::make_drag_closure(closure);
  const double U_target = reynolds_target * mu / (air.density * d);
  const double F_guess = law->friction_factor(reynolds_target, 1.0 - solid_fraction) / (1.0 - solid_fraction);
  const double G = n * 3.0 * std::numbers::pi * mu * d * U_target * F_guess;

  Domain domain({0, 0, 0}, {L, L, L}, {true, true, true});
  fluid::GasSolver gas(domain, air, fluid::FlowBoundaries{}, {},
                       {.spacing = h, .velocity_tolerance = 1e-12, .pressure_tolerance = 1e-12,
                        .advection = false, .body_force = Vec3(G, 0, 0)});
  Simulation sim(domain, {.time_step = 1e-6});
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k)
        sim.add_particle({.position = Vec3((i + 0.3) * a, (j + 0.6) * a, (k + 0.45) * a),
                          .velocity = Vec3::Zero(), .radius = radius, .density = 2500});
  auto sampler = std::make_shared<GridGasSampler>(gas);
  auto& drag_effect = sim.add_effect<drag::DragEffect>(GasProperties{.viscosity = mu, .density = air.density}, sampler,
                                                       drag::make_drag_closure(closure));
  TwoWayCoupling coupling(gas, sim, sampler, drag_effect, {.kernel_half_width = h, .min_gas_fraction = 0.3});
  coupling.update_gas_fraction();

  const auto& phi = gas.gas_fraction();
  double lo = 1.0, hi = 0.0, mean_phi_f = 0.0;
  for (double p : phi) {
    lo = std::min(lo, 1.0 - p);
    hi = std::max(hi, 1.0 - p);
    mean_phi_f += p / double(phi.size());
  }
  // Steady state: with the implicit drag and Δt ≫ ρ_f φ_f / B the step is a Newton step on the
  // drag balance, so a few steps converge (f depends on Re_p only at O(Re_p²) or O(Re_p^0.687)).
  auto mean_vx = [&] {
    double s = 0.0;
    for (double v : gas.velocity()[0]) s += v;
    return s / double(gas.velocity()[0].size());
  };
  double previous = 0.0, vx = 0.0;
  int steps = 0;
  for (; steps < 200; ++steps) {
    coupling.advance_with_particles_held(1e-3);
    vx = mean_vx();
    if (steps > 2 && std::abs(vx - previous) <= 1e-12 * std::abs(vx)) break;
    previous = vx;
  }
  // The particles were never moved.
  for (const Vec3& v : sim.particles().velocity()) REQUIRE(v.norm() == 0.0);
  const double U_s = mean_phi_f * vx;  // ⟨φ_f v_x⟩, φ_f uniform (checked by the caller)
  return {1.0 - mean_phi_f, (hi - lo) / (1.0 - mean_phi_f), air.density * U_s * d / mu,
          G / (n * 3.0 * std::numbers::pi * mu * d * U_s), steps};
}

}  // namespace

TEST_CASE("Fixed bed, Benyahia/HKL: the pressure gradient is n 3 pi mu d U_s F(phi_s)",
          "[coupling][fixed-bed][drag-convention]") {
  // HKL's F at Re → 0 (Hill, Koch & Ladd 2001 fits as BSO 2006 Eqs. 5–6, evaluated by hand):
  //   φ_s = 0.1: (1 + 3√0.05 + (135/64)·0.1·ln 0.1 + 1.714) / (1 + 0.0681 − 0.0848 + 0.00816) = 2.9241
  //              (blend weight exp(−30) negligible);
  //   φ_s = 0.3: (1 − w) · 9.8908 + w · 8.7464 with w = exp(−10/3) = 0.035674: 9.8500;
  //   φ_s = 0.5: the Carman–Kozeny limit 10 φ_s/φ_f³ = 40.
  // At Re_p = 0.01 HKL's inertial term F_1 Re_HKL² is below 1e-5 of F.
  const std::pair<double, double> cases[] = {{0.1, 2.9241}, {0.3, 9.8500}, {0.5, 40.0}};
  for (const auto& [phis, F_hkl] : cases) {
    const FixedBedResult r = run_fixed_bed("benyahia", phis, 0.01);
    INFO("phi_s = " << phis << ", Re_p = " << r.reynolds << ", steps = " << r.steps
                    << ", G/(n 3 pi mu d U_s) = " << r.force_over_stokes << ", ratio to HKL F = "
                    << r.force_over_stokes / F_hkl);
    REQUIRE(r.solid_fraction == Approx(phis).epsilon(1e-9));  // every particle's volume deposited
    REQUIRE(r.solid_fraction_spread < 0.01);                 // homogeneous to 1% (issue 11)
    CHECK(r.reynolds < 0.02);
    // Tolerance 3%: the acceptance bound of issue 11 item 2 (HKL's own fits are quoted to ~3%
    // against their LB data). The old model-A mapping f = φ_f² F gave φ_f F here, 10–50% low.
    CHECK(r.force_over_stokes / F_hkl == Approx(1.0).epsilon(0.03));
  }
}

TEST_CASE("Fixed bed, Wen-Yu and Di Felice: the total force of their own definitions",
          "[coupling][fixed-bed][drag-convention]") {
  for (double phis : {0.1, 0.3, 0.5}) {
    const double phif = 1.0 - phis;
    {
      // Wen–Yu is built on Richardson & Zaki (1954): U_s = u_t φ_f^{4.65} in a fluidised bed whose
      // total force per particle is the buoyant weight 3π μ d u_t (Stokes), so the total force over
      // the Stokes drag at U_s is φ_f^{−4.65}, times Schiller–Naumann's 1 + 0.15 Re^0.687.
      const FixedBedResult r = run_fixed_bed("wen-yu", phis, 0.01);
      const double expected = (1.0 + 0.15 * std::pow(r.reynolds, 0.687)) * std::pow(phif, -4.65);
      INFO("wen-yu, phi_s = " << phis << ", Re_p = " << r.reynolds << ", ratio = " << r.force_over_stokes / expected);
      REQUIRE(r.solid_fraction_spread < 0.01);
      CHECK(r.force_over_stokes / expected == Approx(1.0).epsilon(0.03));  // issue 11's 3%
    }
    {
      // Di Felice (1994): his force (Eqs. 3, 10–12) is F_0 φ_f^{−χ} with F_0 the Dallavalle drag at
      // U_s, C_d0 = (0.63 + 4.8/√Re)², χ = 3.7 − 0.65 exp(−(1.5 − log10 Re)²/2); it excludes the
      // pressure-gradient share φ_s of the total, so total / (3π μ d U_s) = (C_d0 Re/24) φ_f^{−χ−1}.
      const FixedBedResult r = run_fixed_bed("di-felice", phis, 0.01);
      const double re = r.reynolds;
      const double cd0_re_24 = std::pow(0.63 * std::sqrt(re) + 4.8, 2) / 24.0;
      const double chi = 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(re), 2));
      const double expected = cd0_re_24 * std::pow(phif, -chi - 1.0);
      INFO("di-felice, phi_s = " << phis << ", Re_p = " << re << ", ratio = " << r.force_over_stokes / expected);
      REQUIRE(r.solid_fraction_spread < 0.01);
      CHECK(r.force_over_stokes / expected == Approx(1.0).epsilon(0.03));  // issue 11's 3%
    }
  }
}
