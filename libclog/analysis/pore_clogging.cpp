#include "clog/analysis/pore_clogging.hpp"

#include "clog/core/error.hpp"

namespace clog::analysis {

namespace {
std::vector<const Wall*> borrowed(const Simulation& sim) {
  std::vector<const Wall*> walls;
  for (const auto& w : sim.walls()) walls.push_back(w.get());
  return walls;
}
}  // namespace

PoreClogging::PoreClogging(const Simulation& sim, const PoreCloggingParams& p)
    : params_(p),
      walls_(borrowed(sim)),
      constriction_(p.constriction_x, walls_),
      monitor_({.permeability_ratio_threshold = 0.0, .no_penetration_window = p.clog_window}, p.gas_viscosity,
               p.inlet_velocity, sim.domain().length()[0]) {
  require_positive("PoreClogging", "clean_pressure_drop", p.clean_pressure_drop);
  require_non_negative("PoreClogging", "deposit_speed", p.deposit_speed);
  monitor_.set_clean_permeability(permeability(p.gas_viscosity, p.inlet_velocity, sim.domain().length()[0],
                                               p.clean_pressure_drop));
}

void PoreClogging::observe(Simulation& sim) {
  if (sim.neighbors())
    deposited_ = deposit_.mark(sim.particles(), sim.domain(), *sim.neighbors(), sim.walls(), params_.deposit_speed);
  passed_ = constriction_.update(sim.particles(), sim.domain());
}

bool PoreClogging::record(const Simulation& sim, double pressure_drop) {
  return monitor_.record(sim.time(), pressure_drop, passed_, deposited_);
}

void PoreClogging::save(BinaryWriter& out) const {
  monitor_.save(out);
  constriction_.save(out);
}

void PoreClogging::load(BinaryReader& in) {
  monitor_.load(in);
  constriction_.load(in);
}

}  // namespace clog::analysis
