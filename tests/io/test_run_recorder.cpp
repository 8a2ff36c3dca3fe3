// RunRecorder: frames on the schedule, the series row by row, the driver's state in the
// checkpoint, a restart that continues the series and the frames exactly, a stop on SIGINT.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <clog/io.hpp>

#include "test_effects.hpp"

using namespace clog;
namespace fs = std::filesystem;

namespace {

Simulation make_scene() {
  const Domain d(Vec3::Zero(), Vec3(200e-6, 30e-6, 40e-6), {false, true, true});
  Simulation sim(d, {.time_step = 2e-6, .neighbor_skin = 0.3e-6});
  InletParams in;
  in.volume_fraction = 0.05;
  in.velocity = Vec3(0.1, 0.0, 0.0);
  in.radius_min = in.radius_max = 1e-6;
  in.density = 2500;
  in.seed = 5;
  sim.set_inlet(in, 3);
  sim.add_effect<testing::LinearRepulsion>(5.0);
  return sim;
}

fluid::GasSolver make_gas(const Domain& d) {
  return fluid::GasSolver(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
}

fs::path fresh_folder(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "clog_tests_run_recorder" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A driver: one row per step (step count and a running sum it keeps), `steps` steps to t_end =
// 100 steps, 4 frames; its sum is its state in the checkpoint.
struct Driver {
  Simulation sim = make_scene();
  fluid::GasSolver gas = make_gas(sim.domain());
  double sum = 0.0;
  io::RunRecorder recorder;
  explicit Driver(const fs::path& folder)
      : recorder({.folder = folder, .program = "driver", .columns = {"time_s", "step", "sum"}, .comment = "test",
                  .end_time = 100 * 2e-6, .frames = 4, .tolerance = 1e-6, .quiet = true},
                 sim, &gas,
                 {.tag = "test driver",
                  .save = [this](BinaryWriter& out) { out.write(sum); },
                  .load = [this](BinaryReader& in) { sum = in.read<double>(); }}) {}
  void record() { recorder.add_row({sim.time(), double(sim.step_count()), sum}); }
  // Runs `steps` steps (or to the end), then finishes unless `stop_after` says otherwise.
  bool run(int steps) {
    if (!recorder.restarted()) record();
    recorder.begin();
    for (int s = 0; s < steps && sim.time() < 100 * 2e-6 - 1e-6; ++s) {
      sim.step();
      sum += double(sim.step_count());
      record();
      if (!recorder.advance()) return false;
    }
    return true;
  }
};

}  // namespace

TEST_CASE("RunRecorder writes frames on the schedule, the series row by row, and a checkpoint with the driver state") {
  const auto folder = fresh_folder("straight");
  Driver d(folder);
  REQUIRE(d.run(1000));
  d.recorder.finish();
  // 4 frames over [0, t_end]: at 0, 1/4, 1/2, 3/4 by the schedule, and the end's by finish().
  CHECK(count_of(read_text(folder / "particles.pvd"), "<DataSet") == 5);
  CHECK(count_of(read_text(folder / "gas.pvd"), "<DataSet") == 5);
  CHECK(fs::exists(folder / "particles_000004.vtp"));
  const std::string series = read_text(folder / "series.csv");
  CHECK(count_of(series, "\n") == 1 + 1 + 101);  // comment, columns, t = 0 and 100 steps
  CHECK(d.sum == 100.0 * 101.0 / 2.0);          // Σ step
  // The checkpoint holds the driver's state beside the particles and the gas.
  Simulation sim = make_scene();
  fluid::GasSolver gas = make_gas(sim.domain());
  std::vector<std::byte> state;
  io::read_checkpoint(folder / "final.ckpt", sim, gas, state);
  CHECK(sim.step_count() == 100);
  BinaryReader in(state);
  in.expect_tag("test driver");
  CHECK(in.read<double>() == d.sum);
}

TEST_CASE("RunRecorder: a run restarted from its checkpoint writes the series and frames of the straight run") {
  const auto straight = fresh_folder("reference");
  {
    Driver d(straight);
    REQUIRE(d.run(1000));
    d.recorder.finish();
  }
  const auto folder = fresh_folder("restarted");
  {
    Driver d(folder);
    REQUIRE(d.run(37));  // ends between the second and third frames
    d.recorder.write_checkpoint();
  }
  Driver d(folder);
  d.recorder.restart(folder / "final.ckpt");
  CHECK(d.recorder.restarted());
  CHECK(d.sim.step_count() == 37);
  CHECK(d.sum == 37.0 * 38.0 / 2.0);  // the driver state came back
  REQUIRE(d.run(1000));
  d.recorder.finish();
  CHECK(read_text(folder / "series.csv") == read_text(straight / "series.csv"));  // bit for bit
  // the frames of the straight run, at the same instants
  CHECK(read_text(folder / "particles.pvd") == read_text(straight / "particles.pvd"));
  // A checkpoint without this driver's state is refused, naming the file.
  const auto plain = fresh_folder("plain");
  {
    Simulation sim = make_scene();
    fluid::GasSolver gas = make_gas(sim.domain());
    io::write_checkpoint(plain / "final.ckpt", sim, gas);
  }
  Driver other(fresh_folder("other"));
  CHECK_THROWS_WITH(other.recorder.restart(plain / "final.ckpt"),
                    Catch::Contains("final.ckpt") && Catch::Contains("holds no state of test driver"));
}

TEST_CASE("RunRecorder: SIGINT ends the loop after the step, with a checkpoint and exit status 130") {
  const auto folder = fresh_folder("stopped");
  Driver d(folder);
  d.recorder.begin();
  d.sim.step();
  d.record();
  std::raise(SIGINT);  // the recorder's StopRequest holds the handler: only a request
  CHECK_FALSE(d.recorder.advance());
  CHECK(d.recorder.stop_requested());
  CHECK(d.recorder.stop() == 130);
  Simulation sim = make_scene();
  fluid::GasSolver gas = make_gas(sim.domain());
  io::read_checkpoint(folder / "final.ckpt", sim, gas);
  CHECK(sim.step_count() == 1);
}

TEST_CASE("RunRecorder refuses a driver state without a gas, and calls out of order") {
  Simulation sim = make_scene();
  const auto folder = fresh_folder("refused");
  CHECK_THROWS_WITH(io::RunRecorder({.folder = folder, .columns = {"t"}, .end_time = 1e-4}, sim, nullptr,
                                    {.tag = "x", .save = [](BinaryWriter&) {}, .load = [](BinaryReader&) {}}),
                    Catch::Contains("needs a gas"));
  io::RunRecorder plain({.folder = folder, .columns = {"t"}, .end_time = 1e-4}, sim, nullptr);
  CHECK_THROWS_WITH(plain.advance(), Catch::Contains("before begin()"));
  plain.begin();
  CHECK_THROWS_WITH(plain.restart(folder / "final.ckpt"), Catch::Contains("after begin()"));
  CHECK_THROWS_WITH(io::RunRecorder({.folder = folder, .columns = {"t"}, .end_time = 1e-4, .time_unit = 0.0}, sim, nullptr),
                    Catch::Contains("time_unit"));
}
