#pragma once
/// @file
/// The implicit viscous operator of one velocity component on its faces, with no-slip obstacles
/// embedded at second order: (α_i + μ (−∇²_h)) u_i = b_i, symmetric positive definite, solved by
/// multigrid-preconditioned conjugate gradients.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "clog/core/wall.hpp"
#include "clog/fluid/flow_boundaries.hpp"
#include <memory>

#include "clog/fluid/multigrid_cg.hpp"
#include "clog/fluid/staggered_grid.hpp"

namespace clog::fluid {

/// The gas-side view of solid bodies: a face or cell centre is solid when it lies inside any wall.
class ObstacleSet {
 public:
  ObstacleSet(const Domain& domain, std::vector<const Wall*> walls) : domain_(domain), walls_(std::move(walls)) {}
  /// Signed distance to the nearest solid surface (< 0 inside a body; +inf without bodies), m.
  double distance(const Vec3& x) const;
  bool solid(const Vec3& x) const { return distance(x) < 0.0; }
  /// Fraction t in (0, 1] of the segment from fluid point a to solid point b at which it meets the
  /// surface (bisection to 1e-12).
  double crossing(const Vec3& a, const Vec3& b) const;
  bool empty() const { return walls_.empty(); }
  const std::vector<const Wall*>& walls() const { return walls_; }

 private:
  Domain domain_;
  std::vector<const Wall*> walls_;
};

/// One velocity component's unknowns and their stencil. A face is *fixed* when its value is known
/// (normal velocity on an inlet or wall face, or a face centre inside an obstacle: zero) and
/// *unknown* otherwise. The Laplacian at an unknown next to an obstacle uses the distance θh to the
/// surface along the grid line and the linear ghost value u_G = (θ − 1)/θ u_i, which keeps the
/// matrix symmetric and the solution second-order accurate (Gibou, Fedkiw, Cheng & Kang, J. Comput.
/// Phys. 176, 205 (2002)). Tangential velocities at domain walls and inlets use the mirror ghost
/// u_G = 2 u_B − u_i; outflow faces have zero normal gradient. Solves use MultigridCG on the box of
/// this component's faces, fixed faces inactive.
class VelocityStencil {
 public:
  VelocityStencil(const StaggeredGrid& grid, int component, const FlowBoundaries& boundaries,
                  const ObstacleSet& obstacles);

  int component() const { return d_; }
  std::size_t unknown_count() const { return face_.size(); }
  /// Face index of unknown u, and unknown index of face f (−1 when the face is fixed).
  std::uint32_t face(std::size_t u) const { return face_[u]; }
  std::int32_t unknown(std::size_t f) const { return unknown_[f]; }
  /// Values of the fixed faces (0 for unknown faces).
  const std::vector<double>& fixed_value() const { return fixed_value_; }
  /// Number of unknowns whose stencil meets an obstacle surface.
  std::size_t cut_count() const { return cut_count_; }

  /// Solves (α + μ(−∇²_h)) u = b + μ g for the unknowns, where g holds the known boundary values'
  /// contribution; `u` (one value per unknown) holds the initial guess. The solver (its tolerance,
  /// iteration limit and coarse space from `settings`) is built at the first solve and again when
  /// the viscosity or the coarse space changes.
  SolveReport solve(std::span<const double> alpha, double viscosity, std::span<const double> b,
                    std::span<double> u, const MultigridCG::Settings& settings);
  /// y = (−∇²_h) x on the unknowns (boundary values excluded).
  void apply_laplacian(std::span<const double> x, std::span<double> y) const;

 private:
  int d_;
  double inv_h2_;
  std::vector<std::uint32_t> face_;
  std::vector<std::int32_t> unknown_;
  std::vector<double> fixed_value_;
  std::vector<std::array<std::int32_t, 6>> neighbor_;  // unknown neighbours, −1: none
  std::vector<double> laplace_diag_;                   // diagonal of −∇²_h
  std::vector<double> boundary_rhs_;                   // known-value part g of −∇²_h's right side
  std::size_t cut_count_ = 0;
  Index3 box_{};
  std::array<bool, 3> periodic_{};
  std::unique_ptr<MultigridCG> solver_;  // built at the first solve, for its viscosity
  double solver_viscosity_ = 0.0;
  MultigridCG::CoarseSpace solver_space_{};
  std::vector<double> extra_, b_full_, x_full_;
};

}  // namespace clog::fluid
