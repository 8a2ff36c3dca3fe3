#include "clog/analysis/permeability_budget.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "clog/analysis/deposit.hpp"

namespace clog::analysis {

DragBudget drag_budget(drag::DragEffect& probe, const drag::GasSampler& gas, const Simulation& sim, double dp0,
                       double U0, std::vector<Vec3>& force) {
  const auto& p = sim.particles();
  force.assign(p.size(), Vec3::Zero());
  probe.add_forces({sim.domain(), nullptr, sim.walls(), sim.time(), sim.time_step(), sim.step_count()}, p,
                   {force, {}});
  const double scale = 1.0 / (U0 * dp0 * sim.domain().length()[1] * sim.domain().length()[2]);
  DragBudget b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double share = force[i].dot(gas.sample_at(p.position()[i]).velocity) * scale;  // reciprocal theorem
    const bool touching = touches_a_wall(sim.walls(), sim.domain(), p.position()[i], p.radius()[i]);
    (p.flags()[i] & flag_deposited ? b.deposit : touching ? b.on_fiber : b.free) += share;
  }
  return b;
}

SteadyBudget steady_pressure_budget(fluid::GasSolver& gas, double dp0, double tolerance, int max_steps) {
  SteadyBudget b;
  b.converged = gas.solve_steady(tolerance, max_steps).converged;
  b.full = gas.pressure_drop(0) / dp0 - 1.0;
  const std::vector<double> phi_f(gas.gas_fraction().begin(), gas.gas_fraction().end());
  std::vector<double> reaction[3], coefficient[3];
  for (int d = 0; d < 3; ++d) {
    reaction[d].assign(gas.interphase_momentum()[d].begin(), gas.interphase_momentum()[d].end());
    coefficient[d].assign(gas.interphase_coefficient()[d].begin(), gas.interphase_coefficient()[d].end());
  }
  gas.set_gas_fraction(std::vector<double>(phi_f.size(), 1.0), std::vector<double>(phi_f.size(), 1.0));
  b.converged &= gas.solve_steady(tolerance, max_steps).converged;
  b.drag_only = gas.pressure_drop(0) / dp0 - 1.0;
  gas.set_gas_fraction(phi_f, phi_f);
  for (int d = 0; d < 3; ++d) {
    std::fill(gas.interphase_momentum()[d].begin(), gas.interphase_momentum()[d].end(), 0.0);
    std::fill(gas.interphase_coefficient()[d].begin(), gas.interphase_coefficient()[d].end(), 0.0);
  }
  b.converged &= gas.solve_steady(tolerance, max_steps).converged;
  b.volume_only = gas.pressure_drop(0) / dp0 - 1.0;
  for (int d = 0; d < 3; ++d) {
    std::copy(reaction[d].begin(), reaction[d].end(), gas.interphase_momentum()[d].begin());
    std::copy(coefficient[d].begin(), coefficient[d].end(), gas.interphase_coefficient()[d].begin());
  }
  return b;
}

std::string describe(const DragBudget& drag, const SteadyBudget& steady, double permeability_ratio) {
  return fmt::format("k/k0 budget: k0/k - 1 = {:.4f}; drag shares: deposit {:.4f}, on the fiber {:.4f}, free {:.4f}; "
                     "steady gas around the frozen particles{}: {:.4f}, with their drag reaction alone: {:.4f}, with "
                     "their volume alone: {:.4f}",
                     1.0 / permeability_ratio - 1.0, drag.deposit, drag.on_fiber, drag.free,
                     steady.converged ? "" : " (NOT converged)", steady.full, steady.drag_only, steady.volume_only);
}

}  // namespace clog::analysis
