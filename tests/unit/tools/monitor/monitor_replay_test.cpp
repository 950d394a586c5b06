#include "tools/monitor/replay.h"
#include "tests/unit/shipped_sources.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace erc::monitor {
namespace {

std::string scenario_file(const std::string& name) { return std::string(ERC_SCENARIO_DIR) + "/" + name; }

// A message of the ReplayError `f` throws; "" when it throws none.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "";
}

const std::string kStepsHeaderLine = "robot,step,t,px,py,pz,vx,vy,vz,ux,uy,uz,mode,kappa,leader";
const std::string kStepsHeader = kStepsHeaderLine + "\n";

TEST(MonitorReplay, StepsCsvReadsBackWhatTheRecorderWrote) {
  std::ostringstream out;
  write_csv_header(out);
  StepRow a;
  a.robot = 3, a.step = 7, a.t_s = 0.35;
  a.p = Vec3(1.5, -2.25, 0), a.v = Vec3(0.1, 0.2, 0), a.u = Vec3(0.5, 0, 0);
  a.mode = Mode::kTailgating, a.kappa = 0.8, a.leader = 1;
  write_csv_row(out, a);
  StepRow b = a;
  b.braking = true, b.mode = Mode::kNone, b.kappa = 1.0, b.leader = -1;
  write_csv_row(out, b);
  std::istringstream in(out.str());
  const std::vector<StepRow> rows = read_steps_csv(in, "steps.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].robot, 3);
  EXPECT_EQ(rows[0].step, 7);
  EXPECT_EQ(rows[0].t_s, 0.35);
  EXPECT_EQ(rows[0].p, a.p);
  EXPECT_EQ(rows[0].v, a.v);
  EXPECT_EQ(rows[0].mode, Mode::kTailgating);
  EXPECT_EQ(rows[0].kappa, 0.8);
  EXPECT_EQ(rows[0].leader, 1);
  EXPECT_FALSE(rows[0].braking);
  EXPECT_TRUE(rows[1].braking);
}

TEST(MonitorReplay, BadStepsCsvNamesFileLineExpectedAndFound) {
  const auto read = [](const std::string& text) {
    return error_of([&] {
      std::istringstream in(text);
      read_steps_csv(in, "run/steps.csv");
    });
  };
  const std::string row = "0,0,0,1,2,0,0,0,0,0,0,0,formation,1,-1\n";
  EXPECT_EQ(read(""), "run/steps.csv:1: expected the header \"" + kStepsHeaderLine +
                          "\", found an empty file");
  EXPECT_EQ(read("robot,step\n" + row),
            "run/steps.csv:1: expected the header \"" + kStepsHeaderLine +
                "\", found \"robot,step\"");
  EXPECT_EQ(read(kStepsHeader), "run/steps.csv: expected rows after the header, found none");
  EXPECT_EQ(read(kStepsHeader + row + "0,1,0.05,x,2,0,0,0,0,0,0,0,formation,1,-1\n"),
            "run/steps.csv:3: px: expected a number, found \"x\"");
  EXPECT_EQ(read(kStepsHeader + row + "0,1,0.05,1,2,0,0,0,0,0,0,0,formation,1\n"),
            "run/steps.csv:3: expected 15 columns, found 14");
  EXPECT_EQ(read(kStepsHeader + row + "0,1,0.05,1,2,0,0,0,0,0,0,0,flying,1,-1\n"),
            "run/steps.csv:3: mode: expected formation, tailgating, none or braking, found \"flying\"");
  EXPECT_EQ(read(kStepsHeader + row + "0,1.5,0.05,1,2,0,0,0,0,0,0,0,formation,1,-1\n"),
            "run/steps.csv:3: step: expected an integer, found \"1.5\"");
}

TEST(MonitorReplay, FaultsCsvWithQuotedDescriptions) {
  std::istringstream in("t_s,what\n0,link rule 0 starts: * -> * loss 0.2\n12.5,\"partition 0 starts: [0, 1] | [2]\"\n");
  const std::vector<faults::FaultEvent> events = read_faults_csv(in, "faults.csv");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].t_s, 12.5);
  EXPECT_EQ(events[1].what, "partition 0 starts: [0, 1] | [2]");
  std::istringstream bad("t_s,what\n1,\"unterminated\n");
  EXPECT_EQ(error_of([&] { read_faults_csv(bad, "faults.csv"); }),
            "faults.csv:2: expected a closing quote, found the end of the line");
}

class MonitorRecordedRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() /
            ("erc-monitor-replay-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::remove_all(dir_);
    scenario_ = load_scenario(scenario_file("safe-pentagon.yaml"), {}, test::shipped_sources());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Three steps of five robots; robot 2 braked at step 2 (its agent silent); a collision at
  // step 1; a fault event with a comma.
  void record() {
    RunRecorder rec(dir_, to_yaml(scenario_));
    for (std::int64_t k = 0; k <= 2; ++k) {
      std::vector<StepRow> rows;
      for (const RobotSpec& r : scenario_.robots) {
        StepRow row;
        row.robot = r.id, row.step = k, row.t_s = k * scenario_.step_s;
        row.p = Vec3(r.id, k, 0), row.v = Vec3(1, 0, 0);
        row.braking = k == 2 && r.id == 2;
        rows.push_back(row);
      }
      StepMetrics m;
      m.step = k, m.t_s = k * scenario_.step_s;
      m.order_polarization = 0.5 + 0.25 * k;
      m.min_robot_distance_m = 2.0 - 0.5 * k;
      m.min_obstacle_clearance_m = 3.0;
      rec.add(rows, m);
    }
    RunSummary s;
    s.outcome = Outcome::kCollision;
    s.scenario = "safe-pentagon";
    s.clock = "lockstep";
    s.steps = 2;
    s.collisions.push_back({0.05, 1, CollisionKind::kRobotRobot, 0, 1, "", 0.5});
    s.faults.push_back({0.0, "partition 0 starts: [0, 1] | [2, 3, 4]"});
    s.faults.push_back({0.1, "partition 0 heals"});
    LinkSummary l;
    l.from = 1, l.to = 0;
    l.counts.sent = 10, l.counts.delivered = 6, l.counts.dropped = 4;
    s.links.push_back(l);
    rec.finish(s);
  }

  std::string dir_;
  Scenario scenario_;
};

TEST_F(MonitorRecordedRun, ReadsTheRunAsSamplesPerStep) {
  record();
  const Recording rec = read_recording(dir_);
  EXPECT_EQ(rec.scenario.robot_count(), 5);
  ASSERT_EQ(rec.steps.size(), 3u);
  EXPECT_EQ(rec.steps[0].states.size(), 5u);
  EXPECT_EQ(rec.steps[2].states.size(), 4u);  // the braked robot sent nothing
  for (const StateSample& s : rec.steps[2].states) EXPECT_NE(s.id, 2);
  EXPECT_EQ(rec.steps[1].states[3].seq, 2u);
  EXPECT_EQ(rec.steps[1].states[3].position, Vec3(3, 1, 0));
  const StatusSample& mid = rec.steps[1].status;
  EXPECT_EQ(mid.phase, Phase::kRunning);
  EXPECT_EQ(mid.sim_time_s, scenario_.step_s);
  EXPECT_EQ(mid.scenario, "safe-pentagon");
  EXPECT_EQ(mid.collisions.size(), 1u);
  EXPECT_EQ(rec.steps[0].status.collisions.size(), 0u);
  EXPECT_EQ(mid.run_min_robot_distance_m, 1.5);
  EXPECT_EQ(mid.run_order_polarization, 0.75);  // steps k >= 1, as the summary
  const StatusSample& last = rec.steps[2].status;
  EXPECT_EQ(last.phase, Phase::kEnded);
  EXPECT_EQ(last.outcome, Outcome::kCollision);
  EXPECT_EQ(last.run_min_robot_distance_m, 1.0);
  EXPECT_EQ(last.run_order_polarization, 0.875);
  ASSERT_EQ(rec.fault_events.size(), 2u);
  EXPECT_EQ(rec.fault_events[0].what, "partition 0 starts: [0, 1] | [2, 3, 4]");
  EXPECT_TRUE(rec.steps[1].link_reports.empty());
  ASSERT_EQ(rec.steps[2].link_reports.size(), 1u);
  EXPECT_EQ(rec.steps[2].link_reports[0].receiver, 0);
  ASSERT_EQ(rec.steps[2].link_reports[0].links.size(), 1u);
  EXPECT_EQ(rec.steps[2].link_reports[0].links[0].counts.dropped, 4u);
}

TEST_F(MonitorRecordedRun, FedToTheModelGivesTheEventsAndOutcome) {
  record();
  const Recording rec = read_recording(dir_);
  MonitorConfig c;
  for (const RobotSpec& r : rec.scenario.robots) c.expected_ids.push_back(r.id);
  c.fault_events = rec.fault_events;
  MonitorModel m(c);
  for (const ReplayStep& step : rec.steps) {
    m.tick(step.t_s);
    m.on_status(step.status, step.t_s);
    for (const StateSample& s : step.states) m.on_state(s, step.t_s);
  }
  EXPECT_TRUE(m.ended());
  const Snapshot s = m.snapshot(rec.steps.back().t_s);
  std::vector<std::string> faults;
  for (const Event& e : s.events) {
    if (e.text.rfind("partition", 0) == 0) faults.push_back(e.text);
  }
  EXPECT_EQ(faults, (std::vector<std::string>{"partition 0 starts: [0, 1] | [2, 3, 4]", "partition 0 heals"}));
  EXPECT_TRUE(std::any_of(s.events.begin(), s.events.end(),
                          [](const Event& e) { return e.text == "end of run: collision" && e.sim_s == 0.1; }));
  EXPECT_EQ(s.collisions, 1);
}

TEST_F(MonitorRecordedRun, ACursorFeedsTheStepsItsPositionReached) {
  record();
  const Recording rec = read_recording(dir_);
  MonitorModel m{MonitorConfig{}};
  ReplayCursor cursor(rec, 2.0);
  const double step_s = scenario_.step_s;
  EXPECT_EQ(cursor.advance(0.0, false, m), rec.steps[0].t_s);  // the first step at once
  EXPECT_TRUE(m.has_data());
  EXPECT_EQ(cursor.advance(step_s, true, m), rec.steps[0].t_s);  // paused: the position stays
  // Twice the recorded speed: 0.6 of a step's wall time moves 1.2 steps on.
  EXPECT_EQ(cursor.advance(0.6 * step_s, false, m), rec.steps[1].t_s);
  EXPECT_FALSE(m.ended());
  EXPECT_EQ(cursor.advance(0.6 * step_s, false, m), rec.steps[2].t_s);
  EXPECT_TRUE(m.ended());
  EXPECT_EQ(cursor.advance(10.0, false, m), rec.steps[2].t_s);  // past the end: the last step's time
}

TEST_F(MonitorRecordedRun, MissingOrBrokenFilesAreNamed) {
  EXPECT_EQ(error_of([&] { read_recording(dir_); }),
            dir_ + ": expected a run directory (written with --record), found nothing");
  record();
  std::filesystem::remove(dir_ + "/metrics.csv");
  EXPECT_EQ(error_of([&] { read_recording(dir_); }),
            dir_ + "/metrics.csv: expected a file of the recording, found none (or unreadable)");
  record();
  {
    std::ofstream metrics(dir_ + "/metrics.csv", std::ios::trunc);
    write_metrics_header(metrics);
    metrics << "0,0,0.5,0,2,-1,-1,3,-1,,0,0,0,null\n";
  }
  EXPECT_EQ(error_of([&] { read_recording(dir_); }),
            "metrics.csv: expected a row for step 1 (steps.csv has one), found none");
  record();
  {
    std::ofstream summary(dir_ + "/summary.json", std::ios::trunc);
    summary << "{\n  \"outcome\": \n";
  }
  const std::string e = error_of([&] { read_recording(dir_); });
  EXPECT_EQ(e.rfind(dir_ + "/summary.json:", 0), 0u) << e;
}

}  // namespace
}  // namespace erc::monitor
