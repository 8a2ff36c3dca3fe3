// Voronoi local volume fraction: exact packing fractions of the cubic lattices, space tiled by the
// cells of random polydisperse sets, cells bounded by walls and fibers, and the histogram.
#include <cmath>
#include <numeric>

#include <catch2/catch.hpp>
#include <clog/analysis.hpp>
#include <clog/core/error.hpp>
#include <clog/core/rng.hpp>

using namespace clog;
using namespace clog::analysis;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double pi = 3.14159265358979323846;


}  // namespace

TEST_CASE("cubic lattices give their packing fraction for every particle") {
  // Touching spheres: SC r = a/2 (π/6), BCC r = √3 a/4 (√3π/8), FCC r = a/(2√2) (π/(3√2)). Exact
  // geometry; tolerance 1e-9 is voro++'s round-off on cell volumes. Shifted by a/4 so that no
  // particle sits exactly on the box faces.
  const double a = 2e-6;
  const int n = 4;
  const Domain box(Vec3::Zero(), Vec3::Constant(n * a), {true, true, true});
  struct Case {
    const char* name;
    std::vector<Vec3> basis;
    double radius, phi;
  };
  const Case cases[] = {
      {"SC", {Vec3(0.25, 0.25, 0.25)}, a / 2, pi / 6},
      {"BCC", {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.75)}, std::sqrt(3.0) * a / 4,
       std::sqrt(3.0) * pi / 8},
      {"FCC",
       {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.25), Vec3(0.75, 0.25, 0.75),
        Vec3(0.25, 0.75, 0.75)},
       a / (2 * std::sqrt(2.0)), pi / (3 * std::sqrt(2.0))},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    std::vector<Vec3> x;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          for (const Vec3& b : c.basis) x.push_back(a * (Vec3(i, j, k) + b));
    const std::vector<double> r(x.size(), c.radius);
    const auto phi = local_volume_fraction(box, x, r);
    REQUIRE(phi.size() == x.size());
    double worst = 0.0;
    for (double p : phi) worst = std::max(worst, std::abs(p / c.phi - 1.0));
    CHECK(worst < 1e-9);
    const auto h = volume_fraction_histogram(phi);
    CHECK(h.mean == Approx(c.phi).epsilon(1e-9));
  }
}

TEST_CASE("cells on a deposit's free surface are the ones that reach the box") {
  // A slab of 4 simple-cubic layers (spacing a, r = a/4) in x from 2a to 5a, in a box open in x
  // from 0 to 8a and periodic in y, z: the two outer layers own the gas out to the x faces
  // (reaches_box), the two inner ones are interior, each cell an a-cube (W = a³, exact geometry;
  // 1e-9 is voro++'s round-off).
  const double a = 2e-6;
  std::vector<Vec3> x;
  for (int i = 2; i <= 5; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) x.push_back(a * Vec3(i + 0.5, j + 0.5, k + 0.5));
  const std::vector<double> r(x.size(), a / 4);
  const Domain open_x(Vec3::Zero(), Vec3(8 * a, 4 * a, 4 * a), {false, true, true});
  const VoronoiCells cells = voronoi_cells(open_x, x, r);
  REQUIRE(cells.volume.size() == x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool outer_layer = x[i][0] < 3 * a || x[i][0] > 5 * a;
    CHECK(bool(cells.reaches_box[i]) == outer_layer);
    if (!outer_layer) CHECK(cells.volume[i] == Approx(a * a * a).epsilon(1e-9));
  }
  // Periodic in x too, with a fiber in the gap between the slab and its image: the fiber's cut
  // planes (they take space from the outer cells: the cells sum to less than the box minus the
  // fiber) are not box faces, so no cell reaches the box.
  const Domain periodic(Vec3::Zero(), Vec3(8 * a, 4 * a, 4 * a), {true, true, true});
  VoronoiOptions o;
  o.fibers.push_back({Vec3(7.5 * a, 2 * a, 0.0), Vec3(0, 0, 1), 0.25 * a});
  const VoronoiCells cut = voronoi_cells(periodic, x, r, o);
  double total = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(cut.reaches_box[i] == 0);
    total += cut.volume[i];
  }
  CHECK(total < 0.99 * (periodic.volume() - pi * 0.0625 * a * a * 4 * a));
}

TEST_CASE("radical cells of a random polydisperse periodic set tile the box") {
  // Power cells partition space: Σ W_i = box volume to round-off (1e-10 relative), in periodic
  // and in bounded (walled) boxes alike. For disjoint spheres each sphere lies inside its own power
  // cell, so W_i >= V_p,i, i.e. 0 < φ_L <= 1 for every particle (random sequential addition of
  // radii 0.3–1.2 μm, no overlaps; minimum-image distances, so also disjoint across the seams).
  Rng rng(7);
  const Vec3 L(30e-6, 20e-6, 25e-6);
  const Domain periodic_box(Vec3::Zero(), L, {true, true, true});
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int attempt = 0; attempt < 20000 && x.size() < 2000; ++attempt) {
    const Vec3 c(rng.uniform(0, L[0]), rng.uniform(0, L[1]), rng.uniform(0, L[2]));
    const double rc = rng.uniform(0.3e-6, 1.2e-6);
    bool free = true;
    for (std::size_t j = 0; j < x.size() && free; ++j)
      free = periodic_box.displacement(c, x[j]).norm() > rc + r[j];
    if (free) x.push_back(c), r.push_back(rc);
  }
  REQUIRE(x.size() > 1000);
  for (std::array<bool, 3> periodic : {std::array{true, true, true}, std::array{false, true, true},
                                       std::array{false, false, false}}) {
    const Domain box(Vec3::Zero(), L, periodic);
    const auto w = voronoi_cell_volumes(box, x, r);
    const double sum = std::accumulate(w.begin(), w.end(), 0.0);
    CHECK(sum == Approx(box.volume()).epsilon(1e-10));
    const auto phi = local_volume_fraction(box, x, r);
    CHECK(*std::min_element(phi.begin(), phi.end()) > 0.0);
    CHECK(*std::max_element(phi.begin(), phi.end()) <= 1.0 + 1e-12);
  }
}

TEST_CASE("a fiber bounds the cells that meet it") {
  // Two particles facing each other across a fiber of radius R along z, in a box periodic in y and
  // z and walled in x: each cell is its half of the box (split by the bisector x = x_c, which is
  // also the plane through the axis) minus the half fiber, so W_1 + W_2 = V_box − π R² L_z. The
  // fiber part is measured by the midpoint rule on 48³ points: the error is ~ (surface cells) /
  // (all cells) ~ 1/48 of the subtracted volume (0.2% of W here); tolerance 0.5%.
  const double rp = 1e-6, R = 10 * rp;
  const Vec3 L(60 * rp, 30 * rp, 8 * rp);
  const Domain box(Vec3::Zero(), L, {false, true, true});
  const Vec3 c(30 * rp, 15 * rp, 4 * rp);
  const std::vector<Vec3> x{c - Vec3(R + rp, 0, 0), c + Vec3(R + rp, 0, 0)};
  const std::vector<double> r{rp, rp};
  VoronoiOptions o;
  o.fibers.push_back({c, Vec3(0, 0, 1), R});
  o.fiber_quadrature = 48;
  const auto w = voronoi_cell_volumes(box, x, r, o);
  const double expected_each = 0.5 * (box.volume() - pi * R * R * L[2]);
  CHECK(w[0] == Approx(expected_each).epsilon(5e-3));
  CHECK(w[1] == Approx(expected_each).epsilon(5e-3));

  // A particle alone owns only its side of the fiber: half the box minus half the fiber.
  const auto w1 = voronoi_cell_volumes(box, std::span(x).first(1), std::span(r).first(1), o);
  CHECK(w1[0] == Approx(expected_each).epsilon(5e-3));

  // The fiber's periodic image in y is seen too: with the axis on the seam y = 0 the same holds.
  VoronoiOptions seam;
  seam.fibers.push_back({Vec3(c[0], 0.0, 0.0), Vec3(0, 0, 1), R});
  seam.fiber_quadrature = 48;
  std::vector<Vec3> xs{Vec3(c[0] - R - rp, 0.5 * rp, c[2]), Vec3(c[0] + R + rp, L[1] - 0.5 * rp, c[2])};
  const auto ws = voronoi_cell_volumes(box, xs, r, seam);
  CHECK(ws[0] + ws[1] == Approx(box.volume() - pi * R * R * L[2]).epsilon(5e-3));
}

TEST_CASE("voronoi input errors name the parameter") {
  const Domain box(Vec3::Zero(), Vec3::Constant(1e-5), {false, true, true});
  const std::vector<Vec3> x{Vec3(5e-6, 5e-6, 5e-6)};
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, x, std::vector<double>{-1e-6}),
                    Catch::Contains("radius = -1e-06"));
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, std::vector<Vec3>{Vec3(2e-5, 5e-6, 5e-6)},
                                         std::vector<double>{1e-6}),
                    Catch::Contains("outside the box"));
  VoronoiOptions o;
  o.fibers.push_back({Vec3(5e-6, 5e-6, 0), Vec3(0, 0, 1), 2e-6});
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, x, std::vector<double>{1e-6}, o),
                    Catch::Contains("inside a fiber"));
  CHECK_THROWS_WITH(volume_fraction_histogram(std::vector<double>{0.5}, 0.0),
                    Catch::Contains("bin_width = 0"));
  // Issue 15, item 8: coincident centres gave phi_local = inf, a NaN fiber all-inf output, and a
  // sphere larger than the box phi = 16.4, all without a word.
  const std::vector<Vec3> twins{Vec3(2e-6, 5e-6, 5e-6), Vec3(7e-6, 5e-6, 5e-6), Vec3(2e-6, 5e-6, 5e-6)};
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, twins, std::vector<double>(3, 1e-6)),
                    Catch::Contains("particles 0 and 2 have the same centre"));
  VoronoiOptions nan_fiber;
  nan_fiber.fibers.push_back({Vec3(std::nan(""), 0, 0), Vec3(0, 0, 1), 1e-6});
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, x, std::vector<double>{1e-6}, nan_fiber),
                    Catch::Contains("fiber axis_point"));
  CHECK_THROWS_WITH(voronoi_cell_volumes(box, x, std::vector<double>{6e-6}),
                    Catch::Contains("particle 0 has radius 6e-06 m") && Catch::Contains("shortest edge"));
  CHECK_NOTHROW(voronoi_cell_volumes(box, x, std::vector<double>{5e-6}));  // a diameter of one edge is valid
}

TEST_CASE("the histogram counts bins of 0.1 and the mean") {
  const std::vector<double> phi{0.05, 0.15, 0.16, 0.55, 0.99, 1.2};
  const auto h = volume_fraction_histogram(phi);
  REQUIRE(h.counts.size() == 10);
  CHECK(h.counts[0] == 1);
  CHECK(h.counts[1] == 2);
  CHECK(h.counts[5] == 1);
  CHECK(h.counts[9] == 2);  // 0.99 and the overlapping 1.2
  CHECK(h.fraction(1) == Approx(2.0 / 6.0));
  CHECK(h.mean == Approx((0.05 + 0.15 + 0.16 + 0.55 + 0.99 + 1.2) / 6.0));
}
