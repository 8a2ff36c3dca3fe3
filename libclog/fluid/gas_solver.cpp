#include "clog/fluid/gas_solver.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"

namespace clog::fluid {
namespace {

constexpr std::size_t kParallelFaces = 32768;

/// Coordinates of the cell on the low (−) or high (+) side of face F of component d (wrapped on a
/// periodic axis; the caller never asks across a bounded end).
Index3 cell_below(const StaggeredGrid& g, int d, Index3 F) {
  F[d] = F[d] == 0 ? g.cells(d) - 1 : F[d] - 1;
  return F;
}

/// The high face of cell c along d, wrapped on a periodic axis.
Index3 high_face(const StaggeredGrid& g, int d, Index3 c) {
  c[d] += 1;
  if (c[d] == g.cells(d) && g.periodic(d)) c[d] = 0;
  return c;
}

/// fn(j, k) for every row (fixed j, k) of a box of n[0] × n[1] × n[2] points, the rows in parallel
/// when the box has at least `min_parallel` points; each row is one call, so the order inside a
/// row is the serial one.
template <class Fn>
void parallel_rows(const Index3& n, std::size_t min_parallel, Fn&& fn) {
  const auto ny = static_cast<std::size_t>(n[1]);
  const std::size_t rows = ny * static_cast<std::size_t>(n[2]);
  const std::size_t points = rows * static_cast<std::size_t>(n[0]);
  parallel_for(rows, points >= min_parallel ? 0 : rows + 1,
               [&](std::size_t row) { fn(static_cast<int>(row % ny), static_cast<int>(row / ny)); });
}

/// f(F, face) for every face of component d whose velocity is unknown, in storage order; rows of
/// faces (fixed j, k) in parallel when the component has at least `min_parallel` faces. The loops
/// carry the coordinates, so no face index is ever divided back into them.
template <class Fn>
void for_each_unknown_face(const StaggeredGrid& g, const VelocityStencil& st, int d, std::size_t min_parallel,
                           Fn&& fn) {
  const Index3& n = g.faces(d);
  parallel_rows(n, min_parallel, [&](int j, int k) {
    std::size_t f = g.face_index(d, 0, j, k);
    for (int i = 0; i < n[0]; ++i, ++f)
      if (st.unknown(f) >= 0) fn(Index3{i, j, k}, f);
  });
}

/// f(C, cell) for every cell, in storage order (for sums over the cells).
template <class Fn>
void for_each_cell(const StaggeredGrid& g, Fn&& fn) {
  const Index3& n = g.cells();
  std::size_t c = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i, ++c) fn(Index3{i, j, k}, c);
}

/// f(C, cell) for every cell, rows of cells (fixed j, k) in parallel from kParallelFaces cells: for
/// loops in which each cell writes only its own values.
template <class Fn>
void parallel_for_each_cell(const StaggeredGrid& g, Fn&& fn) {
  const Index3& n = g.cells();
  parallel_rows(n, kParallelFaces, [&](int j, int k) {
    std::size_t c = g.cell_index(Index3{0, j, k});
    for (int i = 0; i < n[0]; ++i, ++c) fn(Index3{i, j, k}, c);
  });
}

/// f(i) for i in [0, n), in parallel from kParallelFaces items (each i writes only its own values).
template <class Fn>
void parallel_for_each(std::size_t n, Fn&& fn) {
  parallel_for(n, kParallelFaces, std::forward<Fn>(fn));
}

/// Face couplings of −∇·(β∇ψ): β = 1 on faces whose velocity is unknown, 0 on fixed faces (walls,
/// inlets, obstacle interiors), so the projection never alters a prescribed velocity; the reference
/// pressure ψ = 0 holds on outflow faces.
CellOperator pressure_operator(const StaggeredGrid& g, const std::array<VelocityStencil, 3>& stencil,
                               const FlowBoundaries& boundaries) {
  CellOperator op;
  op.cells = g.cells();
  const double inv_h2 = 1.0 / (g.spacing() * g.spacing());
  op.extra_diagonal.assign(g.cell_count(), 0.0);
  for (int a = 0; a < 3; ++a) {
    op.periodic[a] = g.periodic(a);
    op.face_coupling[a].assign(g.face_count(a), 0.0);
    for (std::size_t f = 0; f < g.face_count(a); ++f) {
      if (stencil[static_cast<std::size_t>(a)].unknown(f) < 0) continue;
      const Index3 F = g.face_coords(a, f);
      const bool low_end = !g.periodic(a) && F[a] == 0, high_end = !g.periodic(a) && F[a] == g.cells(a);
      if (!low_end && !high_end) {
        op.face_coupling[a][f] = inv_h2;
        continue;
      }
      // An open outflow face: the reference ψ = 0 is held one cell beyond the last centre (a ghost
      // cell of value 0), so that the discrete gradient there is minus the transpose of the
      // divergence, as everywhere else. With the boundary value on the face itself (ghost −ψ_c,
      // gradient 2ψ_c/h) the pressure update of the rotational scheme overshot there and grew a
      // period-2 instability for Δt above ~3e-5 s on the paper's pore. The flow leaving a long
      // domain is uniform, so where exactly P = 0 is held does not change ΔP.
      const int side = low_end ? 0 : 1;
      if (boundaries.at(a, side).kind != BoundaryKind::outflow) continue;
      Index3 c = F;
      if (high_end) c[a] -= 1;
      op.extra_diagonal[g.cell_index(c)] += inv_h2;
    }
  }
  return op;
}

std::array<VelocityStencil, 3> make_stencils(const StaggeredGrid& g, const FlowBoundaries& b,
                                             const ObstacleSet& o) {
  return {VelocityStencil(g, 0, b, o), VelocityStencil(g, 1, b, o), VelocityStencil(g, 2, b, o)};
}

const StaggeredGrid& checked_grid(const StaggeredGrid& g, const GasProperties& gas,
                                  const std::vector<const Wall*>& obstacles) {
  require_positive("GasSolver", "density", gas.density);
  require_positive("GasSolver", "viscosity", gas.viscosity);
  for (const Wall* w : obstacles) {
    if (w == nullptr) throw Error("GasSolver: obstacle is a null pointer");
    w->check_fits(g.domain());
    if (const auto* c = dynamic_cast<const CylinderWall*>(w); c && c->radius() < 2.0 * g.spacing())
      throw Error(fmt::format("GasSolver: the grid (spacing {:g} m) is too coarse for obstacle {}: its "
                              "radius {:g} m spans fewer than 2 cells (valid: spacing <= radius / 2 = {:g} m)",
                              g.spacing(), w->describe(), c->radius(), 0.5 * c->radius()));
    bool hits = false;
    for (std::size_t c = 0; c < g.cell_count() && !hits; ++c)
      hits = w->proximity(g.cell_center(g.cell_coords(c)), g.domain()).distance < 0.0;
    if (!hits)
      throw Error(fmt::format("GasSolver: obstacle {} contains no cell centre of the grid: it lies "
                              "outside the domain or is thinner than a cell",
                              w->describe()));
  }
  return g;
}

}  // namespace

GasSolver::GasSolver(const Domain& domain, GasProperties gas, FlowBoundaries boundaries,
                     std::vector<const Wall*> obstacles, GasSolverSettings settings)
    : grid_(checked_grid(StaggeredGrid(domain, settings.spacing), gas, obstacles)),
      gas_(gas),
      boundaries_(boundaries),
      obstacles_(domain, std::move(obstacles)),
      settings_(settings),
      stencil_(make_stencils(grid_, boundaries_, obstacles_)),
      pressure_solver_(
          pressure_operator(grid_, stencil_, boundaries_),
          MultigridCG::Settings{
              .tolerance = settings.pressure_tolerance,
              .max_iterations = settings.max_iterations,
              .coarse_correction =
                  settings.coarse_space == MultigridCG::CoarseSpace::aggregation ? 1.8 : 1.0,
              .coarse_space = settings.coarse_space}) {
  require_positive("GasSolver", "velocity_tolerance", settings.velocity_tolerance);
  for (int a = 0; a < 3; ++a) require_finite("GasSolver", "body_force", settings.body_force[a]);
  velocity_ = FaceField(grid_);
  interphase_ = FaceField(grid_);
  interphase_coefficient_ = FaceField(grid_);
  explicit_ = FaceField(grid_);
  Vec3 start = Vec3::Zero();  // initial guess: the inlet velocity where there is one
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      if (!grid_.periodic(a) && boundaries_.at(a, s).kind == BoundaryKind::inlet) start = boundaries_.at(a, s).velocity;
  for (int d = 0; d < 3; ++d) {
    const VelocityStencil& st = stencil_[static_cast<std::size_t>(d)];
    for (std::size_t f = 0; f < grid_.face_count(d); ++f)
      velocity_[d][f] = st.unknown(f) >= 0 ? start[d] : st.fixed_value()[f];
    const std::size_t nu = st.unknown_count();
    alpha_[static_cast<std::size_t>(d)].assign(nu, 0.0);
    rhs_[static_cast<std::size_t>(d)].assign(nu, 0.0);
    unknowns_[static_cast<std::size_t>(d)].assign(nu, 0.0);
  }
  const std::size_t nc = grid_.cell_count();
  pressure_.assign(nc, 0.0);
  gas_fraction_.assign(nc, 1.0);
  gas_fraction_old_.assign(nc, 1.0);
  psi_.assign(nc, 0.0);
  pressure_rhs_.assign(nc, 0.0);
  divergence_.assign(nc, 0.0);
  residual_.assign(nc, 0.0);
  centred_flux_.assign(nc, 0.0);
  mass_flux_ = FaceField(grid_);
  solid_cell_.assign(nc, 0);
  for (std::size_t c = 0; c < nc; ++c)
    solid_cell_[c] = obstacles_.solid(grid_.cell_center(grid_.cell_coords(c))) ? 1 : 0;
  compute_face_fraction(gas_fraction_, phi_face_);
  phi_face_old_ = phi_face_;
}

void GasSolver::set_gas_fraction(std::span<const double> phi_f) {
  if (phi_f.size() != grid_.cell_count())
    throw Error(fmt::format("GasSolver::set_gas_fraction: {} values for {} cells", phi_f.size(), grid_.cell_count()));
  for (double v : phi_f)
    if (!(v > 0.0 && v <= 1.0)) throw_out_of_range("GasSolver::set_gas_fraction", "gas fraction phi_f", v, "(0, 1]");
  std::copy(phi_f.begin(), phi_f.end(), gas_fraction_.begin());
  ++revision_;
}

void GasSolver::set_gas_fraction(std::span<const double> phi_f, std::span<const double> phi_f_previous) {
  if (phi_f_previous.size() != grid_.cell_count())
    throw Error(fmt::format("GasSolver::set_gas_fraction: {} previous values for {} cells", phi_f_previous.size(),
                            grid_.cell_count()));
  for (double v : phi_f_previous)
    if (!(v > 0.0 && v <= 1.0))
      throw_out_of_range("GasSolver::set_gas_fraction", "previous gas fraction phi_f", v, "(0, 1]");
  set_gas_fraction(phi_f);
  std::copy(phi_f_previous.begin(), phi_f_previous.end(), gas_fraction_old_.begin());
  compute_face_fraction(gas_fraction_old_, phi_face_old_);
}

void GasSolver::compute_face_fraction(const CellField& phi, FaceField& phi_face) const {
  if (phi_face.component[0].size() != grid_.face_count(0)) phi_face = FaceField(grid_);
  for (int d = 0; d < 3; ++d) {
    const Index3& fd = grid_.faces(d);
    const int n = grid_.cells(d);
    const bool bounded = !grid_.periodic(d);
    parallel_rows(fd, kParallelFaces, [&](int j, int k) {
      std::size_t f = grid_.face_index(d, 0, j, k);
      for (int i = 0; i < fd[0]; ++i, ++f) {
        const Index3 F{i, j, k};
        if (bounded && F[d] == 0) {
          phi_face[d][f] = phi[grid_.cell_index(F)];
        } else if (bounded && F[d] == n) {
          phi_face[d][f] = phi[grid_.cell_index(cell_below(grid_, d, F))];
        } else {
          phi_face[d][f] = 0.5 * (phi[grid_.cell_index(F)] + phi[grid_.cell_index(cell_below(grid_, d, F))]);
        }
      }
    });
  }
}

double GasSolver::neighbor_value(int d, Index3 F, int a, int side, double self) const {
  // Component d on the face next to F along a (a ≠ d), or its ghost value across a bounded side.
  const int n = grid_.faces(d)[a];
  F[a] += side == 0 ? -1 : 1;
  if (F[a] < 0 || F[a] >= n) {
    if (grid_.periodic(a)) {
      F[a] = F[a] < 0 ? n - 1 : 0;
    } else {
      const BoundaryFace& bf = boundaries_.at(a, side);  // tangential ghost across a side
      switch (bf.kind) {
        case BoundaryKind::outflow: return self;
        case BoundaryKind::wall: return -self;
        case BoundaryKind::inlet: return 2.0 * bf.velocity[d] - self;
      }
    }
  }
  return velocity_[d][grid_.face_index(d, F)];
}

inline double GasSolver::gradient(const CellField& p, int d, const Index3& F) const {
  // ∂p/∂x_d at a face; beyond an outflow face p = 0 in a ghost cell one spacing from the last centre.
  const double h = grid_.spacing();
  if (!grid_.periodic(d) && F[d] == 0) return p[grid_.cell_index(F)] / h;
  if (!grid_.periodic(d) && F[d] == grid_.cells(d)) return -p[grid_.cell_index(cell_below(grid_, d, F))] / h;
  return (p[grid_.cell_index(F)] - p[grid_.cell_index(cell_below(grid_, d, F))]) / h;
}

void GasSolver::explicit_terms(FaceField& out) const {
  const double h = grid_.spacing(), rho = gas_.density, mu = gas_.viscosity;
  // ∇·v per cell, for the μ∇(∇·v) part of ∇·τ (Eq. 2); zero where φ_f is uniform.
  CellField& div = velocity_divergence_;
  div.resize(grid_.cell_count());
  parallel_for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
    double s = 0.0;
    for (int d = 0; d < 3; ++d)
      s += velocity_[d][grid_.face_index(d, high_face(grid_, d, C))] - velocity_[d][grid_.face_index(d, C)];
    div[c] = s / h;
  });
  // φ_f v_a on every a-face, the mass fluxes that carry the cross terms of the advection.
  if (settings_.advection)
    for (int a = 0; a < 3; ++a)
      parallel_for_each(grid_.face_count(a), [&](std::size_t f) { mass_flux_[a][f] = phi_face_old_[a][f] * velocity_[a][f]; });
  for (int d = 0; d < 3; ++d) {
    const int n = grid_.cells(d);
    // φ_f v_d² at the cell centres (v_d the mean of the cell's two d-faces): the flux along d.
    CellField& centred = centred_flux_;
    if (settings_.advection)
      parallel_for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
        const double v = 0.5 * (velocity_[d][grid_.face_index(d, C)] + velocity_[d][grid_.face_index(d, high_face(grid_, d, C))]);
        centred[c] = gas_fraction_old_[c] * v * v;
      });
    for_each_unknown_face(grid_, stencil_[static_cast<std::size_t>(d)], d, kParallelFaces, [&](const Index3& F, std::size_t f) {
      double e = -gradient(pressure_, d, F) + settings_.body_force[d] - interphase_[d][f];
      const bool interior = grid_.periodic(d) || (F[d] > 0 && F[d] < n);
      if (interior) {
        const Index3 cp = F, cm = cell_below(grid_, d, F);
        e += mu * (div[grid_.cell_index(cp)] - div[grid_.cell_index(cm)]) / h;
        if (settings_.advection) {
          // ∇·(φ_f v v_d), conservative central differences on the staggered control volume.
          double adv = (centred[grid_.cell_index(cp)] - centred[grid_.cell_index(cm)]) / h;
          const double self = velocity_[d][f];
          for (int a = 0; a < 3; ++a) {
            if (a == d) continue;
            auto mass_flux = [&](const Index3& c_face) { return mass_flux_[a][grid_.face_index(a, c_face)]; };
            const double up = 0.5 * (mass_flux(high_face(grid_, a, cm)) + mass_flux(high_face(grid_, a, cp)));
            const double lo = 0.5 * (mass_flux(cm) + mass_flux(cp));
            adv += (up * 0.5 * (self + neighbor_value(d, F, a, 1, self)) -
                    lo * 0.5 * (self + neighbor_value(d, F, a, 0, self))) / h;
          }
          e -= rho * adv;
        }
      }
      out[d][f] = e;
    });
  }
}

GasStepReport GasSolver::step(double dt) {
  require_positive("GasSolver::step", "dt", dt);
  ++revision_;
  const double rho = gas_.density, mu = gas_.viscosity, h = grid_.spacing();
  GasStepReport report;
  compute_face_fraction(gas_fraction_, phi_face_);
  explicit_terms(explicit_);
  // Predictor: (ρ φ^{n+1}/Δt + B − μ∇²) v* = (ρ φ^n/Δt + B) v^n + explicit terms, per component.
  double change = 0.0, vmax = 0.0;
  for (int d = 0; d < 3; ++d) {
    const auto k = static_cast<std::size_t>(d);
    VelocityStencil& st = stencil_[k];
    parallel_for_each(st.unknown_count(), [&](std::size_t u) {
      const std::size_t f = st.face(u);
      const double implicit_drag = interphase_coefficient_[d][f];  // B of I_fp + B (v^{n+1} − v^n)
      alpha_[k][u] = rho * phi_face_[d][f] / dt + implicit_drag;
      rhs_[k][u] = (rho * phi_face_old_[d][f] / dt + implicit_drag) * velocity_[d][f] + explicit_[d][f];
      unknowns_[k][u] = velocity_[d][f];
    });
    report.momentum[k] = st.solve(alpha_[k], mu, rhs_[k], unknowns_[k],
                                  {.tolerance = settings_.velocity_tolerance,
                                   .max_iterations = settings_.max_iterations,
                                   .coarse_space = settings_.coarse_space});
    parallel_for_each(st.unknown_count(), [&](std::size_t u) { explicit_[d][st.face(u)] = unknowns_[k][u]; });  // v*
  }
  FaceField& vstar = explicit_;
  for (int d = 0; d < 3; ++d)
    parallel_for_each(grid_.face_count(d), [&](std::size_t f) {
      if (stencil_[static_cast<std::size_t>(d)].unknown(f) < 0) vstar[d][f] = velocity_[d][f];
    });
  // Continuity residual of v*, and the pressure-correction equation −∇·(β∇ψ) = −ρ/Δt (∇·(φ v*) + δφ/Δt).
  continuity_residual(vstar, dt, divergence_);
  parallel_for_each(grid_.cell_count(), [&](std::size_t c) { pressure_rhs_[c] = -rho / dt * divergence_[c]; });
  std::fill(psi_.begin(), psi_.end(), 0.0);
  report.pressure = pressure_solver_.solve(pressure_rhs_, psi_);
  // Corrector v = v* − Δt/(ρ φ_f) ∇ψ on the unknown faces; rotational pressure update.
  // In two passes, so that the gradients run in parallel: v* is replaced by v on the unknown faces,
  // then the largest change and speed are taken while v is copied.
  for (int d = 0; d < 3; ++d) {
    const VelocityStencil& st = stencil_[static_cast<std::size_t>(d)];
    for_each_unknown_face(grid_, st, d, kParallelFaces, [&](const Index3& F, std::size_t f) {
      vstar[d][f] -= dt / (rho * phi_face_[d][f]) * gradient(psi_, d, F);
    });
    for (std::size_t f = 0; f < grid_.face_count(d); ++f) {
      if (st.unknown(f) < 0) continue;
      const double v = vstar[d][f];
      change = std::max(change, std::abs(v - velocity_[d][f]));
      vmax = std::max(vmax, std::abs(v));
      velocity_[d][f] = v;
    }
  }
  parallel_for_each(grid_.cell_count(), [&](std::size_t c) {
    if (pressure_solver_.active(c)) pressure_[c] += psi_[c] - mu * divergence_[c] / gas_fraction_[c];
  });
  continuity_residual(velocity_, dt, residual_);
  double residual = 0.0;
  for (double r : residual_) residual = std::max(residual, std::abs(r));
  report.continuity_residual = vmax > 0 ? residual * h / vmax : residual * h;
  report.velocity_change = vmax > 0 ? change / vmax : change;
  gas_fraction_old_ = gas_fraction_;
  phi_face_old_ = phi_face_;
  for (std::size_t c = 0; c < grid_.cell_count(); ++c)
    if (!std::isfinite(pressure_[c]))
      throw Error(fmt::format("GasSolver::step: non-finite pressure in cell {} at t-step dt = {:g} s", c, dt));
  return report;
}

void GasSolver::continuity_residual(const FaceField& v, double dt, CellField& out) const {
  // ∇·(φ_f v) + (φ_f − φ_f,old)/Δt per cell (Eq. 1), zero on the cells the pressure solve leaves out.
  const double h = grid_.spacing();
  parallel_for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
    if (!pressure_solver_.active(c)) {
      out[c] = 0.0;
      return;
    }
    double s = 0.0;
    for (int d = 0; d < 3; ++d) {
      const std::size_t hi = grid_.face_index(d, high_face(grid_, d, C)), lo = grid_.face_index(d, C);
      s += phi_face_[d][hi] * v[d][hi] - phi_face_[d][lo] * v[d][lo];
    }
    out[c] = s / h + (gas_fraction_[c] - gas_fraction_old_[c]) / dt;
  });
}

SteadyReport GasSolver::solve_steady(double tolerance, int max_steps, double dt) {
  require_positive("GasSolver::solve_steady", "tolerance", tolerance);
  if (dt <= 0.0) {
    // The viscous time ρ ℓ²/μ of the smallest domain length ℓ resolved by more than 4 cells: long
    // enough that each step is close to a Stokes solve, short enough that the ρ/Δt part of the
    // pressure correction still carries the large-scale pressure (Cahouet & Chabard, Int. J.
    // Numer. Methods Fluids 8, 869 (1988)).
    double l = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      if (grid_.cells(a) > 4) l = std::min(l, grid_.domain().length()[a]);
    if (!std::isfinite(l)) l = grid_.domain().length().maxCoeff();
    dt = gas_.density * l * l / gas_.viscosity;
  }
  SteadyReport report;
  // The momentum solves need only be a little more accurate than the current step's change, so
  // their tolerance follows it down to the time-accurate one.
  const double time_accurate_tolerance = settings_.velocity_tolerance;
  double change = 1.0;
  for (report.steps = 1; report.steps <= max_steps; ++report.steps) {
    settings_.velocity_tolerance = std::max(time_accurate_tolerance, 1e-3 * change);
    report.last = step(dt);
    change = report.velocity_change = report.last.velocity_change;
    if (change < tolerance) {
      report.converged = true;
      break;
    }
  }
  settings_.velocity_tolerance = time_accurate_tolerance;
  report.steps = std::min(report.steps, max_steps);
  return report;
}

void GasStepTally::add(const GasStepReport& report) {
  ++steps;
  for (const SolveReport& m : report.momentum) momentum_iterations += static_cast<std::size_t>(m.iterations);
  pressure_iterations += static_cast<std::size_t>(report.pressure.iterations);
  if (!report.converged()) ++unconverged;
  max_continuity_residual = std::max(max_continuity_residual, report.continuity_residual);
}

std::string GasStepTally::describe(double tolerance) const {
  const double n = std::max<double>(1.0, static_cast<double>(steps));
  return fmt::format("{} steps, {:.1f} momentum + {:.1f} pressure MGPCG iterations per step to {:g} relative "
                     "residual ({} steps missed it), continuity residual <= {:.2g} U/h",
                     steps, static_cast<double>(momentum_iterations) / n, static_cast<double>(pressure_iterations) / n,
                     tolerance, unconverged, max_continuity_residual);
}

double GasSolver::stable_time_step() const {
  if (!settings_.advection) return std::numeric_limits<double>::infinity();
  double vmax = 0.0;
  for (int d = 0; d < 3; ++d)
    for (double v : velocity_[d]) vmax = std::max(vmax, std::abs(v));
  return vmax > 0.0 ? 0.5 * grid_.spacing() / vmax : std::numeric_limits<double>::infinity();
}

double GasSolver::pressure_drop(int axis) const {
  auto plane_mean = [&](int layer, int next) {
    double s = 0.0, n = 0.0;
    for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
      if (C[axis] != layer || solid_cell_[c]) return;
      Index3 D = C;
      D[axis] = next;
      s += 1.5 * pressure_[c] - 0.5 * pressure_[grid_.cell_index(D)];  // extrapolated to the face
      n += 1.0;
    });
    return n > 0 ? s / n : 0.0;
  };
  const int n = grid_.cells(axis);
  const double inlet = plane_mean(0, 1);
  const double outlet = (!grid_.periodic(axis) && boundaries_.at(axis, 1).kind == BoundaryKind::outflow)
                            ? 0.0
                            : plane_mean(n - 1, n - 2);
  return inlet - outlet;
}

double GasSolver::flow_rate(int axis, int plane) const {
  const Index3& fd = grid_.faces(axis);
  if (plane < 0 || plane >= fd[axis]) throw_out_of_range("GasSolver::flow_rate", "plane", plane, "[0, faces)");
  double q = 0.0;
  for (std::size_t f = 0; f < grid_.face_count(axis); ++f)
    if (grid_.face_coords(axis, f)[axis] == plane) q += velocity_[axis][f];
  return q * grid_.spacing() * grid_.spacing();
}

void GasSolver::cell_velocity(std::vector<Vec3>& out) const {
  out.resize(grid_.cell_count());
  parallel_for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
    for (int d = 0; d < 3; ++d)
      out[c][d] = 0.5 * (velocity_[d][grid_.face_index(d, C)] + velocity_[d][grid_.face_index(d, high_face(grid_, d, C))]);
  });
}

void GasSolver::cell_vorticity(std::vector<Vec3>& out) const {
  std::vector<Vec3>& v = cell_velocity_scratch_;
  cell_velocity(v);
  out.assign(grid_.cell_count(), Vec3::Zero());
  const double h = grid_.spacing();
  // ∂v_b/∂x_a at cell C by central differences, one-sided at a bounded end.
  auto derivative = [&](const Index3& C, int a, int b) {
    Index3 p = C, m = C;
    const int n = grid_.cells(a);
    double span = 2.0 * h;
    if (grid_.periodic(a)) {
      p[a] = (C[a] + 1) % n;
      m[a] = (C[a] - 1 + n) % n;
    } else {
      if (C[a] + 1 < n) p[a] += 1; else span -= h;
      if (C[a] > 0) m[a] -= 1; else span -= h;
    }
    return (v[grid_.cell_index(p)][b] - v[grid_.cell_index(m)][b]) / span;
  };
  parallel_for_each_cell(grid_, [&](const Index3& C, std::size_t c) {
    out[c] = Vec3(derivative(C, 1, 2) - derivative(C, 2, 1), derivative(C, 2, 0) - derivative(C, 0, 2),
                  derivative(C, 0, 1) - derivative(C, 1, 0));
  });
}

}  // namespace clog::fluid
