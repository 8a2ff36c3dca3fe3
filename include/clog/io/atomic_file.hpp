#pragma once
/// @file
/// Output files that appear complete or not at all: written to "<name>.tmp-<pid>", flushed, then
/// renamed over the final name (rename is atomic on POSIX file systems).

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace clog::io {

/// Writes a file atomically. Usage: AtomicFile f(path); f.write(...); f.commit();
/// If commit() is never reached (an exception, a crash), the temporary is removed and the final
/// name is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view text) { write(text.data(), text.size()); }
  void write(const void* data, std::size_t bytes);
  /// Flushes, closes and renames the temporary to the final name (clog::Error on failure).
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  std::FILE* file_ = nullptr;
};

/// Writes `contents` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace clog::io
