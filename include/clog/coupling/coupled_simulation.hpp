#pragma once
/// @file
/// The coupled scene runner of DESIGN.md ("One coupled step"): owns the schedule of fluid steps,
/// each sub-stepped by the particles (their own rates: clog/core/multi_rate.hpp), and calls an
/// observer after every fluid step. A driver composes the scene and observes it; it does not
/// write the loop.

#include <functional>
#include <memory>

#include "clog/coupling/two_way_coupling.hpp"

namespace clog::coupling {

/// How the fluid steps are chosen.
struct FluidSchedule {
  /// Δt_f, s; 0: the gas's own stable step (GasSolver::stable_time_step, Courant 1/2), re-read
  /// before every step. At Re ≪ 1 the gas is quasi-steady and the step is set by accuracy
  /// instead (docs/reproduction.md, "Stepping").
  double fluid_step = 0.0;
  int max_substeps = 10000;  ///< at most this many particle steps per fluid step (>= 1)
};

class CoupledSimulation {
 public:
  /// Called after every fluid step; returning false ends run_until() there (a stop request).
  using Observer = std::function<bool(const CoupledStepReport&)>;

  /// `gas`, `particles`, `sampler` and `drag` as for TwoWayCoupling (they must outlive the runner).
  CoupledSimulation(fluid::GasSolver& gas, Simulation& particles, std::shared_ptr<GridGasSampler> sampler,
                    drag::DragEffect& drag, CouplingSettings coupling, FluidSchedule schedule);

  /// Advances to t_end in equal fluid steps, each a whole number of particle steps, the last one
  /// ending on t_end (no short last step: a short step magnifies the inertia of the inlet's
  /// gas-flux changes, ∝ 1/Δt_f). Returns true when t_end was reached, false when the observer
  /// stopped the run.
  bool run_until(double t_end, const Observer& observe);

  TwoWayCoupling& coupling() { return coupling_; }
  /// The gas steps taken by run_until so far: iterations, misses, continuity residual.
  const fluid::GasStepTally& gas_steps() const { return gas_steps_; }
  const Simulation& particles() const { return particles_; }
  /// One table of every stage: the particles' (Simulation::timers) and the gas's.
  TimerTable timers() const;

 private:
  fluid::GasSolver& gas_;
  Simulation& particles_;
  TwoWayCoupling coupling_;
  FluidSchedule schedule_;
  fluid::GasStepTally gas_steps_;
};

}  // namespace clog::coupling
