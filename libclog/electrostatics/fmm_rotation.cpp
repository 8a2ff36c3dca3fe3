#include "fmm_rotation.hpp"

#include <atomic>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "clog/core/error.hpp"
#include "fmm_expansions.hpp"
#include "simd_clones.hpp"

namespace clog::electrostatics::detail {

namespace {

constexpr int W = m2l_lanes;
constexpr int P = max_expansion_order;
inline std::size_t at(int n, int m) { return std::size_t(n * n + n + m); }

using Complex = std::complex<double>;

/// The eight lanes as one vector (GCC/Clang vector extension: one zmm register in the AVX-512
/// clone), loaded from and stored to lane-minor arrays. The helpers are always inlined, so the
/// vector never crosses a call (GCC's -Wpsabi note on returning it does not apply).
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Lanes __attribute__((vector_size(W * sizeof(double))));
[[gnu::always_inline]] inline Lanes load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }

/// N_nm = sqrt((n+m)!(n−m)!), the scale between R_n^m and the Racah-normalised C_n^m.
double racah_scale(int n, int m) { return std::exp(0.5 * (std::lgamma(n + m + 1.0) + std::lgamma(n - m + 1.0))); }

/// Racah-normalised harmonics C_n^m(u) = sqrt((n−m)!/(n+m)!) P_n^m(cos θ) e^{imφ} of the unit
/// vector u for all m of degree n (= N_nm R_n^m(u), N_nm = sqrt((n+m)!(n−m)!), by the recurrences
/// of Helgaker et al. Eq. 9.13.78–80 and X^{−m} = (−1)^m conj(X^m)).
std::vector<Complex> racah_harmonics(const Eigen::Vector3d& u, int n) {
  std::vector<Complex> R(expansion_size(n));
  const double x = u[0], y = u[1], z = u[2], r2 = u.squaredNorm();
  R[0] = 1.0;
  for (int m = 0; m <= n; ++m) {
    if (m > 0) R[at(m, m)] = -Complex(x, y) / (2.0 * m) * R[at(m - 1, m - 1)];
    if (m + 1 <= n) R[at(m + 1, m)] = z * R[at(m, m)];
    for (int k = m + 2; k <= n; ++k)
      R[at(k, m)] = ((2 * k - 1) * z * R[at(k - 1, m)] - r2 * R[at(k - 2, m)]) / (double(k + m) * double(k - m));
  }
  std::vector<Complex> C(2 * n + 1);
  for (int m = 0; m <= n; ++m) {
    C[n + m] = racah_scale(n, m) * R[at(n, m)];
    C[n - m] = ((m & 1) ? -1.0 : 1.0) * std::conj(C[n + m]);
  }
  return C;
}

/// T with C_n^m(Q u) = Σ_m' T_{mm'} C_n^{m'}(u) for the rotation Q (indices m + n), fitted on
/// random unit vectors (the Wigner matrix of Q in this normalisation, unitary).
Eigen::MatrixXcd rotation_matrix(const Eigen::Matrix3d& Q, int n) {
  const int size = 2 * n + 1, samples = 2 * size + 4;
  std::mt19937_64 rng(12345 + n);
  std::normal_distribution<double> g;
  Eigen::MatrixXcd A(samples, size), B(samples, size);
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const auto a = racah_harmonics(u, n), b = racah_harmonics(Q * u, n);
    for (int m = 0; m < size; ++m) A(s, m) = a[m], B(s, m) = b[m];
  }
  const Eigen::MatrixXcd Tt = A.colPivHouseholderQr().solve(B);  // B = A Tᵀ
  if ((A * Tt - B).norm() > 1e-10 * B.norm())
    throw Error("FastMultipole: the rotation tables could not be fitted (internal error)");
  return Tt.transpose();
}

/// One degree's linear map on real vectors (Re X^0, Re X^1, Im X^1, …, Re X^n, Im X^n) of the
/// real coefficient sets X^{−m} = (−1)^m conj(X^m). For the rotations G^{±1} three quarters of
/// its entries vanish and the rest fall into independent dense blocks (rows and columns that
/// share no entry with the others), which are stored densely with their row and column indices.
struct BlockReal {
  struct Block {
    std::vector<std::uint16_t> rows, columns;
    std::vector<double> values;  // rows × columns, row-major
  };
  std::vector<Block> blocks;
};

BlockReal real_form(const Eigen::MatrixXcd& K, int n) {
  const int size = 2 * n + 1;
  Eigen::MatrixXd Kr(size, size);
  for (int c = 0; c < size; ++c) {
    Eigen::VectorXcd X = Eigen::VectorXcd::Zero(size);  // the basis set of real index c
    const int m = (c + 1) / 2;
    const Complex unit = c == 0 || (c & 1) ? Complex(1.0) : Complex(0.0, 1.0);
    X[n + m] = unit;
    if (m > 0) X[n - m] = ((m & 1) ? -1.0 : 1.0) * std::conj(unit);
    const Eigen::VectorXcd Y = K * X;
    Kr(0, c) = Y[n].real();
    for (int k = 1; k <= n; ++k) Kr(2 * k - 1, c) = Y[n + k].real(), Kr(2 * k, c) = Y[n + k].imag();
  }
  const double tiny = 1e-13 * Kr.cwiseAbs().maxCoeff();
  // connected components of the bipartite graph rows–columns (union–find on 2·size nodes)
  std::vector<int> parent(2 * std::size_t(size));
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  auto find = [&](int i) {
    while (parent[std::size_t(i)] != i) i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    return i;
  };
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      if (std::abs(Kr(r, c)) > tiny) parent[std::size_t(find(r))] = find(size + c);
  BlockReal out;
  std::vector<int> block_of(2 * std::size_t(size), -1);
  for (int i = 0; i < 2 * size; ++i) {
    const int root = find(i);
    if (block_of[std::size_t(root)] < 0) block_of[std::size_t(root)] = int(out.blocks.size()), out.blocks.emplace_back();
    auto& b = out.blocks[std::size_t(block_of[std::size_t(root)])];
    (i < size ? b.rows : b.columns).push_back(std::uint16_t(i < size ? i : i - size));
  }
  for (auto& b : out.blocks)
    for (const auto r : b.rows)
      for (const auto c : b.columns) b.values.push_back(Kr(r, c));
  return out;
}

/// The tables: per degree the four fixed rotations (fitted on first use of the degree: 0.13 s for
/// all 41 degrees, most of it in the highest), the Racah scale N_nm and the z-axis translation
/// coefficients c(n, k, l) = (n + k)! / (N_nl N_kl).
struct Tables {
  // forward (multipole into the rotated frame): conj T(G), then conj T(G⁻¹); back (local out of
  // it): T(G), then T(G⁻¹); G = R_x(π/2) takes the y axis onto z.
  std::vector<BlockReal> forward_g, forward_g_inv, back_g, back_g_inv;
  double scale[P + 1][P + 1];  // N_nm
  std::vector<double> translation;  // c(n, k, l) at [(l (P+1) + k)(P+1) + n]
  // M2M and L2L along z: a(n, k, m) = N_nm / (N_km (n − k)!) at [(m (P+1) + n)(P+1) + k], k ≤ n
  std::vector<double> shift;
  std::atomic<int> rotations_to{-1};  // the rotations of degrees 0 … rotations_to are built
  std::mutex building;
  // the rotations of the degrees up to p (once; later calls read them without a lock)
  void build_rotations(int p) {
    const std::lock_guard lock(building);
    Eigen::Matrix3d G, Gi;
    G << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    Gi = G.transpose();
    for (int n = rotations_to.load() + 1; n <= p; ++n) {
      const Eigen::MatrixXcd T = rotation_matrix(G, n), Ti = rotation_matrix(Gi, n);
      forward_g[std::size_t(n)] = real_form(T.conjugate(), n);
      forward_g_inv[std::size_t(n)] = real_form(Ti.conjugate(), n);
      back_g[std::size_t(n)] = real_form(T, n);
      back_g_inv[std::size_t(n)] = real_form(Ti, n);
      rotations_to.store(n, std::memory_order_release);
    }
  }
  Tables() : forward_g(P + 1), forward_g_inv(P + 1), back_g(P + 1), back_g_inv(P + 1) {
    for (int n = 0; n <= P; ++n)
      for (int m = 0; m <= n; ++m) scale[n][m] = racah_scale(n, m);
    translation.assign(std::size_t(P + 1) * (P + 1) * (P + 1), 0.0);
    for (int l = 0; l <= P; ++l)
      for (int k = l; k <= P; ++k)
        for (int n = l; n + k <= P; ++n)
          translation[(std::size_t(l) * (P + 1) + k) * (P + 1) + n] =
              std::exp(std::lgamma(n + k + 1.0) - std::log(scale[n][l]) - std::log(scale[k][l]));
    shift.assign(std::size_t(P + 1) * (P + 1) * (P + 1), 0.0);
    for (int m = 0; m <= P; ++m)
      for (int n = m; n <= P; ++n)
        for (int k = m; k <= n; ++k)
          shift[(std::size_t(m) * (P + 1) + n) * (P + 1) + k] =
              std::exp(std::log(scale[n][m]) - std::log(scale[k][m]) - std::lgamma(n - k + 1.0));
  }
};

/// The tables with the rotations of degrees 0 … p.
const Tables& tables(int p) {
  static Tables t;
  if (t.rotations_to.load(std::memory_order_acquire) < p) t.build_rotations(p);
  return t;
}

/// out = K in for degrees 0 … p, eight lanes (lane-minor real vectors, degree n at n² W); four
/// rows of a block at a time, so that four independent sums hide the multiply-add latency.
[[gnu::always_inline]] inline void apply(const std::vector<BlockReal>& K, int p, const double* in, double* out) {
  for (int n = 0; n <= p; ++n) {
    const double* x = in + std::size_t(n) * n * W;
    double* y = out + std::size_t(n) * n * W;
    for (const BlockReal::Block& b : K[std::size_t(n)].blocks) {
      const std::size_t nr = b.rows.size(), nc = b.columns.size();
      std::size_t r = 0;
      for (; r + 4 <= nr; r += 4) {
        const double* k0 = &b.values[r * nc];
        Lanes a0 = {}, a1 = {}, a2 = {}, a3 = {};
        for (std::size_t j = 0; j < nc; ++j) {
          const Lanes v = load(x + std::size_t(b.columns[j]) * W);
          a0 += k0[j] * v, a1 += k0[nc + j] * v, a2 += k0[2 * nc + j] * v, a3 += k0[3 * nc + j] * v;
        }
        store(y + std::size_t(b.rows[r]) * W, a0), store(y + std::size_t(b.rows[r + 1]) * W, a1);
        store(y + std::size_t(b.rows[r + 2]) * W, a2), store(y + std::size_t(b.rows[r + 3]) * W, a3);
      }
      for (; r < nr; ++r) {
        const double* k0 = &b.values[r * nc];
        Lanes a0 = {};
        for (std::size_t j = 0; j < nc; ++j) a0 += k0[j] * load(x + std::size_t(b.columns[j]) * W);
        store(y + std::size_t(b.rows[r]) * W, a0);
      }
    }
  }
}

/// X^m ← X^m e^{imγ} (per lane γ, given cos mγ and sin mγ at [m W]) on real vectors.
[[gnu::always_inline]] inline void phase(const double* cos_m, const double* sin_m, int p, double* v) {
  for (int n = 1; n <= p; ++n)
    for (int m = 1; m <= n; ++m) {
      double* a = v + (std::size_t(n) * n + 2 * m - 1) * W;
      const Lanes c = load(cos_m + m * W), s = load(sin_m + m * W), re = load(a), im = load(a + W);
      store(a, re * c - im * s);
      store(a + W, re * s + im * c);
    }
}

/// X^m ← X^m e^{−imγ}: the inverse of phase().
[[gnu::always_inline]] inline void phase_inverse(const double* cos_m, const double* sin_m, int p, double* v) {
  for (int n = 1; n <= p; ++n)
    for (int m = 1; m <= n; ++m) {
      double* a = v + (std::size_t(n) * n + 2 * m - 1) * W;
      const Lanes c = load(cos_m + m * W), s = load(sin_m + m * W), re = load(a), im = load(a + W);
      store(a, re * c + im * s);
      store(a + W, im * c - re * s);
    }
}

/// The frame of each lane's vector d_w = r (sin β cos α, sin β sin α, cos β): cos mα, sin mα,
/// cos mβ, sin mβ at [m W] for m ≤ p, and 1/r; idle lanes (w ≥ count) get d = ẑ.
[[gnu::always_inline]] inline void lane_frames(const double (*d)[3], int count, int p, double* cos_a, double* sin_a,
                                               double* cos_b, double* sin_b, double* inv_r) {
  for (int w = 0; w < W; ++w) {
    const bool on = w < count;
    const double x = on ? d[w][0] : 0.0, y = on ? d[w][1] : 0.0, z = on ? d[w][2] : 1.0;
    const double rxy = std::sqrt(x * x + y * y), r = std::sqrt(rxy * rxy + z * z);
    inv_r[w] = 1.0 / r;
    cos_a[W + w] = rxy > 0.0 ? x / rxy : 1.0, sin_a[W + w] = rxy > 0.0 ? y / rxy : 0.0;
    cos_b[W + w] = z / r, sin_b[W + w] = rxy / r;
    cos_a[w] = cos_b[w] = 1.0, sin_a[w] = sin_b[w] = 0.0;
  }
  for (int m = 2; m <= p; ++m) {
    const std::size_t i = std::size_t(m) * W, j = i - W;
    store(cos_a + i, load(cos_a + j) * load(cos_a + W) - load(sin_a + j) * load(sin_a + W));
    store(sin_a + i, load(sin_a + j) * load(cos_a + W) + load(cos_a + j) * load(sin_a + W));
    store(cos_b + i, load(cos_b + j) * load(cos_b + W) - load(sin_b + j) * load(sin_b + W));
    store(sin_b + i, load(sin_b + j) * load(cos_b + W) + load(cos_b + j) * load(sin_b + W));
  }
}

/// out[j W + w] = x[w]^j for j = 0 … jmax: the powers of each lane's distance.
[[gnu::always_inline]] inline void lane_powers(const double* x, int jmax, double* out) {
  for (int w = 0; w < W; ++w) out[w] = 1.0;
  for (int j = 1; j <= jmax; ++j) store(out + j * W, load(out + (j - 1) * W) * load(x));
}

/// Scratch of one call: two lane vectors of (p + 1)² coefficients and the four angle tables.
struct Scratch {
  double *u, *v, *cos_a, *sin_a, *cos_b, *sin_b;
};
Scratch scratch(int p) {
  thread_local std::vector<double> buffer;
  const std::size_t ne = expansion_size(p);
  if (buffer.size() < 2 * ne * W + 4 * std::size_t(P + 2) * W) buffer.resize(2 * ne * W + 4 * std::size_t(P + 2) * W);
  Scratch s;
  s.u = buffer.data();
  s.v = s.u + ne * W;
  s.cos_a = s.v + ne * W;
  s.sin_a = s.cos_a + (P + 2) * W;
  s.cos_b = s.sin_a + (P + 2) * W;
  s.sin_b = s.cos_b + (P + 2) * W;
  return s;
}

}  // namespace

CLOG_SIMD_CLONES
void m2l_rotated_batch(const double* const* src_re, const double* const* src_im, const double (*d)[3],
                       const double* ratio, int count, int p, double* acc) {
  const Tables& t = tables(p);
  const std::size_t ne = expansion_size(p);
  const Scratch sc = scratch(p);
  double *u = sc.u, *v = sc.v, *cos_a = sc.cos_a, *sin_a = sc.sin_a, *cos_b = sc.cos_b, *sin_b = sc.sin_b;
  double inv_r[W];
  lane_frames(d, count, p, cos_a, sin_a, cos_b, sin_b, inv_r);  // idle lanes: d = ẑ, M = 0
  // M̃ = N ratio^n M as real vectors (degree n at n²: Re X^0, Re X^1, Im X^1, …), in the target's unit
  for (int w = 0; w < count; ++w) {
    const double* re = src_re[w];
    const double* im = src_im[w];
    double f = 1.0;
    for (int n = 0; n <= p; f *= ratio[w], ++n) {
      double* out = u + std::size_t(n) * n * W + w;
      out[0] = f * t.scale[n][0] * re[at(n, 0)];
      for (int m = 1; m <= n; ++m) {
        out[(2 * m - 1) * W] = f * t.scale[n][m] * re[at(n, m)];
        out[2 * m * W] = f * t.scale[n][m] * im[at(n, m)];
      }
    }
  }
  for (int w = count; w < W; ++w)
    for (std::size_t c = 0; c < ne; ++c) u[c * W + w] = 0.0;
  // into the frame of d: M̃' = conj T(G⁻¹) D(β) conj T(G) D(α) M̃
  phase(cos_a, sin_a, p, u);
  apply(t.forward_g, p, u, v);
  phase(cos_b, sin_b, p, v);
  apply(t.forward_g_inv, p, v, u);
  // along z: L̃'_k^l = (−1)^{k+l} r^{−(k+1)} Σ_{n=l}^{p−k} c(n, k, l) conj(M̃'_n^l) r^{−n}
  double rho[(P + 2) * W];  // r^{−j}
  lane_powers(inv_r, p + 1, rho);
  for (int n = 1; n <= p; ++n) {
    const Lanes f = load(rho + n * W);
    for (int c = 0; c < 2 * n + 1; ++c) store(u + (std::size_t(n) * n + c) * W, f * load(u + (std::size_t(n) * n + c) * W));
  }
  for (int k = 0; k <= p; ++k) {
    const Lanes f = load(rho + (k + 1) * W);
    for (int l = 0; l <= k; ++l) {
      const double* c = &t.translation[(std::size_t(l) * (P + 1) + k) * (P + 1)];
      const std::size_t column = l == 0 ? 0 : 2 * l - 1;  // Re M̃'_n^l at (n² + column) W
      Lanes sr0 = {}, sr1 = {}, si0 = {}, si1 = {};  // even and odd n: two independent sums
      int n = l;
      for (; n + 1 + k <= p; n += 2) {
        const double* m0 = u + (std::size_t(n) * n + column) * W;
        const double* m1 = u + (std::size_t(n + 1) * (n + 1) + column) * W;
        sr0 += c[n] * load(m0), sr1 += c[n + 1] * load(m1);
        if (l > 0) si0 += c[n] * load(m0 + W), si1 += c[n + 1] * load(m1 + W);
      }
      if (n + k <= p) {
        const double* m0 = u + (std::size_t(n) * n + column) * W;
        sr0 += c[n] * load(m0);
        if (l > 0) si0 += c[n] * load(m0 + W);
      }
      const double sign = ((k + l) & 1) ? -1.0 : 1.0;
      double* lr = v + (std::size_t(k) * k + column) * W;
      store(lr, sign * f * (sr0 + sr1));
      if (l > 0) store(lr + W, -sign * f * (si0 + si1));
    }
  }
  // out of the frame: L̃ = D(α) T(G⁻¹) D(β) T(G) L̃', added to the lanes of acc
  apply(t.back_g, p, v, u);
  phase(cos_b, sin_b, p, u);
  apply(t.back_g_inv, p, u, v);
  phase(cos_a, sin_a, p, v);
  for (std::size_t c = 0; c < ne; ++c) store(acc + c * W, load(acc + c * W) + load(v + c * W));
}

CLOG_SIMD_CLONES
void m2l_rotated_finish(const double* acc, int p, double* l_re, double* l_im) {
  const Tables& t = tables(p);
  for (int n = 0; n <= p; ++n) {
    const double* a = acc + std::size_t(n) * n * W;
    for (int c = 0; c < 2 * n + 1; ++c) {
      double sum = 0.0;
      for (int w = 0; w < W; ++w) sum += a[c * W + w];
      const int m = (c + 1) / 2;  // L = N L̃
      if (c == 0 || (c & 1)) l_re[at(n, m)] += t.scale[n][m] * sum;
      else l_im[at(n, m)] += t.scale[n][m] * sum;
    }
  }
}

CLOG_SIMD_CLONES
void m2m_rotated(const double* const* child_re, const double* const* child_im, const double (*shift)[3],
                 double ratio, int count, int p, double* parent_re, double* parent_im) {
  const Tables& t = tables(p);
  const Scratch sc = scratch(p);
  double *u = sc.u, *v = sc.v;
  double inv_r[W];
  lane_frames(shift, count, p, sc.cos_a, sc.sin_a, sc.cos_b, sc.sin_b, inv_r);
  // M̃ = N ratio^k M of each child (lane), in the parent's unit, as real vectors
  for (int w = 0; w < W; ++w) {
    double f = 1.0;
    for (int k = 0; k <= p; f *= ratio, ++k) {
      double* out = u + std::size_t(k) * k * W + w;
      const bool on = w < count;
      out[0] = on ? f * t.scale[k][0] * child_re[w][at(k, 0)] : 0.0;
      for (int m = 1; m <= k; ++m) {
        out[(2 * m - 1) * W] = on ? f * t.scale[k][m] * child_re[w][at(k, m)] : 0.0;
        out[2 * m * W] = on ? f * t.scale[k][m] * child_im[w][at(k, m)] : 0.0;
      }
    }
  }
  // into the frame of the shift (multipoles: M̃' = conj T(G⁻¹) D(β) conj T(G) D(α) M̃)
  phase(sc.cos_a, sc.sin_a, p, u);
  apply(t.forward_g, p, u, v);
  phase(sc.cos_b, sc.sin_b, p, v);
  apply(t.forward_g_inv, p, v, u);
  // along z, R_j^l(s ẑ) = δ_l0 s^j / j!: M̃''_n^m = Σ_{k=m}^{n} a(n, k, m) s^{n−k} M̃'_k^m
  double s[W], sp[(P + 1) * W];  // |shift|, and its powers s^j
  for (int w = 0; w < W; ++w) s[w] = 1.0 / inv_r[w];
  lane_powers(s, p, sp);
  for (int m = 0; m <= p; ++m)
    for (int n = m; n <= p; ++n) {
      const double* a = &t.shift[(std::size_t(m) * (P + 1) + n) * (P + 1)];
      const std::size_t column = m == 0 ? 0 : 2 * m - 1;
      Lanes sr = {}, si = {};
      for (int k = m; k <= n; ++k) {
        const Lanes f = a[k] * load(sp + (n - k) * W);
        const double* x = u + (std::size_t(k) * k + column) * W;
        sr += f * load(x);
        if (m > 0) si += f * load(x + W);
      }
      double* y = v + (std::size_t(n) * n + column) * W;
      store(y, sr);
      if (m > 0) store(y + W, si);
    }
  // back: the inverse map, D(−α) conj T(G⁻¹) D(−β) conj T(G)
  apply(t.forward_g, p, v, u);
  phase_inverse(sc.cos_b, sc.sin_b, p, u);
  apply(t.forward_g_inv, p, u, v);
  phase_inverse(sc.cos_a, sc.sin_a, p, v);
  for (int n = 0; n <= p; ++n) {  // M = M̃ / N, the lanes summed
    const double* x = v + std::size_t(n) * n * W;
    for (int c = 0; c < 2 * n + 1; ++c) {
      double sum = 0.0;
      for (int w = 0; w < W; ++w) sum += x[c * W + w];
      const int m = (c + 1) / 2;
      if (c == 0 || (c & 1)) parent_re[at(n, m)] += sum / t.scale[n][m];
      else parent_im[at(n, m)] += sum / t.scale[n][m];
    }
  }
}

CLOG_SIMD_CLONES
void l2l_rotated(const double* parent_re, const double* parent_im, const double (*shift)[3], double ratio,
                 int count, int p, double* const* child_re, double* const* child_im) {
  const Tables& t = tables(p);
  const Scratch sc = scratch(p);
  double *u = sc.u, *v = sc.v;
  double inv_r[W];
  lane_frames(shift, count, p, sc.cos_a, sc.sin_a, sc.cos_b, sc.sin_b, inv_r);
  // L̃ = L / N of the parent, the same in every lane
  for (int k = 0; k <= p; ++k) {
    double* out = u + std::size_t(k) * k * W;
    const double r0 = parent_re[at(k, 0)] / t.scale[k][0];
    for (int w = 0; w < W; ++w) out[w] = r0;
    for (int m = 1; m <= k; ++m) {
      const double re = parent_re[at(k, m)] / t.scale[k][m], im = parent_im[at(k, m)] / t.scale[k][m];
      for (int w = 0; w < W; ++w) out[(2 * m - 1) * W + w] = re, out[2 * m * W + w] = im;
    }
  }
  // into the frame of the shift (locals: the conjugate map, T(G⁻¹) D(−β) T(G) D(−α))
  phase_inverse(sc.cos_a, sc.sin_a, p, u);
  apply(t.back_g, p, u, v);
  phase_inverse(sc.cos_b, sc.sin_b, p, v);
  apply(t.back_g_inv, p, v, u);
  // along z: L̃''_j^m = Σ_{k=j}^{p} a(k, j, m) s^{k−j} L̃'_k^m
  double s[W], sp[(P + 1) * W];  // |shift|, and its powers s^j
  for (int w = 0; w < W; ++w) s[w] = 1.0 / inv_r[w];
  lane_powers(s, p, sp);
  for (int m = 0; m <= p; ++m)
    for (int j = m; j <= p; ++j) {
      const std::size_t column = m == 0 ? 0 : 2 * m - 1;
      Lanes sr = {}, si = {};
      for (int k = j; k <= p; ++k) {
        const Lanes f = t.shift[(std::size_t(m) * (P + 1) + k) * (P + 1) + j] * load(sp + (k - j) * W);
        const double* x = u + (std::size_t(k) * k + column) * W;
        sr += f * load(x);
        if (m > 0) si += f * load(x + W);
      }
      double* y = v + (std::size_t(j) * j + column) * W;
      store(y, sr);
      if (m > 0) store(y + W, si);
    }
  // back: D(α) T(G⁻¹) D(β) T(G)
  apply(t.back_g, p, v, u);
  phase(sc.cos_b, sc.sin_b, p, u);
  apply(t.back_g_inv, p, u, v);
  phase(sc.cos_a, sc.sin_a, p, v);
  // L = N L̃, in each child's unit (ratio^{j+1}), added to the children
  for (int w = 0; w < count; ++w) {
    double f = ratio;
    for (int j = 0; j <= p; f *= ratio, ++j) {
      const double* x = v + std::size_t(j) * j * W + w;
      child_re[w][at(j, 0)] += f * t.scale[j][0] * x[0];
      for (int m = 1; m <= j; ++m) {
        child_re[w][at(j, m)] += f * t.scale[j][m] * x[(2 * m - 1) * W];
        child_im[w][at(j, m)] += f * t.scale[j][m] * x[2 * m * W];
      }
    }
  }
}

}  // namespace clog::electrostatics::detail
