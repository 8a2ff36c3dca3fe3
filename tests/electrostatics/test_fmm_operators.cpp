// The FMM's translation operators on their own (internal headers): the rotation-based M2L against
// the direct O(p⁴) contraction, and both against the exact potential and field of the source
// charges at a target near the local expansion's centre (the independent reference).
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

#include "fmm_expansions.hpp"
#include "fmm_rotation.hpp"

using namespace clog;
using namespace clog::electrostatics::detail;

namespace {

// Eight source cells of 20 charges each in a cube of half edge h_source = 0.5 about the origin,
// their multipoles about it (P2M, in the unit h_source) and, for each, a target centre at
// displacement d[w] (|d| ≥ 2.5); the targets' expansions are in the unit h_target = 0.3.
constexpr double h_source = 0.5, h_target = 0.3;
struct Sources {
  std::vector<std::vector<double>> x, y, z, q, m_re, m_im;
  double d[m2l_lanes][3];
};

Sources make_sources(int p, Rng& rng) {
  Sources s;
  const double origin[3] = {0, 0, 0};
  for (int w = 0; w < m2l_lanes; ++w) {
    std::vector<double> x(20), y(20), z(20), q(20), re(expansion_size(p), 0.0), im(expansion_size(p), 0.0);
    for (int j = 0; j < 20; ++j)
      x[j] = rng.uniform(-0.5, 0.5), y[j] = rng.uniform(-0.5, 0.5), z[j] = rng.uniform(-0.5, 0.5), q[j] = rng.uniform(-1, 1);
    p2m(x.data(), y.data(), z.data(), q.data(), 20, origin, 1.0 / h_source, p, re.data(), im.data());
    fill_negative(p, re.data(), im.data());
    s.x.push_back(x), s.y.push_back(y), s.z.push_back(z), s.q.push_back(q), s.m_re.push_back(re), s.m_im.push_back(im);
    // along +z and −z (the rotation's degenerate frames), then general directions
    const Vec3 dir = w == 0 ? Vec3(0, 0, 1) : w == 1 ? Vec3(0, 0, -1) : Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const double r = rng.uniform(2.5, 4.0);
    for (int a = 0; a < 3; ++a) s.d[w][a] = r * dir[a];
  }
  return s;
}

}  // namespace

TEST_CASE("M2L by rotation equals the direct contraction and converges to the exact field") {
  Rng rng(7);
  for (const int p : {4, 10, 17, 23, 31, 40}) {
    INFO("order " << p);
    const Sources s = make_sources(p, rng);
    const std::size_t ne = expansion_size(p);
    double ratio[m2l_lanes], d_unit[m2l_lanes][3];  // h_source / h_target, d / h_target
    for (int w = 0; w < m2l_lanes; ++w) {
      ratio[w] = h_source / h_target;
      for (int a = 0; a < 3; ++a) d_unit[w][a] = s.d[w][a] / h_target;
    }
    const double* src_re[m2l_lanes];
    const double* src_im[m2l_lanes];
    for (int w = 0; w < m2l_lanes; ++w) src_re[w] = s.m_re[w].data(), src_im[w] = s.m_im[w].data();
    for (const int count : {1, 3, m2l_lanes}) {
      // each source into its own target: compare lane by lane
      for (int w = 0; w < count; ++w) {
        std::vector<double> a_re(ne, 0.0), a_im(ne, 0.0), b_re(ne, 0.0), b_im(ne, 0.0), acc(ne * m2l_lanes, 0.0);
        m2l_batch(&src_re[w], &src_im[w], &d_unit[w], &ratio[w], 1, p, a_re.data(), a_im.data());
        m2l_rotated_batch(&src_re[w], &src_im[w], &d_unit[w], &ratio[w], 1, p, acc.data());
        m2l_rotated_finish(acc.data(), p, b_re.data(), b_im.data());
        // compared in Racah normalisation, L_n^m / sqrt((n+m)!(n−m)!), the size of each term's
        // contribution to φ (the raw coefficients of one degree span factorials: round-off of
        // the large ones would swamp the small ones in a plain norm)
        double diff = 0.0, norm = 0.0;
        for (int n = 0; n <= p; ++n)
          for (int m = -n; m <= n; ++m) {
            const std::size_t i = std::size_t(n * n + n + m);
            const double racah = std::exp(-0.5 * (std::lgamma(n + m + 1.0) + std::lgamma(n - m + 1.0)));
            if (m < 0) continue;  // b has m ≥ 0 only
            const double dr = racah * (a_re[i] - b_re[i]), di = racah * (a_im[i] - b_im[i]);
            diff += dr * dr + di * di;
            norm += racah * racah * (a_re[i] * a_re[i] + a_im[i] * a_im[i]);
          }
        // two evaluations of one linear map in double precision: round-off, measured ≤ 1e-14
        CHECK(std::sqrt(diff / norm) < 1e-12);
      }
      // all `count` sources into one target at the origin of d[0]'s frame: the local expansion,
      // shifted to a target point by L2P, against the exact sums (the bound of Greengard &
      // Rokhlin Thm 3.2, ρ^{p+1}/(1 − ρ) with ρ = (√3/2 + 0.3)/2.5 ≈ 0.47, times the margin 10)
      std::vector<double> l_re(ne, 0.0), l_im(ne, 0.0), acc(ne * m2l_lanes, 0.0);
      double d[m2l_lanes][3];
      for (int w = 0; w < count; ++w)
        for (int a = 0; a < 3; ++a) d[w][a] = d_unit[0][a];  // every source cell at the same place
      m2l_rotated_batch(src_re, src_im, d, ratio, count, p, acc.data());
      m2l_rotated_finish(acc.data(), p, l_re.data(), l_im.data());
      fill_negative(p, l_re.data(), l_im.data());
      const double target[3] = {s.d[0][0] + 0.2, s.d[0][1] - 0.1, s.d[0][2] + 0.15};
      double ex = 0, ey = 0, ez = 0, phi = 0;
      l2p(l_re.data(), l_im.data(), s.d[0], 1.0 / h_target, p, &target[0], &target[1], &target[2], 1, &ex, &ey, &ez, &phi);
      double exact_phi = 0.0;
      Vec3 exact_e = Vec3::Zero();
      for (int w = 0; w < count; ++w)
        for (int j = 0; j < 20; ++j) {
          const Vec3 r(target[0] - s.x[w][j], target[1] - s.y[w][j], target[2] - s.z[w][j]);
          exact_phi += s.q[w][j] / r.norm();
          exact_e += s.q[w][j] * r / std::pow(r.norm(), 3);
        }
      const double rho = (std::sqrt(3.0) / 2.0 + 0.3) / 2.5, bound = 10 * std::pow(rho, p + 1) / (1 - rho);
      double total_q = 0.0;
      for (int w = 0; w < count; ++w)
        for (int j = 0; j < 20; ++j) total_q += std::abs(s.q[w][j]);
      CHECK(std::abs(phi - exact_phi) <= bound * total_q / 2.5 + 1e-13 * total_q);
      CHECK((Vec3(ex, ey, ez) - exact_e).norm() <= p * bound * total_q / (2.5 * 2.5) + 1e-12 * total_q);
    }
  }
}

namespace {

/// Relative difference of two expansions' m ≥ 0 coefficients in Racah normalisation (the size of
/// each term's contribution to φ; see the M2L test above).
double racah_difference(int p, const std::vector<double>& a_re, const std::vector<double>& a_im,
                        const std::vector<double>& b_re, const std::vector<double>& b_im) {
  double diff = 0.0, norm = 0.0;
  for (int n = 0; n <= p; ++n)
    for (int m = 0; m <= n; ++m) {
      const std::size_t i = std::size_t(n * n + n + m);
      const double racah = std::exp(-0.5 * (std::lgamma(n + m + 1.0) + std::lgamma(n - m + 1.0)));
      const double dr = racah * (a_re[i] - b_re[i]), di = racah * (a_im[i] - b_im[i]);
      diff += dr * dr + di * di;
      norm += racah * racah * (a_re[i] * a_re[i] + a_im[i] * a_im[i]);
    }
  return std::sqrt(diff / norm);
}

}  // namespace

TEST_CASE("M2M and L2L by rotation equal the direct contractions") {
  // Eight children of a parent cell (the octree's shifts (±1/2, ±1/2, ±1/2), ratio 1/2) and, for
  // the degenerate frames, shifts along ±z and a general one: the rotated operators against
  // m2m/l2l of fmm_expansions.cpp, an independent O(p⁴) contraction of the addition theorem.
  // Two evaluations of one linear map in double precision: round-off (measured ≤ 1e-14).
  Rng rng(11);
  double shift[8][3];
  for (int w = 0; w < 8; ++w)
    for (int a = 0; a < 3; ++a) shift[w][a] = ((w >> a) & 1) ? 0.5 : -0.5;
  double axial[3][3] = {{0, 0, 0.5}, {0, 0, -0.5}, {0.3, -0.2, 0.4}};
  for (const int p : {3, 8, 15, 24, 40}) {
    INFO("order " << p);
    const std::size_t ne = expansion_size(p);
    auto random_expansion = [&](std::vector<double>& re, std::vector<double>& im) {
      re.assign(ne, 0.0), im.assign(ne, 0.0);
      for (int n = 0; n <= p; ++n)
        for (int m = 0; m <= n; ++m) {  // in the stored units, O(1) at every degree
          re[std::size_t(n * n + n + m)] = rng.uniform(-1, 1);
          im[std::size_t(n * n + n + m)] = m == 0 ? 0.0 : rng.uniform(-1, 1);
        }
      fill_negative(p, re.data(), im.data());
    };
    for (const auto* shifts : {&shift[0], &axial[0]}) {
      const int count = shifts == &shift[0] ? 8 : 3;
      // M2M: the children's multipoles into the parent's
      std::vector<std::vector<double>> c_re(8), c_im(8);
      const double* cr[8];
      const double* ci[8];
      for (int w = 0; w < count; ++w) random_expansion(c_re[w], c_im[w]), cr[w] = c_re[w].data(), ci[w] = c_im[w].data();
      std::vector<double> a_re(ne, 0.0), a_im(ne, 0.0), b_re(ne, 0.0), b_im(ne, 0.0);
      m2m(cr, ci, shifts, 0.5, count, p, a_re.data(), a_im.data());
      m2m_rotated(cr, ci, shifts, 0.5, count, p, b_re.data(), b_im.data());
      CHECK(racah_difference(p, a_re, a_im, b_re, b_im) < 1e-12);
      // L2L: the parent's local expansion into the children's
      std::vector<double> l_re, l_im;
      random_expansion(l_re, l_im);
      std::vector<std::vector<double>> d_re(8, std::vector<double>(ne, 0.0)), d_im = d_re, e_re = d_re, e_im = d_re;
      double* dr[8];
      double* di[8];
      double* er[8];
      double* ei[8];
      for (int w = 0; w < 8; ++w) dr[w] = d_re[w].data(), di[w] = d_im[w].data(), er[w] = e_re[w].data(), ei[w] = e_im[w].data();
      l2l(l_re.data(), l_im.data(), shifts, 0.5, count, p, dr, di);
      l2l_rotated(l_re.data(), l_im.data(), shifts, 0.5, count, p, er, ei);
      for (int w = 0; w < count; ++w) {
        INFO("child " << w);
        CHECK(racah_difference(p, d_re[w], d_im[w], e_re[w], e_im[w]) < 1e-12);
      }
    }
  }
}
