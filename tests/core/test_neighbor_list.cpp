// Neighbour search against the independent O(N²) reference (brute_force_pairs): the cell-list
// Verlet list must return exactly the same set of pairs, including on periodic seams and in boxes
// only one to three cells wide.
#include <algorithm>
#include <set>

#include <omp.h>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

using namespace clog;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet list_pairs(const NeighborList& list) {
  PairSet s;
  const auto off = list.offsets();
  const auto nb = list.neighbors();
  for (std::uint32_t i = 0; i + 1 < off.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nb[k];
      REQUIRE(j > i);  // half list: each pair once, j after i
      s.emplace(i, j);
    }
  return s;
}

PairSet reference_pairs(const ParticleStore& p, const Domain& d, double skin) {
  const auto v = brute_force_pairs(p, d, skin);
  return PairSet(v.begin(), v.end());
}

// n random polydisperse particles (radii in [r_min, r_max]) anywhere in the box.
ParticleStore random_particles(std::size_t n, const Domain& d, double r_min, double r_max,
                               std::uint64_t seed) {
  Rng rng(seed);
  ParticleStore p;
  for (std::size_t i = 0; i < n; ++i) {
    NewParticle q;
    for (int a = 0; a < 3; ++a) q.position[a] = rng.uniform(d.lo()[a], d.hi()[a]);
    q.radius = rng.uniform(r_min, r_max);
    q.density = 1000.0;
    p.add(q);
  }
  return p;
}

}  // namespace

TEST_CASE("neighbour list equals brute force for random polydisperse periodic sets") {
  const auto periodicity = GENERATE(std::array<bool, 3>{true, true, true},
                                    std::array<bool, 3>{false, true, true},
                                    std::array<bool, 3>{false, false, false},
                                    std::array<bool, 3>{true, false, true});
  const Domain d(Vec3(-1.0, 0.0, 2.0), Vec3(9.0, 6.0, 9.0), periodicity);
  const double skin = 0.05;
  // Radii spanning a factor 5: the cell size follows the largest particle.
  const auto p = random_particles(1500, d, 0.05, 0.25, 42);
  NeighborList list(skin);
  list.build(p, d);
  const PairSet got = list_pairs(list);
  CHECK(got == reference_pairs(p, d, skin));
  CHECK(got.size() == list.pair_count());
  CHECK(got.size() > 500);  // the test is not vacuous
}

TEST_CASE("neighbour list handles particles exactly on the periodic seam") {
  const Domain d(Vec3::Zero(), Vec3(4.0, 4.0, 4.0), {true, true, true});
  ParticleStore p;
  auto add = [&](Vec3 x) {
    NewParticle q;
    q.position = x;
    q.radius = 0.2;
    q.density = 1.0;
    p.add(q);
  };
  // On the lo faces, edges and corner, and just inside hi: all mutually within reach across seams.
  add(Vec3(0.0, 0.0, 0.0));
  add(Vec3(0.0, 2.0, 2.0));
  add(Vec3(2.0, 0.0, 2.0));
  add(Vec3(std::nextafter(4.0, 0.0), 0.0, 0.0));
  add(Vec3(0.0, std::nextafter(4.0, 0.0), std::nextafter(4.0, 0.0)));
  add(Vec3(3.7, 3.8, 0.1));
  add(Vec3(0.0, 2.3, 2.0));
  const double skin = 0.1;
  NeighborList list(skin);
  list.build(p, d);
  const PairSet expected = reference_pairs(p, d, skin);
  CHECK(list_pairs(list) == expected);
  CHECK(expected.size() >= 5);
}

TEST_CASE("neighbour list in boxes only one to three cells wide") {
  // Cell edge = 2 r_max + skin = 1.0; periodic lengths of 2.0–3.5 give 2 or 3 cells and the open
  // axis 0.9 gives a single cell: the 27-cell stencil must not count a neighbour cell twice.
  const double length = GENERATE(2.0, 2.5, 3.0, 3.5);
  const Domain d(Vec3::Zero(), Vec3(length, length, 0.9), {true, true, false});
  const auto p = random_particles(300, d, 0.2, 0.45, 7);
  NeighborList list(0.1);
  list.build(p, d);
  CHECK(list_pairs(list) == reference_pairs(p, d, 0.1));
}

TEST_CASE("neighbour list rebuilds exactly when a particle has moved more than half the skin") {
  const Domain d(Vec3::Zero(), Vec3(10.0, 10.0, 10.0), {true, true, true});
  auto p = random_particles(500, d, 0.2, 0.3, 3);
  const double skin = 0.2;
  NeighborList list(skin);
  CHECK(list.update(p, d));  // first call builds
  CHECK_FALSE(list.update(p, d));
  p.position()[17][0] += 0.49 * skin;  // less than skin/2: still valid
  CHECK_FALSE(list.update(p, d));
  p.position()[17][0] += 0.02 * skin;  // now 0.51 skin
  CHECK(list.update(p, d));
  CHECK(list_pairs(list) == reference_pairs(p, d, skin));
  // Jiggle everything by up to 0.14 per axis: with 500 particles some move more than skin/2 = 0.1.
  Rng rng(5);
  for (auto& x : p.position())
    for (int a = 0; a < 3; ++a) x[a] += rng.uniform(-0.14, 0.14);
  CHECK(list.stale(p, d));
  // Adding a particle changes the layout: stale regardless of motion.
  list.build(p, d);
  NewParticle q;
  q.position = Vec3(5, 5, 5);
  q.radius = 0.25;
  q.density = 1.0;
  p.add(q);
  CHECK(list.stale(p, d));
}

TEST_CASE("a valid list contains every touching pair until it is stale") {
  const Domain d(Vec3::Zero(), Vec3(6.0, 6.0, 6.0), {true, true, true});
  auto p = random_particles(800, d, 0.15, 0.3, 11);
  const double skin = 0.1;
  NeighborList list(skin);
  list.build(p, d);
  Rng rng(9);
  // Random walk in steps small enough that no particle passes skin/2 before the check.
  for (int step = 0; step < 30; ++step) {
    for (auto& x : p.position())
      for (int a = 0; a < 3; ++a) x[a] += rng.uniform(-0.003, 0.003);
    if (list.update(p, d)) continue;
    const PairSet in_list = list_pairs(list);
    for (auto [i, j] : brute_force_pairs(p, d, 0.0))  // pairs in contact now
      REQUIRE(in_list.count({i, j}) == 1);
  }
}

TEST_CASE("neighbour list refuses a periodic box smaller than two neighbour cells") {
  const Domain d(Vec3::Zero(), Vec3(1.5, 10.0, 10.0), {true, true, true});
  ParticleStore p;
  NewParticle q;
  q.position = Vec3(0.5, 5, 5);
  q.radius = 0.4;  // cell edge 2·0.4 + 0.1 = 0.9 > 1.5/2
  q.density = 1.0;
  p.add(q);
  NeighborList list(0.1);
  CHECK_THROWS_WITH(list.build(p, d), Catch::Contains("periodic length along x") &&
                                           Catch::Contains("1.5") &&
                                           Catch::Contains("two neighbour cells"));
}

TEST_CASE("neighbour list is identical for one and two threads") {
  // 8 000 particles: above the size (4 096) from which the build runs in parallel.
  const Domain d(Vec3::Zero(), Vec3(24.0, 24.0, 24.0), {true, false, true});
  const auto p = random_particles(8000, d, 0.3, 0.5, 8);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  NeighborList serial(0.1);
  serial.build(p, d);
  omp_set_num_threads(2);
  NeighborList parallel(0.1);
  parallel.build(p, d);
  omp_set_num_threads(threads);
  CHECK(std::equal(serial.offsets().begin(), serial.offsets().end(), parallel.offsets().begin(),
                   parallel.offsets().end()));
  CHECK(std::equal(serial.neighbors().begin(), serial.neighbors().end(),
                   parallel.neighbors().begin(), parallel.neighbors().end()));
  CHECK(list_pairs(parallel) == reference_pairs(p, d, 0.1));
}

TEST_CASE("neighbour list pairs are the same after re-sorting the store") {
  const Domain d(Vec3::Zero(), Vec3(8.0, 8.0, 8.0), {true, true, true});
  auto p = random_particles(3000, d, 0.1, 0.2, 21);
  NeighborList list(0.05);
  list.build(p, d);
  const PairSet ref = list_pairs(list);
  // Re-sort by cell: the pairs, mapped through ids, are the same set.
  auto ids_of = [](const ParticleStore& s, const PairSet& pairs) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> out;
    for (auto [i, j] : pairs)
      out.emplace(std::min(s.id()[i], s.id()[j]), std::max(s.id()[i], s.id()[j]));
    return out;
  };
  const auto ref_ids = ids_of(p, ref);
  std::vector<std::uint32_t> order(list.cell_order().begin(), list.cell_order().end());
  p.permute(order);
  list.build(p, d);
  CHECK(ids_of(p, list_pairs(list)) == ref_ids);
}
