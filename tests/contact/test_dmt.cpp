// The DMT normal model (dmt.hpp) against its closed form: pull-off force 4πγR, Hertz limit,
// γ → 0; DMT impacts through the full engine against an independent integration of the
// relative motion; and the choices of ContactLaws that are refused.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>

using namespace clog;
using namespace clog::contact;
using Approx = Catch::Detail::Approx;

namespace {

ContactLaws dmt_laws() {
  ContactLaws laws;
  laws.normal = NormalModel::dmt;
  laws.rolling = RollingModel::none;  // no DMT rolling law (contact_laws.hpp)
  return laws;
}

ContactLaws hertz_laws() {
  ContactLaws laws;
  laws.normal = NormalModel::hertz;
  laws.rolling = RollingModel::none;
  return laws;
}

ContactKinematics head_on(double overlap, double normal_speed) {
  return {Vec3::UnitX(), overlap, Vec3(normal_speed, 0, 0), Vec3::Zero(), Vec3::Zero(), 1e-6, 1e-6};
}

}  // namespace

TEST_CASE("DMT pull-off force is 4πγR, 4/3 of JKR's 3πγR") {
  // Derjaguin, Muller & Toporov (1975): 2π w R with the work of adhesion w = 2γ (the convention of
  // jkr.hpp, where JKR's (3/2)π w R is 3πγR). Round-off only: 1e-15.
  const double gamma = 10e-3, R = 0.5e-6;
  CHECK(dmt_pull_off_force(gamma, R) == Approx(2 * pi * (2 * gamma) * R).epsilon(1e-15));
  CHECK(dmt_pull_off_force(gamma, R) / pull_off_force(gamma, R) == Approx(4.0 / 3.0).epsilon(1e-15));
  Material m;
  m.surface_energy = gamma;
  const auto c = contact_constants(combine(m, 2 * R, 1e-14, m, 2 * R, 1e-14), dmt_laws());
  CHECK(c.pull_off_force == Approx(4 * pi * gamma * R).epsilon(1e-15));
  CHECK(c.critical_overlap == 0.0);  // no neck
  CHECK(c.a0 == 0.0);
}

TEST_CASE("quasi-static DMT pull-off: largest tension 4πγR at touch, separation as soon as δ < 0") {
  // δ decreases from 2 δ_0 in steps of δ_0/1000 with zero velocity (no damping force). δ = k·h
  // reaches 0 exactly, where the Hertz part vanishes and the tension is F_C; the contact must end
  // at the next step, δ = −h (no hysteresis). Tolerance 1e-12: round-off of F_C = 4πγR.
  Material m;
  m.surface_energy = 20e-3;
  const double r = 2.5e-6, mass = 1e-13;
  for (bool wall : {false, true}) {
    const auto p = wall ? combine(m, r, mass, m, INFINITY, INFINITY) : combine(m, r, mass, m, r, mass);
    const auto c = contact_constants(p, dmt_laws());
    const double expected = 4 * pi * 20e-3 * (wall ? r : r / 2);
    const double delta_0 = dmt_equilibrium_overlap(c.pull_off_force, c.radius, c.modulus);
    const double h = delta_0 / 1000;
    ContactState state;
    double max_tension = 0.0, break_at = 1.0;
    bool was = false;
    for (int k = 2000; k > -1000; --k) {
      const double delta = k * h;
      if (!in_contact(delta, was, c)) {
        if (was) {
          break_at = delta;
          break;
        }
        continue;
      }
      was = true;
      const auto res = evaluate_contact(c, dmt_laws(), head_on(delta, 0.0), state, 1e-9);
      max_tension = std::max(max_tension, -res.force[0]);
    }
    INFO("wall = " << wall);
    CHECK(max_tension == Approx(expected).epsilon(1e-12));
    CHECK(break_at == Approx(-h).epsilon(1e-12));
    // The zero-load overlap: Hertz's force equals F_C there (1e-12: round-off of the 2/3 power).
    CHECK(hertz_normal_force(hertz_contact_radius(delta_0, c.radius), c.radius, c.modulus) ==
          Approx(c.pull_off_force).epsilon(1e-12));
  }
}

TEST_CASE("DMT force plus the pull-off force is Hertz's at every overlap, damping included") {
  // F_ne(DMT) = F_Hertz − F_C with Hertz's contact radius and dashpot (dmt.hpp): with a normal
  // velocity the damping force −η_N v_n must match too. Tolerance: round-off of the sum, 1e-12 of
  // the larger of the two forces.
  Material m;
  m.surface_energy = 10e-3;
  const auto p = combine(m, 1e-6, 1e-14, m, 1e-6, 1e-14);
  const auto dmt = contact_constants(p, dmt_laws());
  const auto hertz = contact_constants(p, hertz_laws());
  REQUIRE(hertz.pull_off_force == 0.0);
  const double delta_0 = dmt_equilibrium_overlap(dmt.pull_off_force, p.radius, p.elastic_modulus);
  int checked = 0;
  for (double delta = 1e-6 * delta_0; delta < 1e3 * delta_0; delta *= 1.3)
    for (double v_n : {0.0, -0.3, 0.7}) {
      ContactState s_dmt, s_hertz;
      const auto f_dmt = evaluate_contact(dmt, dmt_laws(), head_on(delta, v_n), s_dmt, 1e-9);
      const auto f_hertz = evaluate_contact(hertz, hertz_laws(), head_on(delta, v_n), s_hertz, 1e-9);
      const double scale = std::max(std::abs(f_hertz.force[0]), dmt.pull_off_force);
      REQUIRE(f_dmt.force[0] + dmt.pull_off_force == Approx(f_hertz.force[0]).margin(1e-12 * scale));
      REQUIRE(f_dmt.elastic_normal_force + dmt.pull_off_force ==
              Approx(f_hertz.elastic_normal_force).margin(1e-12 * scale));
      REQUIRE(f_dmt.contact_radius == f_hertz.contact_radius);  // a = √(R δ) for both
      // And Hertz's closed form, F = (4/3) E* √R δ^{3/2} (Johnson 1985, Ch. 4).
      const double F_hertz = 4.0 / 3.0 * p.elastic_modulus * std::sqrt(p.radius) * std::pow(delta, 1.5);
      REQUIRE(f_dmt.elastic_normal_force == Approx(F_hertz - dmt.pull_off_force).margin(1e-12 * scale));
      ++checked;
    }
  CHECK(checked > 100);
}

TEST_CASE("DMT with γ = 0 is Hertz, bit for bit, sliding, twisting and damping included") {
  Material m;
  m.surface_energy = 0.0;
  const auto p = combine(m, 1e-6, 1e-14, m, 1.5e-6, 3e-14);
  const auto dmt = contact_constants(p, dmt_laws());
  const auto hertz = contact_constants(p, hertz_laws());
  CHECK(dmt.pull_off_force == 0.0);
  ContactState s_dmt, s_hertz;
  const ContactKinematics k{Vec3(0.6, 0.8, 0.0), 2e-9, Vec3(0.1, -0.2, 0.3), Vec3(1e4, 0, -2e4),
                            Vec3(0, 3e4, 0), 1e-6, 1.5e-6};
  for (int step = 0; step < 50; ++step) {  // the springs load, then slip: the history must agree too
    const auto a = evaluate_contact(dmt, dmt_laws(), k, s_dmt, 1e-9);
    const auto b = evaluate_contact(hertz, hertz_laws(), k, s_hertz, 1e-9);
    REQUIRE(a.force == b.force);
    REQUIRE(a.torque_i == b.torque_i);
    REQUIRE(a.torque_j == b.torque_j);
    REQUIRE(s_dmt.sliding == s_hertz.sliding);
    REQUIRE(s_dmt.twisting == s_hertz.twisting);
  }
  // And through the engine: the same impact, the same rebound.
  ImpactSetup s;
  s.material = m;
  s.speed = 0.3;
  s.laws = dmt_laws();
  const auto r_dmt = simulate_impact(s);
  s.laws = hertz_laws();
  const auto r_hertz = simulate_impact(s);
  CHECK(r_dmt.restitution == r_hertz.restitution);
  CHECK(r_dmt.contact_time == r_hertz.contact_time);
}

namespace {

// The relative motion of a damped DMT impact, integrated independently of the engine (RK4 on the
// scalar ODE, 20 000 steps per Hertz duration): m* δ'' = −(K δ^{3/2} − F_C) − η(δ) δ' with
// K = (4/3) E* √R, F_C = 4πγR and η = α √(2 m* (4/3) E* √(R δ)) (damping.hpp), from δ = 0 at
// δ' = v. Returns the rebound speed at δ = 0, or 0 when the sphere turns back while in contact.
double dmt_rebound_ode(const PairProperties& p, double v) {
  const double m = p.mass, R = p.radius, E = p.elastic_modulus;
  const double K = 4.0 / 3.0 * E * std::sqrt(R), F_C = 4 * pi * p.surface_energy * R;
  const double alpha = damping_ratio_from_restitution(p.restitution);
  auto accel = [&](double d, double u) {
    d = std::max(d, 0.0);
    const double eta = alpha * std::sqrt(2.0 * m * 4.0 / 3.0 * E * std::sqrt(R * d));
    return (-(K * d * std::sqrt(d) - F_C) - eta * u) / m;
  };
  const double t_hertz = 2.868 * std::pow(m * m / (R * E * E * v), 0.2);
  const double h = t_hertz / 20000;
  double d = 0.0, u = v;
  bool separating = false;
  for (long step = 0; step < 20'000'000; ++step) {
    const double k1d = u, k1u = accel(d, u);
    const double k2d = u + 0.5 * h * k1u, k2u = accel(d + 0.5 * h * k1d, u + 0.5 * h * k1u);
    const double k3d = u + 0.5 * h * k2u, k3u = accel(d + 0.5 * h * k2d, u + 0.5 * h * k2u);
    const double k4d = u + h * k3u, k4u = accel(d + h * k3d, u + h * k3u);
    const double d_new = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double u_new = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (d_new < 0.0) return -(u + (u_new - u) * d / (d - d_new));  // speed at δ = 0, interpolated
    if (u_new < 0.0) separating = true;
    else if (separating) return 0.0;  // turned back while in contact: captured
    d = d_new;
    u = u_new;
  }
  return 0.0;
}

double bisect_sticking(auto&& stuck, double lo, double hi) {
  for (int k = 0; k < 30; ++k) {  // (hi/lo)^(2^-30): far below the tolerances
    const double v = std::sqrt(lo * hi);
    (stuck(v) ? lo : hi) = v;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

TEST_CASE("undamped DMT impacts are elastic: no neck, no hysteresis, no capture") {
  // The DMT force is conservative (U = (2/5) K δ^{5/2} − F_C δ for δ >= 0, 0 outside) and acts
  // only while δ >= 0, so without damping the sphere leaves with its approach speed, however slow.
  // Tolerance: the force jumps by F_C at touch and at break, and the step straddling a jump errs
  // by up to F_C v Δt in energy; two jumps give |e − 1| <= 2 F_C Δt / (m* v) (from e² − 1 =
  // ΔE / (½ m* v²)); plus 1e-4 for the smooth part (velocity Verlet). That error grows as the
  // speed falls (the well, 0.6 F_C δ_0, is ~1000 times the kinetic energy at 1 cm/s): with
  // Δt = t_c/500 the bound is 3% at 0.1 m/s and 0.04% at 1 m/s.
  for (bool wall : {false, true})
    for (double v : {0.1, 0.3, 1.0}) {
      ImpactSetup s;
      s.laws = dmt_laws();
      s.laws.damping = DampingModel::none;
      s.safety_factor = 500;
      s.wall = wall;
      s.speed = v;
      const auto r = simulate_impact(s);
      const double mass = 4.0 / 3.0 * pi * std::pow(s.radius, 3) * s.density;
      const auto p = wall ? combine(s.material, s.radius, mass, s.material, INFINITY, INFINITY)
                          : combine(s.material, s.radius, mass, s.material, s.radius, mass);
      const double F_C = dmt_pull_off_force(p.surface_energy, p.radius);
      INFO("wall = " << wall << ", v = " << v << " m/s: e = " << r.restitution);
      REQUIRE_FALSE(r.stuck);
      CHECK(std::abs(r.restitution - 1.0) <= 2 * F_C * r.time_step / (p.mass * v) + 1e-4);
    }
}

TEST_CASE("damped DMT impacts stick below the sticking velocity of the relative-motion ODE") {
  // The engine's sticking velocity (Simulation + ContactEffect, bisection on "captured") against
  // the independent integration above. Tolerance 1%: the energy error of the force jump at touch
  // and at break is first order in Δt (F_C v Δt against the well's 0.6 F_C δ_0, dmt.hpp); with
  // Δt = t_c/500 that is below 0.5% (as the JKR test in test_impacts.cpp).
  for (bool wall : {false, true}) {
    ImpactSetup s;
    s.laws = dmt_laws();
    s.wall = wall;
    s.safety_factor = 500;
    const double mass = 4.0 / 3.0 * pi * std::pow(s.radius, 3) * s.density;
    const auto p = wall ? combine(s.material, s.radius, mass, s.material, INFINITY, INFINITY)
                        : combine(s.material, s.radius, mass, s.material, s.radius, mass);
    const double v_ode = bisect_sticking([&](double v) { return dmt_rebound_ode(p, v) == 0.0; }, 1e-3, 10.0);
    const double v_engine = bisect_sticking(
        [&](double v) {
          s.speed = v;
          return simulate_impact(s).stuck;
        },
        1e-3, 10.0);
    INFO("wall = " << wall << ": ODE " << v_ode << " m/s, engine " << v_engine << " m/s");
    CHECK(v_engine == Approx(v_ode).epsilon(0.01));
  }
}

TEST_CASE("a DMT impact's restitution rises to the Hertz value at high speed") {
  // Hertz with this damping has a speed-independent e_H (test_impacts.cpp). The DMT pull F_C
  // perturbs the impact by its ratio to the peak Hertz force F_max = K δ_max^{3/2}, δ_max =
  // (15 m* v² / (16 E* √R))^{2/5} (Johnson 1985, §11.4), which falls as v^{−6/5}: to first order
  // e_H − e_DMT = c e_H F_C/F_max, with c ≈ 0.5 here. The check allows c = 1, so the gap must
  // close at least as fast as F_C/F_max does; a DMT force that did not tend to Hertz's would not.
  ImpactSetup s;
  s.laws = dmt_laws();
  const double v_stick = bisect_sticking(
      [&](double v) {
        s.speed = v;
        return simulate_impact(s).stuck;
      },
      1e-3, 10.0);
  const double mass = 4.0 / 3.0 * pi * std::pow(s.radius, 3) * s.density;
  const auto p = combine(s.material, s.radius, mass, s.material, s.radius, mass);
  const double F_C = dmt_pull_off_force(p.surface_energy, p.radius);
  double previous = 0.0;
  for (double factor : {3.0, 10.0, 30.0}) {
    s.speed = factor * v_stick;
    s.laws = dmt_laws();
    const auto dmt = simulate_impact(s);
    s.laws = hertz_laws();
    const double e_hertz = simulate_impact(s).restitution;
    const double delta_max = std::pow(15 * p.mass * s.speed * s.speed / (16 * p.elastic_modulus * std::sqrt(p.radius)), 0.4);
    const double F_max = 4.0 / 3.0 * p.elastic_modulus * std::sqrt(p.radius) * std::pow(delta_max, 1.5);
    INFO("v = " << s.speed << " m/s: e(DMT) = " << dmt.restitution << ", e(Hertz) = " << e_hertz
                << ", F_C/F_max = " << F_C / F_max);
    REQUIRE_FALSE(dmt.stuck);
    CHECK(dmt.restitution > previous);
    CHECK(dmt.restitution < e_hertz);  // the gap is closed from below: adhesion only costs energy
    CHECK(e_hertz - dmt.restitution <= e_hertz * F_C / F_max);
    previous = dmt.restitution;
  }
}

TEST_CASE("contact laws that do not fit together, or are no model, are refused") {
  ContactParams params;
  params.laws.normal = NormalModel::hertz;  // rolling = marshall (the default) needs JKR's neck
  CHECK_THROWS_WITH(ContactEffect(params), Catch::Contains("rolling = marshall") &&
                                               Catch::Contains("normal = hertz") &&
                                               Catch::Contains("rolling = none"));
  params.laws.normal = NormalModel::dmt;
  CHECK_THROWS_WITH(ContactEffect(params), Catch::Contains("rolling = marshall") && Catch::Contains("normal = dmt"));
  ImpactSetup s;  // the impact experiment checks through the same ContactEffect
  s.laws.normal = NormalModel::dmt;
  CHECK_THROWS_WITH(simulate_impact(s), Catch::Contains("rolling = marshall"));
  params.laws = ContactLaws{};
  params.laws.normal = static_cast<NormalModel>(7);
  CHECK_THROWS_WITH(ContactEffect(params), Catch::Contains("normal = 7") && Catch::Contains("hertz, jkr, dmt"));
  params.laws = ContactLaws{};
  params.laws.damping = static_cast<DampingModel>(-1);
  CHECK_THROWS_WITH(ContactEffect(params), Catch::Contains("damping = -1"));
  params.laws = dmt_laws();
  CHECK(ContactEffect(params).name() == "contact (DMT)");
  CHECK(ContactEffect(ContactParams{}).name() == "contact (JKR)");
  // Keywords (the examples' --normal-model).
  CHECK(normal_model_from_name("dmt") == NormalModel::dmt);
  CHECK(normal_model_from_name("hertz") == NormalModel::hertz);
  CHECK(normal_model_from_name("jkr") == NormalModel::jkr);
  CHECK_THROWS_WITH(normal_model_from_name("DMT", "--normal-model"),
                    Catch::Contains("--normal-model") && Catch::Contains("'DMT'") && Catch::Contains("hertz, jkr, dmt"));
}
