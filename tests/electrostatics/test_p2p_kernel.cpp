// The pair kernel shared by the direct sums and the FMM near field (internal header), in every
// implementation this CPU can run (portable, AVX2, AVX-512), against an independent scalar sum in
// long double: the one-sided form with and without the target itself among the sources, the
// minimum-image form, the mutual form; point charges and spheres (the overlap rule), with and
// without the potential, on target and source counts that are not multiples of any vector width.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

#include "p2p_kernel.hpp"

using namespace clog;
using namespace clog::electrostatics::detail;

namespace {

struct Charges {
  std::vector<double> x, y, z, q, r;
};

Charges random_charges(std::size_t n, double box, bool radii, Rng& rng) {
  Charges c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back(box * rng.uniform()), c.y.push_back(box * rng.uniform()), c.z.push_back(box * rng.uniform());
    c.q.push_back(rng.uniform(-1.0, 1.0));
    if (radii) c.r.push_back(0.02 * box * (1.0 + rng.uniform()));  // some pairs overlap
  }
  return c;
}

struct Sums {
  std::vector<double> ex, ey, ez, phi;
  explicit Sums(std::size_t n) : ex(n, 0.0), ey(n, 0.0), ez(n, 0.0), phi(n, 0.0) {}
};

// The reference: the kernel's definition (p2p_kernel.hpp) summed pair by pair in long double,
// with the displacement reduced to its nearest image along the axes of period L[a] > 0.
void reference(const Charges& t, const Charges& s, std::ptrdiff_t self_offset, const double L[3], Sums& out,
               std::vector<long double>& scale) {
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    long double e[3] = {0, 0, 0}, phi = 0, size = 0;
    for (std::size_t j = 0; j < s.x.size(); ++j) {
      if (std::ptrdiff_t(j) == std::ptrdiff_t(i) + self_offset) continue;
      long double d[3] = {(long double)t.x[i] - s.x[j], (long double)t.y[i] - s.y[j], (long double)t.z[i] - s.z[j]};
      for (int a = 0; a < 3; ++a)
        if (L[a] > 0) d[a] -= L[a] * std::nearbyint(double(d[a] / L[a]));
      const long double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const long double sij = (t.r.empty() ? 0.0L : t.r[i]) + (s.r.empty() ? 0.0L : s.r[j]);
      const long double rho2 = std::max(r2, sij * sij);
      if (rho2 <= 0) continue;
      const long double rho = std::sqrt(rho2), f = s.q[j] / (rho2 * rho);
      for (int a = 0; a < 3; ++a) e[a] += f * d[a];
      phi += f * (3 * rho2 - r2) / 2;
      size += std::abs(f) * std::sqrt(r2) + std::abs(s.q[j]) / rho;  // Σ |terms|: the rounding scale
    }
    out.ex[i] = double(e[0]), out.ey[i] = double(e[1]), out.ez[i] = double(e[2]), out.phi[i] = double(phi);
    scale[i] = size;
  }
}

// Largest |kernel − reference| over the components, relative to each target's Σ |terms|.
double largest_error(const Sums& got, const Sums& want, const std::vector<long double>& scale, bool potential) {
  double worst = 0.0;
  for (std::size_t i = 0; i < want.ex.size(); ++i) {
    double d = std::max({std::abs(got.ex[i] - want.ex[i]), std::abs(got.ey[i] - want.ey[i]),
                         std::abs(got.ez[i] - want.ez[i])});
    if (potential) d = std::max(d, std::abs(got.phi[i] - want.phi[i]));
    worst = std::max(worst, d / double(scale[i] > 0 ? scale[i] : 1.0L));
  }
  return worst;
}

TargetArrays targets_of(const Charges& c, Sums& out, bool potential) {
  return {c.x.data(), c.y.data(), c.z.data(), c.r.empty() ? nullptr : c.r.data(),
          out.ex.data(), out.ey.data(), out.ez.data(), potential ? out.phi.data() : nullptr};
}
SourceArrays sources_of(const Charges& c) {
  return {c.x.data(), c.y.data(), c.z.data(), c.q.data(), c.r.empty() ? nullptr : c.r.data()};
}

struct RestoreBest {
  ~RestoreBest() { force_p2p_implementation(""); }
};

}  // namespace

TEST_CASE("the pair kernel agrees with a long-double pair sum in every implementation this CPU runs") {
  // Tolerance 1e-14 of each target's Σ |terms|: double rounding over ~50 terms (one ulp is 1.1e-16
  // each); the implementations take 1/ρ correctly rounded or to < 2⁻⁵⁷ (AVX-512's refined estimate).
  const RestoreBest restore;
  Rng rng(7);
  const double box = 1.0, no_period[3] = {0, 0, 0}, slab[3] = {0, 0.7, 0.9};
  for (const std::string& isa : p2p_available_implementations()) {
    force_p2p_implementation(isa);
    REQUIRE(std::string(p2p_implementation()) == isa);
    for (bool radii : {false, true})
      for (bool potential : {false, true}) {
        INFO("implementation " << isa << ", radii " << radii << ", potential " << potential);
        const std::size_t nt = 37, ns = 53;  // not multiples of 4 or 8
        const Charges t = random_charges(nt, box, radii, rng), s = random_charges(ns, box, radii, rng);
        std::vector<long double> scale(nt);
        Sums want(nt), got(nt);
        // one-sided, open
        reference(t, s, -1000, no_period, want, scale);
        p2p(targets_of(t, got, potential), nt, sources_of(s), ns, -1000);
        CHECK(largest_error(got, want, scale, potential) < 1e-14);
        // the targets are the first sources (self_offset 0: each skips itself)
        Charges both = t;
        for (auto [to, from] : {std::pair{&both.x, &s.x}, {&both.y, &s.y}, {&both.z, &s.z}, {&both.q, &s.q}, {&both.r, &s.r}})
          to->insert(to->end(), from->begin(), from->end());
        Sums got_self(nt), want_self(nt);
        reference(t, both, 0, no_period, want_self, scale);
        p2p(targets_of(t, got_self, potential), nt, sources_of(both), both.x.size(), 0);
        CHECK(largest_error(got_self, want_self, scale, potential) < 1e-14);
        // minimum image on a y–z slab (the sources reach across the box's seams)
        Sums got_image(nt), want_image(nt);
        reference(t, both, 0, slab, want_image, scale);
        p2p_minimum_image(targets_of(t, got_image, potential), nt, sources_of(both), both.x.size(), 0, slab);
        CHECK(largest_error(got_image, want_image, scale, potential) < 1e-14);
        // mutual: t gets the field of s, s that of t, each pair once
        Sums got_t(nt), got_s(ns), want_t(nt), want_s(ns);
        std::vector<long double> scale_s(ns);
        reference(t, s, -1000, no_period, want_t, scale);
        reference(s, t, -1000, no_period, want_s, scale_s);
        const SumArrays s_sums{got_s.ex.data(), got_s.ey.data(), got_s.ez.data(), potential ? got_s.phi.data() : nullptr};
        p2p_mutual(targets_of(t, got_t, potential), t.q.data(), nt, sources_of(s), s_sums, ns, false);
        CHECK(largest_error(got_t, want_t, scale, potential) < 1e-14);
        CHECK(largest_error(got_s, want_s, scale_s, potential) < 1e-14);
        // mutual with the Newton option: 1/ρ to 5.6e-9 at most (p2p_kernel.hpp), so 2e-8 of Σ |terms|
        Sums newton_t(nt), newton_s(ns);
        const SumArrays n_sums{newton_s.ex.data(), newton_s.ey.data(), newton_s.ez.data(),
                               potential ? newton_s.phi.data() : nullptr};
        p2p_mutual(targets_of(t, newton_t, potential), t.q.data(), nt, sources_of(s), n_sums, ns, true);
        CHECK(largest_error(newton_t, want_t, scale, potential) < 2e-8);
        CHECK(largest_error(newton_s, want_s, scale_s, potential) < 2e-8);
      }
  }
  CHECK_THROWS_WITH(force_p2p_implementation("sse9"), Catch::Contains("not available"));
}
