#include "fmm_expansions.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define CLOG_M2L_AVX512 1
#endif

// Function multiversioning: the library is built for the baseline ISA; the lane loops below are
// compiled also for AVX2 and AVX-512 and the best one is picked at load time.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define CLOG_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define CLOG_SIMD_CLONES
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

/// Loads up to eight points relative to c into lanes (idle lanes: the centre itself, scale 0).
[[gnu::always_inline]] inline int load_lanes(const double* x, const double* y, const double* z, const double* q, std::size_t j0,
               std::size_t n, const double* c, double* lx, double* ly, double* lz, double* lq) {
  const int count = int(std::min<std::size_t>(lanes, n - j0));
  for (int w = 0; w < lanes; ++w) {
    const bool on = w < count;
    lx[w] = on ? x[j0 + w] - c[0] : 0.0, ly[w] = on ? y[j0 + w] - c[1] : 0.0;
    lz[w] = on ? z[j0 + w] - c[2] : 0.0, lq[w] = on ? (q ? q[j0 + w] : 1.0) : 0.0;
  }
  return count;
}

/// One column m of the regular harmonics for eight points: given R_m^m in (dr, di), writes R_n^m
/// for n = m … p to (re, im)[(n − m) · lanes + w] (the recurrences of regular_harmonics_lanes), and
/// steps (dr, di) on to R_{m+1}^{m+1}. The column-by-column order keeps the working set in L1.
[[gnu::always_inline]] inline void regular_column_lanes(const double* x, const double* y, const double* z,
                                                        const double* r2, int m, int p, double* dr,
                                                        double* di, double* re, double* im) {
  constexpr int W = lanes;
#pragma omp simd
  for (int w = 0; w < W; ++w) re[w] = dr[w], im[w] = di[w];
  if (m + 1 <= p) {
#pragma omp simd
    for (int w = 0; w < W; ++w) re[W + w] = z[w] * dr[w], im[W + w] = z[w] * di[w];
  }
  for (int n = m + 2; n <= p; ++n) {  // R_n^m = ((2n−1) z R_{n−1}^m − r² R_{n−2}^m)/((n+m)(n−m))
    const double f = 1.0 / (double(n + m) * double(n - m)), a = (2 * n - 1) * f;
    double* q_re = re + (n - m) * W;
    double* q_im = im + (n - m) * W;
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      q_re[w] = a * z[w] * q_re[w - W] - f * r2[w] * q_re[w - 2 * W];
      q_im[w] = a * z[w] * q_im[w - W] - f * r2[w] * q_im[w - 2 * W];
    }
  }
  const double f = -1.0 / (2.0 * (m + 1));  // R_{m+1}^{m+1} = −(x + iy)/(2m + 2) R_m^m
#pragma omp simd
  for (int w = 0; w < W; ++w) {
    const double r = dr[w], i = di[w];
    dr[w] = f * (x[w] * r - y[w] * i), di[w] = f * (x[w] * i + y[w] * r);
  }
}

/// Per-thread lane buffers for M2M and L2L, grown once.
double* lane_scratch(int p, int arrays) {
  thread_local std::vector<double> buffer;
  const std::size_t size = std::size_t(arrays) * expansion_size(p) * lanes;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}
}  // namespace

// Column by column (m), eight charges per pass: M_n^m += Σ_j q_j conj(R_n^m(y_j − c)), the lanes
// of each column summed at its end. The charges' running R_m^m (scaled by q) are kept per charge.
CLOG_SIMD_CLONES
void p2m(const double* x, const double* y, const double* z, const double* q, std::size_t n,
         const double* c, int p, double* m_re, double* m_im) {
  constexpr int W = lanes;
  const std::size_t groups = (n + W - 1) / W, col = std::size_t(p + 1) * W;
  thread_local std::vector<double> buffer;
  const std::size_t size = 6 * groups * W + 2 * col + 2 * col;
  if (buffer.size() < size) buffer.resize(size);
  double* px = buffer.data();
  double* py = px + groups * W;
  double* pz = py + groups * W;
  double* pr2 = pz + groups * W;
  double* dr = pr2 + groups * W;  // R_m^m of each charge
  double* di = dr + groups * W;
  double* cr = di + groups * W;  // one column of R, then its lane sums
  double* ci = cr + col;
  double* sr = ci + col;
  double* si = sr + col;
  for (std::size_t g = 0; g < groups; ++g)
    load_lanes(x, y, z, q, g * W, n, c, px + g * W, py + g * W, pz + g * W, dr + g * W);
  for (std::size_t k = 0; k < groups * W; ++k)
    pr2[k] = px[k] * px[k] + py[k] * py[k] + pz[k] * pz[k], di[k] = 0.0;
  for (int m = 0; m <= p; ++m) {
    const std::size_t rows = std::size_t(p + 1 - m) * W;
    std::fill(sr, sr + rows, 0.0);
    std::fill(si, si + rows, 0.0);
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t o = g * W;
      regular_column_lanes(px + o, py + o, pz + o, pr2 + o, m, p, dr + o, di + o, cr, ci);
#pragma omp simd
      for (std::size_t t = 0; t < rows; ++t) sr[t] += cr[t], si[t] += ci[t];
    }
    for (int k = m; k <= p; ++k) {
      double a = 0.0, b = 0.0;
      for (int w = 0; w < W; ++w) a += sr[(k - m) * W + w], b += si[(k - m) * W + w];
      m_re[at(k, m)] += a;
      m_im[at(k, m)] -= b;
    }
  }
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
         int count, int p, double* p_re, double* p_im) {
  constexpr int W = lanes;
  const std::size_t ne = expansion_size(p);
  double* rr = lane_scratch(p, 4);
  double* ri = rr + ne * W;
  double* mr = ri + ne * W;
  double* mi = mr + ne * W;
  shift_harmonics_lanes(shift, count, p, rr, ri);
  for (int w = 0; w < W; ++w)
    for (std::size_t c = 0; c < ne; ++c) {
      mr[c * W + w] = w < count ? child_re[w][c] : 0.0;
      mi[c * W + w] = w < count ? child_im[w][c] : 0.0;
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
               int count, int p, double* l_re, double* l_im) {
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
  for (int w = 0; w < W; ++w)
    for (std::size_t c = 0; c < ne; ++c) {
      mr[c * W + w] = w < count ? src_re[w][c] : 0.0;
      mi[c * W + w] = w < count ? src_im[w][c] : 0.0;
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
void l2l(const double* p_re, const double* p_im, const double (*shift)[3], int count, int p,
         double* const* child_re, double* const* child_im) {
  constexpr int W = lanes;
  const std::size_t ne = expansion_size(p);
  double* rr = lane_scratch(p, 2);
  double* ri = rr + ne * W;
  shift_harmonics_lanes(shift, count, p, rr, ri);
  for (int j = 0; j <= p; ++j)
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
      for (int w = 0; w < count; ++w) child_re[w][at(j, s)] += sr[w], child_im[w][at(j, s)] += si[w];
    }
}

// Eight targets per pass (lanes), the m < 0 terms folded onto m > 0 by X_n^{−m} = (−1)^m conj(X_n^m):
//   φ = Σ_k Σ_{l ≥ 0} w_l Re(L_k^l conj(R_k^l)),  w_0 = 1, w_{l>0} = 2,
//   L'_1^0 = Σ_k Σ_{0 ≤ l ≤ k−1} w_l Re(L_k^l conj(R_{k−1}^l)),
//   L'_1^1 = Σ_k [Σ_{1 ≤ l ≤ k} L_k^l conj(R_{k−1}^{l−1}) − Σ_{0 ≤ l ≤ k−2} conj(L_k^l) R_{k−1}^{l+1}].
// The harmonics are made column by column (l), three columns (l − 1, l, l + 1) at a time.
CLOG_SIMD_CLONES
void l2p(const double* l_re, const double* l_im, const double* c, int p, const double* x,
         const double* y, const double* z, std::size_t n, double* ex, double* ey, double* ez,
         double* phi) {
  constexpr int W = lanes;
  const std::size_t col = std::size_t(p + 2) * W;
  thread_local std::vector<double> buffer;
  if (buffer.size() < 6 * col) buffer.resize(6 * col);
  // column l holds R_k^l at [(k − l) W + w]; prev = l − 1, cur = l, next = l + 1
  double* prev_re = buffer.data();
  double* prev_im = prev_re + col;
  double* cur_re = prev_im + col;
  double* cur_im = cur_re + col;
  double* next_re = cur_im + col;
  double* next_im = next_re + col;
  double lx[W], ly[W], lz[W], one[W], r2[W], dr[W], di[W];
  for (std::size_t i0 = 0; i0 < n; i0 += W) {
    const int count = load_lanes(x, y, z, nullptr, i0, n, c, lx, ly, lz, one);
#pragma omp simd
    for (int w = 0; w < W; ++w) r2[w] = lx[w] * lx[w] + ly[w] * ly[w] + lz[w] * lz[w], dr[w] = 1.0, di[w] = 0.0;
    double ph[W] = {}, g0[W] = {}, g1r[W] = {}, g1i[W] = {};
    regular_column_lanes(lx, ly, lz, r2, 0, p, dr, di, cur_re, cur_im);
    for (int l = 0; l <= p; ++l) {
      if (l + 1 <= p) regular_column_lanes(lx, ly, lz, r2, l + 1, p, dr, di, next_re, next_im);
      const double wl = l == 0 ? 1.0 : 2.0;
      for (int k = l; k <= p; ++k) {
        const double ar = l_re[at(k, l)], ai = l_im[at(k, l)];
        const double* br = cur_re + (k - l) * W;
        const double* bi = cur_im + (k - l) * W;
#pragma omp simd
        for (int w = 0; w < W; ++w) ph[w] += wl * (ar * br[w] + ai * bi[w]);
        if (k >= l + 1) {  // w_l Re(L_k^l conj(R_{k−1}^l))
#pragma omp simd
          for (int w = 0; w < W; ++w) g0[w] += wl * (ar * br[w - W] + ai * bi[w - W]);
        }
        if (l >= 1) {  // L_k^l conj(R_{k−1}^{l−1})
          const double* cr = prev_re + (k - l) * W;
          const double* ci = prev_im + (k - l) * W;
#pragma omp simd
          for (int w = 0; w < W; ++w) g1r[w] += ar * cr[w] + ai * ci[w], g1i[w] += ai * cr[w] - ar * ci[w];
        }
        if (k >= l + 2) {  // − conj(L_k^l) R_{k−1}^{l+1}
          const double* cr = next_re + (k - l - 2) * W;
          const double* ci = next_im + (k - l - 2) * W;
#pragma omp simd
          for (int w = 0; w < W; ++w) g1r[w] -= ar * cr[w] + ai * ci[w], g1i[w] -= ar * ci[w] - ai * cr[w];
        }
      }
      std::swap(prev_re, cur_re), std::swap(prev_im, cur_im);
      std::swap(cur_re, next_re), std::swap(cur_im, next_im);
    }
    for (int w = 0; w < count; ++w) {
      phi[i0 + w] += ph[w];
      ex[i0 + w] += g1r[w];
      ey[i0 + w] += g1i[w];
      ez[i0 + w] -= g0[w];
    }
  }
}

}  // namespace clog::electrostatics::detail
