#include "agent/sensors_link.h"

#include <gtest/gtest.h>

namespace erc::agent {
namespace {

constexpr double kStep = 0.05;

Sensors at(std::int64_t step) {
  Sensors s;
  s.step = step;
  s.body.position = Vec3(static_cast<double>(step), 0, 0);
  return s;
}

faults::NetworkFaults world_to(int robot, double loss, double delay_ms, double jitter_ms = 0.0, std::uint64_t seed = 1) {
  faults::NetworkFaults f;
  f.seed = seed;
  faults::LinkRule r;
  r.from = faults::EndpointSet::of({faults::kWorld});
  r.to = faults::EndpointSet::of({robot});
  r.loss = loss;
  r.delay_ms = delay_ms;
  r.jitter_ms = jitter_ms;
  f.links.push_back(r);
  return f;
}

TEST(SensorsLink, WithoutFaultsEveryStepsOwnSample) {
  SensorsLink link(2, {}, kStep);
  for (std::int64_t k = 0; k < 20; ++k) {
    const Sensors& got = link.deliver(at(k));
    EXPECT_EQ(got.step, k);
    EXPECT_EQ(got.body.position.x(), static_cast<double>(k));
  }
  EXPECT_EQ(link.model().counts().at({faults::kWorld, 2}).delivered, 19u);
}

// 120 ms late at 50 ms a step: step k's sample has arrived by step k + 3 (0.15 s later), not k + 2.
TEST(SensorsLink, LateSamplesAreMeasuredWhenTheyArrive) {
  SensorsLink link(2, world_to(2, 0.0, 120.0), kStep);
  for (std::int64_t k = 0; k < 30; ++k) {
    const Sensors& got = link.deliver(at(k));
    EXPECT_EQ(got.step, k < 3 ? 0 : k - 3) << k;
  }
  EXPECT_EQ(link.model().counts().at({faults::kWorld, 2}).sent, 29u);  // the start is no sample of the link
}

// The start always arrives (the world repeats it until every robot has it); after it, a link that
// loses everything leaves the robot with the start's sample.
TEST(SensorsLink, TheStartAlwaysArrives) {
  SensorsLink link(1, world_to(1, 1.0, 0.0), kStep);
  for (std::int64_t k = 0; k < 10; ++k) EXPECT_EQ(link.deliver(at(k)).step, 0);
  EXPECT_EQ(link.model().counts().at({faults::kWorld, 1}).dropped, 9u);
}

// With jitter samples overtake each other: the robot's measurement never goes back in time.
TEST(SensorsLink, AnOvertakenSampleIsNotMeasured) {
  SensorsLink link(0, world_to(0, 0.0, 60.0, 50.0, 7), kStep);
  std::int64_t newest = 0;
  bool lagged = false;
  for (std::int64_t k = 0; k < 400; ++k) {
    const std::int64_t got = link.deliver(at(k)).step;
    EXPECT_GE(got, newest) << k;
    EXPECT_LE(got, k);
    lagged = lagged || got < k - 1;
    newest = got;
  }
  EXPECT_TRUE(lagged);
  // Counted as a real reader counts: what arrives after a newer one is overtaken, not delivered.
  const faults::LinkCounts& c = link.model().counts().at({faults::kWorld, 0});
  EXPECT_GT(c.overtaken, 20u);  // +-50 ms at 50 ms a step: often
  EXPECT_EQ(c.delivered + c.overtaken, c.sent);
}

// Links to other robots are not this robot's.
TEST(SensorsLink, OnlyTheLinkFromTheWorldToThisRobot) {
  SensorsLink link(3, world_to(2, 1.0, 0.0), kStep);
  for (std::int64_t k = 0; k < 5; ++k) EXPECT_EQ(link.deliver(at(k)).step, k);
}

}  // namespace
}  // namespace erc::agent
