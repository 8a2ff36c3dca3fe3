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
  if (!(p.accuracy > 0.0 && p.accuracy < 0.1))
    throw_out_of_range("Ewald", "accuracy", p.accuracy, "0 < accuracy < 0.1");
  require_non_negative("Ewald", "real_cutoff", p.real_cutoff);
  const double log_eps = std::sqrt(-std::log(p.accuracy));
  r_cut_ = p.real_cutoff > 0.0 ? p.real_cutoff : 0.5 * p.box.minCoeff();
  alpha_ = log_eps / r_cut_;
  k_max_ = 2.0 * alpha_ * log_eps;
}

namespace {
void check_sizes(const char* who, const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  const std::size_t n = c.position.size();
  if (c.charge.size() != n || field.size() != n || (!potential.empty() && potential.size() != n))
    throw Error(fmt::format("{}: {} positions but {} charges, {} field and {} potential entries", who,
                            n, c.charge.size(), field.size(), potential.size()));
}
}  // namespace

void Ewald::real_space_sum(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) const {
  const std::size_t n = c.position.size();
  const Vec3& L = params_.box;
  const double alpha = alpha_, rc2 = r_cut_ * r_cut_;
  const double two_alpha_over_sqrt_pi = 2.0 * alpha / std::sqrt(units::pi);
  // The pair term: erfc(αr)/r into φ and its field into E, for one displacement d = x_i − x_j.
  auto add_pair = [&](const Vec3& d, double qj, Vec3& E, double& phi) {
    const double r2 = d.squaredNorm();
    if (r2 >= rc2 || r2 == 0.0) return;  // r = 0: the charge itself (self term in finish())
    const double r = std::sqrt(r2);
    const double erfc_term = std::erfc(alpha * r) / r;
    phi += qj * erfc_term;
    E += qj * (erfc_term + two_alpha_over_sqrt_pi * std::exp(-alpha * alpha * r2)) / r2 * d;
  };

  // With at least 3 cells of edge >= r_c per axis, only the 27 neighbouring cells can hold
  // partners, each at its minimum image: O(N) work per charge instead of O(N).
  int ncell[3];
  bool use_cells = true;
  for (int a = 0; a < 3; ++a) {
    ncell[a] = int(std::floor(L[a] / r_cut_));
    use_cells = use_cells && ncell[a] >= 3;
  }
  if (use_cells) {
    const std::size_t cells = std::size_t(ncell[0]) * ncell[1] * ncell[2];
    auto& [cell_of, order, start, fill] = scratch_;  // reused across calls: no allocation once grown
    cell_of.resize(n);
    order.resize(n);
    start.assign(cells + 1, 0);
    auto coordinate = [&](double x, int a) {
      const double u = x / L[a] - std::floor(x / L[a]);  // in [0, 1)
      return std::min(int(u * ncell[a]), ncell[a] - 1);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = coordinate(c.position[i][0], 0), cy = coordinate(c.position[i][1], 1),
                cz = coordinate(c.position[i][2], 2);
      cell_of[i] = std::uint32_t((cz * ncell[1] + cy) * ncell[0] + cx);
      ++start[cell_of[i] + 1];
    }
    for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = std::uint32_t(i);
    parallel_for(n, 64, [&](std::size_t i) {
      const int c0 = int(cell_of[i] % ncell[0]), c1 = int(cell_of[i] / ncell[0] % ncell[1]),
                c2 = int(cell_of[i] / ncell[0] / ncell[1]);
      Vec3 E = Vec3::Zero();
      double phi = 0.0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int cell = (((c2 + dz + ncell[2]) % ncell[2]) * ncell[1] + (c1 + dy + ncell[1]) % ncell[1]) *
                                 ncell[0] + (c0 + dx + ncell[0]) % ncell[0];
            for (std::uint32_t k = start[cell]; k < start[cell + 1]; ++k) {
              const std::uint32_t j = order[k];
              Vec3 d = c.position[i] - c.position[j];
              for (int a = 0; a < 3; ++a) d[a] -= L[a] * std::nearbyint(d[a] / L[a]);
              add_pair(d, c.charge[j], E, phi);
            }
          }
      field[i] = E;
      if (!potential.empty()) potential[i] = phi;
    });
    return;
  }

  int images[3];
  for (int a = 0; a < 3; ++a) images[a] = int(std::ceil(r_cut_ / L[a]));
  // Otherwise every image within r_c of every charge (no minimum image, so r_c may exceed L/2).
  parallel_for(n, 64, [&](std::size_t i) {
    Vec3 E = Vec3::Zero();
    double phi = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      Vec3 d0 = c.position[i] - c.position[j];
      for (int a = 0; a < 3; ++a) d0[a] -= L[a] * std::nearbyint(d0[a] / L[a]);
      for (int nx = -images[0]; nx <= images[0]; ++nx)
        for (int ny = -images[1]; ny <= images[1]; ++ny)
          for (int nz = -images[2]; nz <= images[2]; ++nz) {
            add_pair(d0 + Vec3(nx * L[0], ny * L[1], nz * L[2]), c.charge[j], E, phi);
          }
    }
    field[i] = E;
    if (!potential.empty()) potential[i] = phi;
  });
}

void Ewald::finish(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) const {
  const double V = params_.box.prod();
  const double k_c = 1.0 / (4.0 * units::pi * params_.permittivity);
  const double two_alpha_over_sqrt_pi = 2.0 * alpha_ / std::sqrt(units::pi);
  double Q = 0.0;
  for (double q : c.charge) Q += q;
  for (std::size_t i = 0; i < field.size(); ++i) {
    field[i] *= k_c;
    if (!potential.empty())
      potential[i] = k_c * (potential[i] - two_alpha_over_sqrt_pi * c.charge[i] -
                            units::pi * Q / (V * alpha_ * alpha_));
  }
}

void Ewald::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_sizes("Ewald::compute", c, field, potential);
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
