// The cached field of the static cake: static–static from a cached FMM evaluation, everything
// involving mobile charges exact, against the direct sum of all charges.
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;

TEST_CASE("static cake cache: the direct sum's field, the cake's own part computed once") {
  constexpr double eps = 8.85e-12;  // Table I, F/m
  Rng rng(21);
  std::vector<Vec3> x;
  std::vector<double> q, r;
  std::vector<std::uint8_t> deposited;
  for (int i = 0; i < 4000; ++i) {  // a cake on a fiber of radius 10 μm, and free particles
    const bool cake = i < 3700;
    const double a = rng.uniform(-0.6, 0.6), rho = cake ? 1.05e-5 + rng.uniform(0, 3e-6) : rng.uniform(2e-5, 6e-5);
    x.emplace_back(-rho * std::cos(a), rho * std::sin(a), rng.uniform(0, 4e-5));
    q.push_back(rng.uniform(0.5e-15, 1.5e-15));
    r.push_back(5e-7);
    deposited.push_back(cake);
  }
  const double accuracy = 1e-8;
  StaticCakeField cache(std::make_unique<FastMultipole>(FmmParams{.permittivity = eps, .accuracy = accuracy}), eps);
  cache.set_static(deposited);
  std::vector<Vec3> E(x.size()), E_ref(x.size());
  std::vector<double> phi(x.size()), phi_ref(x.size());
  DirectSum direct(eps);
  for (int step = 0; step < 3; ++step) {
    cache.compute({x, q, r}, E, phi);
    CHECK(cache.refilled() == (step == 0));
    CHECK(cache.updated() == (step == 2 ? 1u : 0u));  // the creeping charge alone
    direct.compute({x, q, r}, E_ref, phi_ref);
    // only the static–static part is approximate (the FMM at its requested accuracy)
    CHECK(testing::relative_l2_error(E, E_ref) <= accuracy);
    CHECK(testing::relative_l2_error(phi, phi_ref) <= accuracy);
    for (std::size_t i = 3700; i < x.size(); ++i) x[i] += Vec3(1e-6, 0, 0);  // the free ones move
    if (step == 1) x[5] += Vec3(0, 1e-9, 0);  // a deposited one creeps: its part is updated
  }
}

TEST_CASE("CoulombEffect with the cake cache: deposited particles are the static set") {
  // Two equal charges, one deposited: the pair force is the same as without the cache (the
  // cached part is only the deposited charge's field on itself, zero), and equal and opposite.
  constexpr double eps = 8.85e-12, q = 1e-15, radius = 1e-6, rho = 1000.0;
  Simulation sim(Domain(Vec3::Constant(-1e-3), Vec3::Constant(1e-3), {false, false, false}), {.time_step = 1e-7});
  sim.add_particle({.position = Vec3(-5e-6, 0, 0), .radius = radius, .density = rho, .charge = q});
  sim.add_particle({.position = Vec3(5e-6, 0, 0), .radius = radius, .density = rho, .charge = q});
  sim.particles().flags()[0] = flag_deposited;
  auto& effect = sim.add_effect<CoulombEffect>(FieldMethodParams{.permittivity = eps, .cache_deposited = true});
  CHECK(effect.name() == "coulomb (direct sum)");  // the cache changes the cost, not the sum
  sim.run_until(1e-7);
  const double k = 1.0 / (4.0 * units::pi * eps);
  // the field of the last evaluation, at the positions after the step (velocity Verlet)
  const double d = (sim.particles().position()[1] - sim.particles().position()[0]).norm();  // ≈ 10 μm
  CHECK(effect.field()[1][0] == Catch::Detail::Approx(k * q / (d * d)).epsilon(1e-12));  // round-off
  CHECK(effect.field()[0][0] == Catch::Detail::Approx(-k * q / (d * d)).epsilon(1e-12));
  CHECK_THROWS_WITH(make_field_solver({.periodicity = Periodicity::yz, .images = ImageTreatment::all,
                                       .box_hi = Vec3(1, 1, 1), .cache_deposited = true}),
                    Catch::Contains("not periodicity yz with images all"));
  CHECK_THROWS_WITH(make_field_solver({.cache_deposited = true, .cache_tolerance = -1e-9}),
                    Catch::Contains("cache_tolerance"));
}

namespace {

// A yz-periodic box of 600 charges (the paper's periodicity): 500 static ones in a slab around
// x = 2e-5 m, 100 mobile ones upstream, with their persistent ids.
struct PeriodicCake {
  std::vector<Vec3> x;
  std::vector<double> q, r;
  std::vector<std::uint8_t> is_static;
  std::vector<std::uint64_t> id;
  explicit PeriodicCake(Rng& rng) {
    for (int i = 0; i < 600; ++i) {
      const bool cake = i < 500;
      x.emplace_back(cake ? rng.uniform(1.8e-5, 2.2e-5) : rng.uniform(0.0, 1.5e-5), rng.uniform(0.0, 3e-5),
                     rng.uniform(0.0, 4e-5));
      q.push_back(rng.uniform(-0.5e-15, 1.5e-15));
      r.push_back(rng.uniform(4e-7, 6e-7));
      is_static.push_back(cake);
      id.push_back(1000 + 7 * std::uint64_t(i));
    }
  }
};

}  // namespace

TEST_CASE("static cake cache with the image sums: each update exact against the image sum") {
  constexpr double eps = 8.85e-12;  // Table I, F/m
  const Vec3 lo(0, 0, 0), hi(4e-5, 3e-5, 4e-5);
  for (ImageTreatment images : {ImageTreatment::open, ImageTreatment::shell}) {
    CAPTURE(image_treatment_name(images));
    const ImageSumParams params{.images = images, .periodic = {false, true, true}, .box_lo = lo, .box_hi = hi,
                                .permittivity = eps};
    StaticCakeField cache(std::make_unique<ImageSum>(params), eps);  // tolerance 0: exact
    CHECK(cache.boundaries().periodic == std::array<bool, 3>{false, true, true});
    ImageSum reference(params);
    Rng rng(5);
    PeriodicCake c(rng);
    std::vector<Vec3> E(c.x.size()), E_ref(c.x.size());
    std::vector<double> phi(c.x.size()), phi_ref(c.x.size());
    // Each step changes the charges, then both are evaluated; the cache's response to the change.
    struct Expect {
      const char* change;
      bool refilled;
      std::size_t updated;
    };
    const std::vector<Expect> steps = {
        {"first evaluation", true, 0},
        {"the mobile charges move", false, 0},
        {"three static charges creep", false, 3},
        {"five static charges leave the cake, four mobile ones join it", false, 9},
        {"the charges are reordered", false, 0},
        {"a static charge changes its charge", false, 1},
        {"a static charge crosses the periodic seam at y = 0", false, 1},
        {"two hundred static charges move", true, 0},
    };
    for (std::size_t step = 0; step < steps.size(); ++step) {
      CAPTURE(steps[step].change);
      switch (step) {
        case 1:
          for (std::size_t i = 500; i < 600; ++i) c.x[i] += Vec3(3e-7, 0, 0);
          break;
        case 2:
          for (std::size_t i : {3, 77, 401}) c.x[i] += Vec3(0, 2e-9, -1e-9);
          break;
        case 3:
          for (std::size_t i : {10, 20, 30, 40, 50}) c.is_static[i] = 0;
          for (std::size_t i : {510, 520, 530, 540}) c.is_static[i] = 1;
          break;
        case 4: {  // a permutation, as the particle store's sort does: the ids follow the charges
          std::vector<std::size_t> order(c.x.size());
          for (std::size_t i = 0; i < order.size(); ++i) order[i] = (i * 7 + 3) % order.size();
          PeriodicCake p = c;
          for (std::size_t i = 0; i < order.size(); ++i) {
            const std::size_t j = order[i];
            p.x[i] = c.x[j], p.q[i] = c.q[j], p.r[i] = c.r[j], p.is_static[i] = c.is_static[j], p.id[i] = c.id[j];
          }
          c = p;
          break;
        }
        case 5:
          for (std::size_t i = 0; i < c.x.size(); ++i)
            if (c.is_static[i]) {
              c.q[i] *= -2.0;
              break;
            }
          break;
        case 6:
          for (std::size_t i = 0; i < c.x.size(); ++i)
            if (c.is_static[i] && c.x[i][1] < 1e-6) {
              c.x[i][1] += hi[1] - 1.2e-6;  // from just above y = 0 to just below y = L_y
              break;
            }
          break;
        case 7:
          for (std::size_t i = 0, moved = 0; i < c.x.size() && moved < 200; ++i)
            if (c.is_static[i]) c.x[i][0] += 1e-8, ++moved;
          break;
      }
      cache.set_static(c.is_static, c.id);
      cache.compute({c.x, c.q, c.r}, E, phi);
      CHECK(cache.refilled() == steps[step].refilled);
      CHECK(cache.updated() == steps[step].updated);
      reference.compute({c.x, c.q, c.r}, E_ref, phi_ref);
      // The same pair sum in another order: round-off of a few hundred terms (1e-12, the
      // accumulated subtractions of the updates included).
      CHECK(testing::relative_l2_error(E, E_ref) <= 1e-12);
      CHECK(testing::relative_l2_error(phi, phi_ref) <= 1e-12);
    }
  }
}

TEST_CASE("static cake cache: charges that creep less than the tolerance keep their cached part") {
  // Open boundaries, DirectSum the static solver. Every static charge moves by δ ≤ tolerance:
  // nothing is updated, and the field at a static charge errs by the static–static part's change,
  // at most Σ_j k |q_j| · 2 (|δ_i| + |δ_j|) / ρ_ij³ to first order (|∇(r̂/r²)| ≤ 2/r³),
  // ρ_ij ≥ r_i + r_j the overlap rule's distance.
  constexpr double eps = 8.85e-12, tolerance = 2e-9;
  const double k = 1.0 / (4.0 * units::pi * eps);
  Rng rng(9);
  const Vec3 lo(0, 0, 0), hi(4e-5, 3e-5, 4e-5);
  PeriodicCake c(rng);
  StaticCakeField cache(std::make_unique<DirectSum>(eps), eps, tolerance);
  cache.set_static(c.is_static, c.id);
  std::vector<Vec3> E(c.x.size()), E_ref(c.x.size());
  cache.compute({c.x, c.q, c.r}, E, {});
  REQUIRE(cache.refilled());
  std::vector<Vec3> delta(c.x.size(), Vec3::Zero());
  for (std::size_t i = 0; i < 500; ++i) {
    delta[i] = tolerance * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) / std::sqrt(3.0);
    c.x[i] += delta[i];
  }
  cache.compute({c.x, c.q, c.r}, E, {});
  CHECK_FALSE(cache.refilled());
  CHECK(cache.updated() == 0);
  DirectSum(eps).compute({c.x, c.q, c.r}, E_ref, {});
  for (std::size_t i = 0; i < 500; ++i) {
    double bound = 0.0;
    for (std::size_t j = 0; j < 500; ++j) {
      if (j == i) continue;
      const double rho = std::max((c.x[i] - c.x[j]).norm(), c.r[i] + c.r[j]);
      bound += k * std::abs(c.q[j]) * 2.0 * (delta[i].norm() + delta[j].norm()) / (rho * rho * rho);
    }
    CHECK((E[i] - E_ref[i]).norm() <= 1.05 * bound);  // 5 %: the second order, (δ/ρ)² ≲ 1e-4
  }
  for (std::size_t i = 500; i < 600; ++i)  // the mobile charges' field is exact
    CHECK((E[i] - E_ref[i]).norm() <= 1e-12 * E_ref[i].norm());
}

TEST_CASE("static cake cache: bad input") {
  constexpr double eps = 8.85e-12;
  CHECK_THROWS_WITH(StaticCakeField(std::make_unique<SlabEwald>(SlabParams{.x_max = 1, .period_y = 1, .period_z = 1}),
                                    eps),
                    Catch::Contains("periodic lattice sum"));
  CHECK_THROWS_WITH(StaticCakeField(std::make_unique<DirectSum>(eps), eps, -1.0), Catch::Contains("tolerance"));
  StaticCakeField cache(std::make_unique<DirectSum>(eps), eps);
  std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(1e-6, 0, 0)}, E(2);
  std::vector<double> q{1e-15, 1e-15};
  const std::vector<std::uint8_t> both{1, 1};
  const std::vector<std::uint64_t> same{4, 4};
  cache.set_static(both, same);
  CHECK_THROWS_WITH(cache.compute({x, q, {}}, E, {}), Catch::Contains("the id 4 is given to two static charges"));
  CHECK_THROWS_WITH(cache.set_static(both, std::vector<std::uint64_t>{1}), Catch::Contains("1 ids for 2 static flags"));
  // shell images: a mobile charge outside the period box is refused, as by the image sum itself
  StaticCakeField shell(std::make_unique<ImageSum>(ImageSumParams{.images = ImageTreatment::shell,
                                                                  .box_hi = Vec3(1e-5, 1e-5, 1e-5),
                                                                  .permittivity = eps}),
                        eps);
  std::vector<Vec3> wrapped{Vec3(1e-6, 2e-6, 3e-6), Vec3(2e-6, 1.2e-5, 3e-6)};
  CHECK_THROWS_WITH(shell.compute({wrapped, q, {}}, E, {}),
                    Catch::Contains("StaticCakeField (shell): charge 1 at y") && Catch::Contains("outside the period box"));
}

namespace {

// A yz-periodic scene whose deposited charges creep a little at every step, each its own way
// (so that they leave the cache's tolerance one by one, at different steps), so that the cake cache, with a tolerance, holds positions older than the state's.
Simulation creeping_cake(bool cache) {
  constexpr double eps = 8.85e-12, q = 1e-18, radius = 5e-7, rho = 1000.0;  // forces that barely bend the paths
  const Domain domain(Vec3::Zero(), Vec3(4e-5, 3e-5, 4e-5), {false, true, true});
  Simulation sim(domain, {.time_step = 1e-7});
  Rng rng(3);
  for (int i = 0; i < 300; ++i) {
    const bool deposited = i < 250;
    sim.add_particle({.position = Vec3(deposited ? rng.uniform(1.8e-5, 2.2e-5) : rng.uniform(2e-6, 1.5e-5),
                                       rng.uniform(0, 3e-5), rng.uniform(0, 4e-5)),
                      .velocity = deposited ? Vec3(rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), 0)
                                            : Vec3(0.05, 0, 0),
                      .radius = radius, .density = rho, .charge = (i % 3 == 0 ? -1 : 1) * q});
    if (deposited) sim.particles().flags()[i] = flag_deposited;
  }
  sim.add_effect<CoulombEffect>(FieldMethodParams{.periodicity = Periodicity::yz, .images = ImageTreatment::open,
                                                  .box_lo = domain.lo(), .box_hi = domain.hi(), .permittivity = eps,
                                                  .cache_deposited = cache, .cache_tolerance = 2e-9},
                                1, 1e-9);
  return sim;
}

}  // namespace

TEST_CASE("CoulombEffect's cake cache: a restarted run continues bit for bit, and either way round") {
  // The cache holds positions up to 2 nm old (the deposit creeps up to 0.14 nm per step): a restart that
  // refilled it would move the forces by the difference (a checkpoint without the cache fails
  // this test). The checkpoint carries it.
  auto reference = creeping_cake(true);
  reference.run_until(200e-7);
  auto before = creeping_cake(true);
  before.run_until(100e-7);
  BinaryWriter out;
  before.save(out);
  auto restarted = creeping_cake(true);
  BinaryReader in(out.bytes());
  restarted.load(in);
  restarted.run_until(200e-7);
  const auto a = reference.particles().position(), b = restarted.particles().position();
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size_bytes()) == 0);
  // A file of a run without the cache: the cache fills at the next evaluation.
  auto refilled = creeping_cake(true);
  BinaryWriter no_cache;
  creeping_cake(false).save(no_cache);
  BinaryReader in2(no_cache.bytes());
  CHECK_NOTHROW(refilled.load(in2));
  // and a run without the cache reads a file with it (skipping the cache)
  auto plain = creeping_cake(false);
  BinaryReader in3(out.bytes());
  CHECK_NOTHROW(plain.load(in3));
}
