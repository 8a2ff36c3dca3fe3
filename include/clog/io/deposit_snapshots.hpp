#pragma once
/// @file
/// Snapshots of a run's deposit at given deposit counts (the frozen structures on which the capture
/// and Voronoi measurements of the paper's Figs. 6, 8 and 9 run): a schedule that survives
/// restarts.

#include <string>
#include <vector>

#include "clog/core/serialization.hpp"
#include "clog/core/simulation.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::io {

/// Where and when DepositSnapshots writes.
struct DepositSnapshotSettings {
  std::string folder;  ///< the snapshots are `<folder>/snapshot_ndep_<N>_deposit.csv` and `.gas`
  std::vector<int> counts;      ///< the deposit counts N (>= 0, any order; 0: the clean pore)
  bool quiet = false;           ///< no line on stderr per snapshot
  std::string time_name = "t";  ///< how the line names the time (as RunSettings::time_name)
  double time_unit = 1.0;       ///< s per unit of that time
};

/// Writes write_deposit_snapshot (checkpoint.hpp) once for each count N when the deposit first
/// holds at least N particles.
class DepositSnapshots {
 public:
  /// clog::Error naming the count if one is negative, or the time unit if it is not positive.
  explicit DepositSnapshots(DepositSnapshotSettings settings);
  /// Writes the snapshots that `deposited` particles reach and that are not written yet.
  void observe(std::size_t deposited, const Simulation& simulation, const fluid::GasSolver& gas);
  /// How many counts are done: saved in a checkpoint, so that a restart continues the schedule
  /// (the restart's counts are the run's, or fewer: a restart that asks none writes none).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  DepositSnapshotSettings settings_;
  std::size_t next_ = 0;  // the next entry of settings_.counts (sorted) to write
};

}  // namespace clog::io
