#pragma once
/// @file
/// The coupled CFD-DEM step of DESIGN.md ("One coupled step"): advance the gas by Δt_f with the
/// current gas fraction and drag reaction, sub-step the particles through Δt_f with the drag from
/// the interpolated gas, then deposit the particles' volume (→ φ_f) and their time-averaged drag
/// (→ I_fp, Eq. 3) on the grid for the next fluid step.

#include <memory>
#include <unordered_map>
#include <vector>

#include "clog/core/simulation.hpp"
#include "clog/coupling/deposition.hpp"
#include "clog/coupling/grid_gas_sampler.hpp"
#include "clog/drag/drag_effect.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::coupling {

struct CouplingSettings {
  double kernel_half_width = 0.0;  ///< w of the deposition kernel, m (required, > 0)
  double min_gas_fraction = 0.3;   ///< φ_f is clamped here in packed cells (drag closures' range)
  bool two_way = true;             ///< false: the particles do not act back on the gas
  int max_substeps = 1000;         ///< cap on particle steps per fluid step when Δt_f is derived
  /// The gas step takes the drag's change with the gas velocity implicitly
  /// (GasSolver::interphase_coefficient); false: fully explicit I_fp, stable only for Δt_f below
  /// ~ρ_f V_kernel / (3π μ_f d_p), about 2.5e-7 s for r_p = 1 μm and a 3 r_p kernel.
  bool implicit_drag = true;
};

/// What one coupled step did.
struct CoupledStepReport {
  fluid::GasStepReport gas;
  int particle_steps = 0;
  std::size_t clamped_cells = 0;   ///< cells whose solid fraction exceeded 1 − min_gas_fraction
  double momentum_to_gas = 0.0;    ///< |Σ I_fp V − Σ F| / |Σ F| (round-off: the exchange is exact)
  double fluid_time_step = 0.0;    ///< Δt_f used, s
};

class TwoWayCoupling {
 public:
  /// `gas`, `simulation`, `sampler` and `drag` must outlive the coupling; `drag` must be registered
  /// in `simulation` and read its gas through `sampler` (advance_with_particles_held() also
  /// evaluates it directly, hence the non-const reference).
  TwoWayCoupling(fluid::GasSolver& gas, Simulation& simulation, std::shared_ptr<GridGasSampler> sampler,
                 drag::DragEffect& drag, CouplingSettings settings);

  /// One coupled step of length dt_fluid; the particles take round(dt_fluid / Δt_p) steps of their
  /// own time step (so dt_fluid should be a multiple of it). dt_fluid = 0 derives it from the
  /// stability limits: the gas's (GasSolver::stable_time_step) rounded down to a whole number of
  /// particle steps, at most `max_substeps` of them.
  CoupledStepReport advance(double dt_fluid = 0.0);

  /// One fluid step with the particles held where they are, at their stored velocities (a fixed
  /// bed, a frozen cake): the gas advances by dt_fluid (> 0), then the drag effect is evaluated once
  /// on the particles as they stand — the Simulation is not stepped, nothing moves and no force
  /// reaches the particles — and its reaction I_fp and implicit coefficient B are deposited for the
  /// next gas step with the same kernel as advance(). φ_f is not re-deposited (the particles did
  /// not move); call update_gas_fraction() once before the first step, as for advance().
  /// The fixed-bed check of the drag convention uses it (tests/coupling, examples/09_fixed_bed).
  CoupledStepReport advance_with_particles_held(double dt_fluid);

  /// Deposits the current particles' volume on the grid and sets the gas fraction (also used once
  /// before the first step). Returns the number of clamped cells. Particles that appeared since the
  /// previous call (injected) or disappeared (removed at an open face) change φ_f without a
  /// ∂φ_f/∂t source in the next gas step: their volume crossed the boundary with them, so the
  /// total (gas + particle) volume flux through the inlet stays U0 A and no gas is expelled.
  std::size_t update_gas_fraction();

  /// After a restart from a coupled checkpoint (which restores the gas fractions): rebuilds the
  /// record of what the last update_gas_fraction() deposited from the particles as they stand,
  /// without touching the gas, so that the next step's deposit is the uninterrupted run's, and
  /// refreshes the sampler's fields derived from the restored gas (the vorticity). Call it instead
  /// of update_gas_fraction() before the first step of a restarted run.
  void resume_deposit();

  /// Wall time of the gas's part of the coupled steps: the gas step with the sampler's refresh
  /// (Eqs. 1–2), and the deposition of the drag reaction and the gas fraction (Eq. 3). The
  /// particle sub-steps are timed in the Simulation's own table.
  const TimerTable& timers() const { return timers_; }

 private:
  // B = ∂I_fp/∂v_f = Σ_p 3π μ_f d_p f_p K / V of the particles at `positions` into coefficient_.
  void deposit_implicit_coefficient(std::span<const Vec3> positions, std::span<const double> radii,
                                    std::span<const double> friction);
  // Deposits the drag `forces` of the particles at `positions` (Eq. 3) as I_fp and hands it, with
  // coefficient_, to the gas; returns |Σ I_fp V − total| / |total| (round-off: the exchange is exact).
  double hand_reaction_to_gas(std::span<const Vec3> positions, std::span<const Vec3> forces, const Vec3& total);
  // The particles' volumes into values_ and the id order into order_.
  void sort_particles_by_id();
  // deposited_ and solid_ from the particles as they stand (after sort_particles_by_id).
  void record_deposit();

  fluid::GasSolver& gas_;
  Simulation& sim_;
  std::shared_ptr<GridGasSampler> sampler_;
  drag::DragEffect& drag_;
  CouplingSettings settings_;
  DepositionKernel kernel_;
  std::array<std::vector<std::uint8_t>, 3> face_active_;
  std::vector<std::uint8_t> cell_active_;
  fluid::FaceField reaction_;              // the drag averaged over the sub-steps, deposited
  fluid::FaceField coefficient_;           // deposited ∂I_fp/∂v_f of the last sub-step
  std::vector<double> solid_, phi_f_, values_;
  // What the last update_gas_fraction() deposited, sorted by id: the particles that appear or
  // disappear between two deposits are no source of gas volume (see update_gas_fraction).
  struct Deposited {
    std::uint64_t id;
    Vec3 position;
    double volume;
  };
  std::vector<Deposited> deposited_;
  std::vector<double> solid_previous_, phi_f_previous_, changed_values_;
  std::vector<Vec3> changed_positions_;
  std::vector<std::uint32_t> order_;
  // Per particle over one fluid step: Σ F/n and the mean position (offsets from the first, so that
  // a periodic seam does not split the mean), found by id when the store changes.
  struct DragSum {
    std::uint64_t id;
    Vec3 force, first_position, offset;
    int samples;
  };
  std::vector<DragSum> sums_;
  std::vector<std::uint64_t> slot_ids_;
  std::vector<std::size_t> slot_;
  std::unordered_map<std::uint64_t, std::size_t> slot_of_id_;
  std::vector<Vec3> mean_positions_, mean_forces_;
  std::vector<Vec3> held_force_;  // advance_with_particles_held(): the drag sink, discarded
  TimerTable timers_;
  std::size_t timer_gas_, timer_deposit_;
};

}  // namespace clog::coupling
