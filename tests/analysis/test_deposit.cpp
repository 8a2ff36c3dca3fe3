// The deposit N_dep (analysis::DepositFinder): particles held on a wall, directly or through a
// chain of touching particles, that came to rest there; checked against clusters built by hand.
#include <catch2/catch.hpp>
#include <clog/analysis.hpp>
#include <clog/core.hpp>

using namespace clog;

TEST_CASE("the deposit is the clusters that came to rest touching a wall, and stay connected") {
  const double r = 1e-6, slow = 1e-3;
  const Domain domain(Vec3(-20e-6, -20e-6, 0), Vec3(20e-6, 20e-6, 40e-6), {true, true, false});
  std::vector<std::shared_ptr<const Wall>> walls;
  walls.push_back(std::make_unique<PlaneWall>(Vec3(0, 0, 0), Vec3(0, 0, 1)));
  ParticleStore p;
  auto add = [&](double x, double z, double speed) {
    p.add({.position = Vec3(x, 0, z), .velocity = Vec3(speed, 0, 0), .radius = r, .density = 2500});
  };
  add(0, r, 0);                      // 0: on the wall, at rest              → deposited
  add(0, 3 * r, 0.5 * slow);         // 1: on 0, slow                         → deposited
  add(0, 5 * r + 0.005 * r, 0);      // 2: on 1 within 1 % of contact         → deposited
  add(0, 7 * r, 10 * slow);          // 3: on 2 but fast                      → not
  add(0, 9 * r, 0);                  // 4: on 3 only (held by a fast one)     → not
  add(10e-6, 5 * r, 0);              // 5, 6: a slow pair off the wall        → not
  add(10e-6 + 2 * r, 5 * r, 0);
  add(-10e-6, 1.02 * r, 0);          // 7: 2 % of r off the wall              → not
  add(-10e-6, 1.005 * r, 0);         // 8 would overlap 7: replaced below
  p.position()[8] = Vec3(-15e-6, 0, 1.005 * r);  // 8: within 1 % of the wall → deposited
  NeighborList list(0.5 * r);
  list.build(p, domain);
  analysis::DepositFinder finder;
  const std::size_t n = finder.mark(p, domain, list, walls, slow);
  const bool expected[] = {true, true, true, false, false, false, false, false, true};
  for (std::size_t i = 0; i < p.size(); ++i) {
    INFO("particle " << i);
    CHECK(bool(p.flags()[i] & flag_deposited) == expected[i]);
  }
  CHECK(n == 4);
  // A deposit creeping under the flow stays a deposit: particle 1 speeds up while it still
  // touches 0 and 2, and all three keep their flags; particle 3, fast and never deposited, still
  // does not count, nor does 4 (held through 3 only).
  p.velocity()[1] = Vec3(10 * slow, 0, 0);
  CHECK(finder.mark(p, domain, list, walls, slow) == 4);
  CHECK(p.flags()[1] & flag_deposited);
  CHECK(p.flags()[2] & flag_deposited);
  CHECK_FALSE(p.flags()[3] & flag_deposited);
  CHECK_FALSE(p.flags()[4] & flag_deposited);
  // Swept off: 1 and 2 leave contact with 0 (1 moves 0.2 r up, beyond the 1 % of contact), and
  // both leave the deposit, though 2 is slow and touches 1: nothing holds them on the wall.
  p.position()[1] += Vec3(0, 0, 0.2 * r);
  p.position()[2] += Vec3(0, 0, 0.2 * r);
  list.build(p, domain);
  CHECK(finder.mark(p, domain, list, walls, slow) == 2);
  CHECK_FALSE(p.flags()[1] & flag_deposited);
  CHECK_FALSE(p.flags()[2] & flag_deposited);
  CHECK_THROWS_WITH(finder.mark(p, domain, list, walls, 0.0), Catch::Contains("speed_limit"));
}
