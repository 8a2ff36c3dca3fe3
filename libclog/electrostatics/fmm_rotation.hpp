#pragma once
// Internal: the M2L translation by rotation to the z axis, O(p³) per translation instead of the
// O(p⁴) of m2l_batch (White & Head-Gordon, J. Chem. Phys. 105, 5061 (1996); the fixed-matrix
// rotation of Pinchon & Hoggan, J. Phys. A 40, 1597 (2007)). Same conventions as
// fmm_expansions.hpp.

namespace clog::electrostatics::detail {

/// The same operation as m2l_batch, for up to m2l_lanes sources into one target,
/// L_k^l += (−1)^k Σ_{n ≤ p−k, m} M_n^m I_{n+k}^{m+l}(d_w) (triangular truncation n + k ≤ p),
/// d_w = c_L − c_M(w) and the units of fmm_expansions.hpp (d_w in the target's unit, ratio[w] =
/// h_M(w)/h_L), reading the sources' m ≥ 0 coefficients only. Each source is rotated so
/// that d_w lies on +z (where only I_j^0 = j!/|d|^{j+1} survives and the translation is diagonal
/// in m), translated, and rotated back: rotation about z is a phase e^{imγ}; rotation about y by
/// β is the fixed rotation G (y axis onto z), a rotation about z by β and G⁻¹, whose matrices
/// per degree are tabulated once. Coefficients are handled in Racah normalisation (where
/// rotations are unitary) as real vectors (Re X^0, Re X^1, Im X^1, …, Re X^n, Im X^n) per
/// degree n at n². The result is added to the lanes of `acc` (one lane per source, (p + 1)²
/// real coefficients of m2l_lanes each, zeroed by the caller), so that the lanes are summed and
/// converted once per target by m2l_rotated_finish rather than per batch.
void m2l_rotated_batch(const double* const* sources_re, const double* const* sources_im,
                       const double (*d)[3], const double* ratio, int count, int p, double* acc);
/// L_k^l += the lanes of acc summed, converted back from the real Racah form (orders ≤ p).
void m2l_rotated_finish(const double* acc, int p, double* l_re, double* l_im);


/// The same operation as m2m (fmm_expansions.hpp) by rotation: each child's multipole is rotated
/// so that its shift lies on +z, translated there (R_j^l(s ẑ) = δ_l0 s^j/j!, diagonal in m), and
/// rotated back: O(p³) per child instead of O(p⁴). Up to eight children (one per lane), m ≥ 0 read
/// and written.
void m2m_rotated(const double* const* child_re, const double* const* child_im, const double (*shift)[3],
                 double ratio, int count, int p, double* parent_re, double* parent_im);
/// The same operation as l2l (fmm_expansions.hpp) by rotation, O(p³) per child; m ≥ 0 read and
/// written.
void l2l_rotated(const double* parent_re, const double* parent_im, const double (*shift)[3], double ratio,
                 int count, int p, double* const* child_re, double* const* child_im);

}  // namespace clog::electrostatics::detail

