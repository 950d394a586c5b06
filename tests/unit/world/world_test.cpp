#include "world/world.h"

#include <gtest/gtest.h>

#include "common/scenario.h"
#include "tests/unit/shipped_sources.h"

namespace erc::world {
namespace {

// Two robots heading for a goal 1 m ahead, one wall below them.
Scenario two_robots(const std::string& extra = "") {
  return load_scenario_text(
      "robots:\n"
      "  radius_m: 0.3\n"
      "  starts: [[0, 2, 0], [0, 4, 0]]\n"
      "task: {shape: line, spacing_m: 1.0}\n"
      "map:\n"
      "  arena: {x: [-1, 5], y: [0, 6]}\n"
      "  obstacles:\n"
      "    - {name: floor, polygon: [[-1, 0], [5, 0], [5, 1], [-1, 1]], z: [-1, 3]}\n"
      "goal: {x: 1.0}\n"
      "time: {step_s: 0.1, limit_s: 2.0}\n" + extra,
      "test.yaml", {}, test::shipped_sources());
}

TEST(World, IntegratesWithBoundsAndRecordsRows) {
  World w(two_robots());
  ASSERT_EQ(w.rows().size(), 2u);
  EXPECT_EQ(w.rows()[0].step, 0);
  // 10 m/s^2 is clipped to u_max = 2: v = 0.2, p = 0.02 after one step of 0.1 s.
  w.advance({{Vec3(10, 0, 0)}, {Vec3(0, 0, 0)}});
  EXPECT_EQ(w.step(), 1);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.2, 1e-15);
  EXPECT_NEAR(w.body(0).position.x(), 0.02, 1e-15);
  EXPECT_NEAR(w.rows()[0].u.x(), 2.0, 1e-15);
  EXPECT_EQ(w.rows()[1].p, Vec3(0, 4, 0));
}

// The world says, per robot, which command it held at the last step: the robot learns from its
// sensors how late its commands take effect.
TEST(World, RemembersTheStepOfTheCommandItHeld) {
  World w(two_robots());
  EXPECT_EQ(w.command_step(0), -1);
  ControlInput late{Vec3(1, 0, 0)};
  late.step = 0;
  ControlInput none{Vec3(0, 0, 0)};
  w.advance({late, none});
  EXPECT_EQ(w.command_step(0), 0);
  EXPECT_EQ(w.command_step(1), -1);
  late.age_s = 0.1;  // held a second step
  w.advance({late, none});
  EXPECT_EQ(w.command_step(0), 0);
}

TEST(World, ScanSeesTheFloorWithinRange) {
  World w(two_robots());
  const std::vector<Vec3> near = w.scan(0).obstacle_points;  // 1 m above the floor's top
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].y(), 1.0, 1e-9);
  EXPECT_NEAR(near[0].x(), 0.0, 1e-9);
  EXPECT_TRUE(w.scan(1).obstacle_points.size() == 1u);  // 3 m: at the edge of the 3 m range
  World short_range(two_robots("sensing: {range_m: 2.0}\n"));
  EXPECT_TRUE(short_range.scan(1).obstacle_points.empty());
  // Without sensing.detect_robots the other robot, 2 m away, is not in the scan.
  EXPECT_TRUE(w.scan(0).robot_points.empty());
  EXPECT_TRUE(w.scan(1).robot_points.empty());
}

// Robot 0 at the origin among four others (r = 0.25, range 3): robot 2 nearest, robot 1 next,
// robot 3's surface exactly at the range, robot 4 beyond it; a floor 2.8 m below robot 0.
Scenario crowd(const std::string& sensing = "sensing: {range_m: 3.0}\n") {
  return load_scenario_text(
      "robots:\n"
      "  radius_m: 0.25\n"
      "  starts: [[0, 0, 0], [0, -2, 0], [1, 0, 0], [3.25, 0, 0], [0, 3.5, 0]]\n"
      "task: {shape: line, spacing_m: 1.0}\n"
      "map:\n"
      "  arena: {x: [-5, 5], y: [-3, 5]}\n"
      "  obstacles:\n"
      "    - {name: floor, polygon: [[-5, -3], [5, -3], [5, -2.8], [-5, -2.8]], z: [-1, 3]}\n" + sensing,
      "crowd.yaml", {}, test::shipped_sources());
}

TEST(World, ScanReturnsTheNearestPointOfEveryRobotBodyInRangeNearestFirst) {
  const World w(crowd("sensing: {range_m: 3.0, detect_robots: true}\n"));
  const SensorScan s = w.scan(0);
  ASSERT_EQ(s.robot_points.size(), 3u);  // robot 4's surface is 3.25 m away
  EXPECT_EQ(s.robot_points[0], Vec3(0.75, 0, 0));   // robot 2, surface 0.75 m
  EXPECT_EQ(s.robot_points[1], Vec3(0, -1.75, 0));  // robot 1, 1.75 m
  EXPECT_NEAR((s.robot_points[2] - Vec3(3, 0, 0)).norm(), 0.0, 1e-15);  // robot 3, at the range: in
  // Obstacle points are what they are without the option.
  EXPECT_EQ(s.obstacle_points, World(crowd()).scan(0).obstacle_points);
  ASSERT_EQ(s.obstacle_points.size(), 1u);
  // Seen from robot 1, robot 0 is 1.75 m up; robot 2's nearest point is on the line to its centre.
  const SensorScan s1 = w.scan(1);
  ASSERT_GE(s1.robot_points.size(), 2u);
  EXPECT_EQ(s1.robot_points[0], Vec3(0, -0.25, 0));
  const Vec3 toward_1 = Vec3(-1, -2, 0).normalized();
  EXPECT_NEAR((s1.robot_points[1] - (Vec3(1, 0, 0) + 0.25 * toward_1)).norm(), 0.0, 1e-15);
}

TEST(World, TheRadioReachesTheRobotsWithinTheCommunicationRange) {
  const World w(crowd("sensing: {range_m: 3.0, comm_range_m: 3.25}\n"));
  EXPECT_EQ(w.heard_by(0), (std::vector<int>{1, 2, 3}));  // robot 3 at 3.25 m: in; robot 4 at 3.5 m: out
  EXPECT_TRUE(w.in_comm_range(3, 0));
  EXPECT_TRUE(w.in_comm_range(0, 3));
  EXPECT_FALSE(w.in_comm_range(4, 0));
  EXPECT_TRUE(w.heard_by(4).empty());  // 3.5 m and more from every robot
  EXPECT_EQ(w.heard_by(2), (std::vector<int>{0, 1, 3}));  // robot 1 at 2.24 m, robot 3 at 2.25 m
  EXPECT_EQ(w.robots_within(0, 3.4), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(w.robots_within(0, 3.5), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(w.robots_within(0, 0.5).empty());
  // Without a range every robot hears every other.
  const World all(crowd());
  EXPECT_EQ(all.heard_by(0), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(all.in_comm_range(4, 0));
}

TEST(World, ScanWithoutDetectRobotsHasNoRobotPoints) {
  const World w(crowd());
  for (int i = 0; i < w.robot_count(); ++i) EXPECT_TRUE(w.scan(i).robot_points.empty()) << i;
}

TEST(World, RobotPointsKeepTheSensingRangeWhenTheWidthRangeIsUnlimited) {
  const World w(crowd("sensing: {range_m: 3.0, detect_robots: true}\ncontroller: {width_range: unlimited}\n"));
  EXPECT_EQ(w.scan(0).robot_points.size(), 3u);
  const World nearer(crowd("sensing: {range_m: 1.0, detect_robots: true}\n"));
  ASSERT_EQ(nearer.scan(0).robot_points.size(), 1u);
  EXPECT_EQ(nearer.scan(0).robot_points[0], Vec3(0.75, 0, 0));
}

TEST(World, RobotPointOfABodyAroundTheSensorIsTheSensorItself) {
  const World w(load_scenario_text("robots: {radius_m: 0.3, starts: [[0, 0, 0], [0.2, 0, 0]]}\n"
                                   "sensing: {detect_robots: true}\n",
                                   "contact.yaml", {}, test::shipped_sources()));
  ASSERT_EQ(w.scan(0).robot_points.size(), 1u);
  EXPECT_EQ(w.scan(0).robot_points[0], Vec3(0, 0, 0));
}

TEST(World, RobotCollisionEndsTheRun) {
  World w(two_robots());
  // Robot 1 dives at robot 0 at full acceleration until they touch.
  Outcome o = Outcome::kRunning;
  for (int k = 0; k < 20 && o == Outcome::kRunning; ++k) o = w.advance({{Vec3::Zero()}, {Vec3(0, -2, 0)}});
  ASSERT_EQ(o, Outcome::kCollision);
  ASSERT_FALSE(w.collisions().empty());
  const CollisionEvent& c = w.collisions()[0];
  EXPECT_EQ(c.kind, CollisionKind::kRobotRobot);
  EXPECT_LT(c.distance_m, 0.6);
  EXPECT_EQ(w.summary().outcome, Outcome::kCollision);
}

TEST(World, ObstacleCollisionNamesTheObstacle) {
  World w(two_robots());
  Outcome o = Outcome::kRunning;
  for (int k = 0; k < 20 && o == Outcome::kRunning; ++k) o = w.advance({{Vec3(0, -2, 0)}, {Vec3::Zero()}});
  ASSERT_EQ(o, Outcome::kCollision);
  EXPECT_EQ(w.collisions()[0].kind, CollisionKind::kRobotObstacle);
  EXPECT_EQ(w.collisions()[0].other_name, "floor");
  EXPECT_LT(w.collisions()[0].distance_m, 0.3);
}

TEST(World, SuccessWhenAllPastGoalAndTimeoutOtherwise) {
  World w(two_robots());
  Outcome o = Outcome::kRunning;
  while (o == Outcome::kRunning) o = w.advance({{Vec3(2, 0, 0)}, {Vec3(2, 0, 0)}});
  EXPECT_EQ(o, Outcome::kSuccess);
  EXPECT_GT(w.body(0).position.x(), 1.0);

  World slow(two_robots());
  o = Outcome::kRunning;
  while (o == Outcome::kRunning) o = slow.advance({{Vec3::Zero()}, {Vec3::Zero()}});
  EXPECT_EQ(o, Outcome::kTimeout);
  EXPECT_EQ(slow.step(), 20);
}

TEST(World, ArenaWallsAreSensedAndCollidedWith) {
  // two_robots' arena is y in [0, 6]: robot 1 at y 4 is 2 m below the top edge.
  World open(two_robots());
  World walled([] {
    Scenario s = two_robots();
    s.map.arena_walls = true;
    return s;
  }());
  EXPECT_EQ(open.scan(1).obstacle_points.size(), 1u);  // the floor only
  bool sees_top = false;
  for (const Vec3& p : walled.scan(1).obstacle_points) sees_top = sees_top || std::abs(p.y() - 6.0) < 1e-9;
  EXPECT_TRUE(sees_top);
  Outcome o = Outcome::kRunning;
  for (int k = 0; k < 20 && o == Outcome::kRunning; ++k) o = walled.advance({{Vec3::Zero()}, {Vec3(0, 2, 0)}});
  ASSERT_EQ(o, Outcome::kCollision);
  EXPECT_EQ(walled.collisions()[0].other_name, "arena-top");
}

// metrics.csv's row: order, distances with who they are between, the nearest obstacle (an
// arena wall when walls are on) and the modes, all of the current step.
TEST(World, StepMetricsAreTheStepsGroundTruth) {
  Scenario s = two_robots();
  s.map.arena_walls = true;
  World w(s);
  const StepMetrics& m = w.step_metrics();
  EXPECT_EQ(m.step, 0);
  EXPECT_EQ(m.order_polarization, 0.0);  // at rest
  EXPECT_DOUBLE_EQ(m.min_robot_distance_m, 2.0);
  EXPECT_EQ(m.closest_robot_a, 0);
  EXPECT_EQ(m.closest_robot_b, 1);
  // Robot 0 is 1 m from the floor and from the left wall: the lower index, the floor, wins.
  EXPECT_DOUBLE_EQ(m.min_obstacle_clearance_m, 1.0);
  EXPECT_EQ(m.clearance_robot, 0);
  EXPECT_EQ(m.nearest_obstacle, "floor");
  EXPECT_EQ(m.formation, 2);
  EXPECT_EQ(m.kappa_mean_formation, 1.0);
  // Robot 1 climbs towards the top wall (y 6) in tailgating; robot 0 rests in formation.
  for (int k = 0; k < 10; ++k) {
    w.advance({{Vec3::Zero(), Mode::kFormation, 0.5, -1}, {Vec3(0, 2, 0), Mode::kTailgating, 1.0, 0}});
  }
  EXPECT_EQ(m.step, 10);
  EXPECT_DOUBLE_EQ(m.t_s, 1.0);
  EXPECT_DOUBLE_EQ(m.order_polarization, 0.5);  // one robot moving, one at rest
  EXPECT_DOUBLE_EQ(m.order_pairwise, 0.0);
  EXPECT_NEAR(m.min_obstacle_clearance_m, 6.0 - w.body(1).position.y(), 1e-12);
  EXPECT_LT(m.min_obstacle_clearance_m, 1.0);
  EXPECT_EQ(m.clearance_robot, 1);
  EXPECT_EQ(m.nearest_obstacle, "arena-top");
  EXPECT_EQ(m.min_obstacle_clearance_m, w.min_obstacle_clearance_m());
  EXPECT_EQ(m.formation, 1);
  EXPECT_EQ(m.tailgating, 1);
  EXPECT_EQ(m.none, 0);
  EXPECT_EQ(m.kappa_mean_formation, 0.5);
  EXPECT_EQ(w.summary().min_obstacle_clearance_m, m.min_obstacle_clearance_m);  // ever closer
  // Without walls the same motion stays nearest to the floor.
  World open(two_robots());
  for (int k = 0; k < 10; ++k) open.advance({{Vec3::Zero()}, {Vec3(0, 2, 0)}});
  EXPECT_EQ(open.step_metrics().nearest_obstacle, "floor");
  EXPECT_DOUBLE_EQ(open.step_metrics().min_obstacle_clearance_m, 1.0);
}

TEST(World, RecordsRobotsThatLeaveTheArena) {
  World w(two_robots());
  // Robot 1 backs out over the arena's left edge (x -1) to x -1.5, wholly outside (r 0.3), and
  // turns back; robot 0 stays inside. Grazing the edge (x -1.1 after 10 steps) does not count.
  for (int k = 0; k < 10; ++k) w.advance({{Vec3::Zero()}, {Vec3(-2, 0, 0)}});
  EXPECT_NEAR(w.body(1).position.x(), -1.1, 1e-9);
  EXPECT_TRUE(w.summary().left_arena.empty());
  for (int k = 0; k < 6; ++k) w.advance({{Vec3::Zero()}, {Vec3(k < 2 ? -2 : 2, 0, 0)}});
  EXPECT_EQ(w.outcome(), Outcome::kRunning);
  EXPECT_EQ(w.summary().left_arena, std::vector<int>({1}));
  World inside(two_robots());
  inside.advance({{Vec3::Zero()}, {Vec3::Zero()}});
  EXPECT_TRUE(inside.summary().left_arena.empty());
  EXPECT_NE(to_json(w.summary()).find("\"left_arena\": [1]"), std::string::npos);
  EXPECT_NE(format_result_table(w.summary()).find("robot 1"), std::string::npos);
}

// two_robots' tau is 0.1 s, u_max 2 m/s^2, the watchdog's timeout the default 0.25 s.
ControlInput aged(const Vec3& acceleration, double age_s) {
  ControlInput c{acceleration};
  c.age_s = age_s;
  return c;
}

TEST(WorldWatchdog, HoldsAFreshCommandAndBrakesAtUmaxOnceItIsTooOld) {
  World w(two_robots());
  ASSERT_EQ(w.scenario().run.command_timeout_s, 0.25);
  for (int k = 0; k < 3; ++k) w.advance({aged(Vec3(2, 0, 0), 0.0), {}});
  EXPECT_NEAR(w.body(0).velocity.x(), 0.6, 1e-12);
  // Up to the timeout itself the command holds.
  w.advance({aged(Vec3(2, 0, 0), 0.25), {}});
  EXPECT_NEAR(w.body(0).velocity.x(), 0.8, 1e-12);
  EXPECT_FALSE(w.rows()[0].braking);
  // Beyond it: toward rest at u_max, whatever the stale command says.
  w.advance({aged(Vec3(2, 0, 0), 0.3), {}});
  EXPECT_TRUE(w.rows()[0].braking);
  EXPECT_NEAR(w.rows()[0].u.x(), -2.0, 1e-12);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.6, 1e-12);
  EXPECT_EQ(w.rows()[0].mode, Mode::kNone);
  EXPECT_EQ(w.rows()[0].leader, -1);
  EXPECT_FALSE(w.rows()[1].braking);  // a fresh command of zero is no braking
  for (int k = 0; k < 3; ++k) w.advance({aged(Vec3(2, 0, 0), 0.4 + 0.1 * k), {}});
  EXPECT_NEAR(w.body(0).velocity.x(), 0.0, 1e-12);
  EXPECT_EQ(w.outcome(), Outcome::kRunning);
}

TEST(WorldWatchdog, BrakingEndsExactlyAtRestAndAStoppedRobotStaysStopped) {
  World w(two_robots());
  w.advance({aged(Vec3(2, 1, 0), 0.0), {}});  // |v| = u_max tau: exactly one step's braking
  const Vec3 p = w.body(0).position;
  const Vec3 v = w.body(0).velocity;
  w.advance({aged(Vec3(2, 1, 0), 1.0), {}});
  EXPECT_EQ(w.body(0).velocity, Vec3::Zero());
  EXPECT_NEAR((w.rows()[0].u + v / 0.1).norm(), 0.0, 1e-12);
  EXPECT_EQ(w.body(0).position, p);
  for (int k = 0; k < 5; ++k) w.advance({aged(Vec3(2, 1, 0), 1.1 + k), {}});
  EXPECT_EQ(w.body(0).velocity, Vec3::Zero());
  EXPECT_EQ(w.body(0).position, p);
  EXPECT_EQ(w.rows()[0].u, Vec3::Zero());
  EXPECT_TRUE(w.rows()[0].braking);
}

// tau 0.1 s; at time scale 2 a wall second is 2 simulated seconds.
TEST(WorldWatchdog, ARealtimeCommandIsAsOldAsBothClocksAgree) {
  Scenario s = two_robots();
  s.run.time_scale = 2.0;
  EXPECT_DOUBLE_EQ(realtime_command_age_s(3, 0.15, s), 0.3);   // on time: as old as its steps
  EXPECT_DOUBLE_EQ(realtime_command_age_s(1, 0.5, s), 0.1);    // the world ticked late
  EXPECT_DOUBLE_EQ(realtime_command_age_s(6, 0.05, s), 0.1);   // ticks caught up in a burst
  EXPECT_DOUBLE_EQ(realtime_command_age_s(0, 0.01, s), 0.0);   // arrived during this step
}

// A robot its agent no longer drives shows in the others' scans as soon as it brakes, not only
// once it is lost, and leaves them when driven again.
TEST(WorldWatchdog, ABrakedRobotIsInTheOthersScans) {
  World w(two_robots());
  w.advance({{}, aged(Vec3::Zero(), 0.0)});
  EXPECT_EQ(w.scan(0).obstacle_points.size(), 1u);  // the floor
  w.advance({{}, aged(Vec3::Zero(), 0.3)});
  ASSERT_EQ(w.scan(0).obstacle_points.size(), 2u);
  EXPECT_NEAR((w.scan(0).obstacle_points[1] - Vec3(0, 3.7, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(w.scan(1).obstacle_points.size(), 1u);
  w.advance({{}, aged(Vec3::Zero(), 0.0)});
  EXPECT_EQ(w.scan(0).obstacle_points.size(), 1u);
}

// run.stale_command: brake. A command older than the step's own is not held: the robot brakes
// at u_max from the first step its agent misses, and the row says so; only after the timeout do
// the others' scans see its body (a late tick is not yet a silent agent).
TEST(WorldWatchdog, BrakeHoldsOneLateTickThenBrakesAtOnce) {
  World w(two_robots("run: {stale_command: brake}\n"));
  for (int k = 0; k < 3; ++k) w.advance({aged(Vec3(2, 0, 0), 0.0), {}});
  ASSERT_NEAR(w.body(0).velocity.x(), 0.6, 1e-12);
  EXPECT_FALSE(w.rows()[0].braking);
  // One step late (a realtime command that just missed its tick): held.
  w.advance({aged(Vec3(2, 0, 0), 0.1), {}});
  EXPECT_FALSE(w.rows()[0].braking);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.8, 1e-12);
  // Two steps late, well within the 0.25 s timeout: braked, not held.
  w.advance({aged(Vec3(2, 0, 0), 0.2), {}});
  EXPECT_TRUE(w.rows()[0].braking);
  EXPECT_NEAR(w.rows()[0].u.x(), -2.0, 1e-12);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.6, 1e-12);
  EXPECT_EQ(w.rows()[0].mode, Mode::kNone);
  EXPECT_EQ(w.scan(1).obstacle_points.size(), 1u);  // the floor only: not timed out yet
  w.advance({aged(Vec3(2, 0, 0), 0.3), {}});  // past the timeout: an obstacle
  EXPECT_NEAR(w.body(0).velocity.x(), 0.4, 1e-12);
  EXPECT_EQ(w.scan(1).obstacle_points.size(), 2u);
  w.advance({aged(Vec3(2, 0, 0), 0.4), {}});
  w.advance({aged(Vec3(2, 0, 0), 0.5), {}});
  EXPECT_NEAR(w.body(0).velocity.x(), 0.0, 1e-12);  // at rest
  // The step's own command drives it again.
  w.advance({aged(Vec3(2, 0, 0), 0.0), {}});
  EXPECT_FALSE(w.rows()[0].braking);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.2, 1e-12);
  EXPECT_EQ(w.scan(1).obstacle_points.size(), 1u);
}

// The default holds the same stale command until the timeout, as before.
TEST(WorldWatchdog, HoldIsTheDefault) {
  World held(two_robots());
  EXPECT_EQ(held.scenario().run.stale_command, StaleCommand::kHold);
  held.advance({aged(Vec3(2, 0, 0), 0.0), {}});
  held.advance({aged(Vec3(2, 0, 0), 0.1), {}});
  EXPECT_FALSE(held.rows()[0].braking);
  EXPECT_NEAR(held.body(0).velocity.x(), 0.4, 1e-12);
}

TEST(WorldWatchdog, AFreshCommandTakesOverAgain) {
  World w(two_robots());
  w.advance({aged(Vec3(0, 2, 0), 0.0), {}});
  w.advance({aged(Vec3(0, 2, 0), 5.0), {}});
  ASSERT_TRUE(w.rows()[0].braking);
  ASSERT_EQ(w.body(0).velocity, Vec3::Zero());
  w.advance({{Vec3(1, 0, 0), Mode::kTailgating, 0.0, 1, 0.0}, {}});
  EXPECT_FALSE(w.rows()[0].braking);
  EXPECT_NEAR(w.body(0).velocity.x(), 0.1, 1e-15);
  EXPECT_EQ(w.rows()[0].mode, Mode::kTailgating);
  EXPECT_EQ(w.rows()[0].leader, 1);
}

TEST(WorldLoss, ALostRobotBrakesWhateverItsLastCommandAndIsSensedAndCollidedWith) {
  World w(two_robots());
  w.advance({{Vec3::Zero()}, aged(Vec3(0, -2, 0), 0.0)});  // robot 1 heads for robot 0 at 0.2 m/s
  EXPECT_EQ(w.scan(0).obstacle_points.size(), 1u);  // the floor only while robot 1 is heard from
  w.set_lost(1, true);
  EXPECT_TRUE(w.lost(1));
  EXPECT_EQ(w.lost_robots(), std::vector<int>({1}));
  w.advance({{Vec3::Zero()}, aged(Vec3(0, -2, 0), 0.0)});
  EXPECT_TRUE(w.rows()[1].braking);
  EXPECT_EQ(w.body(1).velocity, Vec3::Zero());
  // Robot 0's sensor sees robot 1's body: its nearest surface point, r below its centre.
  const std::vector<Vec3> points = w.scan(0).obstacle_points;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[1].x(), 0.0, 1e-12);
  EXPECT_NEAR(points[1].y(), w.body(1).position.y() - 0.3, 1e-12);
  EXPECT_EQ(w.scan(1).obstacle_points.size(), 1u);  // not itself
  World short_range(two_robots("sensing: {range_m: 1.0}\n"));
  short_range.set_lost(1, true);
  EXPECT_EQ(short_range.scan(0).obstacle_points.size(), 1u);  // 1.7 m to its surface: out of range
  // Robot 0 drives into the standing robot: a collision, whoever is lost.
  Outcome o = Outcome::kRunning;
  for (int k = 0; k < 20 && o == Outcome::kRunning; ++k) o = w.advance({{Vec3(0, 2, 0)}, {}});
  ASSERT_EQ(o, Outcome::kCollision);
  EXPECT_EQ(w.collisions()[0].kind, CollisionKind::kRobotRobot);
}

TEST(WorldLoss, SuccessIsJudgedOnTheRobotsNotLost) {
  World w(two_robots());
  w.set_lost(1, true);
  Outcome o = Outcome::kRunning;
  while (o == Outcome::kRunning) o = w.advance({{Vec3(2, 0, 0)}, {Vec3(2, 0, 0)}});
  EXPECT_EQ(o, Outcome::kSuccess);
  EXPECT_GT(w.body(0).position.x(), 1.0);
  EXPECT_EQ(w.body(1).position, Vec3(0, 4, 0));  // braked from rest: it never moved
  const RunSummary s = w.summary();
  EXPECT_EQ(s.outcome, Outcome::kSuccess);
  EXPECT_EQ(s.lost_robots, std::vector<int>({1}));
  ASSERT_EQ(s.losses.size(), 1u);
  EXPECT_EQ(s.losses[0].robot, 1);
  EXPECT_EQ(s.losses[0].step, 0);
  EXPECT_FALSE(s.losses[0].rejoined);
}

TEST(WorldLoss, ARejoinedRobotIsWaitedForAtTheGoalAgain) {
  World w(two_robots());
  w.set_lost(1, true);
  for (int k = 0; k < 3; ++k) w.advance({{Vec3(2, 0, 0)}, {Vec3(2, 0, 0)}});
  w.set_lost(1, false);
  EXPECT_TRUE(w.lost_robots().empty());
  Outcome o = Outcome::kRunning;
  while (o == Outcome::kRunning) o = w.advance({{Vec3(2, 0, 0)}, {Vec3(2, 0, 0)}});
  EXPECT_EQ(o, Outcome::kSuccess);
  EXPECT_GT(w.body(1).position.x(), 1.0);  // it drove again, and was waited for
  const RunSummary s = w.summary();
  EXPECT_EQ(s.lost_robots, std::vector<int>({1}));
  ASSERT_EQ(s.losses.size(), 1u);
  EXPECT_EQ(s.losses[0].step, 0);
  EXPECT_TRUE(s.losses[0].rejoined);
  EXPECT_EQ(s.losses[0].rejoined_step, 3);
  EXPECT_NEAR(s.losses[0].rejoined_t_s, 0.3, 1e-12);
  // Robot 0 alone would have been past the goal two steps earlier than both.
  World alone(two_robots());
  alone.set_lost(1, true);
  o = Outcome::kRunning;
  while (o == Outcome::kRunning) o = alone.advance({{Vec3(2, 0, 0)}, {Vec3(2, 0, 0)}});
  EXPECT_LT(alone.step(), w.step());
}

TEST(WorldLoss, TheRunEndsAsAgentLostOnlyWhenEveryRobotIsLost) {
  World w(two_robots());
  w.set_lost(0, true);
  w.advance({{}, {}});
  w.set_lost(0, false);  // back before robot 1 goes: one robot still runs
  w.set_lost(1, true);
  EXPECT_EQ(w.outcome(), Outcome::kRunning);
  w.advance({{}, {}});
  w.set_lost(0, true);
  EXPECT_EQ(w.outcome(), Outcome::kAgentLost);
  const RunSummary s = w.summary();
  EXPECT_EQ(s.outcome, Outcome::kAgentLost);
  EXPECT_EQ(s.reason, "every robot lost (no command for 5.0 s): robot 0 at 0.20 s, robot 1 at 0.10 s");
  EXPECT_EQ(s.lost_robots, std::vector<int>({0, 1}));
  ASSERT_EQ(s.losses.size(), 3u);
  EXPECT_TRUE(s.losses[0].rejoined);
  EXPECT_EQ(s.losses[0].rejoined_step, 1);
  EXPECT_EQ(s.losses[1].robot, 1);
  EXPECT_EQ(s.losses[2].robot, 0);
  EXPECT_EQ(s.losses[2].step, 2);
  EXPECT_FALSE(s.losses[2].rejoined);
  EXPECT_THROW(w.advance({{}, {}}), std::logic_error);
}

TEST(WorldLoss, AgentsThatNeverJoinedAreLostAtTheStart) {
  World w(two_robots());
  w.fail_start({1});
  const RunSummary s = w.summary();
  EXPECT_EQ(s.outcome, Outcome::kAgentLost);
  EXPECT_EQ(s.reason, "robot 1 sent no command for step 0 within 30.0 s (start-up)");
  EXPECT_EQ(s.steps, 0);
  EXPECT_EQ(s.lost_robots, std::vector<int>({1}));
  ASSERT_EQ(s.losses.size(), 1u);
  EXPECT_EQ(s.losses[0].step, 0);
}

// Every missing robot is named, however many, and the reason still ends as scripts expect.
TEST(WorldLoss, AFailedStartNamesEveryMissingRobot) {
  std::string starts;
  std::vector<int> missing;
  for (int i = 0; i < 40; ++i) {
    starts += (i ? ", " : "") + std::string("[0, ") + std::to_string(2 + i) + ", 0]";
    if (i >= 2) missing.push_back(i);
  }
  World w(load_scenario_text("robots:\n  radius_m: 0.3\n  starts: [" + starts + "]\n"
                             "task: {shape: line, spacing_m: 1.0}\n"
                             "map: {arena: {x: [-1, 5], y: [0, 50]}}\n"
                             "goal: {x: 1.0}\n"
                             "run: {startup_timeout_s: 2.5}\n",
                             "test.yaml"));
  w.fail_start(missing);
  EXPECT_EQ(w.outcome(), Outcome::kAgentLost);
  const std::string reason = w.summary().reason;
  EXPECT_EQ(reason.rfind("robots 2, 3, 4, ", 0), 0u) << reason;
  const std::string tail = ", 38, 39 sent no command for step 0 within 2.5 s (start-up)";
  ASSERT_GT(reason.size(), tail.size());
  EXPECT_EQ(reason.substr(reason.size() - tail.size()), tail);
  EXPECT_EQ(w.lost_robots(), missing);
}

}  // namespace
}  // namespace erc::world
