// The paper's mixed periodicity (periodic y and z, open x) against an independent brute-force
// reference: direct sums over growing squares of y–z images, Richardson-extrapolated in the
// truncation radius. Charges of one sign (net charge ≠ 0, the clogging scene) and mixed signs;
// the charged-sheet limit E_x → σ/(2ε); invariance under periodic translations.
#include <cmath>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double eps = 8.85e-12;  // Table I, F/m
const double k = 1.0 / (4.0 * units::pi * eps);
// A slab of the paper's proportions, scaled down: 100 μm open along x, periods 30 μm × 40 μm
// (Y = 30 r_p, Z = 40 r_p with r_p = 1 μm).
constexpr double X = 100e-6, Ly = 30e-6, Lz = 40e-6;

struct Reference {
  std::vector<Vec3> E;
  std::vector<double> dphi;  // φ_i − φ_0
};

// Σ_j Σ_{|n_y|,|n_z| ≤ R} over the square of images, for R = 8, 16, 32, 64, 128, extrapolated
// to R → ∞ by Neville's scheme in h = 1/(R + 1/2) (the truncated sheet's field and potential
// differences converge as a power series in h: E_x of a square sheet of half-width a is
// σ/(2ε)(1 − (2/π) atan(a²/(x√(2a² + x²)))) = σ/(2ε)(1 − O(x/a))). Measured residual of the
// extrapolation ≈ 1.5e-7 (relative, from the spread between four and five levels).
Reference images(const std::vector<Vec3>& x, const std::vector<double>& q) {
  const std::size_t n = x.size();
  const int radii[] = {8, 16, 32, 64, 128};
  constexpr int levels = 5;
  std::vector<std::array<double, 4>> f[levels];  // E_x, E_y, E_z, φ per level and target
  for (int s = 0; s < levels; ++s) {
    const int R = radii[s];
    f[s].assign(n, {0, 0, 0, 0});
    for (std::size_t i = 0; i < n; ++i) {
      double e[3] = {0, 0, 0}, phi = 0;
      for (int a = -R; a <= R; ++a)
        for (int b = -R; b <= R; ++b)
          for (std::size_t j = 0; j < n; ++j) {
            if (a == 0 && b == 0 && i == j) continue;
            const Vec3 d = x[i] - x[j] - Vec3(0, a * Ly, b * Lz);
            const double inv = 1.0 / d.norm(), w = q[j] * inv * inv * inv;
            for (int c = 0; c < 3; ++c) e[c] += w * d[c];
            phi += q[j] * inv;
          }
      f[s][i] = {k * e[0], k * e[1], k * e[2], k * phi};
    }
  }
  Reference ref{std::vector<Vec3>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c) {
      double v[levels], h[levels];
      for (int s = 0; s < levels; ++s) {
        v[s] = c < 3 ? f[s][i][c] : f[s][i][3] - f[s][0][3];
        h[s] = 1.0 / (radii[s] + 0.5);
      }
      for (int lev = 1; lev < levels; ++lev)  // Neville: polynomial in h evaluated at h = 0
        for (int s = levels - 1; s >= lev; --s) v[s] = (h[s - lev] * v[s] - h[s] * v[s - 1]) / (h[s - lev] - h[s]);
      if (c < 3) ref.E[i][c] = v[levels - 1];
      else ref.dphi[i] = v[levels - 1];
    }
  return ref;
}

void check_against_images(const std::vector<Vec3>& x, const std::vector<double>& q) {
  const Reference ref = images(x, q);
  for (const bool mesh : {false, true})
    for (const double accuracy : {1e-4, 1e-6}) {
      INFO((mesh ? "slab pme" : "slab ewald") << ", requested " << accuracy);
      SlabEwald slab({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .permittivity = eps,
                      .accuracy = accuracy, .mesh = mesh});
      std::vector<Vec3> E(x.size());
      std::vector<double> phi(x.size()), dphi(x.size());
      slab.compute({x, q, {}}, E, phi);
      for (std::size_t i = 0; i < x.size(); ++i) dphi[i] = phi[i] - phi[0];
      // Requested accuracy, plus the reference's own extrapolation residual (≈ 1.5e-7).
      CHECK(testing::relative_l2_error(E, ref.E) <= accuracy + 3e-7);
      CHECK(testing::relative_l2_error(dphi, ref.dphi) <= accuracy + 3e-7);
    }
}

// n charges uniform in the box X × Ly × Lz, charges uniform in [q_lo, q_hi] (seeded).
std::pair<std::vector<Vec3>, std::vector<double>> random_in_box(int n, double q_lo, double q_hi, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3> x;
  std::vector<double> q;
  for (int i = 0; i < n; ++i) {
    x.emplace_back(rng.uniform(0, X), rng.uniform(0, Ly), rng.uniform(0, Lz));
    q.push_back(rng.uniform(q_lo, q_hi));
  }
  return {x, q};
}

}  // namespace

TEST_CASE("periodic yz, open x: charges of one sign against the brute-force image sums") {
  const auto [x, q] = random_in_box(20, 0.5e-15, 1.5e-15, 5);
  check_against_images(x, q);
}

TEST_CASE("periodic yz, open x: mixed signs against the brute-force image sums") {
  const auto [x, q] = random_in_box(20, -1e-15, 1e-15, 6);
  check_against_images(x, q);
}

TEST_CASE("periodic yz, open x: the field of a charged sheet far away is σ/(2ε)") {
  // One charge per periodic cell at x = 0 and a neutral probe at x = X = 3.3 L_y: the sheet's
  // in-plane structure decays as e^{−2π X / L_z} ≈ 1e-7, so E_x = σ/(2ε) to that level
  // (Gauss's law, no background: the net charge is physical here).
  const std::vector<Vec3> x{Vec3(0, 1e-5, 2e-5), Vec3(X, 2.5e-5, 0.5e-5)};
  const std::vector<double> q{1e-15, 0.0};
  std::vector<Vec3> E(2);
  std::vector<double> phi(2);
  SlabEwald({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .permittivity = eps, .accuracy = 1e-8, .mesh = false})
      .compute({x, q, {}}, E, phi);
  const double sigma = q[0] / (Ly * Lz);
  CHECK(E[1][0] == Approx(sigma / (2 * eps)).epsilon(1e-6));
  CHECK(std::abs(E[1][1]) < 1e-6 * sigma / (2 * eps));
  CHECK(std::abs(E[1][2]) < 1e-6 * sigma / (2 * eps));
}

TEST_CASE("periodic yz, open x: invariant under translations along y and z") {
  Rng rng(8);
  std::vector<Vec3> x, shifted;
  std::vector<double> q;
  for (int i = 0; i < 200; ++i) {
    x.emplace_back(rng.uniform(0, X), rng.uniform(0, Ly), rng.uniform(0, Lz));
    shifted.push_back(x.back() + Vec3(0, 0.37 * Ly, -1.61 * Lz));  // crosses the periodic seams
    q.push_back(rng.uniform(0.5e-15, 1.5e-15));
  }
  SlabEwald slab({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .permittivity = eps, .accuracy = 1e-6});
  std::vector<Vec3> E(x.size()), E_shifted(x.size());
  slab.compute({x, q, {}}, E, {});
  slab.compute({shifted, q, {}}, E_shifted, {});
  CHECK(testing::relative_l2_error(E_shifted, E) <= 1e-6);  // PME's grid moves: within its accuracy
}

// The finest request every method takes (min_accuracy = 1e-12) is accepted by the slab too (its
// inner Ewald once got a third of it, 3.3e-13, and refused), and it is met: classic slab Ewald at
// 1e-12 against slab PME at 1e-12, two independent 3D solvers, within 1e-11.
TEST_CASE("periodic yz, open x: the finest request, 1e-12, is accepted and met") {
  const auto [x, q] = random_in_box(30, -1e-15, 1e-15, 9);
  std::vector<Vec3> E_ewald(x.size()), E_pme(x.size());
  SlabEwald({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .permittivity = eps, .accuracy = min_accuracy})
      .compute({x, q, {}}, E_ewald, {});
  SlabEwald({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .permittivity = eps, .accuracy = min_accuracy,
             .mesh = true})
      .compute({x, q, {}}, E_pme, {});
  CHECK(testing::relative_l2_error(E_pme, E_ewald) <= 1e-11);
}

TEST_CASE("periodic yz, open x: bad input is refused with the parameter's name") {
  CHECK_THROWS_WITH(SlabEwald({.x_min = 1, .x_max = 0, .period_y = Ly, .period_z = Lz}), Catch::Contains("x_max"));
  CHECK_THROWS_WITH(SlabEwald({.x_min = 0, .x_max = X, .period_y = 0, .period_z = Lz}), Catch::Contains("period_y"));
  CHECK_THROWS_WITH(SlabEwald({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz, .accuracy = 1}), Catch::Contains("accuracy"));
  SlabEwald slab({.x_min = 0, .x_max = X, .period_y = Ly, .period_z = Lz});
  const std::vector<Vec3> x{Vec3(2 * X, 0, 0)};
  const std::vector<double> q{1e-15};
  std::vector<Vec3> E(1);
  CHECK_THROWS_WITH(slab.compute({x, q, {}}, E, {}), Catch::Contains("outside"));
}
