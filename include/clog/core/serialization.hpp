#pragma once
/// @file
/// Byte buffers for checkpoints: each stateful component writes and reads its own state; the file
/// format (header, version, checksum, atomic rename) lives in clog::io.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "clog/core/error.hpp"

namespace clog {

/// Types stored as their raw bytes: trivially copyable ones, and Eigen's fixed-size vectors and
/// quaternions (plain arrays of doubles that Eigen does not declare trivially copyable).
template <class T>
inline constexpr bool is_bitwise_v = std::is_trivially_copyable_v<T>;
template <class S, int R, int C, int O, int MR, int MC>
inline constexpr bool is_bitwise_v<Eigen::Matrix<S, R, C, O, MR, MC>> = (R > 0 && C > 0);
template <class S, int O>
inline constexpr bool is_bitwise_v<Eigen::Quaternion<S, O>> = true;
struct RestState;  // clog/core/particle_store.hpp
template <>
inline constexpr bool is_bitwise_v<RestState> = true;  // Vec3s and integers

/// Appends trivially copyable values and arrays to a byte buffer (native byte order).
class BinaryWriter {
 public:
  template <class T>
  void write(const T& value) {
    static_assert(is_bitwise_v<T>);
    append(&value, sizeof(T));
  }
  template <class T>
  void write_array(std::span<const T> values) {
    static_assert(is_bitwise_v<T>);
    write<std::uint64_t>(values.size());
    append(values.data(), values.size_bytes());
  }
  /// A short tag that load() checks, so that a reader out of step fails loudly.
  void write_tag(std::string_view tag) {
    write<std::uint32_t>(static_cast<std::uint32_t>(tag.size()));
    append(tag.data(), tag.size());
  }
  const std::vector<std::byte>& bytes() const { return bytes_; }

 private:
  // resize + memcpy rather than insert of a byte range: GCC 12 reports a false out-of-bounds
  // access (-Warray-bounds, -Wstringop-overflow) for the inlined insert.
  void append(const void* data, std::size_t size) {
    if (size == 0) return;  // data may be null then
    const std::size_t at = bytes_.size();
    bytes_.resize(at + size);
    std::memcpy(bytes_.data() + at, data, size);
  }
  std::vector<std::byte> bytes_;
};

/// Reads what a BinaryWriter wrote; every read is bounds-checked (clog::Error on truncation).
class BinaryReader {
 public:
  /// `format_version`: that of the file the bytes come from (io::checkpoint_format_version), so
  /// that a state section added later can be skipped in older files; 0 (in memory): the current.
  explicit BinaryReader(std::span<const std::byte> bytes, std::uint32_t format_version = 0)
      : bytes_(bytes), format_version_(format_version) {}
  /// The format version the bytes were written in; 0: the current one.
  std::uint32_t format_version() const { return format_version_; }

  template <class T>
  T read() {
    static_assert(is_bitwise_v<T>);
    T value;
    std::memcpy(static_cast<void*>(&value), take(sizeof(T)), sizeof(T));
    return value;
  }
  template <class T>
  void read_array(std::vector<T>& values) {
    const auto n = read<std::uint64_t>();
    if (n > remaining() / (sizeof(T) ? sizeof(T) : 1)) fail("array longer than the data left");
    values.resize(n);
    const std::byte* source = take(n * sizeof(T));
    if (n > 0) std::memcpy(static_cast<void*>(values.data()), source, n * sizeof(T));  // data() may be null
  }
  void expect_tag(std::string_view tag) {
    const auto n = read<std::uint32_t>();
    if (n != tag.size() || std::memcmp(take(n), tag.data(), n) != 0)
      fail("expected section '" + std::string(tag) + "'");
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }

 private:
  const std::byte* take(std::size_t n) {
    if (n > remaining()) fail("truncated state");
    const auto* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] static void fail(const std::string& what) {
    throw Error("BinaryReader: " + what);
  }
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  std::uint32_t format_version_;
};

}  // namespace clog
