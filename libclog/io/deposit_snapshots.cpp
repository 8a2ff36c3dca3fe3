#include "clog/io/deposit_snapshots.hpp"

#include <algorithm>
#include <cstdio>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/io/checkpoint.hpp"

namespace clog::io {

DepositSnapshots::DepositSnapshots(DepositSnapshotSettings settings)
    : settings_(std::move(settings)) {
  for (int n : settings_.counts)
    if (n < 0) throw_out_of_range("DepositSnapshots", "deposit count", double(n), ">= 0");
  require_positive("DepositSnapshots", "time_unit", settings_.time_unit);
  std::sort(settings_.counts.begin(), settings_.counts.end());
}

void DepositSnapshots::observe(std::size_t deposited, const Simulation& simulation,
                               const fluid::GasSolver& gas) {
  for (; next_ < settings_.counts.size() && deposited >= std::size_t(settings_.counts[next_]);
       ++next_) {
    const std::string prefix =
        fmt::format("{}/snapshot_ndep_{}", settings_.folder, settings_.counts[next_]);
    write_deposit_snapshot(prefix, simulation, gas);
    if (!settings_.quiet)
      fmt::print(stderr, "\n  snapshot at N_dep = {} ({} = {:.2f}): {}_deposit.csv, {}.gas\n",
                 deposited, settings_.time_name, simulation.time() / settings_.time_unit, prefix,
                 prefix);
  }
}

void DepositSnapshots::save(BinaryWriter& out) const {
  out.write<std::uint64_t>(next_);
}

void DepositSnapshots::load(BinaryReader& in) {
  // A restart may ask fewer counts than the run had (none, to extend a run): those are done too.
  next_ = std::size_t(std::min<std::uint64_t>(in.read<std::uint64_t>(), settings_.counts.size()));
}

}  // namespace clog::io
