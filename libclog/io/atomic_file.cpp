#include "clog/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <unistd.h>

#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::io {

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), temp_(path_.string() + fmt::format(".tmp-{}", ::getpid())) {
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_)
    throw Error(fmt::format("AtomicFile: cannot open '{}' for writing: {}", temp_.string(),
                            std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (file_) {  // not committed: leave no trace
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (std::fwrite(data, 1, bytes, file_) != bytes)
    throw Error(fmt::format("AtomicFile: writing '{}' failed: {}", temp_.string(), std::strerror(errno)));
}

void AtomicFile::commit() {
  const bool ok = std::fflush(file_) == 0 && ::fsync(fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (!ok || !closed) {
    std::filesystem::remove(temp_, ec);
    throw Error(fmt::format("AtomicFile: flushing '{}' failed", temp_.string()));
  }
  std::filesystem::rename(temp_, path_, ec);
  if (ec) {
    std::filesystem::remove(temp_);
    throw Error(fmt::format("AtomicFile: renaming to '{}' failed: {}", path_.string(), ec.message()));
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

}  // namespace clog::io
