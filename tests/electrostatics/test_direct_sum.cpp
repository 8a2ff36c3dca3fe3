// The direct Coulomb sum against closed forms: two charges, Newton's third law, E = −∇φ, the
// treatment of overlapping spheres, and a two-body repulsion through the engine (energy balance).
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

using namespace clog;
using namespace clog::electrostatics;
using Approx = Catch::Detail::Approx;

namespace {
constexpr double eps = 8.85e-12;  // Table I, F/m
const double k = 1.0 / (4.0 * units::pi * eps);
}  // namespace

TEST_CASE("two charges: Coulomb's law to round-off") {
  const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(3e-6, -4e-6, 12e-6)};  // 13 μm apart
  const std::vector<double> q{2e-15, -5e-15};
  std::vector<Vec3> E(2);
  std::vector<double> phi(2);
  DirectSum(eps).compute({x, q, {}}, E, phi);
  const Vec3 r = x[0] - x[1];
  const double d = r.norm();
  for (int a = 0; a < 3; ++a) CHECK(E[0][a] == Approx(k * q[1] * r[a] / (d * d * d)).epsilon(1e-14));
  CHECK(phi[0] == Approx(k * q[1] / d).epsilon(1e-14));
  CHECK(phi[1] == Approx(k * q[0] / d).epsilon(1e-14));
}

TEST_CASE("random charges: Newton's third law and E = −∇φ") {
  Rng rng(5);
  const std::size_t n = 400;
  std::vector<Vec3> x(n + 1);
  std::vector<double> q(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = Vec3(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), rng.uniform(0, 1e-4));
    q[i] = rng.uniform(-1e-14, 1e-14);
  }
  std::vector<Vec3> E(n + 1);
  std::vector<double> phi(n + 1);
  DirectSum solver(eps);
  solver.compute({std::span(x).first(n), std::span(q).first(n), {}}, std::span(E).first(n), std::span(phi).first(n));
  Vec3 total = Vec3::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    total += q[i] * E[i];
    scale += std::abs(q[i]) * E[i].norm();
  }
  CHECK(total.norm() < 1e-13 * scale);  // pair forces cancel to round-off
  // A neutral probe (index n) at a point and its neighbours: central differences of φ give E to
  // O(h²) = 1e-8 relative at h = 1e-4 of the mean spacing.
  const Vec3 p(4.2e-5, 5.5e-5, 3.1e-5);
  const double h = 1e-9;
  q[n] = 0.0;
  auto probe = [&](const Vec3& at) {
    x[n] = at;
    solver.compute({x, q, {}}, E, phi);
    return std::pair(E[n], phi[n]);
  };
  const Vec3 E_p = probe(p).first;
  for (int a = 0; a < 3; ++a) {
    const double plus = probe(p + h * Vec3::Unit(a)).second, minus = probe(p - h * Vec3::Unit(a)).second;
    CHECK(-(plus - minus) / (2 * h) == Approx(E_p[a]).epsilon(1e-6));
  }
}

TEST_CASE("overlapping and coincident spheres give finite, continuous fields") {
  const double r = 1e-6;
  const std::vector<double> q{1e-15, 1e-15}, radius{r, r};
  auto field_at = [&](double distance) {
    const std::vector<Vec3> x{Vec3::Zero(), Vec3(distance, 0, 0)};
    std::vector<Vec3> E(2);
    std::vector<double> phi(2);
    DirectSum(eps).compute({x, q, radius}, E, phi);
    return std::pair(E[1][0], phi[1]);
  };
  // Continuous at contact (s = 2r): the Coulomb law outside, the uniform sphere inside.
  const auto out = field_at(2 * r * (1 + 1e-12)), in = field_at(2 * r * (1 - 1e-12));
  CHECK(in.first == Approx(out.first).epsilon(1e-9));
  CHECK(in.second == Approx(out.second).epsilon(1e-9));
  CHECK(out.first == Approx(k * q[0] / (4 * r * r)).epsilon(1e-9));
  const auto half = field_at(r);  // deep overlap: E = q d / s³
  CHECK(half.first == Approx(k * q[0] * r / (8 * r * r * r)).epsilon(1e-12));
  const auto same = field_at(0.0);  // coincident centres
  CHECK(same.first == 0.0);
  CHECK(std::isfinite(same.second));
  // Without radii, coincident point charges ignore each other instead of producing inf.
  const std::vector<Vec3> x{Vec3::Zero(), Vec3::Zero()};
  std::vector<Vec3> E(2);
  DirectSum(eps).compute({x, q, {}}, E, {});
  CHECK(E[0].allFinite());
  CHECK(E[0].norm() == 0.0);
}

TEST_CASE("two like charges fly apart as the energy balance says") {
  // ½ m* v² = k q² (1/r0 − 1/r): released at rest 4 μm apart, the pair's speed at separation r.
  // q = 1e-16 C is Table I's largest charge density (10 μC/m²) on a 1 μm sphere.
  const double q = 1e-16, radius = 1e-6, rho = 2500, r0 = 4e-6;
  Simulation sim(Domain(Vec3::Constant(-1e-3), Vec3::Constant(1e-3), {false, false, false}),
                 {.time_step = 2e-7});
  sim.add_particle({.position = Vec3(-0.5 * r0, 0, 0), .radius = radius, .density = rho, .charge = q});
  auto& effect = sim.add_effect<CoulombEffect>(std::make_unique<DirectSum>(eps));
  sim.add_particle({.position = Vec3(0.5 * r0, 0, 0), .radius = radius, .density = rho, .charge = q});
  CHECK(sim.particles().charge()[0] == q);  // added before the effect: its charge is kept
  sim.run_until(2e-3);
  const auto& p = sim.particles();
  const double r = (p.position()[1] - p.position()[0]).norm();
  const double v = (p.velocity()[1] - p.velocity()[0]).norm();
  const double m_star = 0.5 * p.mass()[0];
  REQUIRE(r > 10 * r0);
  INFO("kinetic " << 0.5 * m_star * v * v << " J, potential drop " << k * q * q * (1 / r0 - 1 / r) << " J, r = " << r);
  // Velocity Verlet: O(Δt²) energy error; 1e-4 is ~10× what Δt = 0.2 μs gives here.
  CHECK(0.5 * m_star * v * v == Approx(k * q * q * (1 / r0 - 1 / r)).epsilon(1e-4));
  CHECK(effect.name() == "coulomb (direct sum)");
}

TEST_CASE("refreshed on motion, the flying-apart pair's energy balance errs by at most 2 d / r0") {
  // As above, with the field refreshed only when a charge has moved d = r0 / 100 since the last
  // evaluation: the force applied lags the separation by at most 2 d (both charges move), so the
  // work done exceeds the potential drop by at most ∫ |dF/dr| 2 d dr = 2 d F(r0) = (2 d / r0) of
  // k q² / r0.
  const double q = 1e-16, radius = 1e-6, rho = 2500, r0 = 4e-6, d = 0.01 * r0;
  Simulation sim(Domain(Vec3::Constant(-1e-3), Vec3::Constant(1e-3), {false, false, false}),
                 {.time_step = 2e-7});
  sim.add_particle({.position = Vec3(-0.5 * r0, 0, 0), .radius = radius, .density = rho, .charge = q});
  sim.add_particle({.position = Vec3(0.5 * r0, 0, 0), .radius = radius, .density = rho, .charge = q});
  sim.add_effect<CoulombEffect>(std::make_unique<DirectSum>(eps), 1, d);
  sim.run_until(2e-3);
  const auto& p = sim.particles();
  const double r = (p.position()[1] - p.position()[0]).norm();
  const double v = (p.velocity()[1] - p.velocity()[0]).norm();
  const double kinetic = 0.25 * p.mass()[0] * v * v, drop = k * q * q * (1 / r0 - 1 / r);
  REQUIRE(r > 10 * r0);
  INFO("kinetic " << kinetic << " J, potential drop " << drop << " J: relative excess " << kinetic / drop - 1);
  CHECK(kinetic >= drop * (1 - 1e-4));  // a lagging repulsion only adds work (1e-4: Verlet, above)
  CHECK(kinetic <= drop + 2 * d / r0 * k * q * q / r0);
}

TEST_CASE("electrostatics input is validated") {
  CHECK_THROWS_WITH(DirectSum(0.0), Catch::Contains("permittivity = 0"));
  CHECK_THROWS_WITH(CoulombEffect(std::make_unique<DirectSum>(eps), 0), Catch::Contains("refresh_period = 0"));
  const std::vector<Vec3> x(3, Vec3::Zero());
  const std::vector<double> q(2, 0.0);
  std::vector<Vec3> E(3);
  CHECK_THROWS_WITH(DirectSum(eps).compute({x, q, {}}, E, {}), Catch::Contains("3 positions but 2 charges"));
}

// Without a potential the kernels skip its operations (issue 14, the field-only path); the field
// they give is the same floating-point computation, so it must equal the field computed with the
// potential bit for bit: the direct sum (points and spheres), the image sums (open, shell) and the
// FMM at a given order (its near field through the one-sided and the mutual kernels).
TEST_CASE("the field alone equals the field computed with the potential, bit for bit") {
  Rng rng(12);
  const std::size_t n = 3000;
  std::vector<Vec3> x;
  std::vector<double> q, r;
  for (std::size_t i = 0; i < n; ++i) {
    x.emplace_back(rng.uniform(0, 3e-4), rng.uniform(0, 3e-5), rng.uniform(0, 4e-5));
    q.push_back(rng.uniform(-1e-15, 1e-15));
    r.push_back(rng.uniform(0.5e-6, 1.5e-6));
  }
  const double eps = 8.85e-12;
  auto same_field = [&](FieldSolver& solver, const ChargeSet& c) {
    std::vector<Vec3> with(n), alone(n);
    std::vector<double> phi(n);
    solver.compute(c, with, phi);
    solver.compute(c, alone, {});
    for (std::size_t i = 0; i < n; ++i) REQUIRE(alone[i] == with[i]);
  };
  for (const bool spheres : {false, true}) {
    INFO((spheres ? "spheres" : "point charges"));
    const ChargeSet c{x, q, spheres ? std::span<const double>(r) : std::span<const double>()};
    DirectSum direct(eps);
    same_field(direct, c);
    for (const ImageTreatment images : {ImageTreatment::open, ImageTreatment::shell}) {
      ImageSum sum({.images = images, .box_lo = Vec3::Zero(), .box_hi = Vec3(3e-4, 3e-5, 4e-5), .permittivity = eps});
      same_field(sum, c);
    }
    FastMultipole fmm({.permittivity = eps, .order = 10, .leaf_size = 64});
    same_field(fmm, c);
  }
}
