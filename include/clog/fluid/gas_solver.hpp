#pragma once
/// @file
/// The volume-averaged incompressible gas of the paper's Eqs. (1)–(2) on a staggered grid:
/// ∂(φ_f ρ v)/∂t + ∇·(φ_f ρ v v) = −∇P + ∇·τ − I_fp,  ∂φ_f/∂t + ∇·(φ_f v) = 0,
/// advanced by an incremental pressure-correction projection in rotational form (Guermond, Minev &
/// Shen, Comput. Methods Appl. Mech. Eng. 195, 6011 (2006)) with the viscous term implicit, so the
/// time step is not bound by the explicit viscous limit; and a steady mode for the paper's creeping
/// flows (Re ≪ 1).
///
/// Two-fluid convention: MFIX's model B. The momentum equation carries the whole pressure
/// gradient −∇P (not −φ_f ∇P; `body_force` adds to it as a mean −∇P), so the particles feel no
/// pressure-gradient force and I_fp must be the *total* fluid force on them: in a steady fixed bed
/// ⟨I_fp⟩ = −⟨∇P⟩. The drag closures of clog::drag are written for this (friction_factor.hpp).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/wall.hpp"
#include "clog/core/gas_properties.hpp"
#include "clog/fluid/fields.hpp"
#include "clog/fluid/flow_boundaries.hpp"
#include "clog/fluid/multigrid_cg.hpp"
#include "clog/fluid/staggered_grid.hpp"
#include "clog/fluid/velocity_stencil.hpp"

namespace clog::fluid {

using clog::GasProperties;  // μ_f, ρ_f

struct GasSolverSettings {
  double spacing = 0.0;                 ///< cell side h, m (required)
  double velocity_tolerance = 1e-10;    ///< relative residual of each momentum solve
  double pressure_tolerance = 1e-10;    ///< relative residual of each pressure solve
  int max_iterations = 5000;            ///< per linear solve
  bool advection = true;                ///< the inertial term ∇·(φ_f ρ v v) (central, explicit)
  Vec3 body_force = Vec3::Zero();       ///< N/m³, e.g. a mean pressure gradient driving a periodic flow
  /// Coarse space of the multigrid preconditioner of every linear solve (multigrid_cg.hpp).
  MultigridCG::CoarseSpace coarse_space = MultigridCG::CoarseSpace::interpolating;
};

/// What one step did: iterations and residuals of the linear solves, and the largest discrete
/// continuity residual |∂φ_f/∂t + ∇·(φ_f v)| · h / U (dimensionless, U the largest speed).
struct GasStepReport {
  std::array<SolveReport, 3> momentum;
  SolveReport pressure;
  double continuity_residual = 0.0;
  double velocity_change = 0.0;  ///< max |v^{n+1} − v^n| / max |v^{n+1}|
  /// Whether all four linear solves met their tolerance.
  bool converged() const {
    return momentum[0].converged && momentum[1].converged && momentum[2].converged && pressure.converged;
  }
};

/// Totals over many steps' reports, for a run's summary: the iterations per step of the three
/// momentum solves and of the pressure solve, the steps that missed their tolerance, and the
/// largest continuity residual.
struct GasStepTally {
  std::size_t steps = 0, momentum_iterations = 0, pressure_iterations = 0, unconverged = 0;
  double max_continuity_residual = 0.0;

  void add(const GasStepReport& report);
  /// One line, e.g. "2400 steps, 19.6 momentum + 12.0 pressure MGPCG iterations per step to 1e-06, ...".
  std::string describe(double tolerance) const;
};

struct SteadyReport {
  int steps = 0;
  double velocity_change = 0.0;
  bool converged = false;
  GasStepReport last;
};

class GasSolver {
 public:
  /// `obstacles` are the solid bodies (no slip on their surfaces); they must outlive the solver.
  /// clog::Error for non-physical properties, a spacing that does not divide the domain, a
  /// periodic axis given a boundary, an obstacle that misses the grid or is resolved by fewer than
  /// two cells per radius.
  GasSolver(const Domain& domain, GasProperties gas, FlowBoundaries boundaries,
            std::vector<const Wall*> obstacles, GasSolverSettings settings);

  /// Advances Eqs. (1)–(2) by dt with the current gas fraction and interphase momentum.
  GasStepReport step(double dt);
  /// The largest stable Δt_f: the viscous term is implicit, so only the explicit advection limits
  /// it, to a Courant number of 1/2 on the largest face speed (+inf with advection off or at rest).
  double stable_time_step() const;
  /// Pseudo-time steps of size dt (0: the viscous time ρ ℓ²/μ of the smallest domain length ℓ
  /// spanning more than 4 cells) until the relative velocity change per step is below `tolerance`.
  SteadyReport solve_steady(double tolerance = 1e-8, int max_steps = 400, double dt = 0.0);

  const StaggeredGrid& grid() const { return grid_; }
  const GasProperties& properties() const { return gas_; }
  const FlowBoundaries& boundaries() const { return boundaries_; }
  const ObstacleSet& obstacles() const { return obstacles_; }
  const GasSolverSettings& settings() const { return settings_; }  ///< as constructed

  /// Face velocities v_f (m/s) and cell pressures P (Pa; P = 0 just beyond outflow faces).
  const FaceField& velocity() const { return velocity_; }
  FaceField& velocity() { return velocity_; }
  const CellField& pressure() const { return pressure_; }
  CellField& pressure() { return pressure_; }  ///< e.g. to restart from a saved state
  /// Gas fraction φ_f per cell, (0, 1]; set it with set_gas_fraction (checked).
  const CellField& gas_fraction() const { return gas_fraction_; }
  /// The previous step's gas fraction, as the next step's ∂φ_f/∂t will see it (checkpoints).
  const CellField& previous_gas_fraction() const { return gas_fraction_old_; }
  void set_gas_fraction(std::span<const double> phi_f);
  /// As set_gas_fraction(phi_f), and replaces the previous step's gas fraction, from which the next
  /// step forms ∂φ_f/∂t = (φ_f − φ_f,previous)/Δt (Eq. 1) and the ∂(φ_f ρ v)/∂t of Eq. (2).
  /// The coupling uses it so that volume which crossed the boundary with a particle — injected at
  /// the inlet, removed at the outlet — is no source or sink of gas (TwoWayCoupling).
  void set_gas_fraction(std::span<const double> phi_f, std::span<const double> phi_f_previous);
  /// Changes with every step() and every set_gas_fraction(): what a cache of the gas (the drag's
  /// reused samples, GridGasSampler::revision) compares. Writes through the non-const accessors do
  /// not count.
  std::uint64_t revision() const { return revision_; }
  /// I_fp of Eq. (3) on the faces (N/m³): the drag the particles receive, per unit volume; the gas
  /// feels −I_fp. Written by the coupling, read by the next step.
  FaceField& interphase_momentum() { return interphase_; }
  const FaceField& interphase_momentum() const { return interphase_; }
  /// B = ∂I_fp/∂v_f on the faces (N s/m⁴, ≥ 0; zero by default): the next step takes the drag
  /// reaction as I_fp + B (v^{n+1} − v^n), the change of the particles' drag with the gas's own
  /// velocity implicit (a linearised implicit drag; the coupling deposits B = Σ 3π μ_f d_p f_p K/V,
  /// the diagonal of the exchange, which over- rather than under-damps). It keeps the two-way
  /// exchange stable when Δt_f exceeds the time ρ_f φ_f / B in which the drag would reverse the
  /// gas near a particle; steady states do not depend on it. Written by the coupling.
  FaceField& interphase_coefficient() { return interphase_coefficient_; }
  const FaceField& interphase_coefficient() const { return interphase_coefficient_; }

  /// The unknowns and stencil of velocity component d (a face is free when its velocity is computed).
  const VelocityStencil& stencil(int d) const { return stencil_[static_cast<std::size_t>(d)]; }
  /// Whether the centre of a cell lies inside an obstacle.
  bool solid_cell(std::size_t cell) const { return solid_cell_[cell] != 0; }

  /// Mean pressure over the fluid cells of the first cell layer along `axis` (extrapolated to the
  /// low face) minus that on the high face: the pressure drop ΔP of the paper, Pa.
  double pressure_drop(int axis = 0) const;
  /// Volume flux through the face plane index i (0 … n) normal to `axis`, m³/s.
  double flow_rate(int axis, int plane) const;
  /// Cell-centred velocity (average of the two faces per component) for output.
  void cell_velocity(std::vector<Vec3>& out) const;
  /// Vorticity ∇ × v at cell centres, 1/s (central differences of the cell-centred velocity).
  void cell_vorticity(std::vector<Vec3>& out) const;

 private:
  void compute_face_fraction(const CellField& phi, FaceField& phi_face) const;
  void explicit_terms(FaceField& out) const;
  double neighbor_value(int d, Index3 F, int a, int side, double self) const;
  double gradient(const CellField& p, int d, const Index3& F) const;  // of a cell field at face F
  void continuity_residual(const FaceField& v, double dt, CellField& out) const;

  StaggeredGrid grid_;
  GasProperties gas_;
  FlowBoundaries boundaries_;
  ObstacleSet obstacles_;
  GasSolverSettings settings_;
  std::array<VelocityStencil, 3> stencil_;
  MultigridCG pressure_solver_;
  FaceField velocity_, interphase_, interphase_coefficient_, explicit_, phi_face_old_, phi_face_;
  CellField pressure_, gas_fraction_, gas_fraction_old_, psi_, pressure_rhs_, divergence_, residual_;
  std::uint64_t revision_ = 0;
  mutable CellField velocity_divergence_, centred_flux_;  // explicit_terms() scratch: ∇·v, φ_f v_d²
  mutable FaceField mass_flux_;                            // and φ_f v_a on the faces
  mutable std::vector<Vec3> cell_velocity_scratch_;  // of cell_vorticity()
  std::vector<std::uint8_t> solid_cell_;
  std::array<std::vector<double>, 3> alpha_, rhs_, unknowns_;
};

}  // namespace clog::fluid
