#include "common/wire/wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace erc::wire {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Header kHeader{0x1234567890ULL, 42, 17, 1'700'000'000'123'456'789LL};

void expect_header(const Header& h) {
  EXPECT_EQ(h.incarnation, kHeader.incarnation);
  EXPECT_EQ(h.seq, kHeader.seq);
  EXPECT_EQ(h.step, kHeader.step);
  EXPECT_EQ(h.stamp_ns, kHeader.stamp_ns);
}

TEST(Wire, StateRoundTrip) {
  const StateMessage in{3, kHeader, BodyState{Vec3(1, -2, 0.5), Vec3(0.25, 0, -1)}, Mode::kTailgating, 0.75, 4, "erc"};
  const msg::RobotState wire = to_wire(in);
  EXPECT_EQ(wire.robot_id(), 3u);
  EXPECT_EQ(wire.mode(), msg::MODE_TAILGATING);
  const StateMessage out = from_wire(wire);
  EXPECT_EQ(out.robot_id, 3);
  expect_header(out.header);
  EXPECT_EQ(out.body.position, in.body.position);
  EXPECT_EQ(out.body.velocity, in.body.velocity);
  EXPECT_EQ(out.mode, Mode::kTailgating);
  EXPECT_EQ(out.kappa, 0.75);
  EXPECT_EQ(out.leader, 4);
  EXPECT_EQ(out.controller, "erc");
  EXPECT_EQ(out.odometry_step, kHeader.step);  // none given: the step it speaks at
  StateMessage late = in;
  late.odometry_step = kHeader.step - 3;  // its odometry three steps late
  EXPECT_EQ(from_wire(to_wire(late)).odometry_step, kHeader.step - 3);
}

TEST(Wire, StateControllerNameIsCutToTheWireBound) {
  StateMessage in;
  in.controller = "external:a-very-long-controller-name";
  EXPECT_EQ(from_wire(to_wire(in)).controller, "external:a-very-");
}

TEST(Wire, RejectedReportRoundTripDropsUnknownReasons) {
  RejectedReportMessage in;
  in.receiver = 3;
  in.header = kHeader;
  in.final = true;
  in.entries = {{"robot 4", checks::Reason::kOldSequence, 12}, {std::string(80, 'x'), checks::Reason::kWrongSender, 1}};
  msg::RejectedReport wire = to_wire(in);
  EXPECT_EQ(wire.counts()[1].sender().size(), 64u);  // cut to the wire's bound
  msg::RejectedCount unknown;
  unknown.reason(200);
  wire.counts().push_back(unknown);
  const RejectedReportMessage out = from_wire(wire);
  EXPECT_EQ(out.receiver, 3);
  expect_header(out.header);
  EXPECT_TRUE(out.final);
  ASSERT_EQ(out.entries.size(), 2u);
  EXPECT_EQ(out.entries[0], in.entries[0]);
  EXPECT_EQ(out.entries[1].sender, std::string(64, 'x'));
}

TEST(Wire, ModeCodes) {
  EXPECT_EQ(mode_to_wire(Mode::kFormation), msg::MODE_FORMATION);
  EXPECT_EQ(mode_to_wire(Mode::kTailgating), msg::MODE_TAILGATING);
  EXPECT_EQ(mode_to_wire(Mode::kNone), msg::MODE_NONE);
  EXPECT_EQ(mode_from_wire(msg::MODE_FORMATION), Mode::kFormation);
  EXPECT_EQ(mode_from_wire(msg::MODE_TAILGATING), Mode::kTailgating);
  EXPECT_EQ(mode_from_wire(msg::MODE_NONE), Mode::kNone);
  EXPECT_EQ(mode_from_wire(200), Mode::kNone);
}

// A robot's sensors with only a scan's range and points (the body at rest at the origin).
SensorsMessage scan(double range_m, std::vector<Vec3> points, std::vector<Vec3> robot_points) {
  return SensorsMessage{1, kHeader, BodyState{}, {}, {}, range_m, std::move(points), std::move(robot_points)};
}

TEST(Wire, SensorsRoundTripAndFiniteCheck) {
  const SensorsMessage in{2, kHeader, BodyState{Vec3(5, 6, 7), Vec3(-1, -2, -3)}, {0, 3, 17}, {4}, 3.0,
                          {Vec3(1, 2, 0)}, {Vec3(0.5, 0.25, 0)}, kHeader.step - 2};
  const SensorsMessage out = from_wire(to_wire(in));
  EXPECT_EQ(out.command_step, kHeader.step - 2);
  EXPECT_EQ(from_wire(to_wire(scan(3.0, {}, {}))).command_step, -1);  // no command yet
  EXPECT_EQ(out.robot_id, 2);
  EXPECT_EQ(out.in_range, (std::vector<int>{0, 3, 17}));
  EXPECT_EQ(out.nearby, (std::vector<int>{4}));
  expect_header(out.header);
  EXPECT_EQ(out.body.position, in.body.position);
  EXPECT_EQ(out.body.velocity, in.body.velocity);
  EXPECT_EQ(out.range_m, 3.0);
  EXPECT_EQ(out.points, in.points);
  EXPECT_EQ(out.robot_points, in.robot_points);
  EXPECT_TRUE(finite(out.body));
  EXPECT_FALSE(finite(BodyState{Vec3(kNaN, 0, 0), Vec3::Zero()}));
  EXPECT_FALSE(finite(BodyState{Vec3::Zero(), Vec3(0, kInf, 0)}));
}

TEST(Wire, ScanUnlimitedRangeIsMinusOneOnTheWire) {
  const SensorsMessage in = scan(kInf, {Vec3(1, 2, 0), Vec3(3, 4, 0)}, {});
  const msg::Sensors wire = to_wire(in);
  EXPECT_EQ(wire.range_m(), -1.0);
  const SensorsMessage out = from_wire(wire);
  EXPECT_EQ(out.range_m, kInf);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_EQ(out.points[1], Vec3(3, 4, 0));
  EXPECT_EQ(from_wire(to_wire(scan(3.0, {}, {}))).range_m, 3.0);
}

TEST(Wire, ScanDropsNonFinitePoints) {
  const SensorsMessage out = from_wire(to_wire(scan(3.0, {Vec3(kNaN, 0, 0), Vec3(1, 1, 0), Vec3(0, 0, kInf)},
                                                     {Vec3(2, 2, 0), Vec3(kNaN, 1, 0)})));
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(out.points[0], Vec3(1, 1, 0));
  ASSERT_EQ(out.robot_points.size(), 1u);
  EXPECT_EQ(out.robot_points[0], Vec3(2, 2, 0));
}

TEST(Wire, ScanCarriesRobotPointsApartFromObstaclePoints) {
  const SensorsMessage in = scan(3.0, {Vec3(1, 2, 0)}, {Vec3(0.5, 0.25, 0), Vec3(-1, 2, 0.125)});
  const msg::Sensors wire = to_wire(in);
  ASSERT_EQ(wire.points().size(), 1u);
  ASSERT_EQ(wire.robot_points().size(), 2u);
  const SensorsMessage out = from_wire(wire);
  EXPECT_EQ(out.points, in.points);
  EXPECT_EQ(out.robot_points, in.robot_points);
  EXPECT_TRUE(from_wire(to_wire(scan(3.0, {Vec3(1, 2, 0)}, {}))).robot_points.empty());
}

TEST(Wire, ScanKeepsTheNearestRobotPointsTheSequenceHolds) {
  SensorsMessage in = scan(3.0, {}, {});
  for (int i = 0; i < 600; ++i) in.robot_points.push_back(Vec3(i, 0, 0));  // nearest first
  const SensorsMessage out = from_wire(to_wire(in));
  ASSERT_EQ(out.robot_points.size(), 512u);
  EXPECT_EQ(out.robot_points.front(), Vec3(0, 0, 0));
  EXPECT_EQ(out.robot_points.back(), Vec3(511, 0, 0));
}

TEST(Wire, CommandRoundTrip) {
  const CommandMessage in{4, kHeader, Vec3(0.5, -0.5, 0), Mode::kNone, 0.5, -1};
  const CommandMessage out = from_wire(to_wire(in));
  EXPECT_EQ(out.robot_id, 4);
  expect_header(out.header);
  EXPECT_EQ(out.acceleration, in.acceleration);
  EXPECT_EQ(out.mode, Mode::kNone);
  EXPECT_EQ(out.kappa, 0.5);
  EXPECT_EQ(out.leader, -1);
}

TEST(Wire, StatusRoundTrip) {
  StatusMessage in;
  in.header = kHeader;
  in.scenario = "paper-pentagon";
  in.realtime = true;
  in.sim_time_s = 12.5;
  in.step_s = 0.05;
  in.phase = WorldPhase::kEnded;
  in.outcome = Outcome::kAgentLost;
  in.robots_expected = 5;
  in.robots_alive = 4;
  in.min_robot_distance_m = 0.7;
  in.min_obstacle_clearance_m = 0.4;
  in.run_min_robot_distance_m = 0.6;
  in.run_min_obstacle_clearance_m = 0.3;
  CollisionEvent c;
  c.t_s = 3.5;
  c.kind = CollisionKind::kRobotObstacle;
  c.robot = 2;
  c.other = 5;
  c.distance_m = 0.29;
  in.collisions = {c};
  in.lost_robots = {3};
  const msg::WorldStatus wire = to_wire(in);
  EXPECT_EQ(wire.phase(), msg::PHASE_ENDED);
  EXPECT_EQ(wire.outcome(), msg::OUTCOME_AGENT_LOST);
  EXPECT_EQ(wire.clock(), 1);
  const StatusMessage out = from_wire(wire);
  expect_header(out.header);
  EXPECT_EQ(out.scenario, "paper-pentagon");
  EXPECT_TRUE(out.realtime);
  EXPECT_EQ(out.sim_time_s, 12.5);
  EXPECT_EQ(out.step_s, 0.05);
  EXPECT_EQ(out.phase, WorldPhase::kEnded);
  EXPECT_EQ(out.outcome, Outcome::kAgentLost);
  EXPECT_EQ(out.robots_expected, 5);
  EXPECT_EQ(out.robots_alive, 4);
  EXPECT_EQ(out.min_robot_distance_m, 0.7);
  EXPECT_EQ(out.min_obstacle_clearance_m, 0.4);
  EXPECT_EQ(out.run_min_robot_distance_m, 0.6);
  EXPECT_EQ(out.run_min_obstacle_clearance_m, 0.3);
  ASSERT_EQ(out.collisions.size(), 1u);
  EXPECT_EQ(out.collisions[0].t_s, 3.5);
  EXPECT_EQ(out.collisions[0].kind, CollisionKind::kRobotObstacle);
  EXPECT_EQ(out.collisions[0].robot, 2);
  EXPECT_EQ(out.collisions[0].other, 5);
  EXPECT_EQ(out.collisions[0].distance_m, 0.29);
  EXPECT_EQ(out.lost_robots, std::vector<int>{3});
}

TEST(Wire, StatusPhasesAndOutcomes) {
  for (WorldPhase p : {WorldPhase::kWaiting, WorldPhase::kRunning, WorldPhase::kEnded}) {
    StatusMessage in;
    in.phase = p;
    EXPECT_EQ(from_wire(to_wire(in)).phase, p);
  }
  msg::WorldStatus unknown;
  unknown.phase(99);
  unknown.outcome(99);
  EXPECT_EQ(from_wire(unknown).phase, WorldPhase::kUnknown);
  EXPECT_EQ(from_wire(unknown).outcome, Outcome::kRunning);
  for (Outcome o : {Outcome::kRunning, Outcome::kSuccess, Outcome::kCollision, Outcome::kTimeout,
                    Outcome::kAgentLost, Outcome::kInterrupted}) {
    StatusMessage in;
    in.outcome = o;
    EXPECT_EQ(from_wire(to_wire(in)).outcome, o);
  }
}

TEST(Wire, StatusKeepsTheWireBounds) {
  StatusMessage in;
  in.scenario = std::string(80, 's');
  in.collisions.resize(70);
  for (int i = 0; i < 70; ++i) in.lost_robots.push_back(i);
  const StatusMessage out = from_wire(to_wire(in));
  EXPECT_EQ(out.scenario.size(), 64u);
  EXPECT_EQ(out.collisions.size(), 64u);
  EXPECT_EQ(out.lost_robots.size(), 64u);
  EXPECT_EQ(out.lost_robots.back(), 63);
}

TEST(Wire, FaultControlRoundTrip) {
  FaultControlMessage m;
  m.header = {7, 3, 120, 99};
  m.revision = 4;
  m.change = "partition [0, 1] | [2, 3, 4] from 12.00 s";
  m.network_yaml = "seed: 1\npartitions:\n  - {groups: [[0, 1], [2, 3, 4]], at_s: 12, until_s: null}\n";
  m.active = {{"partition [0, 1] | [2, 3, 4]", 12.0, -1.0}};
  m.processes = {{1, 2, 55, ProcessAction::kPause, 2.0}, {2, -1, 9, ProcessAction::kKill, 0.0}};
  const FaultControlMessage back = from_wire(to_wire(m));
  EXPECT_EQ(back.header.incarnation, 7u);
  EXPECT_EQ(back.revision, 4u);
  EXPECT_EQ(back.change, m.change);
  EXPECT_EQ(back.network_yaml, m.network_yaml);
  ASSERT_EQ(back.active.size(), 1u);
  EXPECT_EQ(back.active[0].what, m.active[0].what);
  EXPECT_EQ(back.active[0].until_s, -1.0);
  ASSERT_EQ(back.processes.size(), 2u);
  EXPECT_EQ(back.processes[0].target, 2);
  EXPECT_EQ(back.processes[0].incarnation, 55u);
  EXPECT_EQ(back.processes[0].action, ProcessAction::kPause);
  EXPECT_EQ(back.processes[0].for_s, 2.0);
  EXPECT_EQ(back.processes[1].target, -1);
  EXPECT_EQ(back.processes[1].action, ProcessAction::kKill);
}

TEST(Wire, FaultControlKeepsTheNewestCommandsAndRefusesOversizedFaults) {
  FaultControlMessage m;
  for (std::uint32_t i = 1; i <= 20; ++i) m.processes.push_back({i, 0, 1, ProcessAction::kKill, 0.0});
  const FaultControlMessage back = from_wire(to_wire(m));
  ASSERT_EQ(back.processes.size(), 16u);
  EXPECT_EQ(back.processes.front().command_id, 5u);
  EXPECT_EQ(back.processes.back().command_id, 20u);
  m.network_yaml.assign(16385, 'x');
  EXPECT_THROW(to_wire(m), std::length_error);
}

}  // namespace
}  // namespace erc::wire
