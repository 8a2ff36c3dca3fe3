#pragma once
// Internal: multipole and local expansions of the Laplace kernel in complex solid harmonics, and
// the FMM operators P2M, M2M, M2L, L2L, L2P on them.
//
// Convention (scaled solid harmonics with the Condon–Shortley phase; Helgaker, Jørgensen & Olsen,
// Molecular Electronic-Structure Theory, Sec. 9.13; Dehnen, Comput. Astrophys. Cosmol. 1, 1 (2014)):
//   R_n^m(r) = r^n P_n^m(cos θ) e^{imφ} / (n+m)!        (regular)
//   I_n^m(r) = (n−m)! P_n^m(cos θ) e^{imφ} / r^{n+1}     (irregular)
// with X^{−m} = (−1)^m conj(X^m) and the addition theorems
//   R_n^m(a + b) = Σ_{k,l} R_k^l(a) R_{n−k}^{m−l}(b),
//   I_n^m(x − y) = Σ_{k,l} conj(R_k^l(y)) I_{n+k}^{m+l}(x)   (|y| < |x|),
// whose n = 0 case is 1/|x − y| = Σ conj(R_k^l(y)) I_k^l(x).
// Multipole about c: M_n^m = Σ_j q_j conj(R_n^m(y_j − c)), φ(x) = Σ M_n^m I_n^m(x − c).
// Local about c:     φ(x) = Σ L_k^l conj(R_k^l(x − c)).
// Coefficients are stored for all n ≤ p, −n ≤ m ≤ n at index n² + n + m, real and imaginary
// parts in separate arrays.
// Units: each cell's expansions are stored in the unit of its own size h (half edge), that is
// M̂_n^m = M_n^m / h^n and L̂_k^l = L_k^l h^{k+1}, so that all coefficients stay O(q) at any depth
// of the tree (with absolute lengths M_n ~ h^n and I_n ~ n!/d^{n+1} under- and overflow for
// cells 1e-9 of the root at order 30). The operators take the lengths in the unit of the cell
// they write (P2M, L2P: 1/h; M2M, L2L: the parent's; M2L: the target's) and the ratio of the
// sizes.

#include <cstddef>

namespace clog::electrostatics::detail {

/// Number of coefficients of an expansion of order p: (p + 1)².
constexpr std::size_t expansion_size(int p) { return std::size_t(p + 1) * std::size_t(p + 1); }

/// The largest order the operators accept (stack scratch).
inline constexpr int max_expansion_order = 40;

/// P2M: M̂_n^m += Σ_j q_j conj(R_n^m((y_j − c)/h)) for the n sources (m ≥ 0 only; see
/// fill_negative); inv_h = 1/h of the cell.
void p2m(const double* x, const double* y, const double* z, const double* q, std::size_t n,
         const double* center, double inv_h, int p, double* m_re, double* m_im);
/// M2M: the multipoles of up to eight children about c_child added to their parent's about
/// c_parent, M'_n^m += Σ_{k,l} M_k^l conj(R_{n−k}^{m−l}(c_child − c_parent)) (m ≥ 0 only);
/// `count` children with shifts shift[w] = (c_child − c_parent)/h_parent and ratio =
/// h_child/h_parent.
void m2m(const double* const* child_re, const double* const* child_im, const double (*shift)[3],
         double ratio, int count, int p, double* parent_re, double* parent_im);
/// M2L for up to m2l_lanes sources into one target at once, vectorised across the sources (each
/// SIMD lane one source cell): L_k^l += (−1)^k Σ_{n ≤ p−k, m} M_n^m I_{n+k}^{m+l}(c_L − c_M)
/// (m ≥ 0 only; triangular truncation n + k ≤ p). `count` ≤ m2l_lanes sources with multipoles
/// sources_re[w], sources_im[w] at displacements d[w] = (c_L − c_M(w))/h_L and size ratios
/// ratio[w] = h_M(w)/h_L. `p` may be below the order of the stored expansions (the layout
/// n² + n + m does not depend on it): the terms n + k ≤ p.
inline constexpr int m2l_lanes = 8;
void m2l_batch(const double* const* sources_re, const double* const* sources_im, const double (*d)[3],
               const double* ratio, int count, int p, double* l_re, double* l_im);
/// L2L to up to eight children: L'_j^s += Σ_{k ≥ j, l} L_k^l conj(R_{k−j}^{l−s}(c_child − c_parent))
/// (s ≥ 0 only), `count` children with shifts shift[w] = (c_child − c_parent)/h_parent and
/// ratio = h_child/h_parent.
void l2l(const double* parent_re, const double* parent_im, const double (*shift)[3], double ratio,
         int count, int p, double* const* child_re, double* const* child_im);
/// L2P: φ += Σ L_k^l conj(R_k^l(x − c)) and E += −∇φ, from the degree-1 coefficients of the
/// local expansion shifted to x: E = (Re L'_1^1, Im L'_1^1, −L'_1^0); inv_h = 1/h of the cell.
void l2p(const double* l_re, const double* l_im, const double* center, double inv_h, int p,
         const double* x, const double* y, const double* z, std::size_t n, double* ex, double* ey,
         double* ez, double* phi);
/// Sets the coefficients m < 0 from X_n^{−m} = (−1)^m conj(X_n^m) (real sources and fields).
void fill_negative(int p, double* re, double* im);

}  // namespace clog::electrostatics::detail
