// Progress lines on a non-terminal stream: periodic plain lines with time, rate and ETA; nothing
// when switched off.
#include <cstdio>
#include <string>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

using namespace clog;

namespace {
std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += char(c);
  return s;
}
}  // namespace

TEST_CASE("plain progress lines when the stream is not a terminal") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  Simulation sim(Domain(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true}), {.time_step = 1e-3});
  ProgressReporter progress(0.1, ProgressReporter::Mode::automatic, 0.0, f);
  sim.run_until(0.1, &progress);
  const std::string s = contents(f);
  CHECK_THAT(s, Catch::Contains("t = ") && Catch::Contains("steps/s") && Catch::Contains("ETA") &&
                    Catch::Contains("elapsed") && Catch::Contains("100.0%") &&
                    Catch::Contains("integrate (velocity Verlet)"));  // the timing table
  CHECK(s.find('\r') == std::string::npos);  // no in-place rewriting in a log file
  std::fclose(f);
}

TEST_CASE("progress can be switched off") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  ProgressReporter progress(1.0, ProgressReporter::Mode::off, 0.0, f);
  progress.update(0.0, 0);
  progress.update(0.5, 10);
  progress.finish(1.0, 20);
  CHECK(contents(f).empty());
  std::fclose(f);
}
