#include "clog/electrostatics/particle_mesh_ewald.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include <fftw3.h>
#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"

namespace clog::electrostatics {

namespace {

// Smallest n' >= n of the form 2^a 3^b 5^c (sizes FFTW transforms fastest).
int fft_friendly(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int f : {2, 3, 5})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

// Cardinal B-spline weights M_p(w + j) and their derivatives, j = 0..p−1, for w in [0, 1)
// (Essmann et al. 1995, Eqs. 4.1 and 4.2, by the recursion on the order).
void bspline(double w, int p, double* M, double* dM) {
  M[0] = w;
  M[1] = 1.0 - w;  // order 2: M_2(w) = w, M_2(w + 1) = 1 − w
  for (int j = 2; j < p; ++j) M[j] = 0.0;
  for (int order = 3; order <= p; ++order) {
    if (order == p)  // derivative from the order p − 1 values: M_p'(x) = M_{p−1}(x) − M_{p−1}(x − 1)
      for (int j = 0; j < p; ++j) dM[j] = M[j] - (j > 0 ? M[j - 1] : 0.0);
    for (int j = order - 1; j >= 0; --j) {
      const double x = w + j;
      M[j] = (x * M[j] + (order - x) * (j > 0 ? M[j - 1] : 0.0)) / (order - 1);
    }
  }
}

}  // namespace

struct ParticleMeshEwald::Fft {
  std::array<int, 3> K;
  std::vector<std::complex<double>> grid;
  std::vector<double> influence;  // C(m) |b(m)|², the reciprocal-space kernel on the grid
  std::vector<std::uint32_t> cell;  // per charge, axis and weight j: the wrapped grid index of ⌊u⌋ − j
  std::vector<double> W, dW;      // per charge and axis: the p spline weights and derivatives
  fftw_plan forward = nullptr, backward = nullptr;
  ~Fft() {
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
  }
};

namespace {
PmeParams with_order(PmeParams p) {
  if (p.order == 0) {
    const double e = p.ewald.accuracy;
    p.order = e >= 1e-4 ? 6 : e >= 1e-6 ? 8 : e >= 1e-8 ? 10 : 12;
  }
  return p;
}
// The real-space truncation gets a third of the error budget, the mesh the rest; at requests below
// 3 min_accuracy the real space gets min_accuracy (the sums' round-off is of that order anyway).
EwaldParams split_budget(EwaldParams e) {
  e.accuracy = std::max(e.accuracy / 3.0, min_accuracy);
  return e;
}
}  // namespace

ParticleMeshEwald::ParticleMeshEwald(const PmeParams& params) : params_(with_order(params)) {
  const PmeParams& p = params_;
  if (p.order < 4 || p.order > 12 || p.order % 2)
    throw_out_of_range("ParticleMeshEwald", "order", p.order, "an even number in 4..12");
  require_positive("ParticleMeshEwald", "grid_factor", p.grid_factor);
  require_accuracy("ParticleMeshEwald", p.ewald.accuracy);
  Ewald check(p.ewald);  // validates box, permittivity and cut-off now
  grid_ = {0, 0, 0};
  if (p.ewald.real_cutoff > 0.0) setup(p.ewald.real_cutoff);
}

void ParticleMeshEwald::setup(double real_cutoff) {
  const PmeParams& p = params_;
  EwaldParams e = split_budget(p.ewald);
  e.real_cutoff = real_cutoff;
  real_space_.emplace(e);
  const Vec3& L = p.ewald.box;
  for (int a = 0; a < 3; ++a)
    grid_[a] = fft_friendly(int(std::ceil(p.grid_factor * real_space_->reciprocal_cutoff() * L[a] / units::pi)) + 1);

  fft_ = std::make_unique<Fft>();
  auto& f = *fft_;
  f.K = grid_;
  const std::size_t cells = std::size_t(grid_[0]) * grid_[1] * grid_[2];
  f.grid.resize(cells);
  auto* data = reinterpret_cast<fftw_complex*>(f.grid.data());
  f.forward = fftw_plan_dft_3d(grid_[2], grid_[1], grid_[0], data, data, FFTW_FORWARD, FFTW_ESTIMATE);
  f.backward = fftw_plan_dft_3d(grid_[2], grid_[1], grid_[0], data, data, FFTW_BACKWARD, FFTW_ESTIMATE);

  // |b_a(m)|² = 1 / |Σ_{j=0}^{p−2} M_p(j + 1) e^{2πi m j / K}|² (Essmann Eq. 4.4), per axis.
  std::vector<double> M(p.order), dM(p.order);
  bspline(0.0, p.order, M.data(), dM.data());  // M[j] = M_p(j): the values at the integers
  std::array<std::vector<double>, 3> b2;
  for (int a = 0; a < 3; ++a) {
    b2[a].resize(grid_[a]);
    for (int m = 0; m < grid_[a]; ++m) {
      std::complex<double> s = 0.0;
      for (int j = 0; j <= p.order - 2; ++j) s += M[j + 1] * std::polar(1.0, 2 * units::pi * m * j / grid_[a]);
      b2[a][m] = 1.0 / std::norm(s);
    }
  }
  // C(m) = e^{−π² m² / α²} / (π V m²), m = (m_x/L_x, m_y/L_y, m_z/L_z) ≠ 0 (Essmann Eq. 2.7).
  const double alpha = real_space_->splitting(), V = L.prod();
  f.influence.resize(cells);
  for (int kz = 0; kz < grid_[2]; ++kz)
    for (int ky = 0; ky < grid_[1]; ++ky)
      for (int kx = 0; kx < grid_[0]; ++kx) {
        auto freq = [&](int k, int a) { return (k <= grid_[a] / 2 ? k : k - grid_[a]) / L[a]; };
        const double m2 = std::pow(freq(kx, 0), 2) + std::pow(freq(ky, 1), 2) + std::pow(freq(kz, 2), 2);
        const std::size_t idx = (std::size_t(kz) * grid_[1] + ky) * grid_[0] + kx;
        f.influence[idx] = m2 == 0.0 ? 0.0
                                     : std::exp(-units::pi * units::pi * m2 / (alpha * alpha)) /
                                           (units::pi * V * m2) * b2[0][kx] * b2[1][ky] * b2[2][kz];
      }
}

ParticleMeshEwald::~ParticleMeshEwald() = default;

void ParticleMeshEwald::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("ParticleMeshEwald::compute", c, field, potential);
  const std::size_t n = c.position.size();
  if (!real_space_) {  // automatic cut-off, from the first charge set's density
    const Vec3& L = params_.ewald.box;
    setup(std::min(0.5 * L.minCoeff(), 3.5 * std::cbrt(L.prod() / double(std::max<std::size_t>(n, 1)))));
  }
  real_space_->real_space_sum(c, field, potential);

  auto& f = *fft_;
  const int p = params_.order;
  const Vec3& L = params_.ewald.box;
  const auto& K = grid_;
  // Spline weights of every charge: p grid indices, weights and derivatives per axis.
  auto& cell = f.cell;  // reused across calls
  auto& W = f.W;
  auto& dW = f.dW;
  cell.resize(3 * n * p);
  W.resize(3 * n * p);
  dW.resize(3 * n * p);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      double u = c.position[i][a] / L[a] * K[a];
      u -= K[a] * std::floor(u / K[a]);  // into [0, K)
      const double fl = std::floor(u);
      bspline(u - fl, p, &W[(3 * i + a) * p], &dW[(3 * i + a) * p]);
      for (int j = 0; j < p; ++j) {  // the grid point of weight j: ⌊u⌋ − j, wrapped (no division below)
        const int k = int(fl) - j;
        cell[(3 * i + a) * p + j] = std::uint32_t(k < 0 ? k + K[a] : k);
      }
    }
  const std::size_t row = std::size_t(K[0]), plane = std::size_t(K[0]) * K[1];
  // Spread: Q(k) = Σ_i q_i Π_a M_p(u_ia − k_a), the grid point of weight j being ⌊u⌋ − j.
  std::fill(f.grid.begin(), f.grid.end(), 0.0);
  double* Q = reinterpret_cast<double*>(f.grid.data());  // interleaved re, im: Q[2k] = Re
  for (std::size_t i = 0; i < n; ++i) {
    const double* wx = &W[(3 * i) * p], *wy = &W[(3 * i + 1) * p], *wz = &W[(3 * i + 2) * p];
    const std::uint32_t *cx = &cell[(3 * i) * p], *cy = &cell[(3 * i + 1) * p], *cz = &cell[(3 * i + 2) * p];
    for (int jz = 0; jz < p; ++jz) {
      const double qz = c.charge[i] * wz[jz];
      for (int jy = 0; jy < p; ++jy) {
        const double qzy = qz * wy[jy];
        double* line = Q + 2 * (cz[jz] * plane + cy[jy] * row);
        for (int jx = 0; jx < p; ++jx) line[2 * cx[jx]] += qzy * wx[jx];
      }
    }
  }
  // Convolve with the kernel: Ψ = F⁺[ C |b|² F⁻[Q] ].
  fftw_execute(f.forward);
  for (std::size_t k = 0; k < f.grid.size(); ++k) f.grid[k] *= f.influence[k];
  fftw_execute(f.backward);
  // Interpolate back: φ_i = Σ_k W_i(k) Ψ(k), E_i = −Σ_k ∇W_i(k) Ψ(k) (each charge on its own).
  parallel_for(n, 256, [&](std::size_t i) {
    const double* wx = &W[(3 * i) * p], *wy = &W[(3 * i + 1) * p], *wz = &W[(3 * i + 2) * p];
    const double* dx = &dW[(3 * i) * p], *dy = &dW[(3 * i + 1) * p], *dz = &dW[(3 * i + 2) * p];
    const std::uint32_t *cx = &cell[(3 * i) * p], *cy = &cell[(3 * i + 1) * p], *cz = &cell[(3 * i + 2) * p];
    double phi = 0.0;
    Vec3 grad = Vec3::Zero();  // ∂/∂u_a
    for (int jz = 0; jz < p; ++jz) {
      double s_phi = 0.0, s_x = 0.0, s_y = 0.0;  // sums over the (jy, jx) plane at this jz
      for (int jy = 0; jy < p; ++jy) {
        const double* line = Q + 2 * (cz[jz] * plane + cy[jy] * row);
        double t_w = 0.0, t_d = 0.0;  // Σ_jx w_x Ψ, Σ_jx w'_x Ψ
        for (int jx = 0; jx < p; ++jx) {
          const double psi = line[2 * cx[jx]];
          t_w += wx[jx] * psi, t_d += dx[jx] * psi;
        }
        s_phi += wy[jy] * t_w, s_x += wy[jy] * t_d, s_y += dy[jy] * t_w;
      }
      phi += wz[jz] * s_phi;
      grad[0] += wz[jz] * s_x, grad[1] += wz[jz] * s_y, grad[2] += dz[jz] * s_phi;
    }
    if (!potential.empty()) potential[i] += phi;
    for (int a = 0; a < 3; ++a) field[i][a] -= grad[a] * K[a] / L[a];  // du/dx = K/L
  });
  real_space_->finish(c, field, potential);
}

}  // namespace clog::electrostatics
