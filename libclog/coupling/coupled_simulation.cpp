#include "clog/coupling/coupled_simulation.hpp"

#include <algorithm>
#include <cmath>

#include "clog/core/error.hpp"

namespace clog::coupling {

CoupledSimulation::CoupledSimulation(fluid::GasSolver& gas, Simulation& particles,
                                     std::shared_ptr<GridGasSampler> sampler, drag::DragEffect& drag,
                                     CouplingSettings coupling, FluidSchedule schedule)
    : gas_(gas), particles_(particles), coupling_(gas, particles, std::move(sampler), drag, coupling),
      schedule_(schedule) {
  require_non_negative("CoupledSimulation", "fluid_step", schedule.fluid_step);
  if (schedule.max_substeps < 1)
    throw_out_of_range("CoupledSimulation", "max_substeps", schedule.max_substeps, ">= 1");
}

bool CoupledSimulation::run_until(double t_end, const Observer& observe) {
  require_finite("CoupledSimulation::run_until", "t_end", t_end);
  const double dt_p = particles_.time_step();
  while (particles_.time() < t_end - 0.5 * dt_p) {
    // Equal fluid steps, each a whole number of particle steps, that end on t_end.
    const double left = std::round((t_end - particles_.time()) / dt_p) * dt_p;
    const double target = schedule_.fluid_step > 0.0 ? schedule_.fluid_step : gas_.stable_time_step();
    const double limit = std::min(target, schedule_.max_substeps * dt_p);
    const double steps_left = std::max(1.0, std::ceil(left / limit - 1e-9));
    const double dt_f = std::max(dt_p, std::floor(left / steps_left / dt_p + 0.5) * dt_p);
    const CoupledStepReport report = coupling_.advance(dt_f);
    gas_steps_.add(report.gas);
    if (observe && !observe(report)) return false;
  }
  return true;
}

TimerTable CoupledSimulation::timers() const {
  TimerTable table = particles_.timers();
  table.merge(coupling_.timers());
  return table;
}

}  // namespace clog::coupling
