#include "clog/io/run_folder.hpp"

#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/io/atomic_file.hpp"

namespace clog::io {

bool matches_output_pattern(const std::string& name, const std::string& pattern) {
  const std::size_t star = pattern.find('*');
  if (star == std::string::npos) return name == pattern;
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  return name.size() >= head.size() + tail.size() && name.starts_with(head) && name.ends_with(tail);
}

void claim_run_folder(const RunFolderRequest& r) {
  namespace fs = std::filesystem;
  const fs::path record = r.folder / "run.txt";
  const std::string identity = r.identity + "\n";
  std::string recorded;
  if (std::ifstream in(record); in) recorded.assign(std::istreambuf_iterator<char>(in), {});
  const auto is_output = [&](const std::string& name) {
    if (name == "run.txt") return true;
    for (const std::string& pattern : r.outputs)
      if (matches_output_pattern(name, pattern)) return true;
    return false;
  };
  bool has_output = false;
  if (fs::exists(r.folder))
    for (const auto& entry : fs::directory_iterator(r.folder))
      has_output |= entry.is_regular_file() && is_output(entry.path().filename().string());
  const bool same = !recorded.empty() && recorded == identity;
  const std::string before = recorded.empty() ? "unrecorded" : recorded.substr(0, recorded.size() - 1);
  if (r.restart) {
    if (!recorded.empty() && !same)
      throw Error(fmt::format("--restart: the folder '{}' holds the run '{}'; a restart continues that run with its "
                              "own parameters (these are '{}')",
                              r.folder.string(), before, r.identity));
  } else if (has_output && !same && !r.overwrite) {
    throw Error(fmt::format("{}: the folder '{}' holds another run ({}); choose another folder, or give "
                            "--overwrite to replace it",
                            r.option, r.folder.string(), before));
  }
  if (!r.restart && fs::exists(r.folder))  // a new run: the old run's outputs go
    for (const auto& entry : fs::directory_iterator(r.folder))
      if (entry.is_regular_file() && is_output(entry.path().filename().string())) fs::remove(entry.path());
  fs::create_directories(r.folder);
  write_file_atomically(record.string(), identity);
}

}  // namespace clog::io
