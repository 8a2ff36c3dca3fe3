#include "clog/io/checkpoint.hpp"

#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/serialization.hpp"
#include "clog/io/atomic_file.hpp"

namespace clog::io {

namespace {
constexpr char magic[8] = {'C', 'L', 'O', 'G', 'C', 'K', 'P', 'T'};
constexpr std::size_t header_size = sizeof(magic) + 4 + 8 + 8;
}  // namespace

std::uint64_t fnv1a64(std::span<const std::byte> bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::byte b : bytes) {
    h ^= std::uint64_t(b);
    h *= 0x100000001b3ull;
  }
  return h;
}

namespace {

void write_payload(const std::filesystem::path& path, const BinaryWriter& payload) {
  const auto& bytes = payload.bytes();
  const std::uint32_t version = checkpoint_format_version;
  const std::uint64_t size = bytes.size();
  const std::uint64_t hash = fnv1a64(bytes);
  AtomicFile file(path);
  file.write(magic, sizeof(magic));
  file.write(&version, sizeof(version));
  file.write(&size, sizeof(size));
  file.write(&hash, sizeof(hash));
  file.write(bytes.data(), bytes.size());
  file.commit();
}

// Reads and checks the file; `read` consumes the payload, which must be used up exactly.
template <class Read>
void read_payload(const std::filesystem::path& path, Read&& read, const char* function = "read_checkpoint") {
  const std::string where = fmt::format("{}('{}')", function, path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(where + ": cannot open the file");
  in.seekg(0, std::ios::end);
  std::vector<std::byte> data(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size()));
  if (data.size() < header_size || std::memcmp(data.data(), magic, sizeof(magic)) != 0)
    throw Error(where + ": not a libclog checkpoint (bad magic or too short)");
  std::uint32_t version;
  std::uint64_t size, hash;
  std::memcpy(&version, data.data() + 8, 4);
  std::memcpy(&size, data.data() + 12, 8);
  std::memcpy(&hash, data.data() + 20, 8);
  if (version < oldest_checkpoint_format_version || version > checkpoint_format_version)
    throw_out_of_range(where, "format version", version,
                       fmt::format("{} … {}", oldest_checkpoint_format_version, checkpoint_format_version));
  if (data.size() - header_size != size)
    throw Error(fmt::format("{}: truncated or padded: payload is {} bytes, the header says {}",
                            where, data.size() - header_size, size));
  const std::span<const std::byte> payload(data.data() + header_size, size);
  if (fnv1a64(payload) != hash) throw Error(where + ": corrupted (checksum mismatch)");
  BinaryReader reader(payload, version);
  read(reader, where);
  if (reader.remaining() != 0)
    throw Error(fmt::format("{}: {} unread bytes after the state", where, reader.remaining()));
}

void write_faces(BinaryWriter& out, const fluid::FaceField& f) {
  for (int d = 0; d < 3; ++d) out.write_array(std::span<const double>(f[d]));
}

void read_faces(BinaryReader& in, fluid::FaceField& f, const std::string& where) {
  std::vector<double> v;
  for (int d = 0; d < 3; ++d) {
    in.read_array(v);
    if (v.size() != f[d].size())
      throw Error(fmt::format("{}: gas grid differs ({} faces of component {}, the solver has {})", where, v.size(),
                              d, f[d].size()));
    std::copy(v.begin(), v.end(), f[d].begin());
  }
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation) {
  BinaryWriter payload;
  simulation.save(payload);
  write_payload(path, payload);
}

void read_checkpoint(const std::filesystem::path& path, Simulation& simulation) {
  read_payload(path, [&](BinaryReader& reader, const std::string&) { simulation.load(reader); });
}

void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation, const fluid::GasSolver& gas) {
  write_checkpoint(path, simulation, gas, {});
}

void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation, const fluid::GasSolver& gas,
                      std::span<const std::byte> driver_state) {
  BinaryWriter payload;
  simulation.save(payload);
  payload.write_tag("gas");
  write_faces(payload, gas.velocity());
  payload.write_array(std::span<const double>(gas.pressure()));
  write_faces(payload, gas.interphase_momentum());
  write_faces(payload, gas.interphase_coefficient());
  payload.write_array(std::span<const double>(gas.gas_fraction()));
  payload.write_array(std::span<const double>(gas.previous_gas_fraction()));
  if (!driver_state.empty()) {
    payload.write_tag("driver");
    payload.write_array(driver_state);
  }
  write_payload(path, payload);
}

void read_checkpoint(const std::filesystem::path& path, Simulation& simulation, fluid::GasSolver& gas) {
  std::vector<std::byte> driver_state;
  read_checkpoint(path, simulation, gas, driver_state);
}

void read_checkpoint(const std::filesystem::path& path, Simulation& simulation, fluid::GasSolver& gas,
                     std::vector<std::byte>& driver_state) {
  // Read into copies first, so that a damaged file leaves both unchanged.
  fluid::FaceField velocity = gas.velocity(), momentum = gas.interphase_momentum(),
                   coefficient = gas.interphase_coefficient();
  std::vector<double> pressure, fraction, previous_fraction;
  read_payload(path, [&](BinaryReader& reader, const std::string& where) {
    BinaryWriter backup;
    simulation.save(backup);
    try {
      simulation.load(reader);
      reader.expect_tag("gas");
      read_faces(reader, velocity, where);
      reader.read_array(pressure);
      if (pressure.size() != gas.pressure().size())
        throw Error(fmt::format("{}: gas grid differs ({} cells, the solver has {})", where, pressure.size(),
                                gas.pressure().size()));
      read_faces(reader, momentum, where);
      read_faces(reader, coefficient, where);
      reader.read_array(fraction);
      reader.read_array(previous_fraction);
      if (fraction.size() != pressure.size() || previous_fraction.size() != pressure.size())
        throw Error(fmt::format("{}: {} and {} gas fractions for {} cells", where, fraction.size(),
                                previous_fraction.size(), pressure.size()));
      driver_state.clear();
      if (reader.remaining() != 0) {
        reader.expect_tag("driver");
        reader.read_array(driver_state);
      }
      if (reader.remaining() != 0)
        throw Error(fmt::format("{}: {} unread bytes after the state", where, reader.remaining()));
    } catch (...) {
      BinaryReader restore(backup.bytes());
      simulation.load(restore);
      throw;
    }
  });
  gas.velocity() = velocity;
  std::copy(pressure.begin(), pressure.end(), gas.pressure().begin());
  gas.interphase_momentum() = momentum;
  gas.interphase_coefficient() = coefficient;
  gas.set_gas_fraction(fraction, previous_fraction);
}

void write_gas_state(const std::filesystem::path& path, const fluid::GasSolver& gas) {
  BinaryWriter payload;
  payload.write_tag("gas state");
  write_faces(payload, gas.velocity());
  payload.write_array(std::span<const double>(gas.pressure()));
  payload.write_array(std::span<const double>(gas.gas_fraction()));
  write_payload(path, payload);
}

void read_gas_state(const std::filesystem::path& path, fluid::GasSolver& gas) {
  fluid::FaceField velocity = gas.velocity();
  std::vector<double> pressure, fraction;
  read_payload(path, [&](BinaryReader& reader, const std::string& where) {
    reader.expect_tag("gas state");
    read_faces(reader, velocity, where);
    reader.read_array(pressure);
    reader.read_array(fraction);
    if (pressure.size() != gas.pressure().size() || fraction.size() != gas.gas_fraction().size())
      throw Error(fmt::format("{}: gas grid differs ({} cells, the solver has {})", where, pressure.size(),
                              gas.pressure().size()));
  }, "read_gas_state");
  gas.set_gas_fraction(fraction);  // checked: 0 < φ_f <= 1
  gas.velocity() = velocity;
  std::copy(pressure.begin(), pressure.end(), gas.pressure().begin());
}

void write_deposit_snapshot(const std::string& prefix, const Simulation& sim, const fluid::GasSolver& gas) {
  const auto& p = sim.particles();
  std::string csv = "x,y,z,r,q\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.flags()[i] & flag_deposited)
      csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.6g}\n", p.position()[i][0], p.position()[i][1],
                         p.position()[i][2], p.radius()[i], p.has(OptionalField::charge) ? p.charge()[i] : 0.0);
  write_file_atomically(prefix + "_deposit.csv", csv);
  write_gas_state(prefix + ".gas", gas);
}

}  // namespace clog::io
