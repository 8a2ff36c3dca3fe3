// The output folder of one run (clog/io/run_folder.hpp): another run's folder is refused, a new
// run removes only its own outputs, a restart must continue the run recorded in the folder.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/io.hpp>

using namespace clog;
namespace fs = std::filesystem;

namespace {
void touch(const fs::path& path) { std::ofstream(path) << "x\n"; }
io::RunFolderRequest request(const fs::path& folder, const std::string& identity) {
  return {.folder = folder, .identity = identity, .outputs = {"series.csv", "final.ckpt", "particles*.vtp"}};
}
}  // namespace

TEST_CASE("output patterns match one run of characters at their star") {
  CHECK(io::matches_output_pattern("particles_000012.vtp", "particles*.vtp"));
  CHECK(io::matches_output_pattern("particles.vtp", "particles*.vtp"));
  CHECK_FALSE(io::matches_output_pattern("particles.vtp.bak", "particles*.vtp"));
  CHECK_FALSE(io::matches_output_pattern("gas_0.vtp", "particles*.vtp"));
  CHECK(io::matches_output_pattern("series.csv", "series.csv"));
  CHECK_FALSE(io::matches_output_pattern("series.csv.tmp", "series.csv"));
}

TEST_CASE("a run folder is claimed once: another run is refused, overwritten, or continued by its own restart") {
  const fs::path folder = fs::temp_directory_path() / "clog_test_run_folder";
  fs::remove_all(folder);
  io::claim_run_folder(request(folder, "seed = 1"));  // a new folder
  CHECK(fs::exists(folder / "run.txt"));
  touch(folder / "series.csv");
  touch(folder / "particles_000003.vtp");
  touch(folder / "notes.txt");  // the user's, not the run's
  io::claim_run_folder(request(folder, "seed = 1"));  // the same run again: allowed, outputs renewed
  CHECK_FALSE(fs::exists(folder / "series.csv"));
  CHECK(fs::exists(folder / "notes.txt"));
  touch(folder / "series.csv");
  CHECK_THROWS_WITH(io::claim_run_folder(request(folder, "seed = 2")),
                    Catch::Contains("holds another run (seed = 1)") && Catch::Contains("--overwrite"));
  CHECK(fs::exists(folder / "series.csv"));  // a refusal removes nothing
  auto restart = request(folder, "seed = 2");
  restart.restart = true;
  CHECK_THROWS_WITH(io::claim_run_folder(restart), Catch::Contains("holds the run 'seed = 1'"));
  restart.identity = "seed = 1";
  io::claim_run_folder(restart);  // its own restart keeps the outputs
  CHECK(fs::exists(folder / "series.csv"));
  auto overwrite = request(folder, "seed = 2");
  overwrite.overwrite = true;
  io::claim_run_folder(overwrite);
  CHECK_FALSE(fs::exists(folder / "series.csv"));
  CHECK(fs::exists(folder / "notes.txt"));
  std::ifstream in(folder / "run.txt");
  std::string line;
  std::getline(in, line);
  CHECK(line == "seed = 2");
  fs::remove_all(folder);
}
