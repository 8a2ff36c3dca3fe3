#pragma once
/// @file
/// The measurements of one clogging run (the paper's Sec. III A): the deposit N_dep (particles
/// held by the fiber through contacts, DepositFinder), N* (particles through the gap between the
/// fiber and its image, ConstrictionCounter), k/k0 and the clogging instant (ClogMonitor), kept
/// together so that a driver observes, records and checkpoints them as one.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "clog/analysis/deposit.hpp"
#include "clog/analysis/permeability.hpp"
#include "clog/analysis/pore_crossing.hpp"
#include "clog/core/serialization.hpp"
#include "clog/core/simulation.hpp"

namespace clog::analysis {

struct PoreCloggingParams {
  double constriction_x = 0.0;       ///< m: the plane of N*, the fiber axis
  double clean_pressure_drop = 0.0;  ///< ΔP0, Pa (> 0): k0 = μ U0 X / ΔP0
  double gas_viscosity = 0.0;        ///< μ, Pa s
  double inlet_velocity = 0.0;       ///< U0, m/s
  /// s: clogged at the last passage after which none passes for this long (ClogCriterion).
  double clog_window = 0.0;
  /// m/s: a particle joins the deposit when slower than this and connected to the fiber through
  /// contacts (DepositFinder::mark).
  double deposit_speed = 0.0;
};

class PoreClogging {
 public:
  /// The walls are the simulation's (the fiber); clog::Error for invalid parameters.
  PoreClogging(const Simulation& sim, const PoreCloggingParams& params);

  /// Marks the deposit (flag_deposited) and counts N* on the current state (once the neighbour
  /// list exists: before the first step the deposit is empty).
  void observe(Simulation& sim);
  /// One sample of the clogging monitor: the current time, ΔP (Pa) and the last observe()'s
  /// counts; returns whether this sample finds the pore clogged. clog::Error when ΔP is not
  /// finite and positive (a gas state that is not physical), naming the time and step.
  bool record(const Simulation& sim, double pressure_drop);
  /// One line of the run's outcome: injected, N_dep, N*, passed the outlet, in the domain, k/k0,
  /// and when it clogged (times in units of `time_unit` s, named `time_name`).
  std::string describe(const Simulation& sim, double time_unit = 1.0, std::string_view time_name = "s") const;

  std::size_t deposited() const { return deposited_; }  ///< N_dep at the last observe()
  std::uint64_t passed() const { return passed_; }      ///< N* so far
  const ClogMonitor& monitor() const { return monitor_; }

  /// The monitor's and the counter's state, for checkpoints (the deposit is re-marked from the
  /// particles' flags, which the checkpoint holds).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  PoreCloggingParams params_;
  std::vector<const Wall*> walls_;
  ConstrictionCounter constriction_;
  ClogMonitor monitor_;
  DepositFinder deposit_;
  std::size_t deposited_ = 0;
  std::uint64_t passed_ = 0;
};

}  // namespace clog::analysis
