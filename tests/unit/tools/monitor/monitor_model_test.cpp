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

bool has_event(const Snapshot& s, const std::string& text) {
  for (const Event& e : s.events) {
    if (e.text == text) return true;
  }
  return false;
}

StatusSample running_at(double t_s) {
  StatusSample st;
  st.phase = Phase::kRunning;
  st.sim_time_s = t_s;
  return st;
}

TEST(MonitorModel, SilentRobotIsStaleThenBackBeforeItIsLost) {
  MonitorConfig c = two_robots();
  c.stale_after_s = 0.25;
  MonitorModel m(c);
  m.on_state(state(0, 1, 0, Vec3::Zero()), 0.0);
  m.on_state(state(1, 1, 0, Vec3::Zero()), 0.0);
  m.on_state(state(0, 2, 1, Vec3::Zero()), 0.2);
  m.tick(0.2);
  EXPECT_FALSE(m.snapshot(0.2).robots[1].stale);  // 200 ms: not yet
  m.on_state(state(0, 3, 2, Vec3::Zero()), 0.3);
  m.tick(0.3);
  Snapshot s = m.snapshot(0.3);
  EXPECT_FALSE(s.robots[0].stale);
  EXPECT_TRUE(s.robots[1].stale);
  EXPECT_TRUE(s.robots[1].alive);  // stale is not lost
  EXPECT_EQ(s.events.back().text, "robot 1 stale (no state for 300 ms)");
  EXPECT_NE(to_json_line(s).find("\"id\": 1, \"alive\": true"), std::string::npos);
  EXPECT_NE(to_json_line(s).find("\"stale\": true"), std::string::npos);
  m.tick(0.4);  // still silent: one event only
  EXPECT_EQ(m.snapshot(0.4).events.size(), s.events.size());
  m.on_state(state(1, 2, 1, Vec3::Zero()), 0.5);
  s = m.snapshot(0.5);
  EXPECT_FALSE(s.robots[1].stale);
  EXPECT_EQ(s.events.back().text, "robot 1 back");
  EXPECT_EQ(to_json_line(s).find("\"stale\": true"), std::string::npos);
}

TEST(MonitorModel, LostRobotIsNotStaleAndComesBackAsBefore) {
  MonitorModel m(two_robots());
  m.on_state(state(1, 1, 0, Vec3::Zero()), 0.0);
  m.tick(0.5);
  EXPECT_TRUE(m.snapshot(0.5).robots[1].stale);
  m.tick(1.5);
  Snapshot s = m.snapshot(1.5);
  EXPECT_FALSE(s.robots[1].alive);
  EXPECT_FALSE(s.robots[1].stale);
  EXPECT_EQ(s.events.back().text, "robot 1 LOST");
  m.on_state(state(1, 2, 1, Vec3::Zero()), 1.6);
  s = m.snapshot(1.6);
  EXPECT_EQ(s.events.back().text, "robot 1 is back");
  EXPECT_FALSE(has_event(s, "robot 1 back"));
}

TEST(MonitorModel, NoStaleRobotsOnceTheRunEnded) {
  MonitorModel m(two_robots());
  m.on_state(state(1, 1, 0, Vec3::Zero()), 0.0);
  StatusSample st = running_at(0.0);
  st.phase = Phase::kEnded;
  m.on_status(st, 0.0);
  m.tick(0.5);
  EXPECT_FALSE(m.snapshot(0.5).robots[1].stale);
}

TEST(MonitorModel, LinkMatrixFromTheTwoNewestReportsOfEachReceiver) {
  MonitorModel m(two_robots());
  LinkReportSample r{0, 3, 1, {}};
  LinkSample from1{1, {}, 0.05};
  from1.counts.sent = 10, from1.counts.delivered = 8, from1.counts.dropped = 2;
  LinkSample world{faults::kWorld, {}, -1.0};
  r.links = {from1, world};
  m.on_links(r, 0.0);
  Snapshot s = m.snapshot(0.0);
  ASSERT_EQ(s.links.size(), 2u);
  const LinkView* l = &s.links[1];  // by sender: world (-1) first, then robot 1
  EXPECT_EQ(l->from, 1);
  EXPECT_EQ(l->to, 0);
  EXPECT_DOUBLE_EQ(l->loss_recent, 0.2);  // the first report: since the start
  EXPECT_TRUE(std::isnan(s.links[0].loss_recent));  // nothing sent from the world

  // Next report: 10 more sent, 5 of them dropped.
  r.seq = 2;
  r.links[0].counts.sent = 20, r.links[0].counts.delivered = 13, r.links[0].counts.dropped = 7;
  m.on_links(r, 0.5);
  // An older one arriving late changes nothing.
  LinkReportSample old = r;
  old.seq = 1;
  old.links[0].counts.sent = 12;
  m.on_links(old, 0.6);
  s = m.snapshot(0.6);
  l = &s.links[1];
  EXPECT_EQ(l->sent, 20u);
  EXPECT_DOUBLE_EQ(l->loss_recent, 0.5);
  EXPECT_FALSE(l->cut);
  EXPECT_DOUBLE_EQ(l->age_s, 0.05);
  const std::string j = to_json_line(s);
  EXPECT_NE(j.find("{\"from\": 1, \"to\": 0, \"sent\": 20, \"delivered\": 13, \"dropped\": 7, "
                   "\"overtaken\": 0, \"loss_recent\": 0.5, \"age_s\": 0.05, \"cut\": false}"), std::string::npos) << j;
  EXPECT_NE(j.find("{\"from\": \"world\", \"to\": 0"), std::string::npos) << j;
  EXPECT_NE(j.find("\"age_s\": null"), std::string::npos) << j;

  // A restarted reporter (new incarnation) starts over: no delta against its predecessor.
  LinkReportSample again{0, 4, 1, {from1}};
  again.links[0].counts.sent = 4, again.links[0].counts.delivered = 4, again.links[0].counts.dropped = 0;
  m.on_links(again, 1.0);
  s = m.snapshot(1.0);
  ASSERT_EQ(s.links.size(), 1u);
  EXPECT_DOUBLE_EQ(s.links[0].loss_recent, 0.0);
}

TEST(MonitorModel, ScheduledFaultsAreLoggedAtTheirSimTimeAndShownWhileOpen) {
  MonitorConfig c = two_robots();
  faults::NetworkFaults net;
  faults::LinkRule loss;
  loss.loss = 0.2;
  net.links.push_back(loss);
  faults::Partition cut;
  cut.groups = {{0}, {1}};
  cut.window = {2.0, 3.0};
  net.partitions.push_back(cut);
  c.fault_windows = fault_windows(net);
  c.fault_events = faults::FaultModel(net).schedule();
  MonitorModel m(c);
  EXPECT_TRUE(m.snapshot(0.0).has_faults);
  m.on_status(running_at(1.0), 0.0);
  Snapshot s = m.snapshot(0.0);
  EXPECT_EQ(s.faults_active, (std::vector<std::string>{"loss 0.2 * -> *"}));
  EXPECT_TRUE(has_event(s, c.fault_events[0].what));
  EXPECT_FALSE(has_event(s, c.fault_events[1].what));  // the partition: at 2 s
  m.on_status(running_at(2.0), 1.0);
  s = m.snapshot(1.0);
  EXPECT_EQ(s.faults_active, (std::vector<std::string>{"loss 0.2 * -> *", "partition [0]|[1]"}));
  EXPECT_EQ(s.events.back().text, "partition 0 starts: [0] | [1]");
  EXPECT_EQ(s.events.back().sim_s, 2.0);
  m.on_status(running_at(3.5), 2.0);
  s = m.snapshot(2.0);
  EXPECT_EQ(s.faults_active, (std::vector<std::string>{"loss 0.2 * -> *"}));
  EXPECT_EQ(s.events.back().text, "partition 0 heals");
  EXPECT_EQ(s.events.back().sim_s, 3.0);  // when it happened, not when it was seen
  const std::string j = to_json_line(s);
  EXPECT_NE(j.find("\"faults_active\": [\"loss 0.2 * -> *\"]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"text\": \"partition 0 heals\""), std::string::npos) << j;
  // Events already printed are left out of the next line.
  EXPECT_EQ(to_json_line(s, s.events.back().number).find("partition 0 heals"), std::string::npos);
}

TEST(MonitorModel, TheHighestFaultControlRevisionCounts) {
  MonitorModel m(two_robots());
  EXPECT_FALSE(m.snapshot(0.0).has_faults);
  m.on_status(running_at(5.0), 0.0);
  m.on_fault_control({2, "loss 0.5 on 1 -> 0", {{"loss 0.5 1 -> 0", 4.0, -1.0}, {"partition [0]|[1]", 6.0, 8.0}}, {}}, 0.0);
  Snapshot s = m.snapshot(0.0);
  EXPECT_TRUE(s.has_faults);
  EXPECT_EQ(s.faults_active, (std::vector<std::string>{"loss 0.5 1 -> 0"}));
  EXPECT_EQ(s.events.back().text, "erc-fault: loss 0.5 on 1 -> 0");
  EXPECT_EQ(s.events.back().sim_s, 5.0);
  m.on_fault_control({1, "older", {}, {}}, 0.1);  // an older revision: ignored
  m.on_status(running_at(6.5), 0.2);
  s = m.snapshot(0.2);
  EXPECT_FALSE(has_event(s, "erc-fault: older"));
  EXPECT_EQ(s.faults_active, (std::vector<std::string>{"loss 0.5 1 -> 0", "partition [0]|[1]"}));
  m.on_fault_control({3, "cleared", {}, {}}, 0.3);
  s = m.snapshot(0.3);
  EXPECT_TRUE(s.faults_active.empty());
  EXPECT_EQ(s.events.back().text, "erc-fault: cleared");
}

TEST(MonitorModel, JsonLineHasTheDocumentedFields) {
  MonitorModel m(two_robots());
  m.on_state(state(0, 1, 0, Vec3(1, 0, 0)), 0.0);
  const std::string j = to_json_line(m.snapshot(0.0));
  EXPECT_EQ(j.find('\n'), std::string::npos);
  for (const char* key : {"\"t\"", "\"step\"", "\"robots_alive\"", "\"robots_expected\": 2",
                          "\"order_polarization\"", "\"order_pairwise\"", "\"min_robot_distance_m\"",
                          "\"min_obstacle_clearance_m\"", "\"collisions\"", "\"modes\"", "\"robots\"",
                          "\"age_ms\"", "\"rate_hz\"", "\"loss\"",
                          "\"stale\"", "\"faults_active\"", "\"links\"", "\"events\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace erc::monitor

namespace erc::monitor {
namespace {

TEST(MonitorModel, AnOpenPartitionCutsItsLinksBeforeAnyReportShowsIt) {
  MonitorConfig config;
  config.expected_ids = {0, 1};
  config.partitions = {faults::Partition{{{0}, {1}}, {20.0, 30.0}}};  // the scenario's
  MonitorModel m(config);
  LinkReportSample r{0, 3, 1, {}};
  LinkSample from1{1, {}, 0.05};
  from1.counts.sent = 10, from1.counts.delivered = 10;
  r.links = {from1};
  m.on_links(r, 0.0);
  StatusSample st;
  st.sim_time_s = 10.0;
  m.on_status(st, 0.0);
  EXPECT_FALSE(m.snapshot(0.0).links[0].cut);
  // A live partition from erc-fault, open from 12 s: cut at once, whatever the counts say.
  FaultControlSample c;
  c.revision = 1;
  c.partitions = {faults::Partition{{{1}, {0}}, {12.0, std::numeric_limits<double>::infinity()}}};
  m.on_fault_control(c, 0.1);
  st.sim_time_s = 11.95;
  m.on_status(st, 0.1);
  EXPECT_FALSE(m.snapshot(0.1).links[0].cut);
  st.sim_time_s = 12.0;
  m.on_status(st, 0.2);
  EXPECT_TRUE(m.snapshot(0.2).links[0].cut);
  // Healed (a new revision without it); the scenario's own partition opens at 20 s.
  c.revision = 2;
  c.partitions.clear();
  m.on_fault_control(c, 0.3);
  EXPECT_FALSE(m.snapshot(0.3).links[0].cut);
  st.sim_time_s = 20.0;
  m.on_status(st, 0.4);
  EXPECT_TRUE(m.snapshot(0.4).links[0].cut);
}

}  // namespace
}  // namespace erc::monitor

namespace erc::monitor {
namespace {

TEST(MonitorModel, RefusedSamplesSumEachReceiversNewestReport) {
  MonitorModel m(two_robots());
  m.on_refused({0, 9, 1, {{"participant 01.0f", "wrong_sender", 10}}}, 0.0);
  m.on_refused({0, 9, 2, {{"participant 01.0f", "wrong_sender", 30}, {"robot 1", "non_finite", 2}}}, 0.5);
  m.on_refused({0, 9, 1, {{"participant 01.0f", "wrong_sender", 99}}}, 0.6);  // older: ignored
  m.on_refused({kThisMonitor, 0, 1, {{"participant 01.0f", "future_step", 4}}}, 0.7);
  const Snapshot s = m.snapshot(1.0);
  EXPECT_EQ(s.refused, 36u);
  EXPECT_EQ(s.refused_by_reason.at("wrong_sender"), 30u);
  EXPECT_EQ(s.refused_by_reason.at("non_finite"), 2u);
  EXPECT_EQ(s.refused_by_reason.at("future_step"), 4u);
  EXPECT_EQ(s.refused_senders, (std::vector<std::string>{"participant 01.0f", "robot 1"}));
  // One event per sender, when it is first refused.
  int events = 0;
  for (const Event& e : s.events) events += e.text.find("refused") != std::string::npos ? 1 : 0;
  EXPECT_EQ(events, 2);
  EXPECT_NE(to_json_line(s).find("\"refused\": 36, \"refused_by_reason\": {\"future_step\": 4, \"non_finite\": 2, "
                                 "\"wrong_sender\": 30}"),
            std::string::npos);
}

}  // namespace
}  // namespace erc::monitor
