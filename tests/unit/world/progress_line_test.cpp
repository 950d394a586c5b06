#include "world/progress_line.h"

#include <gtest/gtest.h>

namespace erc::world {
namespace {

using std::chrono::milliseconds;
using Clock = ProgressLine::Clock;

Scenario two_robots() {
  return load_scenario_text(
      "robots:\n"
      "  radius_m: 0.3\n"
      "  starts: [[0, 2, 0], [0, 4, 0]]\n"
      "task: {shape: line, spacing_m: 1.0}\n"
      "map: {arena: {x: [-1, 5], y: [0, 6]}}\n"
      "goal: {x: 1.0}\n"
      "time: {step_s: 0.1, limit_s: 2.0}\n",
      "test.yaml");
}

TEST(ProgressLine, ALogGetsALineEveryFiveSecondsAndTheLast) {
  World w(two_robots());
  ProgressLine p(false);
  const Clock::time_point t0 = Clock::time_point{} + std::chrono::hours(1);
  EXPECT_EQ(p.at(t0, w), "erc-world: step 0/20  t=0.00 s  min robot distance 2.000 m  clearance inf m\n");
  w.advance({{}, {}});
  EXPECT_EQ(p.at(t0 + milliseconds(4999), w), "");
  EXPECT_EQ(p.at(t0 + milliseconds(5000), w), "erc-world: step 1/20  t=0.10 s  min robot distance 2.000 m  clearance inf m\n");
  EXPECT_EQ(p.at(t0 + milliseconds(5001), w, true),
            "erc-world: step 1/20  t=0.10 s  min robot distance 2.000 m  clearance inf m\n");
}

// A terminal's line is redrawn in place twice a second; the last one ends it.
TEST(ProgressLine, ATerminalsLineIsRedrawnTwiceASecond) {
  World w(two_robots());
  ProgressLine p(true);
  const Clock::time_point t0 = Clock::time_point{} + std::chrono::hours(1);
  EXPECT_EQ(p.at(t0, w), "\rerc-world: step 0/20  t=0.00 s  min robot distance 2.000 m  clearance inf m  ");
  EXPECT_EQ(p.at(t0 + milliseconds(499), w), "");
  EXPECT_EQ(p.at(t0 + milliseconds(500), w), "\rerc-world: step 0/20  t=0.00 s  min robot distance 2.000 m  clearance inf m  ");
  EXPECT_EQ(p.at(t0 + milliseconds(501), w, true),
            "\rerc-world: step 0/20  t=0.00 s  min robot distance 2.000 m  clearance inf m\n");
}

}  // namespace
}  // namespace erc::world
