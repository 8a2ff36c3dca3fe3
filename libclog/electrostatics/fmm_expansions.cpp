#include "fmm_expansions.hpp"
#include "simd_clones.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define CLOG_M2L_AVX512 1
#endif


namespace clog::electrostatics::detail {

namespace {
inline std::size_t at(int n, int m) { return std::size_t(n * n + n + m); }
constexpr std::size_t scratch = expansion_size(max_expansion_order);
}  // namespace

void fill_negative(int p, double* re, double* im) {
  for (int n = 1; n <= p; ++n)
    for (int m = 1; m <= n; ++m) {
      const double sign = (m & 1) ? -1.0 : 1.0;
      re[at(n, -m)] = sign * re[at(n, m)];
      im[at(n, -m)] = -sign * im[at(n, m)];
    }
}

namespace {
/// Eight points at once (the lanes of one AVX-512 vector): their regular harmonics R_n^m for
/// m ≥ 0 in lane-minor layout, re[at(n, m) · lanes + w], each multiplied by scale[w]
/// (R_0^0 = scale), by the recurrences of Helgaker et al. Eq. 9.13.78–80.
constexpr int lanes = 8;
[[gnu::always_inline]] inline void regular_harmonics_lanes(const double* x, const double* y, const double* z, const double* scale,
                             int p, double* re, double* im) {
  constexpr int W = lanes;
  double r2[W];
#pragma omp simd
  for (int w = 0; w < W; ++w) r2[w] = x[w] * x[w] + y[w] * y[w] + z[w] * z[w], re[w] = scale[w], im[w] = 0.0;
  for (int m = 0; m <= p; ++m) {
    if (m > 0) {  // R_m^m = −(x + iy)/(2m) R_{m−1}^{m−1}
      const double* pr = re + at(m - 1, m - 1) * W;
      const double* pi = im + at(m - 1, m - 1) * W;
      double* qr = re + at(m, m) * W;
      double* qi = im + at(m, m) * W;
      const double f = -1.0 / (2.0 * m);
#pragma omp simd
      for (int w = 0; w < W; ++w) qr[w] = f * (x[w] * pr[w] - y[w] * pi[w]), qi[w] = f * (x[w] * pi[w] + y[w] * pr[w]);
    }
    if (m + 1 <= p) {  // R_{m+1}^m = z R_m^m
      const double* pr = re + at(m, m) * W;
      const double* pi = im + at(m, m) * W;
      double* qr = re + at(m + 1, m) * W;
      double* qi = im + at(m + 1, m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) qr[w] = z[w] * pr[w], qi[w] = z[w] * pi[w];
    }
    for (int n = m + 2; n <= p; ++n) {  // R_n^m = ((2n−1) z R_{n−1}^m − r² R_{n−2}^m)/((n+m)(n−m))
      const double f = 1.0 / (double(n + m) * double(n - m)), a = (2 * n - 1) * f;
      const double* p1r = re + at(n - 1, m) * W;
      const double* p1i = im + at(n - 1, m) * W;
      const double* p2r = re + at(n - 2, m) * W;
      const double* p2i = im + at(n - 2, m) * W;
      double* qr = re + at(n, m) * W;
      double* qi = im + at(n, m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        qr[w] = a * z[w] * p1r[w] - f * r2[w] * p2r[w];
        qi[w] = a * z[w] * p1i[w] - f * r2[w] * p2i[w];
      }
    }
  }
}

/// The coefficients of the recurrence R_n^m = a_nm z R_{n−1}^m − f_nm r² R_{n−2}^m (Helgaker et al.
/// Eq. 9.13.80): f_nm = 1/((n + m)(n − m)), a_nm = (2n − 1) f_nm, for n ≥ m + 2, n ≤ 41.
struct RegularRecurrence {
  double a[max_expansion_order + 2][max_expansion_order + 2] = {};
  double f[max_expansion_order + 2][max_expansion_order + 2] = {};
  RegularRecurrence() {
    for (int n = 2; n <= max_expansion_order + 1; ++n)
      for (int m = 0; m + 2 <= n; ++m) {
        f[n][m] = 1.0 / (double(n + m) * double(n - m));
        a[n][m] = (2 * n - 1) * f[n][m];
      }
  }
};
const RegularRecurrence& regular_recurrence() {
  static const RegularRecurrence table;
  return table;
}

/// Per-thread lane buffers for M2M and L2L, grown once.
double* lane_scratch(int p, int arrays) {
  thread_local std::vector<double> buffer;
  const std::size_t size = std::size_t(arrays) * expansion_size(p) * lanes;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

/// The regular harmonics of n points row by row: for each column m = 0 … p and row k = m … p,
/// calls row(k, m, re, im) with R_k^m of all points (arrays of n; the recurrences of Helgaker
/// et al. Eq. 9.13.78–80, vectorised over the points, two rows per point kept). dx … r2: the
/// points (and |·|²); dr, di: R_0^0 of each point on entry (1, or a charge), overwritten;
/// rows: scratch for 4n values.
template <class Row>
[[gnu::always_inline]] inline void regular_rows(const double* __restrict dx, const double* __restrict dy,
                                                const double* __restrict dz, const double* __restrict r2,
                                                std::size_t n, int p, double* __restrict dr,
                                                double* __restrict di, double* __restrict rows, Row&& row) {
  const RegularRecurrence& rec = regular_recurrence();
  for (int m = 0; m <= p; ++m) {
    row(m, m, static_cast<const double*>(dr), static_cast<const double*>(di));  // R_m^m
    double* p1r = rows;  // row k − 1
    double* p1i = rows + n;
    double* p2r = rows + 2 * n;  // row k − 2, overwritten by row k
    double* p2i = rows + 3 * n;
    if (m + 1 <= p) {
#pragma omp simd
      for (std::size_t j = 0; j < n; ++j) {
        p2r[j] = dr[j], p2i[j] = di[j];
        p1r[j] = dz[j] * dr[j], p1i[j] = dz[j] * di[j];  // R_{m+1}^m = z R_m^m
      }
      row(m + 1, m, static_cast<const double*>(p1r), static_cast<const double*>(p1i));
    }
    for (int k = m + 2; k <= p; ++k) {
      const double a = rec.a[k][m], f = rec.f[k][m];
#pragma omp simd
      for (std::size_t j = 0; j < n; ++j) {
        p2r[j] = a * dz[j] * p1r[j] - f * r2[j] * p2r[j];
        p2i[j] = a * dz[j] * p1i[j] - f * r2[j] * p2i[j];
      }
      row(k, m, static_cast<const double*>(p2r), static_cast<const double*>(p2i));
      std::swap(p1r, p2r), std::swap(p1i, p2i);
    }
    const double g = -1.0 / (2.0 * (m + 1));  // R_{m+1}^{m+1} = −(x + iy)/(2m + 2) R_m^m
#pragma omp simd
    for (std::size_t j = 0; j < n; ++j) {
      const double vr = dr[j], vi = di[j];
      dr[j] = g * (dx[j] * vr - dy[j] * vi), di[j] = g * (dx[j] * vi + dy[j] * vr);
    }
  }
}

/// The points relative to c in the unit h, their |·|², and R_0^0 = `start` (per point, or 1).
struct Points {
  double *dx, *dy, *dz, *r2, *dr, *di, *rows;
};
Points relative_points(const double* x, const double* y, const double* z, const double* start,
                       std::size_t n, const double* c, double inv_h, std::vector<double>& buffer,
                       std::size_t extra) {
  if (buffer.size() < (10 + extra) * n) buffer.resize((10 + extra) * n);
  Points pt{buffer.data(), buffer.data() + n, buffer.data() + 2 * n, buffer.data() + 3 * n,
            buffer.data() + 4 * n, buffer.data() + 5 * n, buffer.data() + 6 * n};
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    pt.dx[j] = (x[j] - c[0]) * inv_h, pt.dy[j] = (y[j] - c[1]) * inv_h, pt.dz[j] = (z[j] - c[2]) * inv_h;
    pt.r2[j] = pt.dx[j] * pt.dx[j] + pt.dy[j] * pt.dy[j] + pt.dz[j] * pt.dz[j];
    pt.dr[j] = start ? start[j] : 1.0, pt.di[j] = 0.0;
  }
  return pt;
}
}  // namespace

// All charges of the cell at once: M_n^m += Σ_j q_j conj(R_n^m(y_j − c)), each row of q R summed
// by a SIMD reduction.
CLOG_SIMD_CLONES
void p2m(const double* x, const double* y, const double* z, const double* q, std::size_t n,
         const double* c, double inv_h, int p, double* m_re, double* m_im) {
  thread_local std::vector<double> buffer;
  const Points pt = relative_points(x, y, z, q, n, c, inv_h, buffer, 0);
  regular_rows(pt.dx, pt.dy, pt.dz, pt.r2, n, p, pt.dr, pt.di, pt.rows,
               [&](int k, int m, const double* re, const double* im) {
                 double sr = 0.0, si = 0.0;
#pragma omp simd reduction(+ : sr, si)
                 for (std::size_t j = 0; j < n; ++j) sr += re[j], si += im[j];
                 m_re[at(k, m)] += sr, m_im[at(k, m)] -= si;
               });
}

namespace {
/// Fills the m < 0 entries of lane-minor coefficients from X_n^{−m} = (−1)^m conj(X_n^m).
[[gnu::always_inline]] inline void fill_negative_lanes(int p, double* re, double* im) {
  constexpr int W = lanes;
  for (int n = 1; n <= p; ++n)
    for (int m = 1; m <= n; ++m) {
      const double sign = (m & 1) ? -1.0 : 1.0;
      const double* pr = re + at(n, m) * W;
      const double* pi = im + at(n, m) * W;
      double* qr = re + at(n, -m) * W;
      double* qi = im + at(n, -m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) qr[w] = sign * pr[w], qi[w] = -sign * pi[w];
    }
}

/// R(shift_w) for all n ≤ p, m (lane-minor; idle lanes w ≥ count get a zero shift).
[[gnu::always_inline]] inline void shift_harmonics_lanes(const double (*shift)[3], int count, int p,
                                                         double* rr, double* ri) {
  double x[lanes], y[lanes], z[lanes], one[lanes];
  for (int w = 0; w < lanes; ++w) {
    const bool on = w < count;
    x[w] = on ? shift[w][0] : 0.0, y[w] = on ? shift[w][1] : 0.0, z[w] = on ? shift[w][2] : 0.0;
    one[w] = 1.0;
  }
  regular_harmonics_lanes(x, y, z, one, p, rr, ri);
  fill_negative_lanes(p, rr, ri);
}
}  // namespace

// The children in lanes: M'_n^m += Σ_w Σ_{k,l} M_k^l(w) conj(R_{n−k}^{m−l}(shift_w)).
CLOG_SIMD_CLONES
void m2m(const double* const* child_re, const double* const* child_im, const double (*shift)[3],
         double ratio, int count, int p, double* p_re, double* p_im) {
  constexpr int W = lanes;
  const std::size_t ne = expansion_size(p);
  double* rr = lane_scratch(p, 4);
  double* ri = rr + ne * W;
  double* mr = ri + ne * W;
  double* mi = mr + ne * W;
  shift_harmonics_lanes(shift, count, p, rr, ri);
  double f = 1.0;  // ratio^k: the children's multipoles in the parent's unit
  for (int k = 0; k <= p; f *= ratio, ++k)
    for (std::size_t c = at(k, -k); c <= at(k, k); ++c)
      for (int w = 0; w < W; ++w) {
        mr[c * W + w] = w < count ? f * child_re[w][c] : 0.0;
        mi[c * W + w] = w < count ? f * child_im[w][c] : 0.0;
      }
  for (int n = 0; n <= p; ++n)
    for (int m = 0; m <= n; ++m) {
      double sr[W] = {}, si[W] = {};
      for (int k = 0; k <= n; ++k) {
        const int j = n - k;
        const int l_lo = std::max(-k, m - j), l_hi = std::min(k, m + j);
        for (int l = l_lo; l <= l_hi; ++l) {  // M_k^l conj(R_j^{m−l})
          const double* ar = mr + at(k, l) * W;
          const double* ai = mi + at(k, l) * W;
          const double* br = rr + at(j, m - l) * W;
          const double* bi = ri + at(j, m - l) * W;
#pragma omp simd
          for (int w = 0; w < W; ++w) sr[w] += ar[w] * br[w] + ai[w] * bi[w], si[w] += ai[w] * br[w] - ar[w] * bi[w];
        }
      }
      double tr = 0.0, ti = 0.0;
      for (int w = 0; w < W; ++w) tr += sr[w], ti += si[w];
      p_re[at(n, m)] += tr;
      p_im[at(n, m)] += ti;
    }
}

#ifdef CLOG_M2L_AVX512
// GCC 12's _mm512_reduce_add_pd passes an undefined merge source: a -Wmaybe-uninitialized false
// positive once inlined (as in p2p_kernel.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The M2L contraction of m2l_batch in AVX-512 (one zmm = the eight lanes): four l at a time, the
// eight accumulators in registers, each M_n^m loaded once per block. Reads up to three
// coefficients past a row of I when k − l0 < 3 (inside the scratch buffer; those sums are dropped).
__attribute__((target("avx512f,fma"))) void m2l_contract_avx512(const double* mr, const double* mi,
                                                                 const double* ir, const double* ii, int p,
                                                                 double* l_re, double* l_im) {
  constexpr int W = m2l_lanes;
  for (int k = 0; k <= p; ++k) {
    const double sign = (k & 1) ? -1.0 : 1.0;
    for (int l0 = 0; l0 <= k; l0 += 4) {
      const int nl = std::min(4, k + 1 - l0);
      __m512d r0 = _mm512_setzero_pd(), r1 = r0, r2 = r0, r3 = r0, i0 = r0, i1 = r0, i2 = r0, i3 = r0;
      for (int n = 0; n <= p - k; ++n) {
        const double* a_re = mr + at(n, -n) * W;
        const double* a_im = mi + at(n, -n) * W;
        const double* b_re = ir + at(n + k, -n + l0) * W;
        const double* b_im = ii + at(n + k, -n + l0) * W;
        for (int t = 0; t < (2 * n + 1) * W; t += W) {
          const __m512d ar = _mm512_loadu_pd(a_re + t), ai = _mm512_loadu_pd(a_im + t);
#define CLOG_M2L_TERM(c, R, I)                                               \
  {                                                                          \
    const __m512d br = _mm512_loadu_pd(b_re + t + (c) * W);                  \
    const __m512d bi = _mm512_loadu_pd(b_im + t + (c) * W);                  \
    R = _mm512_fnmadd_pd(ai, bi, _mm512_fmadd_pd(ar, br, R));               \
    I = _mm512_fmadd_pd(ai, br, _mm512_fmadd_pd(ar, bi, I));                \
  }
          CLOG_M2L_TERM(0, r0, i0)
          CLOG_M2L_TERM(1, r1, i1)
          CLOG_M2L_TERM(2, r2, i2)
          CLOG_M2L_TERM(3, r3, i3)
#undef CLOG_M2L_TERM
        }
      }
      const __m512d re[4] = {r0, r1, r2, r3}, im[4] = {i0, i1, i2, i3};
      for (int c = 0; c < nl; ++c) {
        l_re[at(k, l0 + c)] += sign * _mm512_reduce_add_pd(re[c]);
        l_im[at(k, l0 + c)] += sign * _mm512_reduce_add_pd(im[c]);
      }
    }
  }
}
#pragma GCC diagnostic pop

bool m2l_have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
  return yes;
}
#endif


CLOG_SIMD_CLONES
void m2l_batch(const double* const* src_re, const double* const* src_im, const double (*d)[3],
               const double* ratio, int count, int p, double* l_re, double* l_im) {
  constexpr int W = m2l_lanes;
  const std::size_t ne = expansion_size(p);
  // per-thread scratch, grown once: I(d_w) and M_w in lane-minor layout, index·W + w
  thread_local std::vector<double> buffer;
  if (buffer.size() < 4 * ne * W) buffer.resize(4 * ne * W);
  double* ir = buffer.data();
  double* ii = ir + ne * W;
  double* mr = ii + ne * W;
  double* mi = mr + ne * W;
  double x[W], y[W], z[W], inv_r2[W];
  for (int w = 0; w < W; ++w) {  // idle lanes: a unit displacement and no multipole
    const bool on = w < count;
    x[w] = on ? d[w][0] : 1.0, y[w] = on ? d[w][1] : 0.0, z[w] = on ? d[w][2] : 0.0;
    inv_r2[w] = 1.0 / (x[w] * x[w] + y[w] * y[w] + z[w] * z[w]);
  }
  for (int w = 0; w < W; ++w) {
    double f = 1.0;  // ratio^n: the source's multipole in the target's unit
    for (int n = 0; n <= p; f *= w < count ? ratio[w] : 0.0, ++n)
      for (std::size_t c = at(n, -n); c <= at(n, n); ++c) {
        mr[c * W + w] = w < count ? f * src_re[w][c] : 0.0;
        mi[c * W + w] = w < count ? f * src_im[w][c] : 0.0;
      }
  }
  // irregular harmonics, lane by lane in step (Helgaker et al. Eq. 9.13.81–83): I_0^0 = 1/r,
  // I_m^m = −(2m−1)(x + iy)/r² I_{m−1}^{m−1}, I_{m+1}^m = (2m+1) z/r² I_m^m,
  // I_n^m = ((2n−1) z I_{n−1}^m − ((n−1)² − m²) I_{n−2}^m)/r²
#pragma omp simd
  for (int w = 0; w < W; ++w) ir[w] = std::sqrt(inv_r2[w]), ii[w] = 0.0;
  for (int m = 0; m <= p; ++m) {
    if (m > 0) {
      double* pr = ir + at(m - 1, m - 1) * W;
      double* pi = ii + at(m - 1, m - 1) * W;
      double* qr = ir + at(m, m) * W;
      double* qi = ii + at(m, m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        const double f = -(2 * m - 1) * inv_r2[w];
        qr[w] = f * (x[w] * pr[w] - y[w] * pi[w]);
        qi[w] = f * (x[w] * pi[w] + y[w] * pr[w]);
      }
    }
    if (m + 1 <= p) {
      double* pr = ir + at(m, m) * W;
      double* pi = ii + at(m, m) * W;
      double* qr = ir + at(m + 1, m) * W;
      double* qi = ii + at(m + 1, m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        const double f = (2 * m + 1) * z[w] * inv_r2[w];
        qr[w] = f * pr[w], qi[w] = f * pi[w];
      }
    }
    for (int n = m + 2; n <= p; ++n) {
      const double b = double((n - 1) * (n - 1) - m * m);
      double* p1r = ir + at(n - 1, m) * W;
      double* p1i = ii + at(n - 1, m) * W;
      double* p2r = ir + at(n - 2, m) * W;
      double* p2i = ii + at(n - 2, m) * W;
      double* qr = ir + at(n, m) * W;
      double* qi = ii + at(n, m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        const double a = (2 * n - 1) * z[w];
        qr[w] = inv_r2[w] * (a * p1r[w] - b * p2r[w]);
        qi[w] = inv_r2[w] * (a * p1i[w] - b * p2i[w]);
      }
    }
  }
  for (int n = 1; n <= p; ++n)
    for (int m = 1; m <= n; ++m) {
      const double sign = (m & 1) ? -1.0 : 1.0;
      double* pr = ir + at(n, m) * W;
      double* pi = ii + at(n, m) * W;
      double* qr = ir + at(n, -m) * W;
      double* qi = ii + at(n, -m) * W;
#pragma omp simd
      for (int w = 0; w < W; ++w) qr[w] = sign * pr[w], qi[w] = -sign * pi[w];
    }
  // L_k^l += (−1)^k Σ_{n ≤ p−k, m} M_n^m I_{n+k}^{m+l}, summed over the lanes at the end. Blocks
  // of LB consecutive l share each M_n^m (their I_{n+k}^{m+l} are neighbours in memory), so that
  // the accumulators stay in registers and each M load serves LB complex products.
#ifdef CLOG_M2L_AVX512
  if (m2l_have_avx512()) {
    m2l_contract_avx512(mr, mi, ir, ii, p, l_re, l_im);
    return;
  }
#endif
  constexpr int LB = 4;
  for (int k = 0; k <= p; ++k) {
    const double sign = (k & 1) ? -1.0 : 1.0;
    for (int l0 = 0; l0 <= k; l0 += LB) {
      const int nl = std::min(LB, k + 1 - l0);
      double sr[LB][W] = {}, si[LB][W] = {};
      for (int n = 0; n <= p - k; ++n)
        for (int m = -n; m <= n; ++m) {
          const double* ar = mr + at(n, m) * W;
          const double* ai = mi + at(n, m) * W;
          const double* br = ir + at(n + k, m + l0) * W;  // I_{n+k}^{m+l0+b} at br + b W
          const double* bi = ii + at(n + k, m + l0) * W;
          if (nl == LB) {
            for (int c = 0; c < LB; ++c)
#pragma omp simd
              for (int w = 0; w < W; ++w) {
                sr[c][w] += ar[w] * br[c * W + w] - ai[w] * bi[c * W + w];
                si[c][w] += ar[w] * bi[c * W + w] + ai[w] * br[c * W + w];
              }
          } else {
            for (int c = 0; c < nl; ++c)
#pragma omp simd
              for (int w = 0; w < W; ++w) {
                sr[c][w] += ar[w] * br[c * W + w] - ai[w] * bi[c * W + w];
                si[c][w] += ar[w] * bi[c * W + w] + ai[w] * br[c * W + w];
              }
          }
        }
      for (int c = 0; c < nl; ++c) {
        double tr = 0.0, ti = 0.0;
        for (int w = 0; w < W; ++w) tr += sr[c][w], ti += si[c][w];
        l_re[at(k, l0 + c)] += sign * tr;
        l_im[at(k, l0 + c)] += sign * ti;
      }
    }
  }
}

// The children in lanes: L'_j^s(w) += Σ_{k ≥ j, l} L_k^l conj(R_{k−j}^{l−s}(shift_w)).
CLOG_SIMD_CLONES
void l2l(const double* p_re, const double* p_im, const double (*shift)[3], double ratio, int count,
         int p, double* const* child_re, double* const* child_im) {
  constexpr int W = lanes;
  const std::size_t ne = expansion_size(p);
  double* rr = lane_scratch(p, 2);
  double* ri = rr + ne * W;
  shift_harmonics_lanes(shift, count, p, rr, ri);
  double f = ratio;  // ratio^{j+1}: the children's local expansions in their own unit
  for (int j = 0; j <= p; f *= ratio, ++j)
    for (int s = 0; s <= j; ++s) {
      double sr[W] = {}, si[W] = {};
      for (int k = j; k <= p; ++k) {
        const int d = k - j;
        const int l_lo = std::max(-k, s - d), l_hi = std::min(k, s + d);
        for (int l = l_lo; l <= l_hi; ++l) {  // L_k^l conj(R_{k−j}^{l−s})
          const double ar = p_re[at(k, l)], ai = p_im[at(k, l)];
          const double* br = rr + at(d, l - s) * W;
          const double* bi = ri + at(d, l - s) * W;
#pragma omp simd
          for (int w = 0; w < W; ++w) sr[w] += ar * br[w] + ai * bi[w], si[w] += ai * br[w] - ar * bi[w];
        }
      }
      for (int w = 0; w < count; ++w) child_re[w][at(j, s)] += f * sr[w], child_im[w][at(j, s)] += f * si[w];
    }
}

// Like P2M, row by row of each column of R_n^m(x_i − c), all targets of the cell at once. With
// the m < 0 terms folded onto m ≥ 0 by X_n^{−m} = (−1)^m conj(X_n^m), each R_n^m adds
//   φ += w_m Re(L_n^m conj(R_n^m)),                 w_0 = 1, w_{m>0} = 2,
//   L'_1^0 += w_m Re(L_{n+1}^m conj(R_n^m)),
//   L'_1^1 += L_{n+1}^{m+1} conj(R_n^m) − [m ≥ 1] conj(L_{n+1}^{m−1}) R_n^m,
// the degree-1 coefficients of L shifted to x_i (L'_j^s = Σ L_k^l conj(R_{k−j}^{l−s})); E = −∇φ =
// (Re L'_1^1, Im L'_1^1, −L'_1^0).
CLOG_SIMD_CLONES
void l2p(const double* l_re, const double* l_im, const double* c, double inv_h, int p,
         const double* x, const double* y, const double* z, std::size_t n, double* ex, double* ey,
         double* ez, double* phi) {
  thread_local std::vector<double> buffer;
  const Points pt = relative_points(x, y, z, nullptr, n, c, inv_h, buffer, 4);
  double* __restrict ph = pt.rows + 4 * n;  // the sums φ, L'_1^0, L'_1^1 of each target
  double* __restrict g0 = ph + n;
  double* __restrict g1r = g0 + n;
  double* __restrict g1i = g1r + n;
  std::fill(ph, ph + 4 * n, 0.0);
  regular_rows(pt.dx, pt.dy, pt.dz, pt.r2, n, p, pt.dr, pt.di, pt.rows,
               [&](int k, int m, const double* vr, const double* vi) {
                 const double wm = m == 0 ? 1.0 : 2.0;
                 const double lr = l_re[at(k, m)], li = l_im[at(k, m)];
                 const bool up = k + 1 <= p;
                 const double ur = up ? l_re[at(k + 1, m)] : 0.0, ui = up ? l_im[at(k + 1, m)] : 0.0;
                 const double sr = up ? l_re[at(k + 1, m + 1)] : 0.0, si = up ? l_im[at(k + 1, m + 1)] : 0.0;
                 const double tr = up && m >= 1 ? l_re[at(k + 1, m - 1)] : 0.0;
                 const double ti = up && m >= 1 ? l_im[at(k + 1, m - 1)] : 0.0;
#pragma omp simd
                 for (std::size_t j = 0; j < n; ++j) {
                   ph[j] += wm * (lr * vr[j] + li * vi[j]);
                   g0[j] += wm * (ur * vr[j] + ui * vi[j]);
                   g1r[j] += sr * vr[j] + si * vi[j] - (tr * vr[j] + ti * vi[j]);
                   g1i[j] += si * vr[j] - sr * vi[j] - (tr * vi[j] - ti * vr[j]);
                 }
               });
  const double inv_h2 = inv_h * inv_h;  // φ in the unit h: 1/h; its gradient: 1/h²
  for (std::size_t j = 0; j < n; ++j)
    phi[j] += inv_h * ph[j], ex[j] += inv_h2 * g1r[j], ey[j] += inv_h2 * g1i[j], ez[j] -= inv_h2 * g0[j];
}

}  // namespace clog::electrostatics::detail
