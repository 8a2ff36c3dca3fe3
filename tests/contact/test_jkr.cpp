// JKR kernels against the closed-form JKR theory, and the quasi-static pull-off of the full
// contact model (hysteresis): largest tension F_C, separation at δ = −δ_C.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>

using namespace clog;
using namespace clog::contact;
using Approx = Catch::Detail::Approx;

TEST_CASE("contact radius inversion is exact over the whole JKR branch") {
  // overlap_ratio is the closed form of Marshall (2009) Eq. 13; its inverse must return the
  // input to round-off (1e-13 relative) from the break point δ = −δ_C up to large compression.
  for (double d = -1.0; d < 1e5; d = d < 10 ? d + 1e-3 : d * 1.05) {
    const double a = contact_radius_ratio(d);
    REQUIRE(a >= contact_radius_ratio_at_break * (1 - 1e-7));
    REQUIRE(overlap_ratio(a) == Approx(d).margin(1e-13 * std::max(1.0, std::abs(d))));
  }
  CHECK(contact_radius_ratio(-1.0) == Approx(std::pow(6.0, -2.0 / 3.0)).epsilon(1e-7));
  CHECK(contact_radius_ratio(-5.0) == contact_radius_ratio(-1.0));  // clamped below −1
  // At touch (δ = 0) the neck snaps to â = (2/3)^{2/3} and the force is −(8/9) F_C (JKR 1971).
  const double a_touch = contact_radius_ratio(0.0);
  CHECK(a_touch == Approx(std::pow(2.0 / 3.0, 2.0 / 3.0)).epsilon(1e-14));
  CHECK(jkr_normal_force_ratio(a_touch) == Approx(-8.0 / 9.0).epsilon(1e-13));
  CHECK(jkr_normal_force_ratio(1.0) == 0.0);  // zero load at â = 1
}

TEST_CASE("JKR force and overlap agree with the classical JKR relations") {
  // Johnson, Kendall & Roberts (1971) with work of adhesion w = 2γ and K = (4/3)E*:
  //   F = K a³/R − √(6π w K a³),   δ = a²/R − (2/3)√(6π w a / K)
  const double gamma = 10e-3, R = 0.5e-6, E = 1.1e8;
  const double FC = pull_off_force(gamma, R), a0 = equilibrium_contact_radius(gamma, R, E);
  const double dC = critical_overlap(a0, R);
  const double w = 2 * gamma, K = 4.0 / 3.0 * E;
  for (double a_hat : {0.31, 0.5, 0.8, 1.0, 1.7, 4.0}) {
    const double a = a_hat * a0;
    const double F = K * a * a * a / R - std::sqrt(6 * pi * w * K * a * a * a);
    const double delta = a * a / R - 2.0 / 3.0 * std::sqrt(6 * pi * w * a / K);
    CHECK(FC * jkr_normal_force_ratio(a_hat) == Approx(F).epsilon(1e-12));
    CHECK(dC * overlap_ratio(a_hat) == Approx(delta).epsilon(1e-12));
  }
  CHECK(FC == Approx(1.5 * pi * w * R));  // JKR pull-off force (3/2) π w R
}

namespace {

// Quasi-static separation of a contact: δ decreases in small steps with zero velocity (no
// damping force), from compression to beyond −δ_C. Returns {max tension / F_C, δ at break / δ_C}.
std::pair<double, double> pull_off(const ContactConstants& c) {
  ContactLaws laws;
  ContactState state;
  double max_tension = 0.0;
  bool was = false;
  const double d_step = 1e-5 * c.critical_overlap;
  for (double delta = 2.0 * c.critical_overlap; delta > -2.0 * c.critical_overlap; delta -= d_step) {
    if (!in_contact(delta, was, c)) {
      if (was) return {max_tension / c.pull_off_force, delta / c.critical_overlap};
      continue;
    }
    was = true;
    const ContactKinematics k{Vec3::UnitX(), delta, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-6, 1e-6};
    const auto res = evaluate_contact(c, laws, k, state, 1e-9);
    max_tension = std::max(max_tension, -res.force[0]);
  }
  return {max_tension / c.pull_off_force, 0.0};
}

}  // namespace

TEST_CASE("quasi-static pull-off: largest tension F_C, separation at δ = −δ_C") {
  Material m;
  m.surface_energy = 20e-3;
  const double r = 2.5e-6, mass = 1e-13;
  for (bool wall : {false, true}) {
    const auto p = wall ? combine(m, r, mass, m, INFINITY, INFINITY) : combine(m, r, mass, m, r, mass);
    const auto c = contact_constants(p, ContactLaws{});
    CHECK(c.pull_off_force == Approx(3 * pi * 20e-3 * (wall ? r : r / 2)));
    const auto [tension, break_at] = pull_off(c);
    // Tolerance: the δ step of 1e-5 δ_C resolves the peak to ~1e-9 and the break to 1e-5.
    CHECK(tension == Approx(1.0).epsilon(1e-6));
    CHECK(break_at == Approx(-1.0).epsilon(2e-5));
  }
}

TEST_CASE("γ = 0 reduces to Hertz with no tension and no hysteresis") {
  Material m;
  m.surface_energy = 0.0;
  const auto p = combine(m, 1e-6, 1e-14, m, 1e-6, 1e-14);
  const auto c = contact_constants(p, ContactLaws{});
  CHECK(c.pull_off_force == 0.0);
  CHECK(c.critical_overlap == 0.0);
  CHECK_FALSE(in_contact(-1e-12, true, c));
  ContactState s;
  const double delta = 1e-9;
  const ContactKinematics k{Vec3::UnitX(), delta, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-6, 1e-6};
  const auto res = evaluate_contact(c, ContactLaws{}, k, s, 1e-9);
  // Hertz: F = (4/3) E* √R δ^{3/2}
  CHECK(res.force[0] == Approx(4.0 / 3.0 * p.elastic_modulus * std::sqrt(p.radius) * std::pow(delta, 1.5)).epsilon(1e-12));
  CHECK(std::isfinite(res.force.norm()));
}

TEST_CASE("bad material parameters are refused") {
  Material m;
  m.surface_energy = -1e-3;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("surface_energy = -0.001"));
  m = Material{};
  m.restitution = 0.0;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("restitution = 0") && Catch::Contains("0 < restitution <= 1"));
  m.restitution = 1.2;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("restitution = 1.2"));
  m = Material{};
  m.friction = -0.1;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("friction = -0.1"));
  m = Material{};
  m.poisson_ratio = 0.5;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("poisson_ratio = 0.5"));
  m.poisson_ratio = -1.0;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("poisson_ratio = -1"));
  m = Material{};
  m.youngs_modulus = 0.0;
  ContactParams params;
  params.particles = m;
  CHECK_THROWS_WITH(ContactEffect(params), Catch::Contains("youngs_modulus = 0"));
}

TEST_CASE("a time step too large for the contacts is reported, or refused on request") {
  ContactParams params;
  const ContactEffect probe(params);
  const double r = 1e-6, stable = probe.collision_time(r, 2500) / params.safety_factor;
  for (auto check : {TimeStepCheck::warn, TimeStepCheck::error}) {
    Simulation sim(Domain(Vec3::Zero(), Vec3::Constant(1e-5), {true, true, true}),
                   {.time_step = 3 * stable, .time_step_check = check});
    sim.add_particle({.position = Vec3::Constant(5e-6), .radius = r, .density = 2500});
    sim.add_effect<ContactEffect>(params);
    if (check == TimeStepCheck::error)
      CHECK_THROWS_WITH(sim.step(), Catch::Contains("exceeds the stable step") &&
                                        Catch::Contains("contact (JKR)"));
    else
      CHECK_NOTHROW(sim.step());  // warns on stderr once
  }
}

TEST_CASE("the warm-started inversion gives the cold-start root from any guess") {
  for (double d = -1.0; d < 100; d += 0.01)
    for (double guess : {0.31, 0.5, 0.763, 1.0, 2.0, 10.0}) {
      const double cold = contact_radius_ratio(d);
      const double warm = std::pow(contact_radius_root(d, std::sqrt(guess)), 2);
      REQUIRE(overlap_ratio(warm) == Approx(d).margin(1e-13 * std::max(1.0, std::abs(d))));
      REQUIRE(warm == Approx(cold).epsilon(d > -0.999 ? 1e-13 : 1e-7));
    }
}
