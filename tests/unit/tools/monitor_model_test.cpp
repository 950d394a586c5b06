#include "tools/monitor/monitor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc::monitor {
namespace {

StateSample state(int id, std::uint64_t seq, std::int64_t step, Vec3 v, std::uint64_t incarnation = 7) {
  StateSample s;
  s.id = id;
  s.incarnation = incarnation;
  s.seq = seq;
  s.step = step;
  s.position = Vec3(id, 0, 0);
  s.velocity = v;
  return s;
}

MonitorConfig two_robots() {
  MonitorConfig c;
  c.expected_ids = {0, 1};
  c.lost_after_s = 1.0;
  return c;
}

TEST(MonitorModel, OrderCountsOnlyCompleteSteps) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 1, Vec3(1, 0, 0)), 0.0);
  EXPECT_EQ(m.snapshot(0.0).steps_complete, 0);  // robot 1's step 1 not in yet
  m.on_state(state(1, 1, 1, Vec3(0, 1, 0)), 0.0);
  Snapshot s = m.snapshot(0.0);
  EXPECT_EQ(s.steps_complete, 1);
  EXPECT_NEAR(s.order_polarization, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.min_robot_distance_m, 1.0, 1e-12);
  m.on_state(state(0, 2, 2, Vec3(1, 0, 0)), 0.1);
  m.on_state(state(1, 2, 2, Vec3(1, 0, 0)), 0.1);
  s = m.snapshot(0.1);
  EXPECT_EQ(s.steps_complete, 2);
  EXPECT_NEAR(s.order_polarization, 1.0, 1e-12);
  EXPECT_NEAR(s.order_polarization_run, (std::sqrt(0.5) + 1.0) / 2.0, 1e-12);
}

TEST(MonitorModel, LossFromSequenceGapsAndRestarts) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 0, Vec3::Zero()), 0.0);
  m.on_state(state(0, 2, 1, Vec3::Zero()), 0.0);
  m.on_state(state(0, 5, 2, Vec3::Zero()), 0.0);  // 3 and 4 lost
  Snapshot s = m.snapshot(0.0);
  EXPECT_NEAR(s.robots[0].loss, 0.4, 1e-12);
  m.on_state(state(0, 1, 0, Vec3::Zero(), /*incarnation=*/9), 0.1);  // restarted
  s = m.snapshot(0.1);
  EXPECT_EQ(s.robots[0].restarts, 1);
  EXPECT_EQ(s.robots[0].loss, 0.0);
  bool logged = false;
  for (const Event& e : s.events) logged = logged || e.text == "robot 0 restarted (new incarnation)";
  EXPECT_TRUE(logged);
}

TEST(MonitorModel, SilentRobotIsLostThenBack) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 0, Vec3::Zero()), 0.0);
  m.on_state(state(1, 1, 0, Vec3::Zero()), 0.0);
  m.on_state(state(0, 2, 1, Vec3::Zero()), 1.5);
  m.tick(1.5);
  Snapshot s = m.snapshot(1.5);
  EXPECT_TRUE(s.robots[0].alive);
  EXPECT_FALSE(s.robots[1].alive);
  EXPECT_EQ(s.robots_alive, 1);
  EXPECT_EQ(s.events.back().text, "robot 1 LOST");
  m.on_state(state(1, 2, 1, Vec3::Zero()), 1.6);
  EXPECT_EQ(m.snapshot(1.6).events.back().text, "robot 1 is back");
}

TEST(MonitorModel, ModeSwitchesCollisionsAndEndAreEvents) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 0, Vec3::Zero()), 0.0);
  StateSample t = state(0, 2, 1, Vec3::Zero());
  t.mode = Mode::kTailgating;
  m.on_state(t, 0.1);
  EXPECT_EQ(m.snapshot(0.1).events.back().text, "robot 0 formation -> tailgating");
  StatusSample st;
  st.scenario = "x";
  st.phase = Phase::kRunning;
  m.on_status(st, 0.2);
  st.collisions.push_back({1.5, 30, CollisionKind::kRobotRobot, 0, 1, "", 0.55});
  st.phase = Phase::kEnded;
  st.outcome = Outcome::kCollision;
  m.on_status(st, 0.3);
  const Snapshot s = m.snapshot(0.3);
  EXPECT_EQ(s.collisions, 1);
  ASSERT_GE(s.events.size(), 2u);
  EXPECT_EQ(s.events[s.events.size() - 2].text, "COLLISION t=1.50 s robot 0 and robot 1 at 0.550 m");
  EXPECT_EQ(s.events.back().text, "end of run: collision");
  EXPECT_TRUE(m.ended());
}

TEST(MonitorModel, TheWorldsGroundTruthReplacesWhatTheStatesGive) {
  MonitorModel m(two_robots());
  // Robots moving at right angles: polarization sqrt(0.5) from the states.
  m.on_state(state(0, 1, 1, Vec3(1, 0, 0)), 0.0);
  m.on_state(state(1, 1, 1, Vec3(0, 1, 0)), 0.0);
  m.tick(0.0);
  EXPECT_NEAR(m.snapshot(0.0).order_polarization, std::sqrt(0.5), 1e-12);
  StatusSample st;
  st.phase = Phase::kRunning;
  st.order_polarization = 0.25;
  st.order_pairwise = 0.5;
  st.run_order_polarization = 0.75;
  st.run_order_pairwise = 0.125;
  st.min_robot_distance_m = 1.5;
  st.run_min_robot_distance_m = 1.25;
  m.on_status(st, 0.1);
  const Snapshot s = m.snapshot(0.1);
  EXPECT_EQ(s.order_polarization, 0.25);
  EXPECT_EQ(s.order_pairwise, 0.5);
  EXPECT_EQ(s.order_polarization_run, 0.75);
  EXPECT_EQ(s.order_pairwise_run, 0.125);
  EXPECT_EQ(s.min_robot_distance_m, 1.5);
  EXPECT_EQ(s.run_min_robot_distance_m, 1.25);
}

TEST(MonitorModel, JsonLineHasTheDocumentedFields) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 0, Vec3(1, 0, 0)), 0.0);
  const std::string j = to_json_line(m.snapshot(0.0));
  EXPECT_EQ(j.find('\n'), std::string::npos);
  for (const char* key : {"\"t\"", "\"step\"", "\"robots_alive\"", "\"robots_expected\": 2",
                          "\"order_polarization\"", "\"order_pairwise\"", "\"min_robot_distance_m\"",
                          "\"min_obstacle_clearance_m\"", "\"collisions\"", "\"modes\"", "\"robots\"",
                          "\"age_ms\"", "\"rate_hz\"", "\"loss\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace erc::monitor
