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

void write_checkpoint(const std::filesystem::path& path, const Simulation& simulation) {
  BinaryWriter payload;
  simulation.save(payload);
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

void read_checkpoint(const std::filesystem::path& path, Simulation& simulation) {
  const std::string where = fmt::format("read_checkpoint('{}')", path.string());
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
  if (version != checkpoint_format_version)
    throw_out_of_range(where, "format version", version, fmt::format("{}", checkpoint_format_version));
  if (data.size() - header_size != size)
    throw Error(fmt::format("{}: truncated or padded: payload is {} bytes, the header says {}",
                            where, data.size() - header_size, size));
  const std::span<const std::byte> payload(data.data() + header_size, size);
  if (fnv1a64(payload) != hash) throw Error(where + ": corrupted (checksum mismatch)");
  BinaryReader reader(payload);
  simulation.load(reader);
  if (reader.remaining() != 0)
    throw Error(fmt::format("{}: {} unread bytes after the state", where, reader.remaining()));
}

}  // namespace clog::io
