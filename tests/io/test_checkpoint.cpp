// Checkpoint/restart: a restarted run continues bit for bit; damaged files are refused.
#include <cstring>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <clog/io.hpp>

#include "test_effects.hpp"

using namespace clog;
namespace fs = std::filesystem;

namespace {

// A scene that exercises every piece of state a checkpoint must carry: an inlet (random stream,
// carried volume), outlet counters, a neighbour list with automatic rebuilds and sorting, a pair
// effect whose summation order depends on the list, a slow (cached) effect, and rotation.
class SlowSwirl final : public Effect {
 public:
  std::string name() const override { return "slow swirl"; }
  int refresh_period() const override { return 7; }
  FieldSet required_fields() const override { return OptionalField::torque; }
  void add_forces(const StepContext& c, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i) {
      sink.force[i] += Vec3(0, 1e-12 * std::sin(2e5 * p.position()[i][0] + c.time), 0);
      sink.torque[i] += Vec3(0, 0, 1e-18 * p.position()[i][1] * 1e5);
    }
  }
};

Simulation make_scene() {
  const Domain d(Vec3::Zero(), Vec3(200e-6, 30e-6, 40e-6), {false, true, true});
  Simulation sim(d, {.time_step = 2e-6, .neighbor_skin = 0.3e-6, .sort_every_builds = 3});
  InletParams in;
  in.volume_fraction = 0.08;
  in.velocity = Vec3(0.1, 0.003, 0.0);
  in.radius_min = 1e-6;
  in.radius_max = 1.6e-6;
  in.density = 2500;
  in.seed = 77;
  sim.set_inlet(in, 3);
  sim.add_effect<testing::LinearRepulsion>(5.0);
  sim.add_effect<SlowSwirl>();
  return sim;
}

template <class T>
bool bitwise_equal(std::span<const T> a, std::span<const T> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

fs::path scratch(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "clog_tests_checkpoint";
  fs::create_directories(dir);
  return dir / name;
}

}  // namespace

TEST_CASE("a restarted run continues bit for bit") {
  const int first = 700, second = 800;
  auto reference = make_scene();
  for (int s = 0; s < first + second; ++s) reference.step();

  auto before = make_scene();
  for (int s = 0; s < first; ++s) before.step();
  const auto path = scratch("restart.ckpt");
  io::write_checkpoint(path, before);

  auto restarted = make_scene();
  io::read_checkpoint(path, restarted);
  CHECK(restarted.time() == before.time());
  for (int s = 0; s < second; ++s) restarted.step();

  const auto& a = reference.particles();
  const auto& b = restarted.particles();
  REQUIRE(a.size() > 50);
  CHECK(reference.outlet().total() > 0);  // particles crossed the outlet: removal is exercised
  CHECK(reference.neighbors()->build_count() > 5);
  CHECK(bitwise_equal(a.id(), b.id()));
  CHECK(bitwise_equal(a.position(), b.position()));
  CHECK(bitwise_equal(a.velocity(), b.velocity()));
  CHECK(bitwise_equal(a.angular_velocity(), b.angular_velocity()));
  CHECK(bitwise_equal(a.force(), b.force()));
  CHECK(reference.time() == restarted.time());
  CHECK(reference.outlet().total() == restarted.outlet().total());
  CHECK(reference.inlet()->injected_count() == restarted.inlet()->injected_count());
}

TEST_CASE("a damaged checkpoint is refused with a clear error") {
  auto sim = make_scene();
  for (int s = 0; s < 50; ++s) sim.step();
  const auto path = scratch("damaged.ckpt");
  io::write_checkpoint(path, sim);
  std::vector<char> bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::vector<char>& b) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.data(), std::streamsize(b.size()));
  };
  auto fresh = make_scene();

  auto flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;  // one bit in the payload
  write(flipped);
  CHECK_THROWS_WITH(io::read_checkpoint(path, fresh), Catch::Contains("corrupted"));

  write(std::vector<char>(bytes.begin(), bytes.end() - 100));
  CHECK_THROWS_WITH(io::read_checkpoint(path, fresh), Catch::Contains("truncated"));

  write(std::vector<char>(bytes.begin(), bytes.begin() + 10));
  CHECK_THROWS_WITH(io::read_checkpoint(path, fresh), Catch::Contains("not a libclog checkpoint"));

  auto versioned = bytes;
  versioned[8] = 99;
  write(versioned);
  CHECK_THROWS_WITH(io::read_checkpoint(path, fresh), Catch::Contains("format version = 99"));

  CHECK_THROWS_WITH(io::read_checkpoint(scratch("missing.ckpt"), fresh), Catch::Contains("cannot open"));
  CHECK(fresh.step_count() == 0);  // refused files change nothing

  // A checkpoint of another scene (different domain) is refused too.
  write(bytes);
  Simulation other(Domain(Vec3::Zero(), Vec3(1, 1, 1), {false, true, true}), {.time_step = 2e-6});
  CHECK_THROWS_WITH(io::read_checkpoint(path, other), Catch::Contains("another domain") ||
                                                           Catch::Contains("inlet"));
}

TEST_CASE("a coupled checkpoint carries the gas state, and a file of another grid is refused") {
  auto sim = make_scene();
  for (int s = 0; s < 20; ++s) sim.step();
  const Domain d = sim.domain();
  fluid::GasSolver gas(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  gas.step(1e-6);
  gas.interphase_momentum()[0][3] = 1.5;
  gas.interphase_coefficient()[1][2] = 2.5;
  const auto path = scratch("coupled.ckpt");
  io::write_checkpoint(path, sim, gas);

  auto restarted = make_scene();
  fluid::GasSolver fresh(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  io::read_checkpoint(path, restarted, fresh);
  CHECK(restarted.time() == sim.time());
  for (int c = 0; c < 3; ++c) {
    CHECK(fresh.velocity()[c] == gas.velocity()[c]);  // bit for bit
    CHECK(fresh.interphase_momentum()[c] == gas.interphase_momentum()[c]);
    CHECK(fresh.interphase_coefficient()[c] == gas.interphase_coefficient()[c]);
  }
  CHECK(fresh.pressure() == gas.pressure());

  auto other_sim = make_scene();
  fluid::GasSolver coarse(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 5e-6});
  CHECK_THROWS_WITH(io::read_checkpoint(path, other_sim, coarse), Catch::Contains("gas grid differs"));
  CHECK(other_sim.step_count() == 0);  // refused: the simulation is left unchanged
  CHECK_THROWS_WITH(io::read_checkpoint(path, other_sim), Catch::Contains("unread bytes"));
}

TEST_CASE("a gas state carries velocity, pressure and gas fraction, and another grid is refused") {
  const Domain d(Vec3::Zero(), Vec3(100e-6, 30e-6, 40e-6), {false, true, true});
  fluid::GasSolver gas(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  std::vector<double> phi(gas.gas_fraction().size(), 1.0);
  phi[5] = 0.7;  // a cell holding particles
  gas.set_gas_fraction(phi);
  gas.step(1e-6);
  const auto path = scratch("frozen.gas");
  io::write_gas_state(path, gas);

  fluid::GasSolver fresh(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  io::read_gas_state(path, fresh);
  for (int c = 0; c < 3; ++c) CHECK(fresh.velocity()[c] == gas.velocity()[c]);  // bit for bit
  CHECK(fresh.pressure() == gas.pressure());
  CHECK(fresh.gas_fraction() == gas.gas_fraction());
  CHECK(fresh.gas_fraction()[5] == 0.7);

  fluid::GasSolver coarse(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 5e-6});
  const auto before = coarse.velocity()[0];
  CHECK_THROWS_WITH(io::read_gas_state(path, coarse), Catch::Contains("gas grid differs"));
  CHECK(coarse.velocity()[0] == before);  // left unchanged
  // A coupled checkpoint is not a gas state.
  auto sim = make_scene();
  io::write_checkpoint(scratch("not_gas.ckpt"), sim, gas);
  CHECK_THROWS(io::read_gas_state(scratch("not_gas.ckpt"), fresh));
}

TEST_CASE("a coupled checkpoint carries the driver's state, and without it the file still reads") {
  auto sim = make_scene();
  for (int s = 0; s < 5; ++s) sim.step();
  const Domain d = sim.domain();
  fluid::GasSolver gas(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  std::vector<std::byte> driver(13);  // any bytes the driver chooses: here 0, 1, ..., 12
  for (std::size_t k = 0; k < driver.size(); ++k) driver[k] = std::byte(k);
  const auto path = scratch("driver.ckpt");
  io::write_checkpoint(path, sim, gas, driver);

  auto restarted = make_scene();
  fluid::GasSolver fresh(d, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 10e-6});
  std::vector<std::byte> state;
  io::read_checkpoint(path, restarted, fresh, state);
  CHECK(state == driver);
  // The reader that wants no driver state skips it; a file without one gives an empty state.
  auto plain = make_scene();
  io::read_checkpoint(path, plain, fresh);
  CHECK(plain.time() == sim.time());
  io::write_checkpoint(scratch("no_driver.ckpt"), sim, gas);
  io::read_checkpoint(scratch("no_driver.ckpt"), plain, fresh, state);
  CHECK(state.empty());
}
