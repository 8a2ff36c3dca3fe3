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
  /// Target relative L2 error of the field (and of φ) over all charges (1e-12 ≤ accuracy ≤ 0.1).
  /// With `order` 0 the order is chosen for it by the error measured on a sample
  /// (`error_samples`): the achieved error lies between about 0.03 × and 1 × the request
  /// (FastMultipole); θ and the leaf size then come from the cost model. When compute() is not
  /// asked for φ, the field alone is held to it. From 1e-7 up it also lets the near field refine
  /// 1/r by one Newton step (relative error ≤ 1.7e-8 in 1/r³) instead of to full precision.
  double accuracy = 1e-6;
  int order = 0;           ///< expansion order p (1 … 40); 0: from accuracy
  /// θ of the acceptance criterion (0 < θ < 1); 0: with `order` 0 from the cost model
  /// (FastMultipole, "Cost"), with an order given 0.65
  double opening_angle = 0.0;
  /// most charges in a leaf cell (1 … 4096); 0: with `order` 0 from the cost model (128 or 512),
  /// with an order given 2p² within [64, 512]
  int leaf_size = 0;
  /// Error control: the charges (0 … 65536; at least 2^23 / N) at which each compute() evaluates
  /// the exact field by the direct sum (cost: that many × N pairs) to measure the achieved error and raise the
  /// order until it meets the request. 0: no control, the a-priori rule p = ⌈ln(accuracy / C) /
  /// ln θ⌉ with the bound's C = 0.25 (1.5 below 16 charges per leaf), which lands 1e2 … 1e4
  /// below the request on most distributions. Ignored when `order` is given.
  int error_samples = 256;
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
/// for well-separated ones (the lists are sorted by ρ, so by p' at any p, and M2L runs eight
/// sources at a time; from p' = 10 up by rotation of the expansions to the z axis, O(p³), White &
/// Head-Gordon 1996).
///
/// **Error control.** The relative L2 error over all charges behaves as C θ^p, but C depends on
/// the distribution by four orders of magnitude (measured at θ = 0.65, 2e4 charges: ≈ 1e-6 on a
/// plane, 4e-4 for uniform charges, up to 3e-3 for a Plummer cluster or a cake on a fiber; on a
/// line the nearest neighbours carry |E| and the error is ≤ 1e-11 at any order), so no a-priori
/// rule can land within a factor 100 of a request. The order is therefore chosen by measurement:
/// each compute() evaluates the exact E and φ at a sample of the charges (`error_samples`, spread
/// evenly over the tree; at least 2^23 / N of them) by the direct sum, computes the near field
/// once and the far field at a first order, and estimates the achieved error as
/// [(N/S) Σ_sample |ΔE|²]^{1/2} / [Σ_all |E|²]^{1/2} (and the same for φ when it is asked for;
/// the larger of the two). While it exceeds half the request the far field is redone at the order
/// predicted for a fifth of the request. The first call starts with a pilot pass at a low order
/// whose M2L, L2L and L2P run only on the sampled charges' cells and their ancestors (a tenth of
/// the M2L at 1e5 charges; the field's norm then from the exact near field plus the sample's
/// remainder), then takes the full pass at the order it predicts; later calls start from the last
/// call's order and error, and take one pass while the scene changes slowly. Measured on uniform, Plummer, cake and plane sets of 5000 and 20 000 charges (one sign
/// and both signs, requests 1e-3 … 1e-10): achieved 0.029 … 0.85 × the request, the estimate
/// within 0.48 … 1.2 of it; 2 passes on a first call (3 for a few requests ≤ 1e-8), 1 on the next.
/// Exceptions, below 0.01 × the request: a line at any request and a plane's field alone at
/// requests ≥ 1e-4 (the pilot's order already beats them), and fewer than about 5000 charges (the
/// leaves hold most pairs; the direct sum is cheaper there, and `auto` takes it). `stats()`
/// reports the estimate. With `error_samples` = 0 the order follows the a-priori rule of the
/// bound, p = ⌈ln(accuracy / 0.25) / ln θ⌉, at or below the request on every set tested but
/// 1e2 … 1e4 below it on most.
///
/// **Cost.** θ and the leaf size are chosen together with the order by a cost model, on the first
/// call, when N has changed twofold, and once more when the first call's measured error constant
/// differs threefold from the one assumed (unless θ and the leaf size are given): for each
/// candidate leaf size (128, 512) and θ (0.6 … 0.85, those at which the order the request needs
/// is at most 30; the error constant taken as C = 0.05 / (charges per leaf), then as measured)
/// the evaluation's time is modeled from counted interactions — near pairs of charges and of
/// leaves, each M2L at its own order p' (∝ (p'+1)³ by rotation, (p'+1)⁴ below order 10), P2M
/// and L2P per charge (∝ (p+1)²), M2M and L2L per cell (∝ (p+1)³) — counted by a traversal of a
/// sample of target cells on one tree, with constants fitted on this project's machine
/// (fast_multipole.cpp; 9 % rms on the fit, 0.83 … 1.21 of the measured phases out of sample at
/// 1e4 … 1e6 charges; benchmarks/README.md, "The FMM's cost model"). The cheapest is built.
/// Octree leaves of uniform charges are quantised (1e5 charges: 24 or 195 per leaf), so near and
/// far work are balanced through θ: large leaves with a wide angle at moderate requests. Requests
/// finer than every candidate angle reaches at p = 30 take the angle that p needs. `stats()`
/// reports the model's prediction beside the measured phases, and modeled_seconds() what "auto"
/// compares with the direct sum. The sample's direct sum costs max(256 N, 2^23) pair
/// interactions, 2–5 % of the evaluation at 1e5 charges. Called without a potential (an empty
/// span), the near-field kernels skip φ: 9 % faster at order 19, 1e5 charges.
/// tests/electrostatics/test_fmm.cpp checks the window and the estimate. Open boundaries.
/// Coordinates are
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

  /// The cost model's seconds of one compute() of `charges` on one thread, as a later call in a
  /// simulation takes it (FastMultipole, "Cost"): the tree and its lists, the near field, one
  /// far-field pass at the order the request is expected to need (at the typical error constant)
  /// and the error control's sample. It chooses θ and the leaf size as compute() would, and
  /// builds the tree for it. make_field_solver's "auto" weighs it against the direct sum.
  double modeled_seconds(const ChargeSet& charges);
  /// The cost model's seconds of a direct sum over `pairs` ordered pairs of charges (DirectSum)
  static double modeled_direct_seconds(double pairs);

  /// p: the order of the last compute() (before the first, the a-priori rule's)
  int order() const { return order_; }
  double opening_angle() const { return theta_; }       ///< θ
  int leaf_size() const { return leaf_size_; }
  /// Counts of the last compute(): cells, leaves, M2L and P2P interactions, whether the tree
  /// was rebuilt (false: reused within reuse_distance), the far-field passes the error control
  /// took and its estimate of the achieved relative L2 error (−1: not controlled), and wall
  /// time of its phases (s): tree and lists, near field (P2P), far field (P2M, M2M, M2L, L2L,
  /// L2P; all passes), error control (the sample's direct sums and the estimates).
  struct Stats {
    std::size_t cells = 0, leaves = 0, m2l = 0, p2p_pairs = 0;
    bool rebuilt = true;
    int far_passes = 0;
    double estimated_error = -1.0;
    double seconds_tree = 0, seconds_near = 0, seconds_far = 0, seconds_sample = 0;
    /// the cost model's prediction of seconds_near and of one far-field pass at the final order
    double modeled_seconds_near = 0, modeled_seconds_far = 0;
  };
  Stats stats() const { return stats_; }

 private:
  struct Tree;
  FmmParams params_;
  int order_;
  double theta_;
  int leaf_size_;
  double coulomb_constant_;
  int last_order_ = 0;       // the last controlled pass: its order and sampled error (0: none)
  double last_error_ = 0.0;
  std::size_t chosen_for_ = 0;  // the number of charges the cost model last chose θ and the leaf size for
  double constant_times_occupancy_;  // the error model's C × charges per leaf (assumed, then measured)
  double occupancy_ = 1.0;           // charges per leaf of the chosen tree
  bool constant_measured_ = false, rechoose_ = false;
  int order_for(double error, double constant) const;  // ⌈ln(error / C) / ln θ⌉ in [1, 40]
  void choose_tree(const ChargeSet& charges);         // θ and the leaf size by the cost model; builds the tree
  bool chooses_tree() const { return params_.order == 0 && (params_.opening_angle == 0.0 || params_.leaf_size == 0); }
  std::unique_ptr<Tree> tree_;
  Stats stats_;
};

}  // namespace clog::electrostatics
