#pragma once
/// @file
/// Symmetric positive 7-point operators on a box of nodes — the pressure-correction equation
/// −∇·(β ∇ψ) = r and the implicit viscous equations (α − μ∇²) v = b — solved by conjugate gradients
/// preconditioned with one geometric-multigrid V-cycle (MGPCG). The hierarchy (its coarse space
/// chosen by MultigridCG::Settings::coarse_space) is built once and reused for every solve; only
/// its diagonal is refreshed when α changes.

#include <array>
#include <span>
#include <vector>

#include "clog/fluid/staggered_grid.hpp"

namespace clog::fluid {

/// Iterations and final relative residual ‖b − A x‖₂ / ‖b‖₂ of one linear solve.
struct SolveReport {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = true;
};

/// A symmetric 7-point operator on a box of nodes, (A x)_c = e_c x_c + Σ_faces K_f (x_c − x_nb): a
/// coupling K_f ≥ 0 on each face between neighbouring nodes (zero closes the face; faces on the
/// ends of a bounded axis couple nothing) and an extra diagonal e_c ≥ 0 (Dirichlet boundary terms,
/// α of a Helmholtz operator). Nodes with no coupling and no extra diagonal are inactive
/// (identity rows). Without any extra diagonal the operator is singular (constant null space).
struct CellOperator {
  Index3 cells{};
  std::array<bool, 3> periodic{};
  /// face_coupling[a] has the layout of the faces normal to a: nodes with n_a (+1 if bounded) along a.
  std::array<std::vector<double>, 3> face_coupling;
  std::vector<double> extra_diagonal;  ///< one per node, or empty for zero
};

class MultigridCG {
 public:
  /// How a level's correction reaches the finer level (prolongation P), how its residual reaches
  /// the coarser one (restriction Pᵀ), and the coarse operator.
  enum class CoarseSpace {
    /// Piecewise-constant aggregation of up to 2 × 2 × 2 nodes, with the Galerkin coarse operator
    /// Pᵀ A P (each coarse face coupling and extra diagonal the sum of the fine ones); it wants
    /// coarse_correction ≈ 1.8 on Poisson-like operators (below).
    aggregation,
    /// Linear interpolation along each halved axis (cell-centred: 3/4 of the parent node, 1/4 of
    /// the coarse node on the fine node's side; the parent alone where that one is inactive or
    /// beyond a bounded end), its transpose as restriction, and the operator rediscretised on the
    /// coarse grid: each face coupling the sum of its children's over the halving along its normal
    /// (K = β·area/distance), the extra diagonal summed (a volume term). Cell-centred transfers
    /// of this kind: Wesseling, "An Introduction to Multigrid Methods" (1992), chapter 5; the
    /// orders of P and R sum to 4 > 2, which a second-order operator needs, where aggregation's
    /// sum to 2 (hence its over-correction).
    interpolating,
  };

  struct Settings {
    double tolerance = 1e-10;   ///< relative residual at which CG stops
    int max_iterations = 500;
    int smoothing_sweeps = 2;   ///< damped-Jacobi sweeps before and after each coarse correction
    std::size_t coarsest_cells = 64;  ///< coarsening stops at or below this many nodes
    /// Factor on each coarse-grid correction, in [0.5, 2]. The piecewise-constant prolongation's
    /// Galerkin operator is twice as stiff as the Laplacian rediscretised on the coarse grid, so
    /// for Poisson-like operators an over-correction of ~1.8 halves the iterations (Braess,
    /// "Towards algebraic multigrid for elliptic problems of second order", Computing 55, 379
    /// (1995); measured on the paper's pore: 41 → 19 MG-CG iterations to 1e-10). Operators with a
    /// large extra diagonal (Helmholtz, α ≫ K) aggregate exactly and want 1.
    double coarse_correction = 1.0;
    CoarseSpace coarse_space = CoarseSpace::aggregation;
  };

  /// Builds the multigrid hierarchy. clog::Error if a coupling is negative or not finite.
  MultigridCG(CellOperator finest, Settings settings);

  /// Replaces the extra diagonal (same activity pattern: e_c > 0 only where it was, or where the
  /// node has couplings) and refreshes every level's diagonal.
  void set_extra_diagonal(std::span<const double> extra);

  /// Solves A x = b to the settings' tolerance; x holds the initial guess. For a singular operator
  /// b's mean over active nodes is removed and x returned with zero mean.
  SolveReport solve(std::span<const double> b, std::span<double> x);
  void set_tolerance(double tolerance) { settings_.tolerance = tolerance; }

  /// y = A x on the finest level.
  void apply(std::span<const double> x, std::span<double> y) const;
  bool active(std::size_t cell) const { return levels_[0].diag[cell] > 0.0; }
  bool singular() const { return singular_; }
  int level_count() const { return static_cast<int>(levels_.size()); }
  const Index3& level_cells(int level) const { return levels_[static_cast<std::size_t>(level)].op.cells; }

 private:
  /// The interpolating transfer between a level and the next, as one-dimensional passes along the
  /// halved axes a = 0, 1, 2: pass a maps grid dims[a] to dims[a + 1] (axis a halved).
  struct Transfer {
    std::array<Index3, 4> dims{};
    /// Per node of dims[a]: weights on its parent and on its other coarse neighbour along a
    /// (both 0 on an inactive node), and per index along a the parent and that neighbour.
    std::array<std::vector<double>, 3> parent_weight, neighbor_weight;
    std::array<std::vector<int>, 3> parent, neighbor;
    /// Per coarse index along a: the fine indices whose parent or neighbour it is (at most 4).
    std::array<std::vector<std::array<int, 4>>, 3> sources;
    std::vector<double> stage[2];       // intermediate grids
    int first_axis = 0, last_axis = 2;  // the first and last halved axes
  };

  struct Level {
    CellOperator op;
    Transfer transfer;                  // to the next level (interpolating coarse space)
    std::vector<double> diag;           // 0 marks an inactive cell
    std::vector<double> x, b, r;        // work vectors of this level (coarse levels)
    std::vector<double> cg_z, cg_p, cg_q;  // CG vectors of the coarsest level
    std::array<bool, 3> coarsened{};    // axes halved to reach the next level
    /// 1 on the axes halved to reach the next level, 0 on the others: coarse index = fine >> shift.
    std::array<int, 3> shift() const { return {coarsened[0] ? 1 : 0, coarsened[1] ? 1 : 0, coarsened[2] ? 1 : 0}; }
  };
  void compute_diagonals();
  void build_transfer(std::size_t l);
  void restrict_residual(std::size_t l, const double* fine, double* coarse, bool x_done);
  double* restricted_x(std::size_t l, double* coarse);
  const double* interpolate_correction(std::size_t l, const double* coarse, double* fine,
                                       bool stop_before_x);
  static void apply(const Level& level, const double* x, double* y);
  template <class FinishRow>
  static void apply_rows(const Level& level, const double* x, double* y, FinishRow&& finish_row);
  void smooth(Level& level, double* x, const double* b, int sweeps, bool from_zero);
  void v_cycle(std::size_t l, double* x, const double* b);
  void coarse_solve(Level& level, double* x, const double* b);
  void remove_mean(std::span<double> v, const Level& level) const;

  std::vector<Level> levels_;
  Settings settings_;
  bool singular_ = false;
  std::vector<double> r_, z_, p_, q_, fine_work_;  // CG vectors, reused between solves
};

}  // namespace clog::fluid
