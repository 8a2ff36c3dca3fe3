// The fast multipole method against the exact direct sum: accuracy held at the requested level on
// uniform, clustered and surface charge distributions, two charges to round-off, Newton's third
// law, the hard cases (line, plane, tiny cluster, coincident charges), tree reuse, bad input.
#include <cmath>
#include <vector>

#include <omp.h>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double eps = 8.85e-12;  // Table I, F/m

struct Charges {
  std::vector<Vec3> x;
  std::vector<double> q, r;
};

// Uniform in a cube of 100 μm.
Charges uniform(std::size_t n, Rng& rng) {
  Charges c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.emplace_back(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), rng.uniform(0, 1e-4));
    c.q.push_back(rng.uniform(-1e-15, 2e-15));
  }
  return c;
}

// Plummer sphere of scale 10 μm (Aarseth, Hénon & Wielen 1974: r = a (u^{−2/3} − 1)^{−1/2}),
// cut at 100 a: strongly clustered, densities over 1e6 : 1.
Charges plummer(std::size_t n, Rng& rng) {
  Charges c;
  while (c.x.size() < n) {
    const double r = 1e-5 / std::sqrt(std::pow(rng.uniform(1e-9, 1.0), -2.0 / 3.0) - 1.0);
    if (r > 1e-3) continue;
    const double cos_t = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * units::pi);
    const double sin_t = std::sqrt(1 - cos_t * cos_t);
    c.x.emplace_back(r * sin_t * std::cos(phi), r * sin_t * std::sin(phi), r * cos_t);
    c.q.push_back(rng.uniform(0.5e-15, 1.5e-15));  // one sign, as in the clogging scene
  }
  return c;
}

// A dense cake on a fiber: charges on a cylinder of radius 10 μm (the paper's r_f), axis z,
// length 40 μm, all of one sign, mostly in a 60° sector facing the flow.
Charges cylinder_surface(std::size_t n, Rng& rng) {
  Charges c;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = i % 4 ? rng.uniform(-0.5, 0.5) : rng.uniform(0, 2 * units::pi);
    const double rho = 1e-5 + rng.uniform(0, 2e-7);
    c.x.emplace_back(-rho * std::cos(a), rho * std::sin(a), rng.uniform(0, 4e-5));
    c.q.push_back(rng.uniform(0.5e-15, 1.5e-15));
  }
  return c;
}

struct Result {
  double field_error, potential_error;
  std::vector<Vec3> E;
};

Result fmm_against_direct(const Charges& c, const FmmParams& params) {
  const std::size_t n = c.x.size();
  std::vector<Vec3> E_ref(n), E(n);
  std::vector<double> phi_ref(n), phi(n);
  DirectSum(params.permittivity).compute({c.x, c.q, c.r}, E_ref, phi_ref);
  FastMultipole fmm(params);
  fmm.compute({c.x, c.q, c.r}, E, phi);
  for (std::size_t i = 0; i < n; ++i) REQUIRE((E[i].allFinite() && std::isfinite(phi[i])));
  return {testing::relative_l2_error(E, E_ref), testing::relative_l2_error(phi, phi_ref), E};
}

// Charges on a plane (z = 20 μm) in a 100 μm square: the near field carries most of |E|.
Charges plane(std::size_t n, bool mixed, Rng& rng) {
  Charges c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.emplace_back(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), 2e-5);
    c.q.push_back(mixed ? rng.uniform(-1e-15, 1e-15) : rng.uniform(0.5e-15, 1.5e-15));
  }
  return c;
}

// The same set with charges of both signs, uniform in [−1, 1] fC.
Charges mixed_signs(Charges c, Rng& rng) {
  for (double& q : c.q) q = rng.uniform(-1e-15, 1e-15);
  return c;
}

}  // namespace

// Requested 1e-3, 1e-6, 1e-9 with the default leaf size, and 1e-3, 1e-6 in a deep tree (leaf
// size 24: many more M2L, L2L levels); 2500 charges.
void check_accuracy(const Charges& c) {
  for (const double accuracy : {1e-3, 1e-6, 1e-9})
    for (const int leaf : {0, 24}) {
      if (leaf && accuracy < 1e-6) continue;  // order 29 in a deep tree: slow, nothing new
      INFO("requested " << accuracy << ", leaf size " << leaf);
      const Result r = fmm_against_direct(c, {.permittivity = eps, .accuracy = accuracy, .leaf_size = leaf});
      // The requirement of issue 4: relative L2 field error at or below the request.
      CHECK(r.field_error <= accuracy);
      CHECK(r.potential_error <= accuracy);
      // Newton's third law: the forces q_i E_i sum to zero for the exact field; the FMM's field
      // errors may break it only at the level of the requested accuracy.
      Vec3 total = Vec3::Zero();
      double scale = 0.0;
      for (std::size_t i = 0; i < c.q.size(); ++i) {
        total += c.q[i] * r.E[i];
        scale += std::abs(c.q[i]) * r.E[i].norm();
      }
      CHECK(total.norm() <= accuracy * scale);
    }
}

TEST_CASE("FMM meets the requested accuracy on uniform charges") {
  Rng rng(42);
  check_accuracy(uniform(2500, rng));
}

TEST_CASE("FMM meets the requested accuracy on a Plummer cluster") {
  Rng rng(43);
  check_accuracy(plummer(2500, rng));
}

TEST_CASE("FMM meets the requested accuracy on a charged cake on a fiber surface") {
  Rng rng(44);
  check_accuracy(cylinder_surface(2500, rng));
}

// Issue 14: with the order from the error control, the achieved relative L2 error (the larger of
// field and potential) lies between 0.01 × and 1 × the request for every request from 1e-3 to
// 1e-10, on 3-D uniform, Plummer and cake sets and on a plane, with charges of one sign and of
// both; 10 000 charges (measured: 0.029 … 0.85 × the request at 5000 and 20 000 charges). The
// sampled estimate it reports is within a factor 3 of the achieved error (measured 0.48 … 1.2 at
// 5000 and 20 000 charges).
TEST_CASE("FMM error control: the achieved error lies between 0.01 and 1 times the request") {
  Rng rng(45);
  const std::size_t n = 10000;
  const Charges like[] = {uniform(n, rng), plummer(n, rng), cylinder_surface(n, rng), plane(n, false, rng)};
  const char* names[] = {"uniform", "plummer", "cake on a fiber", "plane"};
  for (int set = 0; set < 4; ++set)
    for (const bool mixed : {false, true}) {
      const Charges c = mixed ? mixed_signs(like[set], rng) : like[set];
      std::vector<Vec3> E_ref(n), E(n);
      std::vector<double> phi_ref(n), phi(n);
      DirectSum(eps).compute({c.x, c.q, {}}, E_ref, phi_ref);
      for (const double accuracy : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
        INFO(names[set] << (mixed ? ", mixed signs" : ", one sign") << ", requested " << accuracy);
        FastMultipole fmm({.permittivity = eps, .accuracy = accuracy});
        fmm.compute({c.x, c.q, {}}, E, phi);
        const double achieved =
            std::max(testing::relative_l2_error(E, E_ref), testing::relative_l2_error(phi, phi_ref));
        INFO("order " << fmm.order() << ", achieved " << achieved << ", estimated " << fmm.stats().estimated_error);
        CHECK(achieved <= accuracy);
        CHECK(achieved >= 0.01 * accuracy);
        CHECK(fmm.stats().estimated_error == Approx(achieved).epsilon(0).margin(2 * achieved));  // ≤ 3×
        CHECK(fmm.stats().estimated_error >= achieved / 3);
      }
    }
}

// A second call on a similar set starts from the first call's (order, error): one far-field
// pass, the error still in the window; without a potential the control holds the field alone.
TEST_CASE("FMM error control: repeated calls take one pass; field only") {
  Rng rng(46);
  const std::size_t n = 10000;
  const Charges c = mixed_signs(uniform(n, rng), rng);
  std::vector<Vec3> E_ref(n), E(n);
  std::vector<double> phi_ref(n), phi(n);
  DirectSum(eps).compute({c.x, c.q, {}}, E_ref, phi_ref);
  for (const double accuracy : {1e-4, 1e-7}) {
    INFO("requested " << accuracy);
    FastMultipole fmm({.permittivity = eps, .accuracy = accuracy});
    fmm.compute({c.x, c.q, {}}, E, phi);
    fmm.compute({c.x, c.q, {}}, E, phi);
    CHECK(fmm.stats().far_passes == 1);
    const double achieved = std::max(testing::relative_l2_error(E, E_ref), testing::relative_l2_error(phi, phi_ref));
    CHECK(achieved <= accuracy);
    CHECK(achieved >= 0.01 * accuracy);
    FastMultipole field_only({.permittivity = eps, .accuracy = accuracy});
    field_only.compute({c.x, c.q, {}}, E, {});
    const double field_error = testing::relative_l2_error(E, E_ref);
    CHECK(field_error <= accuracy);
    CHECK(field_error >= 0.01 * accuracy);
  }
}

// The a-priori rule (error_samples = 0) keeps the bound's margin: at or below the request.
TEST_CASE("FMM without error control: the a-priori rule meets the request") {
  Rng rng(47);
  const Charges c = plummer(5000, rng);
  for (const double accuracy : {1e-3, 1e-6}) {
    const Result r = fmm_against_direct(c, {.permittivity = eps, .accuracy = accuracy, .error_samples = 0});
    CHECK(r.field_error <= accuracy);
    CHECK(r.potential_error <= accuracy);
  }
}

TEST_CASE("FMM: two charges are Coulomb's law to round-off") {
  const Charges c{{Vec3(0, 0, 0), Vec3(3e-6, -4e-6, 12e-6)}, {2e-15, -5e-15}, {}};
  std::vector<Vec3> E(2);
  std::vector<double> phi(2);
  FastMultipole({.permittivity = eps, .accuracy = 1e-3}).compute({c.x, c.q, {}}, E, phi);
  const double k = 1.0 / (4.0 * units::pi * eps);
  const Vec3 r = c.x[0] - c.x[1];
  const double d = r.norm();  // 13 μm
  for (int a = 0; a < 3; ++a) {
    CHECK(E[0][a] == Approx(k * c.q[1] * r[a] / (d * d * d)).epsilon(1e-14));  // round-off
    CHECK(E[1][a] == Approx(-k * c.q[0] * r[a] / (d * d * d)).epsilon(1e-14));
  }
  CHECK(phi[0] == Approx(k * c.q[1] / d).epsilon(1e-14));
}

TEST_CASE("FMM: the expansions alone (leaf size 1) reproduce far pairs to the accuracy") {
  // Leaf size 1 makes almost every interaction go through P2M, M2M, M2L, L2L and L2P.
  Rng rng(3);
  const Charges c = uniform(300, rng);
  for (const double accuracy : {1e-4, 1e-8}) {
    const Result r = fmm_against_direct(c, {.permittivity = eps, .accuracy = accuracy, .leaf_size = 1});
    CHECK(r.field_error <= accuracy);
    CHECK(r.potential_error <= accuracy);
  }
}

TEST_CASE("FMM hard cases: line, plane, coincident charges") {
  Rng rng(11);
  Charges line, plane;
  for (int i = 0; i < 3000; ++i) {
    line.x.emplace_back(rng.uniform(0, 1e-4), 5e-5, 5e-5);
    plane.x.emplace_back(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), 5e-5);
    line.q.push_back(rng.uniform(0.5e-15, 1.5e-15));  // one sign, as on the cake
    plane.q.push_back(rng.uniform(0.5e-15, 1.5e-15));
  }
  // On a line the nearest neighbours carry nearly all of |E|: the field error is ≤ 1e-13 even at
  // the pilot's order, so only the upper bound is asked of it (the plane's window is tested above).
  for (const double accuracy : {1e-3, 1e-6, 1e-9}) {
    CHECK(fmm_against_direct(line, {.permittivity = eps, .accuracy = accuracy}).field_error <= accuracy);
    CHECK(fmm_against_direct(plane, {.permittivity = eps, .accuracy = accuracy}).field_error <= accuracy);
  }
  // 400 charges at one point (octree refinement stops at 2^-40 of the root) plus a cloud; with
  // radii the coincident spheres act as uniformly charged spheres (DirectSum's treatment).
  Charges pile = uniform(1000, rng);
  for (int i = 0; i < 400; ++i) pile.x.emplace_back(3e-5, 3e-5, 3e-5), pile.q.push_back(1e-15);
  const Result points = fmm_against_direct(pile, {.permittivity = eps, .accuracy = 1e-6});
  CHECK(points.field_error <= 1e-6);
  pile.r.assign(pile.x.size(), 1e-6);
  const Result spheres = fmm_against_direct(pile, {.permittivity = eps, .accuracy = 1e-6});
  CHECK(spheres.field_error <= 1e-6);
  CHECK(spheres.potential_error <= 1e-6);
}

TEST_CASE("FMM hard case: 1e5 charges in a cluster 1000 times smaller than the box") {
  // 1e5 charges in a cube of 100 nm, plus 100 charges spread over a box of 100 μm; the direct
  // reference on a sample of 400 targets in the cluster and all the outer ones.
  Rng rng(7);
  Charges c;
  for (int i = 0; i < 100000; ++i) {
    c.x.emplace_back(5e-5 + rng.uniform(0, 1e-7), 5e-5 + rng.uniform(0, 1e-7), 5e-5 + rng.uniform(0, 1e-7));
    c.q.push_back(rng.uniform(-1e-15, 1e-15));
  }
  for (int i = 0; i < 100; ++i) {
    c.x.emplace_back(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), rng.uniform(0, 1e-4));
    c.q.push_back(rng.uniform(-1e-15, 1e-15));
  }
  const std::size_t n = c.x.size();
  std::vector<Vec3> E(n);
  std::vector<double> phi(n);
  const double accuracy = 1e-6;
  FastMultipole({.permittivity = eps, .accuracy = accuracy}).compute({c.x, c.q, {}}, E, phi);
  const double k = 1.0 / (4.0 * units::pi * eps);
  std::vector<Vec3> sample_E, sample_ref;
  for (std::size_t i = 0; i < n; i += (i < 100000 ? 250 : 1)) {
    Vec3 e = Vec3::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3 d = c.x[i] - c.x[j];
      const double r2 = d.squaredNorm();
      if (j != i && r2 > 0) e += c.q[j] / (r2 * std::sqrt(r2)) * d;
    }
    REQUIRE(E[i].allFinite());
    sample_E.push_back(E[i]);
    sample_ref.push_back(k * e);
  }
  CHECK(testing::relative_l2_error(sample_E, sample_ref) <= accuracy);
}

TEST_CASE("FMM hard case: a cluster 1e-9 of the box (cells at depth 30) stays finite and accurate") {
  // 3000 charges in a cube of 0.1 pm inside 3000 spread over 100 μm: the tree is refined to
  // cells 1e-9 of the root, where expansions in absolute lengths under- and overflow at order
  // 30 (M_n ~ h^n, I_n ~ n!/d^{n+1}); each cell's expansions are kept in its own unit.
  Rng rng(8);
  Charges c;
  for (int i = 0; i < 3000; ++i) {
    c.x.emplace_back(rng.uniform(0, 1e-4), rng.uniform(0, 1e-4), rng.uniform(0, 1e-4));
    c.q.push_back(rng.uniform(-1e-15, 1e-15));
  }
  for (int i = 0; i < 3000; ++i) {
    c.x.emplace_back(5e-5 + rng.uniform(0, 1e-13), 5e-5 + rng.uniform(0, 1e-13), 5e-5 + rng.uniform(0, 1e-13));
    c.q.push_back(rng.uniform(-1e-15, 1e-15));
  }
  for (const double accuracy : {1e-6, 1e-10}) {
    INFO("requested " << accuracy);
    const Result r = fmm_against_direct(c, {.permittivity = eps, .accuracy = accuracy, .leaf_size = 16});
    CHECK(r.field_error <= accuracy);  // issue 4: the request held (measured 4e-8, 4e-12)
    CHECK(r.potential_error <= accuracy);
  }
}

TEST_CASE("FMM tree reuse: kept within the reuse distance with the accuracy held, rebuilt beyond") {
  Rng rng(9);
  Charges c = cylinder_surface(3000, rng);
  const double accuracy = 1e-6, reuse = 2e-7;  // 0.2 μm, 1/50 of the fiber radius
  FastMultipole fmm({.permittivity = eps, .accuracy = accuracy, .reuse_distance = reuse});
  std::vector<Vec3> E(c.x.size()), E_ref(c.x.size());
  fmm.compute({c.x, c.q, {}}, E, {});
  CHECK(fmm.stats().rebuilt);
  for (auto& x : c.x) x += Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * (0.5 * reuse / std::sqrt(3.0));
  fmm.compute({c.x, c.q, {}}, E, {});
  CHECK_FALSE(fmm.stats().rebuilt);
  DirectSum(eps).compute({c.x, c.q, {}}, E_ref, {});
  CHECK(testing::relative_l2_error(E, E_ref) <= accuracy);
  c.x[17] += Vec3(2 * reuse, 0, 0);
  fmm.compute({c.x, c.q, {}}, E, {});
  CHECK(fmm.stats().rebuilt);
  DirectSum(eps).compute({c.x, c.q, {}}, E_ref, {});
  CHECK(testing::relative_l2_error(E, E_ref) <= accuracy);
}

TEST_CASE("FMM rejects bad parameters with the parameter's name") {
  CHECK_THROWS_WITH(FastMultipole({.accuracy = 0.5}), Catch::Contains("accuracy"));
  CHECK_THROWS_WITH(FastMultipole({.order = 41}), Catch::Contains("order"));
  CHECK_THROWS_WITH(FastMultipole({.opening_angle = 1.5}), Catch::Contains("opening_angle"));
  CHECK_THROWS_WITH(FastMultipole({.leaf_size = -1}), Catch::Contains("leaf_size"));
  CHECK_THROWS_WITH(FastMultipole({.error_samples = -1}), Catch::Contains("error_samples"));
  CHECK_THROWS_WITH(FastMultipole({.reuse_distance = -1}), Catch::Contains("reuse_distance"));
  CHECK_THROWS_WITH(FastMultipole({.permittivity = 0}), Catch::Contains("permittivity"));
}

TEST_CASE("FMM: one and two threads agree to round-off") {
  // Same tree, lists and expansions; only the near-field chunks and their summation order
  // differ, so the fields agree to a few ulps of the largest terms (1e-12 relative).
  Rng rng(13);
  const Charges c = plummer(5000, rng);
  std::vector<Vec3> E1(c.x.size()), E2(c.x.size());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  FastMultipole({.permittivity = eps, .accuracy = 1e-6}).compute({c.x, c.q, {}}, E1, {});
  omp_set_num_threads(2);
  FastMultipole({.permittivity = eps, .accuracy = 1e-6}).compute({c.x, c.q, {}}, E2, {});
  omp_set_num_threads(threads);
  CHECK(testing::relative_l2_error(E2, E1) <= 1e-12);
}
