#pragma once
/// @file
/// An output folder that holds one run. Its identity (every parameter that changes the physics or
/// the numbers, not the end time or the output options) is kept in run.txt: a folder holding
/// another run is refused unless the caller overwrites it (then that run's outputs are removed),
/// and a restart must continue the run of its own folder.

#include <filesystem>
#include <string>
#include <vector>

namespace clog::io {

struct RunFolderRequest {
  std::filesystem::path folder;
  std::string identity;        ///< one line; written to run.txt
  bool restart = false;        ///< the run continues from a checkpoint in the folder
  bool overwrite = false;      ///< a new run may replace another run's outputs
  /// The run's own outputs, removed when a new run takes the folder: names, or patterns with one
  /// '*' ("particles*.vtp"); run.txt is always one of them.
  std::vector<std::string> outputs;
  std::string option = "--output";  ///< how the caller names the folder, in errors
};

/// Claims the folder for the run (clog::Error naming the folder and both identities when it
/// holds another run) and writes run.txt. Call it before the first expensive step.
void claim_run_folder(const RunFolderRequest& request);

/// Whether `name` matches `pattern` (at most one '*', any run of characters).
bool matches_output_pattern(const std::string& name, const std::string& pattern);

}  // namespace clog::io
