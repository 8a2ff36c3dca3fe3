#include "p2p_kernel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "clog/core/error.hpp"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define CLOG_P2P_X86 1
#endif

namespace clog::electrostatics::detail {

namespace {

// Minimum image along the periodic axes: L and 1/L per axis, both 0 on an open axis (d − 0·round(0)
// = d), so one code path serves any combination of periodic axes.
struct Wrap {
  double L[3] = {0, 0, 0}, inv[3] = {0, 0, 0};
};

// Portable path: one target at a time, the source loop vectorised by the compiler (1/√ in full
// precision). MinImage: each displacement reduced to its nearest image (Wrap).
template <bool MinImage = false>
void p2p_portable(const TargetArrays& t, std::size_t nt, const SourceArrays& s, std::size_t ns,
                  std::ptrdiff_t self_offset, const Wrap& w = {}) {
  for (std::size_t i = 0; i < nt; ++i) {
    const double xi = t.x[i], yi = t.y[i], zi = t.z[i], ri = t.r ? t.r[i] : 0.0;
    const std::ptrdiff_t self = std::ptrdiff_t(i) + self_offset;
    double ex = 0, ey = 0, ez = 0, phi = 0;
#pragma omp simd reduction(+ : ex, ey, ez, phi)
    for (std::size_t j = 0; j < ns; ++j) {
      double dx = xi - s.x[j], dy = yi - s.y[j], dz = zi - s.z[j];
      if constexpr (MinImage) {
        dx -= w.L[0] * std::nearbyint(dx * w.inv[0]);
        dy -= w.L[1] * std::nearbyint(dy * w.inv[1]);
        dz -= w.L[2] * std::nearbyint(dz * w.inv[2]);
      }
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double sij = ri + (s.r ? s.r[j] : 0.0);
      const double rho2 = r2 > sij * sij ? r2 : sij * sij;
      const bool skip = rho2 <= 0.0 || std::ptrdiff_t(j) == self;
      const double inv = skip ? 0.0 : 1.0 / std::sqrt(rho2);
      const double qf = s.q[j] * inv * inv * inv;
      ex += qf * dx;
      ey += qf * dy;
      ez += qf * dz;
      phi += qf * (3.0 * rho2 - r2);
    }
    t.ex[i] += ex;
    t.ey[i] += ey;
    t.ez[i] += ez;
    if (t.phi) t.phi[i] += 0.5 * phi;
  }
}

void p2p_mutual_portable(const TargetArrays& t, const double* tq, std::size_t nt,
                         const SourceArrays& s, const SumArrays& o, std::size_t ns) {
  for (std::size_t i = 0; i < nt; ++i) {
    const double xi = t.x[i], yi = t.y[i], zi = t.z[i], ri = t.r ? t.r[i] : 0.0, qi = tq[i];
    double ex = 0, ey = 0, ez = 0, phi = 0;
    for (std::size_t j = 0; j < ns; ++j) {
      const double dx = xi - s.x[j], dy = yi - s.y[j], dz = zi - s.z[j];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double sij = ri + (s.r ? s.r[j] : 0.0);
      const double rho2 = r2 > sij * sij ? r2 : sij * sij;
      const double inv = rho2 <= 0.0 ? 0.0 : 1.0 / std::sqrt(rho2);
      const double inv3 = inv * inv * inv, g = 0.5 * (3.0 * rho2 - r2) * inv3;
      const double qf = s.q[j] * inv3, w = qi * inv3;
      ex += qf * dx, ey += qf * dy, ez += qf * dz, phi += s.q[j] * g;
      o.ex[j] -= w * dx, o.ey[j] -= w * dy, o.ez[j] -= w * dz;
      if (o.phi) o.phi[j] += qi * g;
    }
    t.ex[i] += ex, t.ey[i] += ey, t.ez[i] += ez;
    if (t.phi) t.phi[i] += phi;
  }
}

#ifdef CLOG_P2P_X86
// 1/√x in the lanes `use` (0 elsewhere; those take √1), correctly rounded by vsqrtpd and vdivpd.
__attribute__((target("avx2,fma"), always_inline)) inline __m256d inverse_sqrt_avx2(__m256d x, __m256d use) {
  const __m256d one = _mm256_set1_pd(1.0);
  return _mm256_and_pd(use, _mm256_div_pd(one, _mm256_sqrt_pd(_mm256_blendv_pd(one, x, use))));
}

// AVX2 + FMA path (CPUs without AVX-512): four targets per vector and two vectors per pass, the
// sources broadcast one by one, as the AVX-512 path; 1/ρ correctly rounded (inverse_sqrt_avx2:
// on Zen 3 faster than a vrsqrtps estimate refined to full precision, 3.6–5.2 against 5.4–6.5 ns
// per pair on the minimum-image sum of 1183 spheres, one thread beside two other jobs). Lanes
// that are idle, the target itself or ρ = 0 contribute 0.
// MinImage: each displacement reduced to its nearest image (Wrap; vroundpd to nearest).
template <bool Radii, bool Potential, bool MinImage = false>
__attribute__((target("avx2,fma"))) void p2p_avx2(const TargetArrays& t, std::size_t nt, const SourceArrays& s,
                                                 std::size_t ns, std::ptrdiff_t self_offset, const Wrap& w = {}) {
  const __m256d zero = _mm256_setzero_pd(), three = _mm256_set1_pd(3.0);
  const __m256i lane = _mm256_set_epi64x(3, 2, 1, 0);
  const __m256d L[3] = {_mm256_set1_pd(w.L[0]), _mm256_set1_pd(w.L[1]), _mm256_set1_pd(w.L[2])};
  const __m256d invL[3] = {_mm256_set1_pd(w.inv[0]), _mm256_set1_pd(w.inv[1]), _mm256_set1_pd(w.inv[2])};
  constexpr int T = 2;  // target vectors per pass
  for (std::size_t i0 = 0; i0 < nt; i0 += 4 * T) {
    __m256d xi[T], yi[T], zi[T], ri[T], ex[T], ey[T], ez[T], ph[T], valid[T];
    __m256i iv[T], load[T];
    for (int a = 0; a < T; ++a) {
      const std::size_t i = i0 + 4 * std::size_t(a);
      const std::int64_t left = i >= nt ? 0 : std::int64_t(nt - i);
      load[a] = _mm256_cmpgt_epi64(_mm256_set1_epi64x(left), lane);  // lanes i + k < nt
      valid[a] = _mm256_castsi256_pd(load[a]);
      xi[a] = _mm256_maskload_pd(t.x + i, load[a]);
      yi[a] = _mm256_maskload_pd(t.y + i, load[a]);
      zi[a] = _mm256_maskload_pd(t.z + i, load[a]);
      ri[a] = Radii ? _mm256_maskload_pd(t.r + i, load[a]) : zero;
      ex[a] = ey[a] = ez[a] = ph[a] = zero;
      iv[a] = _mm256_add_epi64(_mm256_set1_epi64x(std::int64_t(i) + self_offset), lane);
    }
    const std::ptrdiff_t self_lo = std::ptrdiff_t(i0) + self_offset;
    for (std::size_t j = 0; j < ns; ++j) {
      const __m256d xj = _mm256_set1_pd(s.x[j]), yj = _mm256_set1_pd(s.y[j]), zj = _mm256_set1_pd(s.z[j]),
                    qj = _mm256_set1_pd(s.q[j]);
      const bool self_here = std::size_t(std::ptrdiff_t(j) - self_lo) < std::size_t(4 * T);
      for (int a = 0; a < T; ++a) {
        __m256d dx = _mm256_sub_pd(xi[a], xj), dy = _mm256_sub_pd(yi[a], yj), dz = _mm256_sub_pd(zi[a], zj);
        if constexpr (MinImage) {
          constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
          dx = _mm256_fnmadd_pd(L[0], _mm256_round_pd(_mm256_mul_pd(dx, invL[0]), nearest), dx);
          dy = _mm256_fnmadd_pd(L[1], _mm256_round_pd(_mm256_mul_pd(dy, invL[1]), nearest), dy);
          dz = _mm256_fnmadd_pd(L[2], _mm256_round_pd(_mm256_mul_pd(dz, invL[2]), nearest), dz);
        }
        const __m256d r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
        __m256d rho2 = r2;
        if constexpr (Radii) {
          const __m256d sij = _mm256_add_pd(ri[a], _mm256_set1_pd(s.r[j]));
          rho2 = _mm256_max_pd(r2, _mm256_mul_pd(sij, sij));
        }
        __m256d use = _mm256_and_pd(valid[a], _mm256_cmp_pd(rho2, zero, _CMP_GT_OQ));
        if (self_here)
          use = _mm256_andnot_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(iv[a], _mm256_set1_epi64x(std::int64_t(j)))), use);
        const __m256d inv = inverse_sqrt_avx2(rho2, use);
        const __m256d q_inv = _mm256_mul_pd(qj, inv);
        const __m256d qf = _mm256_mul_pd(q_inv, _mm256_mul_pd(inv, inv));
        ex[a] = _mm256_fmadd_pd(qf, dx, ex[a]);
        ey[a] = _mm256_fmadd_pd(qf, dy, ey[a]);
        ez[a] = _mm256_fmadd_pd(qf, dz, ez[a]);
        if constexpr (Potential && Radii)  // q (3ρ² − r²)/ρ³, halved at the end
          ph[a] = _mm256_fmadd_pd(qf, _mm256_fmsub_pd(three, rho2, r2), ph[a]);
        else if constexpr (Potential)  // ρ = r: q/r
          ph[a] = _mm256_add_pd(ph[a], q_inv);
      }
    }
    const __m256d phi_scale = _mm256_set1_pd(Radii ? 0.5 : 1.0);
    for (int a = 0; a < T; ++a) {
      const std::size_t i = i0 + 4 * std::size_t(a);
      if (i >= nt) break;
      double* out[4] = {t.ex + i, t.ey + i, t.ez + i, t.phi + i};
      const __m256d sums[4] = {ex[a], ey[a], ez[a], _mm256_mul_pd(phi_scale, ph[a])};
      for (int c = 0; c < (Potential ? 4 : 3); ++c)
        _mm256_maskstore_pd(out[c], load[a], _mm256_add_pd(_mm256_maskload_pd(out[c], load[a]), sums[c]));
    }
  }
}

// One target (broadcast xi … ri) against the four sources of a vector (lanes `valid`): the
// target's sums ex … ph and the sources' sums sx … sp updated (Newton's third law).
template <bool Radii, bool Potential>
__attribute__((target("avx2,fma"), always_inline)) inline void mutual_block_avx2(
    __m256d xi, __m256d yi, __m256d zi, __m256d qi, __m256d ri, __m256d xj, __m256d yj, __m256d zj, __m256d qj,
    __m256d rj, __m256d valid, __m256d& ex, __m256d& ey, __m256d& ez, __m256d& ph, __m256d& sx, __m256d& sy,
    __m256d& sz, __m256d& sp) {
  const __m256d zero = _mm256_setzero_pd(), half = _mm256_set1_pd(0.5);
  const __m256d dx = _mm256_sub_pd(xi, xj), dy = _mm256_sub_pd(yi, yj), dz = _mm256_sub_pd(zi, zj);
  const __m256d r2 = _mm256_fmadd_pd(dz, dz, _mm256_fmadd_pd(dy, dy, _mm256_mul_pd(dx, dx)));
  __m256d rho2 = r2;
  if constexpr (Radii) {
    const __m256d sij = _mm256_add_pd(ri, rj);
    rho2 = _mm256_max_pd(r2, _mm256_mul_pd(sij, sij));
  }
  const __m256d use = _mm256_and_pd(valid, _mm256_cmp_pd(rho2, zero, _CMP_GT_OQ));
  const __m256d inv = inverse_sqrt_avx2(rho2, use);
  const __m256d inv3 = _mm256_mul_pd(inv, _mm256_mul_pd(inv, inv));
  const __m256d qf = _mm256_mul_pd(qj, inv3), w = _mm256_mul_pd(qi, inv3);
  ex = _mm256_fmadd_pd(qf, dx, ex);
  ey = _mm256_fmadd_pd(qf, dy, ey);
  ez = _mm256_fmadd_pd(qf, dz, ez);
  sx = _mm256_fnmadd_pd(w, dx, sx);
  sy = _mm256_fnmadd_pd(w, dy, sy);
  sz = _mm256_fnmadd_pd(w, dz, sz);
  if constexpr (!Potential) {
  } else if constexpr (Radii) {  // g = (3ρ² − r²)/(2ρ³)
    const __m256d g = _mm256_mul_pd(_mm256_mul_pd(half, inv3), _mm256_fmsub_pd(_mm256_set1_pd(3.0), rho2, r2));
    ph = _mm256_fmadd_pd(qj, g, ph);
    sp = _mm256_fmadd_pd(qi, g, sp);
  } else {
    ph = _mm256_fmadd_pd(qj, inv, ph);
    sp = _mm256_fmadd_pd(qi, inv, sp);
  }
}

__attribute__((target("avx2,fma"), always_inline)) inline double horizontal_sum(__m256d v) {
  const __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}

// Mutual AVX2 form: two targets broadcast at a time against four sources per vector, as the
// AVX-512 mutual form (whose comment says why the targets are separate variables).
template <bool Radii, bool Potential>
__attribute__((target("avx2,fma"))) void p2p_mutual_avx2(const TargetArrays& t, const double* tq, std::size_t nt,
                                                        const SourceArrays& s, const SumArrays& o, std::size_t ns) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256i lane = _mm256_set_epi64x(3, 2, 1, 0);
  const double* __restrict sxp = s.x;
  const double* __restrict syp = s.y;
  const double* __restrict szp = s.z;
  const double* __restrict sqp = s.q;
  const double* __restrict srp = s.r;
  double* __restrict oex = o.ex;
  double* __restrict oey = o.ey;
  double* __restrict oez = o.ez;
  double* __restrict ophi = o.phi;
  for (std::size_t i0 = 0; i0 < nt; i0 += 2) {
    const bool second = i0 + 1 < nt;
    const std::size_t i1 = second ? i0 + 1 : i0;
    const __m256d xa = _mm256_set1_pd(t.x[i0]), ya = _mm256_set1_pd(t.y[i0]), za = _mm256_set1_pd(t.z[i0]);
    const __m256d xb = _mm256_set1_pd(t.x[i1]), yb = _mm256_set1_pd(t.y[i1]), zb = _mm256_set1_pd(t.z[i1]);
    const __m256d qa = _mm256_set1_pd(tq[i0]), qb = second ? _mm256_set1_pd(tq[i1]) : zero;  // idle: acts on nothing
    const __m256d ra = Radii ? _mm256_set1_pd(t.r[i0]) : zero, rb = Radii ? _mm256_set1_pd(t.r[i1]) : zero;
    __m256d exa = zero, eya = zero, eza = zero, pha = zero, exb = zero, eyb = zero, ezb = zero, phb = zero;
    for (std::size_t j = 0; j < ns; j += 4) {
      const __m256i load = _mm256_cmpgt_epi64(_mm256_set1_epi64x(std::int64_t(ns - j)), lane);
      const __m256d valid = _mm256_castsi256_pd(load);
      const __m256d xj = _mm256_maskload_pd(sxp + j, load), yj = _mm256_maskload_pd(syp + j, load),
                    zj = _mm256_maskload_pd(szp + j, load), qj = _mm256_maskload_pd(sqp + j, load);
      const __m256d rj = Radii ? _mm256_maskload_pd(srp + j, load) : zero;
      __m256d sx = _mm256_maskload_pd(oex + j, load), sy = _mm256_maskload_pd(oey + j, load),
              sz = _mm256_maskload_pd(oez + j, load);
      __m256d sp = Potential ? _mm256_maskload_pd(ophi + j, load) : zero;
      mutual_block_avx2<Radii, Potential>(xa, ya, za, qa, ra, xj, yj, zj, qj, rj, valid, exa, eya, eza, pha, sx, sy, sz, sp);
      mutual_block_avx2<Radii, Potential>(xb, yb, zb, qb, rb, xj, yj, zj, qj, rj, valid, exb, eyb, ezb, phb, sx, sy, sz, sp);
      _mm256_maskstore_pd(oex + j, load, sx);
      _mm256_maskstore_pd(oey + j, load, sy);
      _mm256_maskstore_pd(oez + j, load, sz);
      if constexpr (Potential) _mm256_maskstore_pd(ophi + j, load, sp);
    }
    t.ex[i0] += horizontal_sum(exa), t.ey[i0] += horizontal_sum(eya), t.ez[i0] += horizontal_sum(eza);
    if constexpr (Potential) t.phi[i0] += horizontal_sum(pha);
    if (second) {
      t.ex[i1] += horizontal_sum(exb), t.ey[i1] += horizontal_sum(eyb), t.ez[i1] += horizontal_sum(ezb);
      if constexpr (Potential) t.phi[i1] += horizontal_sum(phb);
    }
  }
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

#ifdef CLOG_P2P_X86
// GCC 12's own intrinsics (_mm512_max_pd, _mm512_reduce_add_pd) pass _mm*_undefined_pd() as the
// unused merge source, which -Wmaybe-uninitialized reports once inlined here: a false positive.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// AVX-512 path: eight targets per vector and two vectors per pass, the sources broadcast one by
// one (their loads are shared by sixteen targets; the accumulators stay in registers);
// 1/ρ from the 14-bit vrsqrt14pd estimate refined by one fourth-order step,
// y = y₀ (1 + e/2 + 3e²/8 + 5e³/16), e = 1 − ρ² y₀² (relative error ≤ 0.28 e⁴ < 2⁻⁵⁷).
// MinImage: each displacement reduced to its nearest image (Wrap; vrndscalepd to nearest).
// Potential: also φ (false: the field alone, t.phi unused).
template <bool Radii, bool Potential, bool MinImage = false>
__attribute__((target("avx512f,fma"))) void p2p_avx512(const TargetArrays& t, std::size_t nt,
                                                        const SourceArrays& s, std::size_t ns,
                                                        std::ptrdiff_t self_offset, const Wrap& w = {}) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0),
                half = _mm512_set1_pd(0.5), c2 = _mm512_set1_pd(3.0 / 8.0),
                c3 = _mm512_set1_pd(5.0 / 16.0), three = _mm512_set1_pd(3.0);
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __m512d L[3] = {_mm512_set1_pd(w.L[0]), _mm512_set1_pd(w.L[1]), _mm512_set1_pd(w.L[2])};
  const __m512d invL[3] = {_mm512_set1_pd(w.inv[0]), _mm512_set1_pd(w.inv[1]), _mm512_set1_pd(w.inv[2])};
  constexpr int T = 2;  // target vectors per pass
  for (std::size_t i0 = 0; i0 < nt; i0 += 8 * T) {
    __m512d xi[T], yi[T], zi[T], ri[T], ex[T], ey[T], ez[T], ph[T];
    __mmask8 valid[T];
    __m512i iv[T];
    for (int a = 0; a < T; ++a) {
      const std::size_t i = i0 + 8 * std::size_t(a);
      valid[a] = i >= nt ? __mmask8(0) : nt - i >= 8 ? __mmask8(0xff) : __mmask8((1u << (nt - i)) - 1u);
      xi[a] = _mm512_maskz_loadu_pd(valid[a], t.x + i);
      yi[a] = _mm512_maskz_loadu_pd(valid[a], t.y + i);
      zi[a] = _mm512_maskz_loadu_pd(valid[a], t.z + i);
      ri[a] = Radii ? _mm512_maskz_loadu_pd(valid[a], t.r + i) : zero;
      ex[a] = ey[a] = ez[a] = ph[a] = zero;
      // source index of each lane's own target
      iv[a] = _mm512_add_epi64(_mm512_set1_epi64(std::int64_t(i) + self_offset), lane);
    }
    // the sources that are targets of this pass: j − self_offset ∈ [i0, i0 + 8T)
    const std::ptrdiff_t self_lo = std::ptrdiff_t(i0) + self_offset;
    for (std::size_t j = 0; j < ns; ++j) {
      const __m512d xj = _mm512_set1_pd(s.x[j]), yj = _mm512_set1_pd(s.y[j]),
                    zj = _mm512_set1_pd(s.z[j]), qj = _mm512_set1_pd(s.q[j]);
      const bool self_here = std::size_t(std::ptrdiff_t(j) - self_lo) < std::size_t(8 * T);
      for (int a = 0; a < T; ++a) {
        __m512d dx = _mm512_sub_pd(xi[a], xj), dy = _mm512_sub_pd(yi[a], yj),
                dz = _mm512_sub_pd(zi[a], zj);
        if constexpr (MinImage) {
          constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
          dx = _mm512_fnmadd_pd(L[0], _mm512_roundscale_pd(_mm512_mul_pd(dx, invL[0]), nearest), dx);
          dy = _mm512_fnmadd_pd(L[1], _mm512_roundscale_pd(_mm512_mul_pd(dy, invL[1]), nearest), dy);
          dz = _mm512_fnmadd_pd(L[2], _mm512_roundscale_pd(_mm512_mul_pd(dz, invL[2]), nearest), dz);
        }
        const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        __m512d rho2 = r2;
        if constexpr (Radii) {
          const __m512d sij = _mm512_add_pd(ri[a], _mm512_set1_pd(s.r[j]));
          rho2 = _mm512_max_pd(r2, _mm512_mul_pd(sij, sij));
        }
        __mmask8 use = _mm512_mask_cmp_pd_mask(valid[a], rho2, zero, _CMP_GT_OQ);
        if (self_here) use &= _mm512_cmpneq_epi64_mask(iv[a], _mm512_set1_epi64(std::int64_t(j)));
        const __m512d y0 = _mm512_maskz_rsqrt14_pd(use, rho2);
        const __m512d e = _mm512_fnmadd_pd(_mm512_mul_pd(rho2, y0), y0, one);
        const __m512d poly = _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(c3, e, c2), e, half), e, one);
        const __m512d inv = _mm512_mul_pd(y0, poly);
        const __m512d q_inv = _mm512_mul_pd(qj, inv);
        const __m512d qf = _mm512_mul_pd(q_inv, _mm512_mul_pd(inv, inv));
        ex[a] = _mm512_fmadd_pd(qf, dx, ex[a]);
        ey[a] = _mm512_fmadd_pd(qf, dy, ey[a]);
        ez[a] = _mm512_fmadd_pd(qf, dz, ez[a]);
        if constexpr (Potential && Radii)  // q (3ρ² − r²)/ρ³, halved at the end
          ph[a] = _mm512_fmadd_pd(qf, _mm512_fmsub_pd(three, rho2, r2), ph[a]);
        else if constexpr (Potential)  // ρ = r: q/r
          ph[a] = _mm512_add_pd(ph[a], q_inv);
      }
    }
    const __m512d phi_scale = _mm512_set1_pd(Radii ? 0.5 : 1.0);
    for (int a = 0; a < T; ++a) {
      const std::size_t i = i0 + 8 * std::size_t(a);
      if (!valid[a]) break;
      double* out[4] = {t.ex + i, t.ey + i, t.ez + i, t.phi + i};
      const __m512d sums[4] = {ex[a], ey[a], ez[a], _mm512_mul_pd(phi_scale, ph[a])};
      for (int c = 0; c < (Potential ? 4 : 3); ++c)
        _mm512_mask_storeu_pd(out[c], valid[a],
                              _mm512_add_pd(_mm512_maskz_loadu_pd(valid[a], out[c]), sums[c]));
    }
  }
}

// One target (broadcast xi … ri) against the eight sources of a vector (mask `valid`): the
// target's sums ex … ph and the sources' sums sx … sp updated (Newton's third law).
template <bool Radii, bool Newton, bool Potential>
__attribute__((target("avx512f,fma"), always_inline)) inline void mutual_block(
    __m512d xi, __m512d yi, __m512d zi, __m512d qi, __m512d ri, __m512d xj, __m512d yj, __m512d zj,
    __m512d qj, __m512d rj, __mmask8 valid, __m512d& ex, __m512d& ey, __m512d& ez, __m512d& ph,
    __m512d& sx, __m512d& sy, __m512d& sz, __m512d& sp) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5),
                c2 = _mm512_set1_pd(3.0 / 8.0), c3 = _mm512_set1_pd(5.0 / 16.0);
  const __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj), dz = _mm512_sub_pd(zi, zj);
  const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
  __m512d rho2 = r2;
  if constexpr (Radii) {
    const __m512d sij = _mm512_add_pd(ri, rj);
    rho2 = _mm512_max_pd(r2, _mm512_mul_pd(sij, sij));
  }
  const __mmask8 use = _mm512_mask_cmp_pd_mask(valid, rho2, zero, _CMP_GT_OQ);
  const __m512d y0 = _mm512_maskz_rsqrt14_pd(use, rho2);
  const __m512d e = _mm512_fnmadd_pd(_mm512_mul_pd(rho2, y0), y0, one);
  const __m512d poly = Newton ? _mm512_fmadd_pd(half, e, one)  // y₀ (1 + e/2): one Newton step
                              : _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(c3, e, c2), e, half), e, one);
  const __m512d inv = _mm512_mul_pd(y0, poly);
  const __m512d inv3 = _mm512_mul_pd(inv, _mm512_mul_pd(inv, inv));
  const __m512d qf = _mm512_mul_pd(qj, inv3), w = _mm512_mul_pd(qi, inv3);
  ex = _mm512_fmadd_pd(qf, dx, ex);
  ey = _mm512_fmadd_pd(qf, dy, ey);
  ez = _mm512_fmadd_pd(qf, dz, ez);
  sx = _mm512_fnmadd_pd(w, dx, sx);
  sy = _mm512_fnmadd_pd(w, dy, sy);
  sz = _mm512_fnmadd_pd(w, dz, sz);
  if constexpr (!Potential) {
  } else if constexpr (Radii) {  // g = (3ρ² − r²)/(2ρ³)
    const __m512d g = _mm512_mul_pd(_mm512_mul_pd(half, inv3), _mm512_fmsub_pd(_mm512_set1_pd(3.0), rho2, r2));
    ph = _mm512_fmadd_pd(qj, g, ph);
    sp = _mm512_fmadd_pd(qi, g, sp);
  } else {
    ph = _mm512_fmadd_pd(qj, inv, ph);
    sp = _mm512_fmadd_pd(qi, inv, sp);
  }
}

// Mutual AVX-512 form: two targets broadcast at a time against eight sources per vector; the
// targets' sums stay in registers (one horizontal sum per target at the end) and the sources'
// sums are accumulated in memory, vector by vector (they stay in L1 for a leaf's few hundred).
// The two targets are written out as separate variables and the arrays as local restrict
// pointers: with arrays of accumulators GCC 12 stored every accumulator to the stack in each
// iteration, and reloaded the sum pointers (possible aliasing), which made the mutual form no
// faster than the one-sided one.
template <bool Radii, bool Newton, bool Potential>
__attribute__((target("avx512f,fma"))) void p2p_mutual_avx512(const TargetArrays& t, const double* tq,
                                                               std::size_t nt, const SourceArrays& s,
                                                               const SumArrays& o, std::size_t ns) {
  const __m512d zero = _mm512_setzero_pd();
  const double* __restrict sxp = s.x;
  const double* __restrict syp = s.y;
  const double* __restrict szp = s.z;
  const double* __restrict sqp = s.q;
  const double* __restrict srp = s.r;
  double* __restrict oex = o.ex;
  double* __restrict oey = o.ey;
  double* __restrict oez = o.ez;
  double* __restrict ophi = o.phi;
  for (std::size_t i0 = 0; i0 < nt; i0 += 2) {
    const bool second = i0 + 1 < nt;
    const std::size_t i1 = second ? i0 + 1 : i0;
    const __m512d xa = _mm512_set1_pd(t.x[i0]), ya = _mm512_set1_pd(t.y[i0]), za = _mm512_set1_pd(t.z[i0]);
    const __m512d xb = _mm512_set1_pd(t.x[i1]), yb = _mm512_set1_pd(t.y[i1]), zb = _mm512_set1_pd(t.z[i1]);
    const __m512d qa = _mm512_set1_pd(tq[i0]), qb = second ? _mm512_set1_pd(tq[i1]) : zero;  // idle: acts on nothing
    const __m512d ra = Radii ? _mm512_set1_pd(t.r[i0]) : zero, rb = Radii ? _mm512_set1_pd(t.r[i1]) : zero;
    __m512d exa = zero, eya = zero, eza = zero, pha = zero, exb = zero, eyb = zero, ezb = zero, phb = zero;
    for (std::size_t j = 0; j < ns; j += 8) {
      const __mmask8 valid = ns - j >= 8 ? __mmask8(0xff) : __mmask8((1u << (ns - j)) - 1u);
      const __m512d xj = _mm512_maskz_loadu_pd(valid, sxp + j), yj = _mm512_maskz_loadu_pd(valid, syp + j),
                    zj = _mm512_maskz_loadu_pd(valid, szp + j), qj = _mm512_maskz_loadu_pd(valid, sqp + j);
      const __m512d rj = Radii ? _mm512_maskz_loadu_pd(valid, srp + j) : zero;
      __m512d sx = _mm512_maskz_loadu_pd(valid, oex + j), sy = _mm512_maskz_loadu_pd(valid, oey + j),
              sz = _mm512_maskz_loadu_pd(valid, oez + j);
      __m512d sp = Potential ? _mm512_maskz_loadu_pd(valid, ophi + j) : zero;
      mutual_block<Radii, Newton, Potential>(xa, ya, za, qa, ra, xj, yj, zj, qj, rj, valid, exa, eya, eza, pha, sx, sy, sz, sp);
      mutual_block<Radii, Newton, Potential>(xb, yb, zb, qb, rb, xj, yj, zj, qj, rj, valid, exb, eyb, ezb, phb, sx, sy, sz, sp);
      _mm512_mask_storeu_pd(oex + j, valid, sx);
      _mm512_mask_storeu_pd(oey + j, valid, sy);
      _mm512_mask_storeu_pd(oez + j, valid, sz);
      if constexpr (Potential) _mm512_mask_storeu_pd(ophi + j, valid, sp);
    }
    t.ex[i0] += _mm512_reduce_add_pd(exa), t.ey[i0] += _mm512_reduce_add_pd(eya);
    t.ez[i0] += _mm512_reduce_add_pd(eza);
    if constexpr (Potential) t.phi[i0] += _mm512_reduce_add_pd(pha);
    if (second) {
      t.ex[i1] += _mm512_reduce_add_pd(exb), t.ey[i1] += _mm512_reduce_add_pd(eyb);
      t.ez[i1] += _mm512_reduce_add_pd(ezb);
      if constexpr (Potential) t.phi[i1] += _mm512_reduce_add_pd(phb);
    }
  }
}

#pragma GCC diagnostic pop

bool have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

// The implementation the kernels run: the best this CPU has, or the one a test forced.
enum class Isa { portable, avx2, avx512 };
std::atomic<int> forced_isa{-1};

Isa best_isa() {
#ifdef CLOG_P2P_X86
  if (have_avx512()) return Isa::avx512;
  if (have_avx2()) return Isa::avx2;
#endif
  return Isa::portable;
}

// The vector paths need radii on both sides or on neither (the portable one takes any mix).
Isa isa_for(const TargetArrays& t, const SourceArrays& s) {
  const int forced = forced_isa.load(std::memory_order_relaxed);
  const Isa isa = forced >= 0 ? Isa(forced) : best_isa();
  return bool(t.r) == bool(s.r) ? isa : Isa::portable;
}

constexpr const char* isa_names[] = {"portable", "avx2", "avx512"};

}  // namespace

void p2p(const TargetArrays& t, std::size_t nt, const SourceArrays& s, std::size_t ns,
         std::ptrdiff_t self_offset) {
  const bool phi = t.phi != nullptr, radii = t.r != nullptr;
  switch (isa_for(t, s)) {
#ifdef CLOG_P2P_X86
    case Isa::avx512:
      if (radii) phi ? p2p_avx512<true, true>(t, nt, s, ns, self_offset) : p2p_avx512<true, false>(t, nt, s, ns, self_offset);
      else phi ? p2p_avx512<false, true>(t, nt, s, ns, self_offset) : p2p_avx512<false, false>(t, nt, s, ns, self_offset);
      return;
    case Isa::avx2:
      if (radii) phi ? p2p_avx2<true, true>(t, nt, s, ns, self_offset) : p2p_avx2<true, false>(t, nt, s, ns, self_offset);
      else phi ? p2p_avx2<false, true>(t, nt, s, ns, self_offset) : p2p_avx2<false, false>(t, nt, s, ns, self_offset);
      return;
#endif
    default: p2p_portable(t, nt, s, ns, self_offset);
  }
}

void p2p_mutual(const TargetArrays& t, const double* tq, std::size_t nt, const SourceArrays& s,
                const SumArrays& o, std::size_t ns, bool newton) {
  // the combinations of radii, Newton step (AVX-512 only; AVX2's 1/ρ is exact) and potential
  // (t.phi and o.phi both set or both null)
  const bool phi = t.phi != nullptr, radii = t.r != nullptr;
  switch (isa_for(t, s)) {
#ifdef CLOG_P2P_X86
    case Isa::avx512: {
      auto run = [&]<bool Radii>() {
        if (newton) phi ? p2p_mutual_avx512<Radii, true, true>(t, tq, nt, s, o, ns) : p2p_mutual_avx512<Radii, true, false>(t, tq, nt, s, o, ns);
        else phi ? p2p_mutual_avx512<Radii, false, true>(t, tq, nt, s, o, ns) : p2p_mutual_avx512<Radii, false, false>(t, tq, nt, s, o, ns);
      };
      radii ? run.template operator()<true>() : run.template operator()<false>();
      return;
    }
    case Isa::avx2:
      if (radii) phi ? p2p_mutual_avx2<true, true>(t, tq, nt, s, o, ns) : p2p_mutual_avx2<true, false>(t, tq, nt, s, o, ns);
      else phi ? p2p_mutual_avx2<false, true>(t, tq, nt, s, o, ns) : p2p_mutual_avx2<false, false>(t, tq, nt, s, o, ns);
      return;
#endif
    default: p2p_mutual_portable(t, tq, nt, s, o, ns);
  }
}

void p2p_minimum_image(const TargetArrays& t, std::size_t nt, const SourceArrays& s, std::size_t ns,
                       std::ptrdiff_t self_offset, const double period[3]) {
  Wrap w;
  for (int a = 0; a < 3; ++a)
    if (period[a] > 0.0) w.L[a] = period[a], w.inv[a] = 1.0 / period[a];
  const bool phi = t.phi != nullptr, radii = t.r != nullptr;
  switch (isa_for(t, s)) {
#ifdef CLOG_P2P_X86
    case Isa::avx512:
      if (radii) phi ? p2p_avx512<true, true, true>(t, nt, s, ns, self_offset, w) : p2p_avx512<true, false, true>(t, nt, s, ns, self_offset, w);
      else phi ? p2p_avx512<false, true, true>(t, nt, s, ns, self_offset, w) : p2p_avx512<false, false, true>(t, nt, s, ns, self_offset, w);
      return;
    case Isa::avx2:
      if (radii) phi ? p2p_avx2<true, true, true>(t, nt, s, ns, self_offset, w) : p2p_avx2<true, false, true>(t, nt, s, ns, self_offset, w);
      else phi ? p2p_avx2<false, true, true>(t, nt, s, ns, self_offset, w) : p2p_avx2<false, false, true>(t, nt, s, ns, self_offset, w);
      return;
#endif
    default: p2p_portable<true>(t, nt, s, ns, self_offset, w);
  }
}

const char* p2p_implementation() {
  const int forced = forced_isa.load(std::memory_order_relaxed);
  return isa_names[forced >= 0 ? forced : int(best_isa())];
}

std::vector<std::string> p2p_available_implementations() {
  std::vector<std::string> names{"portable"};
#ifdef CLOG_P2P_X86
  if (have_avx2()) names.push_back("avx2");
  if (have_avx512()) names.push_back("avx512");
#endif
  return names;
}

void force_p2p_implementation(std::string_view name) {
  if (name.empty()) return forced_isa.store(-1);
  const auto available = p2p_available_implementations();
  for (int i = 0; i < 3; ++i)
    if (name == isa_names[i] && std::find(available.begin(), available.end(), name) != available.end())
      return forced_isa.store(i);
  throw Error(fmt::format("force_p2p_implementation: '{}' is not available on this CPU (available: {})", name,
                          fmt::join(available, ", ")));
}

}  // namespace clog::electrostatics::detail
