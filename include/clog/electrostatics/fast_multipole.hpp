#pragma once
/// @file
/// The fast multipole method for the Coulomb field in open space (Greengard & Rokhlin,
/// J. Comput. Phys. 73, 325 (1987)), on an adaptive octree with a dual tree traversal
/// (Dehnen, J. Comput. Phys. 179, 27 (2002); Dehnen, Comput. Astrophys. Cosmol. 1, 1 (2014)).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "clog/core/units.hpp"
#include "clog/electrostatics/field_solver.hpp"

namespace clog::electrostatics {

/// Parameters of FastMultipole. The two accuracy knobs (order p, opening angle θ) follow from
/// `accuracy` unless given.
struct FmmParams {
  double permittivity = units::vacuum_permittivity;  ///< ε, F/m (> 0)
  /// Target relative L2 error of the field over all charges (1e-12 ≤ accuracy ≤ 0.1). Sets
  /// θ = 0.65 and p = ⌈ln(accuracy / C) / ln θ⌉ with C = 0.25 (1.5 below 16 charges per leaf),
  /// and for requests needing p > 30 keeps p = 30 and takes θ = (accuracy / C)^{1/30} (see
  /// FastMultipole); ignored for a knob given explicitly below. From 1e-7 up it also lets the
  /// near field refine 1/r by one Newton step (relative error ≤ 1.7e-8 in 1/r³) instead of to
  /// full precision.
  double accuracy = 1e-6;
  int order = 0;           ///< expansion order p (1 … 40); 0: from accuracy
  double opening_angle = 0.0;  ///< θ of the acceptance criterion (0 < θ < 1); 0: from accuracy
  int leaf_size = 0;       ///< most charges in a leaf cell (1 … 4096); 0: 2p² within [64, 512]
  /// Tree reuse for slowly changing scenes (the deposited cake), m: while no charge has moved
  /// more than this since the tree was built, the tree, its cell radii and the interaction lists
  /// are kept (the acceptance criterion was applied to radii grown by this margin, so the error
  /// bound still holds) and only the expansions are recomputed. 0: rebuild at every call.
  double reuse_distance = 0.0;
};

/// E_i = Σ_{j≠i} q_j r_ij / (4π ε r_ij³) and φ_i (the paper's Eq. 9) in O(N): multipole and local
/// expansions in complex solid harmonics of order p (P2M, M2M, M2L, L2L, L2P), an adaptive
/// octree refined until a cell holds at most `leaf_size` charges, and a dual tree traversal that
/// lets cells A and B interact through their expansions (M2L) when
///   R_A + R_B < θ |c_A − c_B|    (R: radius of the sphere about the cell centre holding all its
///                                 charges; Dehnen 2002, Eq. 16),
/// pairs of leaves failing it interact directly (P2P, the vectorised kernel of DirectSum, with the
/// same overlap treatment), and larger cells are split. With the triangular truncation of M2L
/// (n + k ≤ p) the error of one interaction is bounded by Q/(d − R_A − R_B) θ^{p+1}/(1 − θ)
/// (Greengard & Rokhlin 1987, Theorem 3.2 for the two-sided expansion; Dehnen 2014, Sec. 4.2).
/// Each accepted pair gets its own order p' = ⌈p ln θ / ln ρ⌉ ≤ p, ρ = (R_A + R_B)/d, so that
/// ρ^{p'} ≤ θ^p: every M2L meets the bound of the worst accepted pair, at a fraction of the cost
/// for well-separated ones (the lists are sorted by p' and M2L runs eight sources at a time; from
/// p' = 10 up by rotation of the expansions to the z axis, O(p³), White & Head-Gordon 1996).
/// The relative L2 field error over all charges then behaves as C θ^p; measured at θ = 0.5,
/// p = 6 … 16 (2500 charges): C = 1e-4 … 1.2e-2 for uniform, Plummer and cylinder-surface
/// charges, ≤ 1e-10 on a line, up to 0.083 with 400 coincident charges in a cloud, and 0.24 … 0.69
/// with one charge per leaf (every pair through the expansions); at θ = 0.65, 1e5 uniform
/// charges: C = 1.5e-3 … 3.3e-3, 2500 charges in a deep tree: ≤ 1e-2. The order rule
/// p = ⌈ln(accuracy / C) / ln θ⌉ therefore takes C = 0.25 (a margin of 3 over the worst case
/// with leaves of 16 or more charges) and C = 1.5 for smaller leaves; the easy cases then land two
/// to three orders of magnitude below the request (a user who knows the distribution sets `order`
/// directly: at θ = 0.65, p = 23 gives 1.1e-7 on 1e5 uniform charges). The default θ = 0.65
/// balances the near field (P2P, which a larger θ shrinks) against the O(p⁴) M2L and the O(p²)
/// P2M/L2P per charge (which it makes more expensive); θ from 0.6 to 0.7 costs the same within
/// 10 % at 1e5 charges and 1e-7 (benchmarks/README.md). tests/electrostatics/test_fmm.cpp
/// checks that the achieved error stays at or below the request. Open boundaries. Coordinates are
/// rescaled to the root cell internally, so SI lengths of any size are fine. Work buffers and the
/// tree are kept between calls and grow only. OpenMP over the cells of a level (P2M, M2M, L2L),
/// the M2L targets and the leaves (L2P), each writing only its own cell; the near field takes
/// each unordered pair of leaves once (mutual kernel) in equal-cost runs per thread with
/// per-thread sums, so results are deterministic for a given thread count and agree across
/// thread counts to round-off.
///
/// **The paper's Eq. 10 in this code.** The paper writes the field of a box l at a far target r
/// as a Cartesian Taylor series, E(r) = Σ_{m,n,k} (−1)^{m+n+k}/(m! n! k!) I_{l,mnk}
/// ∂^{m+n+k} K(r − r_l)/∂x^m ∂y^n ∂z^k, with the box moments I_{l,mnk} = Σ_j q_j (x_j − x_l)^m
/// (y_j − y_l)^n (z_j − z_l)^k and the kernel K(Δr) = Δr/(4π ε |Δr|³) = −∇ 1/(4π ε |Δr|). Here
/// the same series is written in solid harmonics: 1/|r − s| = Σ_n Σ_{|m|≤n} conj(R_n^m(s)) I_n^m(r)
/// (R regular, I irregular solid harmonics; the addition theorem), which is the Taylor series of 1/|r − s| in s
/// regrouped by degree n = m + n + k. The correspondence, operator by operator
/// (libclog/electrostatics/fmm_expansions.hpp):
///   - the box moments I_{l,mnk} of degree n ↔ the multipole M_n^m = Σ_j q_j conj(R_n^m(x_j − c)),
///     `detail::p2m` (and `detail::m2m` to move them to a parent box). The (n+1)(n+2)/2 Cartesian
///     moments of degree n hold the 2n + 1 harmonic ones plus traces that the harmonic derivatives
///     ∂^α (1/r) annihilate, so (p+1)² numbers carry what (p+1)(p+2)(p+3)/6 moments do;
///   - the kernel derivatives ∂^{m+n+k} K(r − r_l) ↔ the irregular harmonics I_{n+k}^{m+l} of the
///     separation, `detail::m2l_batch` (`detail::m2l_rotated_batch` from p' = 10 up);
///   - the sum's truncation at m + n + k ≤ p ↔ the order p (`FmmParams::order`), and the analytic
///     error bound the paper controls it with (Salmon & Warren, its Ref. [41]) ↔ the bound above;
///   - evaluating Eq. 10 at the target ↔ M2L into a local expansion about the target's box, L2L
///     down the tree and L2P at the charge (`detail::l2l`, `detail::l2p`: E = −∇φ from the degree-1
///     coefficients). The paper's form is the one-sided M2P; the two-sided M2L+L2P evaluates one
///     expansion for all the charges of a target box, which is what makes the method O(N).
class FastMultipole final : public FieldSolver {
 public:
  explicit FastMultipole(const FmmParams& params);
  ~FastMultipole() override;
  std::string name() const override { return "fmm"; }
  void compute(const ChargeSet& charges, std::span<Vec3> field, std::span<double> potential) override;

  int order() const { return order_; }                  ///< p
  double opening_angle() const { return theta_; }       ///< θ
  int leaf_size() const { return leaf_size_; }
  /// Counts of the last compute(): cells, leaves, M2L and P2P interactions, whether the tree
  /// was rebuilt (false: reused within reuse_distance), and wall time of its phases (s): tree and
  /// lists, P2M + M2M, M2L, L2L + L2P, P2P.
  struct Stats {
    std::size_t cells = 0, leaves = 0, m2l = 0, p2p_pairs = 0;
    bool rebuilt = true;
    double seconds_tree = 0, seconds_upward = 0, seconds_m2l = 0, seconds_l2p = 0, seconds_near = 0;
  };
  Stats stats() const { return stats_; }

 private:
  struct Tree;
  FmmParams params_;
  int order_;
  double theta_;
  int leaf_size_;
  double coulomb_constant_;
  std::unique_ptr<Tree> tree_;
  Stats stats_;
};

}  // namespace clog::electrostatics
