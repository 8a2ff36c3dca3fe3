#pragma once
/// @file
/// Where the extra pressure drop of a loaded pore comes from (docs/reproduction.md, "the k/k0
/// drop"). At Re ≪ 1, by the reciprocal theorem, a force F_i that a particle takes from the gas at
/// x_i raises the pressure drop of a pore fed at the flux U0 A by F_i · v_f(x_i) / (U0 A): the drag
/// counts with the local gas speed over U0 (~3× in the gap, little in the fiber's stagnation zone;
/// the plain force balance Σ F_x / A misses the change of the fiber's own drag). Split into the
/// deposit, the particles touching a wall (rolling over the fiber, not yet held) and the free
/// ones, each sum over ΔP0 is that group's share of k0/k − 1; the rest is the gas's response to
/// the particles' volume (φ_f) and its transient.

#include <string>
#include <vector>

#include "clog/core/simulation.hpp"
#include "clog/drag/drag_effect.hpp"
#include "clog/drag/gas_sampler.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::analysis {

/// Shares of k0/k − 1: Σ F_i · v_f(x_i) / (U0 ΔP0 A) over each group.
struct DragBudget {
  double deposit = 0, on_fiber = 0, free = 0;
};

/// The drag budget of the current state: `probe` evaluates the drag on every particle (a
/// DragEffect sharing the run's gas, without rotation, so that the run's own effect is not
/// disturbed), `gas` samples v_f; deposited particles are those flagged flag_deposited. `force` is
/// scratch (resized). dp0: the clean pore's ΔP0, Pa; U0: the inlet speed, m/s.
DragBudget drag_budget(drag::DragEffect& probe, const drag::GasSampler& gas, const Simulation& sim, double dp0,
                       double U0, std::vector<Vec3>& force);

/// The pressure drops behind k0/k − 1 of the final state, over ΔP0 − 1 each: the gas solved to
/// steady state around the frozen particles with their volume (φ_f) and drag reaction (what the
/// state means without the gas's transient), with the drag reaction alone, and with the volume
/// alone. The gas keeps the last solve's velocity and pressure; its fractions and drag reaction are
/// restored.
struct SteadyBudget {
  double full = 0, drag_only = 0, volume_only = 0;
  bool converged = true;  ///< all three steady solves converged
};
SteadyBudget steady_pressure_budget(fluid::GasSolver& gas, double dp0, double tolerance = 1e-7, int max_steps = 5000);

/// One line of the k/k0 budget: k0/k − 1 from `permeability_ratio` (k/k0), the drag shares and
/// the steady pressure budget.
std::string describe(const DragBudget& drag, const SteadyBudget& steady, double permeability_ratio);

}  // namespace clog::analysis
