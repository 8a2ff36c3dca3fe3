#pragma once
/// @file
/// Checkpoint/restart of a Simulation: a versioned binary file with a checksum.
///
/// Layout (little-endian, as written by the machine):
///   8 bytes  magic "CLOGCKPT"
///   u32      format version (checkpoint_format_version)
///   u64      payload size in bytes
///   u64      FNV-1a 64-bit hash of the payload
///   payload  Simulation::save() (time, particles, forces, neighbour list, inlet, effects)
/// A restarted run continues bit for bit as the uninterrupted one on the same thread count: the
/// payload holds everything the next step reads, including the positions the neighbour list was
/// built from.

#include <cstdint>
#include <filesystem>
#include <string>
#include <span>
#include <vector>

#include "clog/core/simulation.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::io {

/// 2: the coupled file holds the gas fractions; 3: the Coulomb effect holds its cached cake field.
inline constexpr std::uint32_t checkpoint_format_version = 3;
/// The oldest version read_checkpoint still reads (a version-2 file restarts with an empty cake
/// cache, filled at the first evaluation: the run continues statistically, not bit for bit).
inline constexpr std::uint32_t oldest_checkpoint_format_version = 2;

/// Writes the simulation's state to `path` atomically.
void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation);
/// Restores a simulation composed like the one that wrote the file (same domain, effects, inlet).
/// clog::Error if the file is missing, not a checkpoint, of a version outside
/// [oldest_checkpoint_format_version, checkpoint_format_version], truncated or
/// corrupted (checksum mismatch); the simulation is left unchanged in those cases.
void read_checkpoint(const std::filesystem::path& path, Simulation& simulation);

/// A coupled CFD-DEM checkpoint: the simulation's payload followed by the gas's state (face
/// velocities, cell pressures, interphase momentum and its implicit coefficient, the gas fraction
/// and the previous step's, from which the next step forms ∂φ_f/∂t) in the same file, header and
/// checksum. After reading, the coupling rebuilds its record of the last deposit from the
/// particles without touching the gas (TwoWayCoupling::resume_deposit), and the run continues bit
/// for bit.
void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation, const fluid::GasSolver& gas);
/// Reads what the overload above wrote into a simulation and a gas solver composed like the ones
/// that wrote it (same grid); clog::Error as read_checkpoint, or if the grid differs. A driver
/// state in the file (below) is skipped.
void read_checkpoint(const std::filesystem::path& path, Simulation& simulation, fluid::GasSolver& gas);

/// The coupled checkpoint with the driver's own state after the gas (tag "driver"): the bytes of
/// whatever the driver must restore to continue exactly — its measurements (ClogMonitor,
/// ConstrictionCounter, … each with save()/load()) — in the same file, header and checksum, so
/// that the simulation and its measurements are never restored from two different instants.
void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation, const fluid::GasSolver& gas,
                      std::span<const std::byte> driver_state);
/// Reads it; `driver_state` receives the driver's bytes (empty if the file has none).
void read_checkpoint(const std::filesystem::path& path, Simulation& simulation, fluid::GasSolver& gas,
                     std::vector<std::byte>& driver_state);

/// A frozen gas for measurements on a run's own state (capture efficiency by test particles,
/// Sec. III B: "the positions of deposited particles and the flow field are output"): face
/// velocities, cell pressures and the gas fraction φ_f, in the checkpoint's header and checksum
/// with the payload tag "gas state". Written atomically.
void write_gas_state(const std::filesystem::path& path, const fluid::GasSolver& gas);
/// Reads what write_gas_state wrote into a gas solver of the same grid (its obstacles and
/// boundaries as the writer's); clog::Error as read_checkpoint, or if the grid differs; the solver
/// is left unchanged then.
void read_gas_state(const std::filesystem::path& path, fluid::GasSolver& gas);

/// A snapshot for the capture measurements on a run's own state: the deposited particles
/// (flag_deposited) as CSV, x,y,z,r,q in SI, in `<prefix>_deposit.csv`, and the gas state
/// (write_gas_state) in `<prefix>.gas`; clog_capture reads them (--deposit, --gas-state). Both
/// written atomically.
void write_deposit_snapshot(const std::string& prefix, const Simulation& simulation, const fluid::GasSolver& gas);

/// FNV-1a 64-bit hash (exposed for tests).
std::uint64_t fnv1a64(std::span<const std::byte> bytes);

}  // namespace clog::io
