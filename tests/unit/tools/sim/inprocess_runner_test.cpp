#include "tools/sim/inprocess_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "agent/controller.h"
#include "world/world.h"
#include "tests/unit/shipped_sources.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace erc::runner {
namespace {

std::string scenario_file(const std::string& name) { return std::string(ERC_SCENARIO_DIR) + "/" + name; }

// The published implementation's own re-run of its ERC rows (paper-reference.md): what the
// runner must give with that implementation's options and sequential update.
struct PublishedCase {
  const char* file;
  long steps;
  double polarization, mean_speed_paper, energy_paper;
};

class PublishedRerun : public ::testing::TestWithParam<PublishedCase> {};

TEST_P(PublishedRerun, Reproduced) {
  const PublishedCase& c = GetParam();
  const RunSummary s = run_inprocess(load_scenario(scenario_file(c.file), {}, test::shipped_sources()));
  EXPECT_EQ(s.outcome, Outcome::kSuccess);
  EXPECT_EQ(s.steps, c.steps);
  EXPECT_NEAR(s.travel_time_s, c.steps * 0.05, 1e-9);
  EXPECT_NEAR(s.order_polarization, c.polarization, 5e-5);
  EXPECT_NEAR(s.mean_speed_paper, c.mean_speed_paper, 5e-5);
  EXPECT_NEAR(s.energy_paper, c.energy_paper, 0.05);
  EXPECT_TRUE(s.collisions.empty());
  EXPECT_EQ(s.update, "sequential");
}

INSTANTIATE_TEST_SUITE_P(InprocessRunner, PublishedRerun,
                         ::testing::Values(PublishedCase{"published-pentagon.yaml", 710, 0.9417, 0.9773, 7001.6},
                                           PublishedCase{"published-vshape.yaml", 714, 0.9596, 0.9519, 6232.9}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

// The shipped fault scenarios: the safe preset gets through each of them without contact.
TEST(InprocessRunner, ShippedFaultScenariosSucceedWithoutContact) {
  for (const char* file : {"safe-pentagon-lossy.yaml", "safe-vshape-partition.yaml", "safe-vshape-restart.yaml"}) {
    SCOPED_TRACE(file);
    const Scenario scenario = load_scenario(scenario_file(file), {}, test::shipped_sources());
    EXPECT_FALSE(scenario.faults.empty());
    const RunSummary s = run_inprocess(scenario);
    EXPECT_EQ(s.outcome, Outcome::kSuccess) << s.reason;
    EXPECT_TRUE(s.collisions.empty());
    EXPECT_FALSE(s.faults.empty());
  }
}

TEST(InprocessRunner, SameScenarioSameRun) {
  const Scenario s = load_scenario(scenario_file("safe-pentagon.yaml"), {"robots.starts[1]=[-18.3,4.6]"},
                                   test::shipped_sources());
  RunSummary a = run_inprocess(s), b = run_inprocess(s);
  a.wall_time_s = b.wall_time_s = 0.0;
  EXPECT_EQ(to_json(a), to_json(b));
}

// Every lockstep command is the step's own: even the shortest watchdog timeout the scenario
// allows (just above a step) never brakes a robot.
TEST(InprocessRunner, TheWatchdogNeverBrakesALockstepRun) {
  for (const char* update : {"simultaneous", "sequential"}) {
    SCOPED_TRACE(update);
    const Overrides base{std::string("run.update=") + update};
    Overrides tight = base;
    tight.push_back("run.command_timeout_s=0.0500001");
    RunSummary a = run_inprocess(load_scenario(scenario_file("safe-pentagon.yaml"), base, test::shipped_sources()));
    RunSummary b = run_inprocess(load_scenario(scenario_file("safe-pentagon.yaml"), tight, test::shipped_sources()));
    EXPECT_EQ(a.outcome, Outcome::kSuccess);
    a.wall_time_s = b.wall_time_s = 0.0;
    EXPECT_EQ(to_json(a), to_json(b));
  }
}

TEST(InprocessRunner, UpdateOrderChangesTheRun) {
  // Robots that see the earlier robots' next states (sequential) move differently from robots
  // that all decide on the same step's states (simultaneous).
  const Scenario seq = load_scenario(scenario_file("published-vshape.yaml"), {}, test::shipped_sources());
  const Scenario sim = load_scenario(scenario_file("published-vshape.yaml"), {"run.update=simultaneous"},
                                     test::shipped_sources());
  const RunSummary a = run_inprocess(seq), b = run_inprocess(sim);
  EXPECT_EQ(b.update, "simultaneous");
  EXPECT_NE(a.steps, b.steps);
  EXPECT_NE(a.order_polarization, b.order_polarization);
}

TEST(InprocessRunner, CollisionEndsTheRunAtTheFirstContact) {
  // The paper's algorithm run decentralized touches on its own pentagon (paper-reference.md).
  const RunSummary s = run_inprocess(load_scenario(scenario_file("paper-pentagon.yaml"), {}, test::shipped_sources()));
  ASSERT_EQ(s.outcome, Outcome::kCollision);
  ASSERT_FALSE(s.collisions.empty());
  EXPECT_DOUBLE_EQ(s.collisions.front().t_s, s.travel_time_s);
  EXPECT_EQ(s.collisions.front().step, s.steps);
  EXPECT_LT(s.min_robot_distance_m, 0.6);
}

TEST(InprocessRunner, TimeLimitEndsTheRun) {
  const Scenario sc = load_scenario(scenario_file("safe-pentagon.yaml"), {"time.limit_s=2"}, test::shipped_sources());
  const RunSummary s = run_inprocess(sc);
  EXPECT_EQ(s.outcome, Outcome::kTimeout);
  EXPECT_EQ(s.steps, sc.steps_limit());
  EXPECT_EQ(s.steps, 40);
}

TEST(InprocessRunner, OnStepSeesEveryStepAndCanStop) {
  const Scenario sc = load_scenario(scenario_file("safe-pentagon.yaml"), {}, test::shipped_sources());
  std::vector<long> seen;
  InprocessOptions o;
  o.on_step = [&](long step, long limit) {
    EXPECT_EQ(limit, sc.steps_limit());
    seen.push_back(step);
    return step < 10;
  };
  const RunSummary s = run_inprocess(sc, o);
  EXPECT_EQ(s.outcome, Outcome::kInterrupted);
  EXPECT_EQ(s.steps, 10);
  EXPECT_EQ(seen, (std::vector<long>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(InprocessRunner, RecordsTheRun) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("erc-runner-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Scenario sc = load_scenario(scenario_file("safe-pentagon.yaml"), {"time.limit_s=1"}, test::shipped_sources());
  InprocessOptions o;
  o.record_dir = dir.string();
  const RunSummary s = run_inprocess(sc, o);
  std::ifstream csv(dir / "steps.csv");
  long lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  // A header, then one row per robot per step, the start (step 0) included.
  EXPECT_EQ(lines, 1 + sc.robot_count() * (s.steps + 1));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  // The recorded scenario gives the same run again.
  RunSummary again = run_inprocess(load_scenario((dir / "scenario.yaml").string(), {}, test::shipped_sources()));
  RunSummary first = s;
  again.wall_time_s = first.wall_time_s = 0.0;
  EXPECT_EQ(to_json(again), to_json(first));
  std::filesystem::remove_all(dir);
}

// ---- Robots the range sensor returns (sensing.detect_robots, controller.avoid_sensed_robots)

// The safe preset's controller with the sensed robots' use, and the sensor on.
const Overrides kSensedRobots = {"sensing.detect_robots=true", "controller.avoid_sensed_robots=true"};

// Lockstep: every body the sensor returns is a peer whose state is exactly where the body is, so
// using the sensed bodies changes nothing, to the last bit.
TEST(InprocessRunner, SensedRobotsThatArePeersChangeNothing) {
  for (const char* file : {"safe-pentagon.yaml", "safe-vshape.yaml"}) {
    SCOPED_TRACE(file);
    Overrides off = {"sensing.detect_robots=false", "controller.avoid_sensed_robots=false"};
    RunSummary a = run_inprocess(load_scenario(scenario_file(file), off, test::shipped_sources()));
    RunSummary b = run_inprocess(load_scenario(scenario_file(file), kSensedRobots, test::shipped_sources()));
    a.wall_time_s = b.wall_time_s = 0.0;
    b.scenario = a.scenario;
    EXPECT_EQ(to_json(a), to_json(b));
  }
}

// The sensor on and the controller not using it (or the other way round): the run as without.
TEST(InprocessRunner, SensorOrControllerOptionAloneChangesNothing) {
  RunSummary base = run_inprocess(load_scenario(scenario_file("paper-vshape.yaml"), {}, test::shipped_sources()));
  RunSummary sensor = run_inprocess(load_scenario(scenario_file("paper-vshape.yaml"), {"sensing.detect_robots=true"},
                                                  test::shipped_sources()));
  RunSummary use = run_inprocess(load_scenario(scenario_file("paper-vshape.yaml"), {"controller.avoid_sensed_robots=true"},
                                               test::shipped_sources()));
  base.wall_time_s = sensor.wall_time_s = use.wall_time_s = 0.0;
  EXPECT_EQ(to_json(sensor), to_json(base));
  EXPECT_EQ(to_json(use), to_json(base));
}

struct CutNetworkRun {
  double min_distance_m = 0.0;  // centre to centre, over the run
  Outcome outcome = Outcome::kRunning;
  std::size_t collisions = 0;
  std::vector<BodyState> end;  // the bodies at the end
};

// Two robots head-on (robot 0 bound for +x, robot 1 for -x, both at v_ref = v_max) on an open
// map, with the network cut: each controller gets its own odometry and scan and no peer state
// at all, as the in-process runner's loop would give it with every state lost.
CutNetworkRun head_on_without_peers(const Overrides& extra, double lateral_offset_m = 0.0) {
  Overrides set = {"controller.v_ref_mps=2", "controller.speed_cap=true", "controller.brake_aware_alert=true",
                   "controller.peer_velocity_approach_only=true", "sensing.detect_robots=true",
                   "robots.starts=[[-4,3,0],[4," + std::to_string(3.0 + lateral_offset_m) + ",0]]",
                   "goal.x=100", "time.limit_s=12"};
  set.insert(set.end(), extra.begin(), extra.end());
  const Scenario sc = load_scenario_text("robots: {radius_m: 0.3, starts: [[0, 0], [1, 0]]}\n"
                                         "map: {arena: {x: [-10, 10], y: [-5, 11]}}\n",
                                         "head-on.yaml", set, test::shipped_sources());
  world::World w(sc);
  std::vector<std::unique_ptr<agent::Controller>> controllers;
  for (const RobotSpec& r : sc.robots) {
    agent::ControllerContext ctx = agent::make_context(sc, r.id);
    if (r.id == 1) ctx.params.u_ref = Vec3(-1, 0, 0);
    controllers.push_back(agent::make_controller(ctx));
  }
  CutNetworkRun run;
  run.min_distance_m = w.min_robot_distance_m();
  while (w.outcome() == Outcome::kRunning) {
    std::vector<world::ControlInput> commands;
    for (int i = 0; i < w.robot_count(); ++i) {
      world::SensorScan scan = w.scan(i);
      const agent::Decision d = controllers[i]->compute(agent::make_observation(
          w.step(), {w.step(), w.body(i), w.command_step(i)}, std::move(scan.obstacle_points), std::move(scan.robot_points), {}));
      commands.push_back({d.acceleration, d.mode, d.kappa, d.leader});
    }
    run.outcome = w.advance(commands);
    run.min_distance_m = std::min(run.min_distance_m, w.min_robot_distance_m());
  }
  run.collisions = w.collisions().size();
  for (int i = 0; i < w.robot_count(); ++i) run.end.push_back(w.body(i));
  return run;
}

TEST(CutNetwork, HeadOnRobotsThatOnlySenseEachOtherNeverTouch) {
  const CutNetworkRun run = head_on_without_peers({"controller.avoid_sensed_robots=true"});
  EXPECT_EQ(run.outcome, Outcome::kTimeout);
  EXPECT_EQ(run.collisions, 0u);
  // Never within contact plus the speed cap's margin (2r + 0.1 m) ...
  EXPECT_GE(run.min_distance_m, 0.6 + 0.1 - 1e-9);
  // ... though they did come close from 8 m apart, and stopped there.
  EXPECT_LT(run.min_distance_m, 2.5);
  EXPECT_LT(run.end[0].velocity.norm(), 0.05);
  EXPECT_LT(run.end[1].velocity.norm(), 0.05);
}

TEST(CutNetwork, WithoutTheSensedRobotsTheyCollide) {
  // The same run without using the sensor's robot points: nothing tells either robot of the other.
  const CutNetworkRun run = head_on_without_peers({"controller.avoid_sensed_robots=false"});
  EXPECT_EQ(run.outcome, Outcome::kCollision);
}

TEST(CutNetwork, OffsetRobotsSlideAroundEachOtherWithoutTouching) {
  // 0.4 m apart sideways: the caps leave the sideways part of the way, and both get past.
  const CutNetworkRun run = head_on_without_peers({"controller.avoid_sensed_robots=true", "time.limit_s=20"}, 0.4);
  EXPECT_EQ(run.collisions, 0u);
  EXPECT_GE(run.min_distance_m, 0.6 + 0.1 - 1e-9);
  EXPECT_GT(run.end[0].position.x(), run.end[1].position.x() + 2.0);
}

}  // namespace
}  // namespace erc::runner

namespace erc::runner {
namespace {

Scenario safe_pentagon_with(const Overrides& o) {
  return load_scenario(std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/safe-pentagon.yaml", o,
                       test::shipped_sources());
}

TEST(InprocessProcessFaults, ADeadAgentsRobotBrakesIsLostAndARestartTakesItBack) {
  const std::string dir = testing::TempDir() + "erc-process-faults-" + std::to_string(::getpid());
  struct RemoveAtEnd {
    std::string path;
    ~RemoveAtEnd() { std::filesystem::remove_all(path); }
  } remove_at_end{dir};  // the recording, whichever way the test ends
  const Scenario s = safe_pentagon_with({"faults.processes[0]={robot: 2, action: restart, at_s: 12, for_s: 6}"});
  const RunSummary r = run_inprocess(s, {dir, {}});
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  ASSERT_EQ(r.losses.size(), 1u);  // lost after run.agent_timeout_s (5 s) of silence, back at 18 s
  EXPECT_EQ(r.losses[0].robot, 2);
  EXPECT_NEAR(r.losses[0].t_s, 12.0 + s.run.agent_timeout_s, 0.051);
  EXPECT_TRUE(r.losses[0].rejoined);
  EXPECT_NEAR(r.losses[0].rejoined_t_s, 18.0, 0.051);
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[1].what, "robot 2's agent restarted");
  // Robot 2's rows: driven before 12 s, the last command held for the first step its agent
  // misses and braking from the second (the safe scenarios' run.stale_command: brake), driven
  // again after the restart.
  std::ifstream steps(dir + "/steps.csv");
  std::string line;
  std::map<long, std::string> mode_of_step;
  while (std::getline(steps, line)) {
    if (!line.starts_with("2,")) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    mode_of_step[std::stol(cells[1])] = cells[12];
  }
  EXPECT_NE(mode_of_step.at(240), "braking");  // the command of step 239, its last one
  EXPECT_NE(mode_of_step.at(241), "braking");  // step 240's is missing: held one step
  EXPECT_EQ(mode_of_step.at(242), "braking");  // and 241's: braking, not held to the timeout
  EXPECT_EQ(mode_of_step.at(250), "braking");
  EXPECT_EQ(mode_of_step.at(350), "braking");
  EXPECT_NE(mode_of_step.at(362), "braking");
}

// A start (seed 1's trial 4 of the V-shape at +-0.3 m jitter) where robot 2's agent dies at 12 s
// while its last command accelerates it at u_max toward robot 0, which stands squeezed between
// a tree and robot 3. Held for the watchdog's 0.25 s that command reached robot 0 at 12.4 s
// (0.598 m); braked at once, robot 2 stops within what robot 0's speed cap counted on.
Scenario dying_mid_turn(const std::string& stale_command) {
  return load_scenario(std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/safe-vshape.yaml",
                       {"robots.starts=[[-18.18294131623038, 2.8821586457312662, 0], "
                        "[-18.01523468683054, 5.196777464555627, 0], [-18.277700836576106, 4.252537087086048, 0], "
                        "[-18.48309178526494, 1.7110599913131321, 0], [-18.46210383080374, 0.792034161873421, 0]]",
                        "seed=1000007", "faults.processes[0]={robot: 2, action: kill, at_s: 12}",
                        "run.stale_command=" + stale_command}, test::shipped_sources());
}

TEST(InprocessProcessFaults, ARobotWhoseAgentDiesBrakesAtOnceAndTouchesNoNeighbour) {
  const RunSummary braked = run_inprocess(dying_mid_turn("brake"));
  EXPECT_TRUE(braked.collisions.empty());
  EXPECT_GE(braked.min_robot_distance_m, 0.6);
  // What the speed cap of robot 0 did not count on: the same start with the command held.
  const RunSummary held = run_inprocess(dying_mid_turn("hold"));
  ASSERT_EQ(held.collisions.size(), 1u);
  EXPECT_EQ(held.collisions[0].robot, 0);
  EXPECT_EQ(held.collisions[0].other, 2);
  EXPECT_GT(held.collisions[0].t_s, 12.0);
  EXPECT_LE(held.collisions[0].t_s, 12.5);
}

TEST(InprocessProcessFaults, APausedAgentResumesAsTheSameAndKillingTheWorldInterrupts) {
  const RunSummary paused = run_inprocess(safe_pentagon_with({"faults.processes[0]={robot: 1, action: pause, at_s: 8, for_s: 2}"}));
  EXPECT_EQ(paused.outcome, Outcome::kSuccess);
  EXPECT_TRUE(paused.losses.empty());  // 2 s is below the agent timeout
  const RunSummary killed = run_inprocess(safe_pentagon_with({"faults.processes[0]={robot: world, action: kill, at_s: 10}"}));
  EXPECT_EQ(killed.outcome, Outcome::kInterrupted);
  EXPECT_NEAR(killed.travel_time_s, 10.0, 1e-9);
  // Without process faults nothing differs from the plain run.
  EXPECT_EQ(to_json(run_inprocess(safe_pentagon_with({}))).substr(0, 400),
            to_json(run_inprocess(safe_pentagon_with({"faults.processes=[]"}))).substr(0, 400));
}

}  // namespace
}  // namespace erc::runner
