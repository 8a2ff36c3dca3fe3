#include "clog/electrostatics/ewald.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"

namespace clog::electrostatics {

Ewald::Ewald(const EwaldParams& p) : params_(p) {
  for (int a = 0; a < 3; ++a) require_positive("Ewald", "box", p.box[a]);
  require_positive("Ewald", "permittivity", p.permittivity);
  require_accuracy("Ewald", p.accuracy);
  require_non_negative("Ewald", "real_cutoff", p.real_cutoff);
  const double log_eps = std::sqrt(-std::log(p.accuracy));
  r_cut_ = p.real_cutoff > 0.0 ? p.real_cutoff : 0.5 * p.box.minCoeff();
  alpha_ = log_eps / r_cut_;
  k_max_ = 2.0 * alpha_ * log_eps;
}

void Ewald::real_space_sum(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) const {
  const std::size_t n = c.position.size();
  const Vec3& L = params_.box;
  const double alpha = alpha_, rc2 = r_cut_ * r_cut_;
  const double two_alpha_over_sqrt_pi = 2.0 * alpha / std::sqrt(units::pi);
  // The pair term: erfc(αr)/r into φ and its field into E, for one displacement d = x_i − x_j.
  // At r = 0 (the charge itself, or a coincident one) the pair is excluded, as the direct sum and
  // the FMM exclude it: the reciprocal sum holds its smooth part erf(αr)/r → 2α/√π, removed here
  // (for the charge itself this is the usual self term); its field is 0 by symmetry.
  auto add_pair = [&](const Vec3& d, double qj, Vec3& E, double& phi) {
    const double r2 = d.squaredNorm();
    if (r2 >= rc2) return;
    if (r2 == 0.0) {
      phi -= two_alpha_over_sqrt_pi * qj;
      return;
    }
    const double r = std::sqrt(r2);
    const double erfc_term = std::erfc(alpha * r) / r;
    phi += qj * erfc_term;
    E += qj * (erfc_term + two_alpha_over_sqrt_pi * std::exp(-alpha * alpha * r2)) / r2 * d;
  };

  // Cell lists: n_a = max(1, ⌊L_a / r_c⌋) cells per axis of edge e_a = L_a / n_a, positions
  // wrapped into the box. A partner image within r_c of charge i lies in the cells i's cell ± s_a,
  // s_a = ⌈r_c / e_a⌉ (1 unless L_a < r_c), counted without wrapping: each such (cell, number of
  // wraps w_a) is one image region, the partner at x_j + w L. With fewer than three cells on an
  // axis (the paper's 30 × 40 μm cross-section at r_c = 15 μm) a cell is visited as several
  // distinct images, so r_c may exceed L/2; the work stays O(N) per evaluation.
  int ncell[3], reach[3];
  for (int a = 0; a < 3; ++a) {
    ncell[a] = std::max(1, int(std::floor(L[a] / r_cut_)));
    reach[a] = std::max(1, int(std::ceil(r_cut_ / (L[a] / ncell[a]) - 1e-12)));
  }
  const std::size_t cells = std::size_t(ncell[0]) * ncell[1] * ncell[2];
  auto& [cell_of, order, start, fill] = scratch_;  // reused across calls: no allocation once grown
  cell_of.resize(n);
  order.resize(n);
  wrapped_.resize(n);
  start.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int cc[3];
    for (int a = 0; a < 3; ++a) {
      const double u = c.position[i][a] - L[a] * std::floor(c.position[i][a] / L[a]);  // in [0, L)
      wrapped_[i][a] = u;
      cc[a] = std::min(int(u / L[a] * ncell[a]), ncell[a] - 1);
    }
    cell_of[i] = std::uint32_t((cc[2] * ncell[1] + cc[1]) * ncell[0] + cc[0]);
    ++start[cell_of[i] + 1];
  }
  for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = std::uint32_t(i);
  // floor division: the cell index and the number of wraps of an unwrapped cell coordinate
  auto wrap = [](int raw, int count, int& cell) {
    const int w = raw >= 0 ? raw / count : -((-raw + count - 1) / count);
    cell = raw - w * count;
    return w;
  };
  parallel_for(n, 64, [&](std::size_t i) {
    const int c0 = int(cell_of[i] % ncell[0]), c1 = int(cell_of[i] / ncell[0] % ncell[1]),
              c2 = int(cell_of[i] / ncell[0] / ncell[1]);
    const Vec3& xi = wrapped_[i];
    Vec3 E = Vec3::Zero();
    double phi = 0.0;
    for (int dz = -reach[2]; dz <= reach[2]; ++dz)
      for (int dy = -reach[1]; dy <= reach[1]; ++dy)
        for (int dx = -reach[0]; dx <= reach[0]; ++dx) {
          int k0, k1, k2;
          const Vec3 shift(wrap(c0 + dx, ncell[0], k0) * L[0], wrap(c1 + dy, ncell[1], k1) * L[1],
                           wrap(c2 + dz, ncell[2], k2) * L[2]);
          const std::size_t cell = (std::size_t(k2) * ncell[1] + k1) * ncell[0] + k0;
          for (std::uint32_t k = start[cell]; k < start[cell + 1]; ++k) {
            const std::uint32_t j = order[k];
            add_pair(xi - wrapped_[j] - shift, c.charge[j], E, phi);
          }
        }
    field[i] = E;
    if (!potential.empty()) potential[i] = phi;
  });
}

void Ewald::finish(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) const {
  const double V = params_.box.prod();
  const double k_c = 1.0 / (4.0 * units::pi * params_.permittivity);
  double Q = 0.0;
  for (double q : c.charge) Q += q;
  for (std::size_t i = 0; i < field.size(); ++i) {
    field[i] *= k_c;
    if (!potential.empty())
      potential[i] = k_c * (potential[i] - units::pi * Q / (V * alpha_ * alpha_));  // self term: real_space_sum
  }
}

void Ewald::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("Ewald::compute", c, field, potential);
  real_space_sum(c, field, potential);
  const std::size_t n = c.position.size();
  const Vec3& L = params_.box;
  const double V = L.prod();
  const double alpha = alpha_;

  // Reciprocal space: k = 2π (l/L_x, m/L_y, n/L_z), |k| <= k_max, k ≠ 0.
  int kmax[3];
  for (int a = 0; a < 3; ++a) kmax[a] = int(std::ceil(k_max_ * L[a] / (2.0 * units::pi)));
  std::vector<std::complex<double>> phase(n);
  for (int l = -kmax[0]; l <= kmax[0]; ++l)
    for (int m = -kmax[1]; m <= kmax[1]; ++m)
      for (int kz = -kmax[2]; kz <= kmax[2]; ++kz) {
        if (l == 0 && m == 0 && kz == 0) continue;
        const Vec3 k(2 * units::pi * l / L[0], 2 * units::pi * m / L[1], 2 * units::pi * kz / L[2]);
        const double k2 = k.squaredNorm();
        if (k2 > k_max_ * k_max_) continue;
        const double weight = 4.0 * units::pi / V * std::exp(-k2 / (4 * alpha * alpha)) / k2;
        std::complex<double> S = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
          phase[j] = std::polar(1.0, k.dot(c.position[j]));  // e^{i k·x_j}
          S += c.charge[j] * phase[j];
        }
        for (std::size_t i = 0; i < n; ++i) {
          const std::complex<double> term = S * std::conj(phase[i]);  // S(k) e^{−i k·x_i}
          if (!potential.empty()) potential[i] += weight * term.real();
          field[i] -= weight * term.imag() * k;  // E = −∇φ
        }
      }

  finish(c, field, potential);  // self term, neutralising background, Coulomb constant
}

}  // namespace clog::electrostatics
