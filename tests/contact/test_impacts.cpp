// Binary impacts through the full engine (Simulation + ContactEffect): the restitution
// coefficient of non-adhesive impacts, the elastic JKR sticking velocity, and the damped
// adhesive regime.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>

using namespace clog;
using namespace clog::contact;
using Approx = Catch::Detail::Approx;

TEST_CASE("without adhesion the rebound restitution equals the target e") {
  // Tsuji et al. (1992) fit with the mass convention of damping.hpp: e_out = e within 2% for
  // every speed (a Hertz contact with this damping has a speed-independent e) and stiffness.
  for (double E : {2e8, 7e10})
    for (bool wall : {false, true})
      for (double v : {1e-3, 1e-2, 0.1, 1.0, 10.0}) {
        ImpactSetup s;
        s.material.surface_energy = 0.0;
        s.material.youngs_modulus = E;
        s.wall = wall;
        s.speed = v;
        const auto r = simulate_impact(s);
        INFO("E = " << E << " wall = " << wall << " v = " << v);
        REQUIRE_FALSE(r.stuck);
        CHECK(r.restitution == Approx(0.7).epsilon(0.02));
      }
}

TEST_CASE("with the reduced mass in the damping, e = 0.7 would come out near 0.78") {
  // The documented pitfall (damping.hpp): integrate m* δ'' = −K δ^{3/2} − α √(m* K δ^{1/2}) δ'
  // directly (an independent RK-free leapfrog on the scalar ODE) and see e ≈ 0.78, while the
  // library's √(2 m* k) gives 0.70.
  auto rebound = [](double mass_factor) {
    const double alpha = damping_ratio_from_restitution(0.7), m = 1.0, K = 1.0;
    double d = 0.0, v = 1.0;
    const double dt = 2e-5;
    while (!(d < 0.0 && v < 0.0)) {
      const double k = K * std::sqrt(std::max(d, 0.0));
      const double a = (-K * std::pow(std::max(d, 0.0), 1.5) - alpha * std::sqrt(mass_factor * m * k) * v) / m;
      v += a * dt;
      d += v * dt;
    }
    return -v;
  };
  CHECK(rebound(1.0) == Approx(0.78).epsilon(0.01));
  CHECK(rebound(2.0) == Approx(0.70).epsilon(0.005));
}

namespace {

// Work needed to pull a JKR contact from touch (δ = 0) to break (δ = −δ_C), by quadrature over â:
// W = ∫ −F_ne dδ, with F_ne and δ(â) of Marshall (2009) Eqs. 11 and 13 (Simpson, 20 000 panels).
double separation_work(const ContactConstants& c) {
  const double a_lo = std::pow(6.0, -2.0 / 3.0), a_hi = std::pow(2.0 / 3.0, 2.0 / 3.0);
  auto integrand = [&](double a) {
    const double F = c.pull_off_force * 4.0 * (a * a * a - std::pow(a, 1.5));
    const double ddelta = c.critical_overlap * std::cbrt(6.0) * (4.0 * a - (2.0 / 3.0) / std::sqrt(a));
    return -F * ddelta;
  };
  const int n = 20000;
  const double h = (a_hi - a_lo) / n;
  double sum = integrand(a_lo) + integrand(a_hi);
  for (int k = 1; k < n; ++k) sum += integrand(a_lo + k * h) * (k % 2 ? 4 : 2);
  return sum * h / 3.0;
}

double sticking_velocity(ImpactSetup s, double lo, double hi) {
  for (int k = 0; k < 40; ++k) {  // bisection on stuck / rebounded
    s.speed = std::sqrt(lo * hi);
    (simulate_impact(s).stuck ? lo : hi) = s.speed;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

TEST_CASE("undamped adhesive impacts stick below the elastic JKR sticking velocity") {
  // Thornton & Ning (1998): with no dissipation the particle sticks if its kinetic energy is below
  // the work of separation from δ = 0 to δ = −δ_C, ½ m* v_s² = W. Tolerance 1% (issue 3). The
  // force jumps at touch and at break, so the energy error is first order in Δt: a step 500 times
  // below the neck-crossing time δ_C / v keeps it below 0.5% (the default 20 gives ~5%).
  for (bool wall : {false, true}) {
    ImpactSetup s;
    s.material.surface_energy = 10e-3;
    s.laws.damping = DampingModel::none;
    s.wall = wall;
    s.safety_factor = 500;
    const double r = s.radius, m = 4.0 / 3.0 * pi * r * r * r * s.density;
    const auto p = wall ? combine(s.material, r, m, s.material, INFINITY, INFINITY)
                        : combine(s.material, r, m, s.material, r, m);
    const auto c = contact_constants(p, s.laws);
    const double v_expected = std::sqrt(2.0 * separation_work(c) / p.mass);
    const double v_stick = sticking_velocity(s, 1e-4, 10.0);
    INFO("wall = " << wall << ": expected " << v_expected << " m/s, measured " << v_stick);
    CHECK(v_stick == Approx(v_expected).epsilon(0.01));
  }
}

TEST_CASE("damped adhesive impacts stick below a higher critical speed and e rises towards e") {
  ImpactSetup s;
  s.material.surface_energy = 10e-3;
  ImpactSetup undamped = s;
  undamped.laws.damping = DampingModel::none;
  const double v_elastic = sticking_velocity(undamped, 1e-4, 10.0);
  const double v_damped = sticking_velocity(s, 1e-4, 100.0);
  CHECK(v_damped > 1.5 * v_elastic);  // dissipation during loading raises the capture speed
  double previous = 0.0;
  for (double factor : {1.1, 2.0, 5.0, 20.0, 100.0}) {
    s.speed = factor * v_damped;
    const auto r = simulate_impact(s);
    REQUIRE_FALSE(r.stuck);
    CHECK(r.restitution > previous);  // increasing with speed
    CHECK(r.restitution < 0.7 * 1.02);
    previous = r.restitution;
  }
  CHECK(previous > 0.6);  // approaches e = 0.7 at high speed, where adhesion is negligible
}

TEST_CASE("in an isolated contact the mechanical energy never increases") {
  // Kinetic energy of the relative motion plus the elastic and surface energy of the neck,
  // U(δ) = ∫_{−δ_C}^{δ} F_ne dδ' (F_ne = dU/dδ, integrated here by the trapezoidal rule on the
  // JKR closed form — the library never computes U). With damping E must not grow (up to the
  // integrator's O(Δt²) wobble, 1e-3 E); without damping it must be conserved to 1%.
  for (bool damping : {true, false}) {
    Material m;
    m.surface_energy = 10e-3;
    ContactParams params;
    params.particles = params.walls = m;
    params.laws.damping = damping ? DampingModel::restitution : DampingModel::none;
    params.max_impact_speed = 2.0;
    const double r = 1e-6, rho = 2500;
    const ContactEffect probe(params);
    const Domain d(Vec3::Constant(-20 * r), Vec3::Constant(20 * r), {false, false, false});
    Simulation sim(d, {.time_step = probe.collision_time(r, rho) / 100, .neighbor_skin = 0.5 * r});
    sim.add_particle({.position = Vec3(-1.01 * r, 0, 0), .velocity = Vec3(1, 0, 0), .radius = r, .density = rho});
    sim.add_particle({.position = Vec3(1.01 * r, 0, 0), .velocity = Vec3(-1, 0, 0), .radius = r, .density = rho});
    const auto& effect = static_cast<const ContactEffect&>(sim.add_effect<ContactEffect>(params));
    const double mass = sim.particles().mass()[0];
    const auto c = contact_constants(combine(m, r, mass, m, r, mass), params.laws);
    auto F = [&](double delta) {
      return c.pull_off_force * jkr_normal_force_ratio(contact_radius_ratio(delta / c.critical_overlap));
    };
    auto U = [&](double delta) {
      const int n = 4000;
      const double lo = -c.critical_overlap, h = (delta - lo) / n;
      double sum = 0.5 * (F(lo) + F(delta));
      for (int k = 1; k < n; ++k) sum += F(lo + k * h);
      return sum * h;
    };
    auto energy = [&] {
      const auto& p = sim.particles();
      const double delta = 2 * r - (p.position()[1] - p.position()[0]).norm();
      const Vec3 dv = p.velocity()[1] - p.velocity()[0];
      return 0.25 * mass * dv.squaredNorm() + U(delta);  // ½ m* v², m* = m/2
    };
    while (effect.pair_contacts() == 0) sim.step();
    const double e0 = energy();
    double highest = e0, last = e0;
    int steps = 0;
    while (effect.pair_contacts() > 0 && steps++ < 20000) {
      sim.step();
      if (effect.pair_contacts() == 0) break;
      last = energy();
      highest = std::max(highest, last);
    }
    INFO("damping " << damping << ": E0 = " << e0 << " J, highest " << highest << ", last " << last);
    REQUIRE(steps > 50);  // the contact was resolved in time
    if (damping) {
      CHECK(highest <= e0 * (1 + 1e-3));
      CHECK(last < 0.8 * e0);  // and energy was dissipated (e = 0.7 at this speed)
    } else {
      CHECK(highest <= e0 * 1.01);
      CHECK(last >= e0 * 0.99);
    }
  }
}

TEST_CASE("an impact outside the small-strain contact model is refused, not passed through") {
  // Hertz's largest overlap δ_max = (15 m* v² / (16 E* √R*))^{2/5} (Johnson 1985, §11.4): at
  // 1000 m/s it is ≈ 6 r for the paper's particles, and with E = 1e3 Pa at 1 m/s ≈ 3 r, beyond the
  // limit of one radius; the bodies used to pass through each other and the result read v_out = 0,
  // stuck = 0.
  ImpactSetup fast;
  fast.speed = 1000.0;
  CHECK_THROWS_WITH(simulate_impact(fast), Catch::Contains("small-strain") && Catch::Contains("1000 m/s"));
  ImpactSetup soft;
  soft.material.youngs_modulus = 1e3;
  soft.speed = 1.0;
  soft.wall = true;
  CHECK_THROWS_WITH(simulate_impact(soft), Catch::Contains("small-strain"));
}

TEST_CASE("a large sphere's impact is followed to its end: rebound, not a capture by the time limit") {
  // r = 0.1 m at 1 m/s: adhesion is negligible (Ad = γ/(ρ v² r) = 4e-5), so the rebound has the
  // target e = 0.7 within the 2% of the non-adhesive test above. The contact lasts a Hertz time of
  // ~1e-4 s, far beyond 10⁴ times the neck-crossing step that the time limit used to be built on.
  ImpactSetup s;
  s.radius = 0.1;
  s.speed = 1.0;
  const auto r = simulate_impact(s);
  CHECK_FALSE(r.stuck);
  CHECK(r.restitution == Approx(0.7).epsilon(0.02));
}
