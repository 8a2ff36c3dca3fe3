#pragma once
/// @file
/// The steady clean flow of a gas that is uniform along z (the flow past fibers whose axes lie
/// along z, as the paper's pore, Sec. II A), reached at a fraction of the 3-D cost: solved on a
/// periodic z slab two cells thick, copied into every z layer of the 3-D grid, and polished there.

#include "clog/fluid/gas_solver.hpp"

namespace clog::fluid {

/// Stop criteria of solve_steady_z_invariant (each a GasSolver::solve_steady tolerance: the
/// relative velocity change per pseudo-time step).
struct ZInvariantSteadySettings {
  double slab_tolerance = 1e-7;  ///< of the solve on the slab
  double tolerance = 1e-6;       ///< of the 3-D polish that starts from the copied slab
  int max_steps = 5000;          ///< per solve (slab, then polish)
};

/// Brings `gas` to its steady state: a GasSolver on the slab z ∈ [z_lo, z_lo + 2h] with the same
/// properties, boundaries, obstacles and settings is solved to `slab_tolerance`; its velocity
/// (x and y faces; w = 0) and pressure are copied into every z layer of `gas`, which is then
/// polished by gas.solve_steady(tolerance). Valid because a flow with no z dependence in its
/// geometry and driving stays uniform in z, with w = 0 (the clean flow around fibers along z).
/// Returns the polish's report, its step count being the sum of both solves' steps.
///
/// Preconditions, each checked (clog::Error naming the one violated): z periodic; no driving
/// along z (boundary velocities and body force with zero z component); obstacles invariant in z
/// (the same signed distance in every z layer, at every cell and face centre of the grid, to
/// 1e-9 h); a clean gas (gas fraction 1, no interphase momentum). clog::Error also when the slab
/// does not reach `slab_tolerance` within `max_steps`.
SteadyReport solve_steady_z_invariant(GasSolver& gas, const ZInvariantSteadySettings& settings = {});

}  // namespace clog::fluid
