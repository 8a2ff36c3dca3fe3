// The deposit snapshots of a run (io::DepositSnapshots): each count written once, when the deposit
// first reaches it, with the deposited particles only; the schedule continues across a restart.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <clog/io.hpp>

using namespace clog;
namespace fs = std::filesystem;

namespace {

std::size_t lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace

TEST_CASE("deposit snapshots are written once at each count and continue across a restart") {
  const auto dir = fs::temp_directory_path() / "clog_tests_deposit_snapshots";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Domain d(Vec3::Zero(), Vec3(100e-6, 30e-6, 40e-6), {false, true, true});
  Simulation sim(d, {.time_step = 1e-6});
  fluid::GasSolver gas(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  for (int k = 0; k < 6; ++k)
    sim.add_particle(
        {.position = Vec3(10e-6 * (k + 1), 15e-6, 20e-6), .radius = 1e-6, .density = 2500});
  const auto deposit = [&](std::size_t count) {  // the first `count` particles are deposited
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      sim.particles().flags()[i] = i < count ? flag_deposited : 0;
  };
  const auto snapshot = [&](int n) {
    return dir / ("snapshot_ndep_" + std::to_string(n) + "_deposit.csv");
  };

  io::DepositSnapshots snapshots({.folder = dir.string(), .counts = {4, 0, 2}, .quiet = true});
  snapshots.observe(0, sim, gas);
  CHECK(fs::exists(snapshot(0)));
  CHECK(fs::exists(dir / "snapshot_ndep_0.gas"));
  CHECK(lines(snapshot(0)) == 1);  // the header only: nothing deposited
  CHECK_FALSE(fs::exists(snapshot(2)));
  deposit(3);
  snapshots.observe(3, sim, gas);  // reaches 2, not 4
  CHECK(lines(snapshot(2)) == 1 + 3);
  CHECK_FALSE(fs::exists(snapshot(4)));

  // A restart continues the schedule: what was written is not written again.
  BinaryWriter out;
  snapshots.save(out);
  fs::remove(snapshot(2));
  io::DepositSnapshots resumed({.folder = dir.string(), .counts = {0, 2, 4}, .quiet = true});
  BinaryReader in(out.bytes());
  resumed.load(in);
  deposit(5);
  resumed.observe(5, sim, gas);
  CHECK_FALSE(fs::exists(snapshot(2)));
  CHECK(lines(snapshot(4)) == 1 + 5);

  // A restart that asks no snapshots (extending the run) writes none.
  io::DepositSnapshots none({.folder = dir.string(), .counts = {}, .quiet = true});
  BinaryReader again(out.bytes());
  none.load(again);
  fs::remove(snapshot(4));
  none.observe(5, sim, gas);
  CHECK_FALSE(fs::exists(snapshot(4)));

  // Bad input: a negative count.
  CHECK_THROWS_WITH(io::DepositSnapshots({.folder = dir.string(), .counts = {3, -1}}),
                    Catch::Contains("deposit count") && Catch::Contains("-1"));
}
