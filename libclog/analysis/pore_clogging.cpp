#include "clog/analysis/pore_clogging.hpp"

#include <cmath>

#include <fmt/format.h>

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
  if (!std::isfinite(pressure_drop) || !(pressure_drop > 0.0))
    throw Error(fmt::format("PoreClogging: the gas state is not physical at t = {:.6g} s (step {}): pressure drop {} "
                            "Pa (valid: finite and > 0)",
                            sim.time(), sim.step_count(), pressure_drop));
  return monitor_.record(sim.time(), pressure_drop, passed_, deposited_);
}

std::string PoreClogging::describe(const Simulation& sim, double time_unit, std::string_view time_name) const {
  const std::string outcome =
      monitor_.clogged()
          ? fmt::format("clogged at {} = {:.1f} (N* = {}, N_dep = {})", time_name, *monitor_.clog_time() / time_unit,
                        monitor_.penetrated_before_clogging(), monitor_.deposited())
          : fmt::format("not clogged (clogged means: nothing through the gap for {:.3g} {})",
                        params_.clog_window / time_unit, time_name);
  return fmt::format("injected {}, deposited {}, through the gap N* = {}, passed the outlet {}, in the domain {}, "
                     "k/k0 = {:.3f}, {}",
                     sim.inlet() ? sim.inlet()->injected_count() : 0, deposited_, passed_,
                     sim.outlet().count(axis_x, 1), sim.particles().size(), monitor_.permeability_ratio(), outcome);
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
