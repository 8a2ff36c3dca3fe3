// The run loop's bookkeeping: frames at equal intervals of simulated time, checkpoints by the
// wall clock.
#include <chrono>
#include <thread>

#include <catch2/catch.hpp>
#include <clog/core/error.hpp>
#include <clog/core/run_schedule.hpp>

using namespace clog;

TEST_CASE("RunSchedule: a frame at the start and every end / frames, none at the end, a restart on the same grid") {
  // steps of 0.1 s to t = 10 s, 4 frames: due at 0, 2.5, 5, 7.5 (within half a step), not at 10
  RunSchedule schedule(0.0, {.end_time = 10.0, .frames = 4, .tolerance = 0.05});
  std::vector<double> written;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    if (schedule.frame_due(t)) written.push_back(t), schedule.frame_written();
  }
  REQUIRE(written.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(written[i] == Approx(2.5 * double(i)).margin(0.05 + 1e-12));
  // A restart at t = 6 continues the uninterrupted run's frames: the next at 7.5, none at 6
  RunSchedule resumed(6.0, {.end_time = 10.0, .frames = 4, .tolerance = 0.05});
  CHECK_FALSE(resumed.frame_due(6.0));
  CHECK_FALSE(resumed.frame_due(7.4));
  CHECK(resumed.frame_due(7.5));
  // A restart on a frame's instant (its frame was dropped by resume_before) writes it again
  RunSchedule on_grid(5.0, {.end_time = 10.0, .frames = 4, .tolerance = 0.05});
  CHECK(on_grid.frame_due(5.0));
}

TEST_CASE("RunSchedule: checkpoints by the wall clock, none with 0 minutes") {
  RunSchedule never(0.0, {.end_time = 1.0, .frames = 1});
  CHECK_FALSE(never.checkpoint_due());
  RunSchedule often(0.0, {.end_time = 1.0, .frames = 1, .checkpoint_minutes = 1e-4});  // 6 ms
  CHECK_FALSE(often.checkpoint_due());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK(often.checkpoint_due());
  CHECK_FALSE(often.checkpoint_due());  // the clock restarted
}

TEST_CASE("RunSchedule refuses an end before the start, no frames, negative minutes") {
  CHECK_THROWS_WITH(RunSchedule(5.0, {.end_time = 5.0}), Catch::Contains("end_time"));
  CHECK_THROWS_WITH(RunSchedule(0.0, {.end_time = 1.0, .frames = 0}), Catch::Contains("frames"));
  CHECK_THROWS_WITH(RunSchedule(0.0, {.end_time = 1.0, .checkpoint_minutes = -1}), Catch::Contains("checkpoint_minutes"));
}
