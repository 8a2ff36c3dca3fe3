// Atomic output: an interrupted write never leaves a file under the final name; CSV series.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <clog/io.hpp>

using namespace clog;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "clog_tests_io";
  fs::create_directories(dir);
  return dir / name;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::size_t files_in(const fs::path& dir) {
  return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST_CASE("an uncommitted atomic file leaves nothing behind and the old file intact") {
  const auto path = scratch("atomic.txt");
  const auto dir = fs::temp_directory_path() / "clog_tests_io_atomic";
  fs::remove_all(dir);
  const auto p = dir / "out.txt";
  io::write_file_atomically(p, "complete\n");
  {
    io::AtomicFile f(p);
    f.write("half-writ");
    // destroyed without commit(): as if the run was interrupted here
  }
  CHECK(slurp(p) == "complete\n");
  CHECK(files_in(dir) == 1);  // no temporary left
  try {
    io::AtomicFile f(dir / "never.txt");
    f.write("x");
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(dir / "never.txt"));
  CHECK(files_in(dir) == 1);
}

TEST_CASE("CSV series has a header, a comment and one row per call") {
  const auto p = scratch("series.csv");
  fs::remove(p);
  {
    io::CsvSeries csv(p, {"time", "count"}, "machine=test\nsecond line");
    csv.add_row({0.0, 1.0});
    csv.add_row({1.5e-3, 42.0});
    CHECK_THROWS_WITH(csv.add_row({1.0}), Catch::Contains("number of values = 1"));
  }
  CHECK(slurp(p) == "# machine=test\n# second line\ntime,count\n0,1\n0.0015,42\n");
}

TEST_CASE("a CSV series resumed after a restart keeps the rows up to the restart time") {
  const auto p = scratch("resumed.csv");
  fs::remove(p);
  {
    io::CsvSeries csv(p, {"time", "n"}, "run 1");
    for (int i = 0; i < 5; ++i) csv.add_row({0.1 * i, double(i)});
  }
  {
    io::CsvSeries csv(p, {"time", "n"}, "run 1");
    csv.resume_at(0.25);  // keeps t = 0, 0.1, 0.2
    CHECK(csv.rows() == 3);
    csv.add_row({0.3, 30.0});
  }
  CHECK(slurp(p) == "# run 1\ntime,n\n0,0\n0.1,1\n0.2,2\n0.3,30\n");
  {
    // A checkpoint taken at t = 0.2, the instant of a row: that row is the checkpoint's state and
    // stays; the restarted run writes the later ones again.
    io::CsvSeries csv(p, {"time", "n"}, "run 1");
    csv.resume_at(0.1 + 0.1);
    CHECK(csv.rows() == 3);
  }
  CHECK(slurp(p) == "# run 1\ntime,n\n0,0\n0.1,1\n0.2,2\n");
  io::CsvSeries other(p, {"time", "m"});
  CHECK_THROWS_WITH(other.resume_at(1.0), Catch::Contains("expected 'time,m'"));
}

TEST_CASE("a CSV series is on disk row by row, and a row torn by a crash is dropped on resume") {
  const auto p = scratch("streamed.csv");
  fs::remove(p);
  io::CsvSeries csv(p, {"time", "n"});
  CHECK_FALSE(fs::exists(p));  // nothing before the first row
  csv.add_row({0.0, 1.0});
  csv.add_row({0.5, 2.0});
  CHECK(slurp(p) == "time,n\n0,1\n0.5,2\n");  // while the series is still open: a killed run keeps these
  {
    std::ofstream torn(p, std::ios::app);
    torn << "0.7,3";  // what a crash inside a write leaves: no newline
  }
  io::CsvSeries resumed(p, {"time", "n"});
  resumed.resume_at(1.0);
  CHECK(resumed.rows() == 2);
  resumed.add_row({0.75, 4.0});
  CHECK(slurp(p) == "time,n\n0,1\n0.5,2\n0.75,4\n");
}
