#pragma once
// Internal: the particle-to-particle Coulomb kernel shared by the direct sum and the FMM near
// field (structure of arrays, vectorised; AVX-512 or AVX2 chosen at run time, a portable path otherwise).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace clog::electrostatics::detail {

/// Sources in structure-of-arrays form; `r` may be null (point charges).
struct SourceArrays {
  const double* x;
  const double* y;
  const double* z;
  const double* q;
  const double* r;
};

/// Targets and where their sums go (added to, without the factor 1/(4π ε)).
struct TargetArrays {
  const double* x;
  const double* y;
  const double* z;
  const double* r;  ///< null: point charges
  double* ex;
  double* ey;
  double* ez;
  double* phi;  ///< null: the field alone (the potential's operations skipped)
};

/// For targets i ∈ [0, nt) and sources j ∈ [0, ns): E_i += Σ_j q_j f_ij (x_i − x_j),
/// φ_i += Σ_j q_j g_ij (the paper's Eq. 9), with ρ² = max(r_ij², s_ij²), s_ij = r_i + r_j:
/// f = ρ⁻³, g = (3ρ² − r_ij²) / (2ρ³) — the Coulomb law outside contact and the uniformly charged
/// sphere of radius s_ij inside (DirectSum's overlap treatment, written without a branch);
/// ρ = 0 (coincident point charges) contributes nothing. The source with index
/// j = i + self_offset is skipped (the target itself); pass a value outside [−nt, ns) for none.
void p2p(const TargetArrays& t, std::size_t nt, const SourceArrays& s, std::size_t ns,
         std::ptrdiff_t self_offset);

/// As p2p, with each displacement x_i − x_j reduced to its nearest image along the axes with
/// period[a] > 0 (d_a − L_a round(d_a / L_a), |d_a| ≤ L_a/2): every source acts once, from where it
/// is nearest to the target (ImageTreatment::open in a periodic domain). period[a] = 0: open axis.
void p2p_minimum_image(const TargetArrays& t, std::size_t nt, const SourceArrays& s, std::size_t ns,
                       std::ptrdiff_t self_offset, const double period[3]);

/// The mutual form for two disjoint sets (Newton's third law, each pair evaluated once): targets
/// `a` get the field of sources `b` as in p2p, and `b` (whose sums are b_sums) gets that of `a`
/// (charges a_q). Used for the FMM near field between two different leaves.
struct SumArrays {
  double* ex;
  double* ey;
  double* ez;
  double* phi;  ///< null exactly when the targets' phi is null
};
/// `newton`: 1/ρ from the 14-bit estimate and one Newton step, relative error ≤ 1.5·2⁻²⁸ ≈ 5.6e-9
/// (10 % fewer operations; for FMM requests of 1e-7 and coarser) instead of full precision.
void p2p_mutual(const TargetArrays& a, const double* a_q, std::size_t na, const SourceArrays& b,
                const SumArrays& b_sums, std::size_t nb, bool newton = false);

/// Which implementation the kernels run ("avx512", "avx2" or "portable"): the best this CPU has,
/// unless a test forced another.
const char* p2p_implementation();

/// The implementations this CPU can run, from "portable" up (for tests and benchmarks).
std::vector<std::string> p2p_available_implementations();

/// For tests and benchmarks: run `name` (one of p2p_available_implementations(); throws
/// otherwise) until called again; "" restores the best. Process-wide, not thread-safe against
/// kernels running at that moment.
void force_p2p_implementation(std::string_view name);

}  // namespace clog::electrostatics::detail
