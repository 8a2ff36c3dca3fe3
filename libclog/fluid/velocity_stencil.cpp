#include "clog/fluid/velocity_stencil.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"

namespace clog::fluid {
namespace {
constexpr double kMinimumFraction = 1e-6;  // θ below this would make 1/θ overflow-prone; u ≈ 0 there anyway
constexpr std::size_t kParallelUnknowns = 32768;  // below this, the per-unknown loops run on one thread

}  // namespace

double ObstacleSet::distance(const Vec3& x) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Wall* w : walls_) d = std::min(d, w->proximity(x, domain_).distance);
  return d;
}

double ObstacleSet::crossing(const Vec3& a, const Vec3& b) const {
  double lo = 0.0, hi = 1.0;  // distance(a + lo (b − a)) >= 0 > distance(a + hi (b − a))
  for (int it = 0; it < 45; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (distance(a + mid * (b - a)) < 0.0)
      hi = mid;
    else
      lo = mid;
  }
  return std::max(0.5 * (lo + hi), kMinimumFraction);
}

VelocityStencil::VelocityStencil(const StaggeredGrid& grid, int component, const FlowBoundaries& boundaries,
                                 const ObstacleSet& obstacles)
    : d_(component), inv_h2_(1.0 / (grid.spacing() * grid.spacing())) {
  const int d = component;
  const Index3& fd = grid.faces(d);
  const std::size_t nf = grid.face_count(d);
  const double h = grid.spacing();
  unknown_.assign(nf, -1);
  fixed_value_.assign(nf, 0.0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index3 F = grid.face_coords(d, f);
    const bool bounded_face = !grid.periodic(d) && (F[d] == 0 || F[d] == grid.cells(d));
    if (bounded_face) {
      const BoundaryFace& bf = boundaries.at(d, F[d] == 0 ? 0 : 1);
      if (bf.kind == BoundaryKind::inlet) {
        fixed_value_[f] = bf.velocity[d];
        continue;
      }
      if (bf.kind == BoundaryKind::wall) continue;
    }
    if (obstacles.solid(grid.face_center(d, F))) continue;
    unknown_[f] = static_cast<std::int32_t>(face_.size());
    face_.push_back(static_cast<std::uint32_t>(f));
  }
  const std::size_t nu = face_.size();
  neighbor_.assign(nu, {-1, -1, -1, -1, -1, -1});
  laplace_diag_.assign(nu, 0.0);
  boundary_rhs_.assign(nu, 0.0);
  for (std::size_t u = 0; u < nu; ++u) {
    const Index3 F = grid.face_coords(d, face_[u]);
    const Vec3 x = grid.face_center(d, F);
    bool cut = false;
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s) {
        const int step = s == 0 ? -1 : 1;
        Index3 N = F;
        N[a] += step;
        if (grid.periodic(a)) {
          N[a] = (N[a] + fd[a]) % fd[a];
        } else if (N[a] < 0 || N[a] >= fd[a]) {
          if (a == d) continue;  // an outflow face: zero normal gradient, no coupling
          const BoundaryFace& bf = boundaries.at(a, s);
          if (bf.kind == BoundaryKind::outflow) continue;  // ghost = u: zero gradient
          // Mirror ghost across the boundary half a cell away: u_G = 2 u_B − u.
          laplace_diag_[u] += 2.0 * inv_h2_;
          if (bf.kind == BoundaryKind::inlet) boundary_rhs_[u] += 2.0 * bf.velocity[d] * inv_h2_;
          continue;
        }
        const std::size_t nfi = grid.face_index(d, N);
        if (unknown_[nfi] >= 0) {
          neighbor_[u][static_cast<std::size_t>(2 * a + s)] = unknown_[nfi];
          laplace_diag_[u] += inv_h2_;
          continue;
        }
        const bool boundary_neighbor = !grid.periodic(d) && a == d && (N[d] == 0 || N[d] == grid.cells(d));
        if (boundary_neighbor && !obstacles.solid(grid.face_center(d, N))) {
          laplace_diag_[u] += inv_h2_;  // a known value one cell away
          boundary_rhs_[u] += fixed_value_[nfi] * inv_h2_;
          continue;
        }
        // An obstacle: u = 0 on its surface at θh along this grid line.
        Vec3 y = x;
        y[a] += step * h;
        const double theta = obstacles.crossing(x, y);
        laplace_diag_[u] += inv_h2_ / theta;
        cut = true;
      }
    if (cut) ++cut_count_;
  }
  box_ = fd;
  for (int a = 0; a < 3; ++a) periodic_[a] = grid.periodic(a);
}

void VelocityStencil::apply_laplacian(std::span<const double> x, std::span<double> y) const {
  for (std::size_t u = 0; u < face_.size(); ++u) {
    double s = laplace_diag_[u] * x[u];
    for (std::int32_t nb : neighbor_[u])
      if (nb >= 0) s -= inv_h2_ * x[static_cast<std::size_t>(nb)];
    y[u] = s;
  }
}

SolveReport VelocityStencil::solve(std::span<const double> alpha, double viscosity,
                                   std::span<const double> b, std::span<double> x,
                                   const MultigridCG::Settings& settings) {
  const std::size_t n = face_.size();
  SolveReport report;
  if (n == 0) return report;
  const std::size_t nf = unknown_.size();
  if (!solver_ || solver_viscosity_ != viscosity || solver_space_ != settings.coarse_space) {
    // μ/h² between neighbouring unknowns, laid out on the faces of the box of this component's nodes.
    CellOperator op;
    op.cells = box_;
    op.periodic = periodic_;
    for (int a = 0; a < 3; ++a) {
      Index3 fe = box_;
      if (!periodic_[a]) fe[a] += 1;
      op.face_coupling[a].assign(static_cast<std::size_t>(fe[0]) * static_cast<std::size_t>(fe[1]) * static_cast<std::size_t>(fe[2]), 0.0);
      for (std::size_t u = 0; u < n; ++u) {
        const std::int32_t v = neighbor_[u][static_cast<std::size_t>(2 * a + 1)];
        if (v < 0) continue;
        // The face between u and its +a neighbour v is v's low face: v's own coordinates.
        const std::size_t fv = face_[static_cast<std::size_t>(v)];
        Index3 c{static_cast<int>(fv % static_cast<std::size_t>(box_[0])),
                 static_cast<int>((fv / static_cast<std::size_t>(box_[0])) % static_cast<std::size_t>(box_[1])),
                 static_cast<int>(fv / (static_cast<std::size_t>(box_[0]) * static_cast<std::size_t>(box_[1])))};
        op.face_coupling[a][static_cast<std::size_t>(c[0]) +
                            static_cast<std::size_t>(fe[0]) * (static_cast<std::size_t>(c[1]) + static_cast<std::size_t>(fe[1]) * static_cast<std::size_t>(c[2]))] =
            viscosity * inv_h2_;
      }
    }
    op.extra_diagonal.assign(nf, 0.0);
    for (std::size_t u = 0; u < n; ++u) op.extra_diagonal[face_[u]] = 1.0;  // placeholder, set below
    solver_ = std::make_unique<MultigridCG>(std::move(op), settings);
    solver_viscosity_ = viscosity;
    solver_space_ = settings.coarse_space;
    extra_.assign(nf, 0.0);
    b_full_.assign(nf, 0.0);
    x_full_.assign(nf, 0.0);
  }
  // Extra diagonal: α plus the part of μ(−∇²_h)'s diagonal not carried by couplings (walls, θ).
  parallel_for(n, kParallelUnknowns, [&](std::size_t u) {
    int coupled = 0;
    for (std::int32_t v : neighbor_[u]) coupled += v >= 0 ? 1 : 0;
    extra_[face_[u]] = alpha[u] + viscosity * (laplace_diag_[u] - coupled * inv_h2_);
    b_full_[face_[u]] = b[u] + viscosity * boundary_rhs_[u];
    x_full_[face_[u]] = x[u];
  });
  solver_->set_extra_diagonal(extra_);
  solver_->set_tolerance(settings.tolerance);
  report = solver_->solve(b_full_, x_full_);
  parallel_for(n, kParallelUnknowns, [&](std::size_t u) { x[u] = x_full_[face_[u]]; });
  return report;
}

}  // namespace clog::fluid
