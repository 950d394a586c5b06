#include "common/run_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

namespace erc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunSummary sample_summary() {
  RunSummary s;
  s.outcome = Outcome::kCollision;
  s.reason = "robot \"3\"\tstopped";
  s.steps = 123;
  s.travel_time_s = 6.15;
  s.order_polarization = 0.1;
  s.order_pairwise = 1.0 / 3.0;
  s.mean_speed_paper = 1.25;
  s.mean_speed = 0.0;
  s.energy_paper = 1234.5;
  s.min_robot_distance_m = 0.59;
  s.min_obstacle_clearance_m = kInf;
  s.collisions.push_back({6.15, 123, CollisionKind::kRobotObstacle, 2, 1, "wall", 0.29});
  s.collisions.push_back({6.2, 124, CollisionKind::kRobotRobot, 0, 4, "", 0.5});
  s.lost_robots = {3, 1};
  // Robot 3 lost and taken over again by a restarted agent, robot 1 lost for good.
  s.losses.push_back({3, 40, 2.0, true, 61, 3.05});
  s.losses.push_back({1, 100, 5.0, false, 0, 0.0});
  s.left_arena = {1, 4};
  s.controller = "erc";
  s.scenario = "paper-pentagon";
  s.seed = 18446744073709551615ull;
  s.clock = "lockstep";
  s.update = "sequential";
  s.wall_time_s = std::numeric_limits<double>::quiet_NaN();
  s.startup_wall_s = 0.25;
  return s;
}

// json_number (every number of the CSV files and summary.json) writes printf's %.17g, as it always
// has: the recorded files of a run do not change with the way they are formatted.
TEST(RunRecord, NumbersArePrintfsText) {
  std::mt19937_64 bits(7);
  std::uniform_real_distribution<double> metres(-100.0, 100.0);
  char expected[64];
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t b = bits();
    double any;
    std::memcpy(&any, &b, sizeof any);
    for (double x : {any, metres(bits), metres(bits) * 1e-9, std::round(metres(bits) * 100) / 100}) {
      if (!std::isfinite(x)) continue;
      for (int significant : {17, 4}) {
        std::snprintf(expected, sizeof expected, "%.*g", significant, x);
        ASSERT_EQ(json_number(x, significant), expected) << significant;
      }
    }
  }
  EXPECT_EQ(json_number(-0.0), "-0");
  EXPECT_EQ(json_number(5e-324), "4.9406564584124654e-324");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(std::nan("")), "null");
}

TEST(RunRecord, StepsCsvRow) {
  std::ostringstream out;
  write_csv_header(out);
  StepRow r;
  r.robot = 3;
  r.step = 7;
  r.t_s = 0.35;
  r.p = Vec3(-18, 3.5, 0);
  r.v = Vec3(1.0 / 3.0, 0, -0.5);
  r.mode = Mode::kTailgating;
  r.kappa = 0.75;
  r.leader = 2;
  write_csv_row(out, r);
  EXPECT_EQ(out.str(),
            "robot,step,t,px,py,pz,vx,vy,vz,ux,uy,uz,mode,kappa,leader\n"
            "3,7,0.34999999999999998,-18,3.5,0,0.33333333333333331,0,-0.5,0,0,0,tailgating,0.75,2\n");
}

// A row the watchdog braked says so in the mode column; the columns stay.
TEST(RunRecord, StepsCsvRowOfABrakedRobot) {
  std::ostringstream out;
  StepRow r;
  r.robot = 2;
  r.step = 9;
  r.t_s = 0.5;
  r.v = Vec3(0.5, 0, 0);
  r.u = Vec3(-2, 0, 0);
  r.mode = Mode::kNone;
  r.braking = true;
  write_csv_row(out, r);
  EXPECT_EQ(out.str(), "2,9,0.5,0,0,0,0.5,0,0,-2,0,0,braking,1,-1\n");
}

TEST(RunRecord, ResultTableListsLossesAndRejoins) {
  const std::string table = format_result_table(sample_summary());
  EXPECT_NE(table.find("  lost robots                  2\n"
                       "                               t=2.00 s  robot 3, rejoined at t=3.05 s\n"
                       "                               t=5.00 s  robot 1\n"),
            std::string::npos)
      << table;
  EXPECT_EQ(format_result_table(RunSummary{}).find("lost robots"), std::string::npos);
}

TEST(RunRecord, MetricsCsvRow) {
  std::ostringstream out;
  write_metrics_header(out);
  StepMetrics m;
  m.step = 4;
  m.t_s = 0.2;
  m.order_polarization = 0.5;
  m.order_pairwise = -0.25;
  m.min_robot_distance_m = 0.75;
  m.closest_robot_a = 1;
  m.closest_robot_b = 3;
  m.min_obstacle_clearance_m = 0.5;
  m.clearance_robot = 3;
  m.nearest_obstacle = "arena-top";
  m.formation = 2;
  m.tailgating = 1;
  m.none = 0;
  m.kappa_mean_formation = 0.875;
  write_metrics_row(out, m);
  // No obstacle, no robot in formation: null for the non-finite values, -1 and "" for nobody.
  write_metrics_row(out, StepMetrics{});
  // A name with a separator or quote is quoted, quotes doubled.
  m.nearest_obstacle = "wall, \"north\"";
  write_metrics_row(out, m);
  EXPECT_EQ(out.str(),
            "step,t_s,order_polarization,order_pairwise,min_robot_distance_m,closest_robot_a,"
            "closest_robot_b,min_obstacle_clearance_m,clearance_robot,nearest_obstacle,formation,"
            "tailgating,none,kappa_mean_formation\n"
            "4,0.20000000000000001,0.5,-0.25,0.75,1,3,0.5,3,arena-top,2,1,0,0.875\n"
            "0,0,0,0,null,-1,-1,null,-1,,0,0,0,null\n"
            "4,0.20000000000000001,0.5,-0.25,0.75,1,3,0.5,3,\"wall, \"\"north\"\"\",2,1,0,0.875\n");
}

// The exact text: field names, order and number formatting are what readers of summary.json
// (the experiment tables, the plots, other tools) rely on.
TEST(RunRecord, SummaryJsonText) {
  EXPECT_EQ(to_json(sample_summary()),
            "{\n"
            "  \"outcome\": \"collision\",\n"
            "  \"reason\": \"robot \\\"3\\\"\\tstopped\",\n"
            "  \"steps\": 123,\n"
            "  \"travel_time_s\": 6.1500000000000004,\n"
            "  \"order_polarization\": 0.10000000000000001,\n"
            "  \"order_pairwise\": 0.33333333333333331,\n"
            "  \"mean_speed_paper\": 1.25,\n"
            "  \"mean_speed\": 0,\n"
            "  \"energy_paper\": 1234.5,\n"
            "  \"min_robot_distance_m\": 0.58999999999999997,\n"
            "  \"min_obstacle_clearance_m\": null,\n"
            "  \"collisions\": [\n"
            "    {\"t_s\": 6.1500000000000004, \"step\": 123, \"kind\": \"robot_obstacle\", \"robots\": [2], "
            "\"obstacle\": 1, \"obstacle_name\": \"wall\", \"distance_m\": 0.28999999999999998},\n"
            "    {\"t_s\": 6.2000000000000002, \"step\": 124, \"kind\": \"robot_robot\", \"robots\": [0, 4], "
            "\"distance_m\": 0.5}\n"
            "  ],\n"
            "  \"lost_robots\": [3, 1],\n"
            "  \"losses\": [\n"
            "    {\"robot\": 3, \"step\": 40, \"t_s\": 2, \"rejoined\": true, \"rejoined_step\": 61, "
            "\"rejoined_t_s\": 3.0499999999999998},\n"
            "    {\"robot\": 1, \"step\": 100, \"t_s\": 5, \"rejoined\": false}\n"
            "  ],\n"
            "  \"left_arena\": [1, 4],\n"
            "  \"controller\": \"erc\",\n"
            "  \"scenario\": \"paper-pentagon\",\n"
            "  \"seed\": 18446744073709551615,\n"
            "  \"clock\": \"lockstep\",\n"
            "  \"update\": \"sequential\",\n"
            "  \"wall_time_s\": null,\n"
            "  \"startup_wall_s\": 0.25\n"
            "}\n");
  RunSummary empty;
  const std::string text = to_json(empty);
  EXPECT_NE(text.find("  \"collisions\": [],\n  \"lost_robots\": [],\n  \"losses\": [],\n  \"left_arena\": [],\n"),
            std::string::npos)
      << text;
}

TEST(RunRecord, SummaryRoundTrip) {
  const RunSummary s = sample_summary();
  const RunSummary back = from_json(to_json(s));
  EXPECT_EQ(back.outcome, s.outcome);
  EXPECT_EQ(back.reason, s.reason);
  EXPECT_EQ(back.steps, s.steps);
  EXPECT_EQ(back.travel_time_s, s.travel_time_s);  // 17 digits read back to the same double
  EXPECT_EQ(back.order_polarization, s.order_polarization);
  EXPECT_EQ(back.order_pairwise, s.order_pairwise);
  EXPECT_EQ(back.mean_speed_paper, s.mean_speed_paper);
  EXPECT_EQ(back.mean_speed, s.mean_speed);
  EXPECT_EQ(back.energy_paper, s.energy_paper);
  EXPECT_EQ(back.min_robot_distance_m, s.min_robot_distance_m);
  // Non-finite values are written null and come back NaN.
  EXPECT_TRUE(std::isnan(back.min_obstacle_clearance_m));
  EXPECT_TRUE(std::isnan(back.wall_time_s));
  EXPECT_EQ(back.startup_wall_s, 0.25);
  ASSERT_EQ(back.collisions.size(), 2u);
  EXPECT_EQ(back.collisions[0].kind, CollisionKind::kRobotObstacle);
  EXPECT_EQ(back.collisions[0].robot, 2);
  EXPECT_EQ(back.collisions[0].other, 1);
  EXPECT_EQ(back.collisions[0].other_name, "wall");
  EXPECT_EQ(back.collisions[0].step, 123);
  EXPECT_EQ(back.collisions[0].t_s, 6.15);
  EXPECT_EQ(back.collisions[0].distance_m, 0.29);
  EXPECT_EQ(back.collisions[1].kind, CollisionKind::kRobotRobot);
  EXPECT_EQ(back.collisions[1].robot, 0);
  EXPECT_EQ(back.collisions[1].other, 4);
  EXPECT_EQ(back.lost_robots, std::vector<int>({3, 1}));
  ASSERT_EQ(back.losses.size(), 2u);
  EXPECT_EQ(back.losses[0].robot, 3);
  EXPECT_EQ(back.losses[0].step, 40);
  EXPECT_EQ(back.losses[0].t_s, 2.0);
  EXPECT_TRUE(back.losses[0].rejoined);
  EXPECT_EQ(back.losses[0].rejoined_step, 61);
  EXPECT_EQ(back.losses[0].rejoined_t_s, 3.05);
  EXPECT_EQ(back.losses[1].robot, 1);
  EXPECT_EQ(back.losses[1].step, 100);
  EXPECT_EQ(back.losses[1].t_s, 5.0);
  EXPECT_FALSE(back.losses[1].rejoined);
  EXPECT_EQ(back.left_arena, std::vector<int>({1, 4}));
  EXPECT_EQ(back.controller, "erc");
  EXPECT_EQ(back.scenario, "paper-pentagon");
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.clock, "lockstep");
  EXPECT_EQ(back.update, "sequential");
  // What is read writes the same text again.
  EXPECT_EQ(to_json(back), to_json(s));
}

TEST(RunRecord, FaultEventsAndLinksRoundTripAndAreLeftOutWhenEmpty) {
  RunSummary s = sample_summary();
  s.faults = {{0.0, "link rule 0 starts: * -> * loss 0.2"}, {10.5, "partition 0 starts: [0, 1] | [2, world]"}};
  faults::LinkCounts c;
  c.sent = 100;
  c.delivered = 79;
  c.dropped = 21;
  c.delayed = 79;
  c.duplicated = 3;
  c.partitioned = 5;
  s.links = {{faults::kWorld, 2, c}, {0, 1, c}};
  const std::string text = to_json(s);
  EXPECT_NE(text.find("{\"from\": \"world\", \"to\": 2, \"sent\": 100, \"delivered\": 79, \"dropped\": 21, "
                      "\"delayed\": 79, \"duplicated\": 3, \"partitioned\": 5}"),
            std::string::npos)
      << text;
  const RunSummary back = from_json(text);
  ASSERT_EQ(back.faults.size(), 2u);
  EXPECT_EQ(back.faults[1].t_s, 10.5);
  EXPECT_EQ(back.faults[1].what, s.faults[1].what);
  ASSERT_EQ(back.links.size(), 2u);
  EXPECT_EQ(back.links[0].from, faults::kWorld);
  EXPECT_EQ(back.links[1].to, 1);
  EXPECT_EQ(back.links[1].counts.duplicated, 3u);
  EXPECT_EQ(back.links[1].counts.partitioned, 5u);
  EXPECT_EQ(to_json(back), text);
  // Without faults neither key is written (the summary of an unfaulted run is what it was).
  const std::string plain = to_json(sample_summary());
  EXPECT_EQ(plain.find("\"faults\""), std::string::npos);
  EXPECT_EQ(plain.find("\"links\""), std::string::npos);
  EXPECT_TRUE(from_json(plain).links.empty());
}

TEST(RunRecord, RefusedSamplesRoundTripAndAreLeftOutWhenNone) {
  RunSummary s = sample_summary();
  s.rejected = {{faults::kWorld, "participant 01.0f.00.00.00.00.00.00.07.00.00.00", "wrong_sender", 500},
                {3, "robot 4", "future_step", 2}};
  const std::string text = to_json(s);
  EXPECT_NE(text.find("{\"receiver\": 3, \"sender\": \"robot 4\", \"reason\": \"future_step\", \"count\": 2}"),
            std::string::npos)
      << text;
  const RunSummary back = from_json(text);
  EXPECT_EQ(back.rejected, s.rejected);
  EXPECT_EQ(to_json(back), text);
  EXPECT_NE(format_result_table(s).find("refused samples              502 (future_step 2, wrong_sender 500)"),
            std::string::npos)
      << format_result_table(s);
  EXPECT_EQ(to_json(sample_summary()).find("\"rejected\""), std::string::npos);
  EXPECT_EQ(format_result_table(sample_summary()).find("refused"), std::string::npos);
}

TEST(RunRecord, BadLinkEndpointNamesTheField) {
  RunSummary s = sample_summary();
  s.links = {{0, 1, {}}};
  std::string text = to_json(s);
  text.replace(text.find("\"from\": 0"), 9, "\"from\": \"moon\"");
  try {
    from_json(text, "run/summary.json");
    ADD_FAILURE() << "read";
  } catch (const SummaryError& e) {
    EXPECT_EQ(std::string(e.what()), "run/summary.json: links[0].from: expected a robot id or \"world\", found \"moon\"");
  }
}

std::string error_of(const std::string& text) {
  try {
    from_json(text, "run/summary.json");
  } catch (const SummaryError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RunRecord, MalformedSummaryNamesFileAndField) {
  const std::string good = to_json(sample_summary());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_EQ(error_of(with("\"steps\": 123", "\"steps\": 12.5")),
            "run/summary.json: steps: expected an integer, found 12.5");
  EXPECT_EQ(error_of(with("\"outcome\": \"collision\"", "\"outcome\": \"crash\"")),
            "run/summary.json: outcome: expected one of running, success, collision, timeout, "
            "agent_lost, interrupted, found \"crash\"");
  EXPECT_EQ(error_of(with("  \"left_arena\": [1, 4],\n", "")),
            "run/summary.json: left_arena: expected a list of robot ids, found nothing");
  EXPECT_EQ(error_of(with("\"energy_paper\": 1234.5", "\"energy_paper\": \"high\"")),
            "run/summary.json: energy_paper: expected a number or null, found \"high\"");
  EXPECT_EQ(error_of(with("\"robots\": [0, 4]", "\"robots\": [0]")),
            "run/summary.json: collisions[1].robots: expected two robot ids, found [0]");
  EXPECT_EQ(error_of(with("\"left_arena\": [1, 4]", "\"left_arena\": [1, \"x\"]")),
            "run/summary.json: left_arena[1]: expected an integer, found \"x\"");
  EXPECT_EQ(error_of(with("\"rejoined\": false", "\"rejoined\": 0")),
            "run/summary.json: losses[1].rejoined: expected true or false, found 0");
  // A loss that ended says when.
  EXPECT_EQ(error_of(with(", \"rejoined_step\": 61", "")),
            "run/summary.json: losses[0].rejoined_step: expected an integer, found nothing");
  EXPECT_EQ(error_of(with("  \"losses\": [\n", "  \"losses\": 3, \"x\": [\n")),
            "run/summary.json: losses: expected a list of losses, found 3");
  EXPECT_EQ(error_of("[1, 2]"), "run/summary.json: (top): expected a JSON object, found [1,2]");
  // Cut off in the middle (a summary half written): not JSON, with the line where it ends.
  EXPECT_EQ(error_of("{\n  \"outcome\": \"success\",\n  \"steps\": "),
            "run/summary.json:3: expected JSON, found syntax error while parsing value - unexpected "
            "end of input; expected '[', '{', or a literal");
  EXPECT_EQ(error_of(""),
            "run/summary.json:1: expected JSON, found syntax error while parsing value - unexpected "
            "end of input; expected '[', '{', or a literal");
}

TEST(RunRecord, ReadSummaryFile) {
  const std::string dir = ::testing::TempDir() + "/run_record_read";
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/summary.json", to_json(sample_summary()));
  EXPECT_EQ(read_summary(dir + "/summary.json").steps, 123);
  try {
    read_summary(dir + "/missing.json");
    FAIL() << "no error for a missing file";
  } catch (const SummaryError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/missing.json: cannot read: No such file or directory");
  }
}

TEST(RunRecorder, WritesEveryFileOfARun) {
  const std::string dir = ::testing::TempDir() + "/run_record_recorder/run";
  std::filesystem::remove_all(dir);
  {
    RunRecorder rec(dir, "name: x\n");
    StepRow row;
    row.robot = 0;
    StepMetrics m;
    m.min_robot_distance_m = 1.5;
    rec.add({row}, m);
    row.step = m.step = 1;
    rec.add({row}, m);
    rec.finish(sample_summary());
  }
  EXPECT_EQ(read_text(dir + "/scenario.yaml"), "name: x\n");
  std::ostringstream steps, metrics;
  write_csv_header(steps);
  write_metrics_header(metrics);
  StepRow row;
  StepMetrics m;
  m.min_robot_distance_m = 1.5;
  for (int k = 0; k < 2; ++k) {
    row.step = m.step = k;
    write_csv_row(steps, row);
    write_metrics_row(metrics, m);
  }
  EXPECT_EQ(read_text(dir + "/steps.csv"), steps.str());
  EXPECT_EQ(read_text(dir + "/metrics.csv"), metrics.str());
  EXPECT_EQ(read_text(dir + "/summary.json"), to_json(sample_summary()));
}

}  // namespace
// A file that cannot be written names itself and why, and leaves no temporary file behind.
TEST(RunRecorder, WriteFailuresNameTheFileAndLeaveNoTemporaryFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "erc-record-failure-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "summary.json.tmp");  // the temporary file cannot be made
  try {
    write_file_atomically((dir / "summary.json").string(), "{}");
    FAIL() << "no error";
  } catch (const RecordError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "summary.json").string() + ": cannot write: Is a directory");
  }
  std::filesystem::remove_all(dir / "summary.json.tmp");
  std::ofstream(dir / "a-file") << "x";
  EXPECT_THROW(RunRecorder((dir / "a-file" / "run").string(), "name: x\n"), RecordError);
  std::filesystem::remove_all(dir);
}

}  // namespace erc
