#include "tools/research/experiment/experiment.h"

#include "tests/unit/shipped_sources.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace erc::experiment {
namespace {

TEST(Wilson, KnownIntervals) {
  const Interval all = wilson95(10, 10);
  EXPECT_NEAR(all.low, 0.7225, 1e-4);  // the textbook value for 10/10
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  const Interval half = wilson95(50, 100);
  EXPECT_NEAR(half.low, 0.4038, 1e-4);
  EXPECT_NEAR(half.high, 0.5962, 1e-4);
  const Interval none = wilson95(0, 20);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.1611, 1e-4);
}

TEST(PerturbedStarts, JitterStaysInTheBoxAndDependsOnlyOnTheSeed) {
  const std::vector<Vec3> nominal = {Vec3(0, 0, 0), Vec3(5, 5, 1)};
  StartPerturbation p;
  p.kind = StartPerturbation::Kind::kJitter;
  p.jitter_m = 0.3;
  const auto a = perturbed_starts(nominal, p, 42), b = perturbed_starts(nominal, p, 42);
  const auto c = perturbed_starts(nominal, p, 43);
  EXPECT_EQ(a, b);
  // Robots 0.4 m apart with 0.3 m of jitter: draws in contact (< 0.6 m) are drawn again.
  StartPerturbation close = p;
  close.contact_m = 0.6;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const auto s = perturbed_starts({Vec3(0, 0, 0), Vec3(0.4, 0, 0), Vec3(0, 0.4, 0)}, close, seed);
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((s[i] - s[j]).norm(), 0.6);
    }
  }
  EXPECT_NE(a, c);
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    EXPECT_LE(std::abs(a[i].x() - nominal[i].x()), 0.3);
    EXPECT_LE(std::abs(a[i].y() - nominal[i].y()), 0.3);
    EXPECT_EQ(a[i].z(), nominal[i].z());
  }
}

TEST(PerturbedStarts, RandomStartsKeepTheirSeparation) {
  const std::vector<Vec3> nominal(5, Vec3::Zero());
  StartPerturbation p;
  p.kind = StartPerturbation::Kind::kRandom;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto s = perturbed_starts(nominal, p, seed);
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_GE(s[i].x(), -19.5);
      EXPECT_LE(s[i].x(), -16.5);
      EXPECT_GE(s[i].y(), 0.8);
      EXPECT_LE(s[i].y(), 5.7);
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((s[i] - s[j]).norm(), 1.0);
    }
  }
  p.min_separation_m = 10.0;  // cannot fit 5 robots
  EXPECT_THROW(perturbed_starts(nominal, p, 1), std::runtime_error);
}

TrialResult result(const std::string& controller, Outcome o, double travel, CollisionKind kind = CollisionKind::kRobotRobot) {
  TrialResult r;
  r.trial.scenario_name = "s";
  r.trial.controller = controller;
  r.trial.preset = "paper";
  r.ok = true;
  r.summary.outcome = o;
  r.summary.travel_time_s = travel;
  r.summary.order_polarization = 0.9;
  if (o == Outcome::kCollision) r.summary.collisions.push_back({0, 0, kind, 0, 1, "", 0.5});
  return r;
}

TEST(Aggregate, CountsOutcomesAndAveragesSuccessesOnly) {
  const std::vector<TrialResult> rs = {
      result("erc", Outcome::kSuccess, 30), result("erc", Outcome::kSuccess, 40),
      result("erc", Outcome::kCollision, 10, CollisionKind::kRobotObstacle), result("erc", Outcome::kTimeout, 60),
      result("apf", Outcome::kCollision, 5)};
  std::vector<TrialResult> with_bypass = rs;
  with_bypass[1].summary.left_arena = {2, 3};
  const std::vector<GroupStats> g = aggregate(with_bypass);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].successes_outside_arena, 1);
  EXPECT_EQ(g[0].controller, "erc");
  EXPECT_EQ(g[0].trials, 4);
  EXPECT_EQ(g[0].successes, 2);
  EXPECT_EQ(g[0].collisions, 1);
  EXPECT_EQ(g[0].obstacle_collisions, 1);
  EXPECT_EQ(g[0].timeouts, 1);
  EXPECT_DOUBLE_EQ(g[0].metrics.at("travel_time").first, 35.0);
  EXPECT_NEAR(g[0].metrics.at("travel_time").second, std::sqrt(50.0), 1e-12);
  EXPECT_EQ(g[1].successes, 0);
  EXPECT_TRUE(std::isnan(g[1].metrics.at("travel_time").first));
  const std::string csv = table_csv(g);
  EXPECT_NE(csv.find("s,erc,paper,4,2,1,0,1,1,0,0,0.5000,"), std::string::npos) << csv;
  Plan plan;
  plan.trials = 4;
  const std::string md = table_md(g, plan);
  EXPECT_NE(md.find("| s | erc | paper | 2/4 ("), std::string::npos) << md;
  EXPECT_NE(md.find("35.00 ± 7.07"), std::string::npos) << md;
  EXPECT_NE(md.find("1 robot-obstacle, 1 timeout | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("4 trials per row, fixed starts, seed 1."), std::string::npos) << md;
  plan.set = {"map.arena.walls=true"};
  EXPECT_NE(table_md(g, plan).find("fixed starts, with map.arena.walls=true, seed 1."), std::string::npos);
  EXPECT_NE(csv.find(",1\n"), std::string::npos) << csv;  // successes_outside_arena, last column
}

TEST(ReadSummary, RoundTripsWhatTheWorldWrites) {
  RunSummary s;
  s.outcome = Outcome::kCollision;
  s.steps = 123;
  s.travel_time_s = 6.15;
  s.energy_paper = 1234.5;
  s.collisions.push_back({6.15, 123, CollisionKind::kRobotObstacle, 2, 1, "wall", 0.29});
  s.left_arena = {1, 4};
  const std::string path = ::testing::TempDir() + "/summary.json";
  write_file_atomically(path, to_json(s));
  const auto back = read_summary_json(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->outcome, Outcome::kCollision);
  EXPECT_EQ(back->steps, 123);
  EXPECT_DOUBLE_EQ(back->travel_time_s, 6.15);
  EXPECT_DOUBLE_EQ(back->energy_paper, 1234.5);
  ASSERT_EQ(back->collisions.size(), 1u);
  EXPECT_EQ(back->collisions[0].kind, CollisionKind::kRobotObstacle);
  EXPECT_EQ(back->left_arena, std::vector<int>({1, 4}));
  EXPECT_FALSE(read_summary_json(path + ".missing").has_value());
  // A summary from before the arena was recorded is not taken over: its trial runs again.
  std::string old = to_json(s);
  old.erase(old.find("  \"left_arena\""), old.find("\n", old.find("\"left_arena\"")) + 1 - old.find("  \"left_arena\""));
  write_file_atomically(path, old);
  EXPECT_FALSE(read_summary_json(path).has_value());
}

// The shipped `safe` preset, applied to the paper's scenarios, is what the shipped safe-*.yaml
// files say: a user running either gets the same controller.
TEST(ShippedPresets, SafePresetOnThePaperScenariosEqualsTheSafeScenarioFiles) {
  const std::string top = ERC_SOURCE_DIR;
  const auto presets = load_presets(top + "/deploy/presets.yaml");
  ASSERT_TRUE(presets.count("safe"));
  for (const char* shape : {"pentagon", "vshape"}) {
    SCOPED_TRACE(shape);
    const std::string dir = top + "/deploy/scenarios/";
    Scenario from_preset =
        load_scenario(dir + "paper-" + shape + ".yaml", presets.at("safe").set, test::shipped_sources());
    Scenario from_file = load_scenario(dir + "safe-" + shape + ".yaml", {}, test::shipped_sources());
    from_preset.name = from_file.name;
    EXPECT_EQ(to_yaml(from_preset), to_yaml(from_file));
  }
}

// Each ablation differs from `safe` by exactly the addition it names (and safe-at-1mps by v_ref).
TEST(ShippedPresets, AblationsRemoveOneThingEach) {
  const auto presets = load_presets(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml");
  const std::string paper = std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/paper-pentagon.yaml";
  const Scenario safe = load_scenario(paper, presets.at("safe").set, test::shipped_sources());
  const auto with = [&](const char* name) {
    return load_scenario(paper, presets.at(name).set, test::shipped_sources());
  };
  const auto expect_only = [&](Scenario ablated, const std::string& what, auto restore) {
    SCOPED_TRACE(what);
    EXPECT_NE(to_yaml(ablated), to_yaml(safe));
    restore(ablated);
    EXPECT_EQ(to_yaml(ablated), to_yaml(safe));
  };
  EXPECT_TRUE(safe.detect_robots);
  for (const char* name : {"safe-no-speed-cap", "safe-no-approach-only", "safe-no-brake-alert", "safe-no-sensed-robots",
                           "safe-at-1mps", "safe-slots", "safe-no-remember-peers", "safe-no-extrapolation"}) {
    EXPECT_TRUE(with(name).detect_robots) << name;  // every safe preset senses robots
  }
  // The built-in parameter an ablation leaves at its default, set back.
  const auto set_back = [](bool agent::BuiltinParams::*member, bool value) {
    return [member, value](Scenario& s) { agent::mutable_builtin_params(s).*member = value; };
  };
  expect_only(with("safe-no-speed-cap"), "speed cap", set_back(&agent::BuiltinParams::speed_cap, true));
  expect_only(with("safe-no-approach-only"), "approach only",
              set_back(&agent::BuiltinParams::peer_velocity_approach_only, true));
  expect_only(with("safe-no-brake-alert"), "brake alert", set_back(&agent::BuiltinParams::brake_aware_alert, true));
  expect_only(with("safe-no-sensed-robots"), "sensed robots", set_back(&agent::BuiltinParams::avoid_sensed_robots, true));
  expect_only(with("safe-at-1mps"), "v_ref", [](Scenario& s) { s.controller.v_ref_mps = 1.3; });
  expect_only(with("safe-slots"), "slots", set_back(&agent::BuiltinParams::slot_assignment, false));
  expect_only(with("safe-no-remember-peers"), "remember peers", set_back(&agent::BuiltinParams::remember_peers, true));
  expect_only(with("safe-no-extrapolation"), "extrapolation", set_back(&agent::BuiltinParams::extrapolate_peers, true));
}

// ---------------------------------------------------------------------------------------------
// Plan files: the same located reader and one-line errors as scenarios (presets: presets_test)

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // Each case's file, loaded with `load`, fails with "FILE:" + its message.
  template <class Case, class F>
  void expect_errors(const std::vector<Case>& cases, F load) const {
    for (const Case& c : cases) {
      SCOPED_TRACE(c.name);
      const std::string path = write(std::string(c.name) + ".yaml", c.text);
      std::string error;
      try {
        load(path);
      } catch (const ScenarioError& e) {
        error = e.what();
      }
      EXPECT_EQ(error, path + ":" + c.message);
    }
  }
  const std::filesystem::path dir_ =
      std::filesystem::temp_directory_path() / ("erc-input-test-" + std::to_string(::getpid()));
};

struct FileCase {
  const char* name;
  std::string text;
  std::string message;  // after "FILE:"
};

TEST_F(InputFiles, PlanErrorsNameFileLineAndKey) {
  const std::string keys = "scenarios, controllers, presets, trials, seed, start, set";
  const std::vector<FileCase> cases = {
      {"unknown_key", "scenarios: [a.yaml]\ntrial: 3\n", "2: trial: expected one of " + keys + ", found trial"},
      {"no_scenarios", "trials: 3\n", "1: scenarios: expected a list of scenario files, found nothing"},
      {"scenarios_mapping", "scenarios: {a: 1}\n", "1: scenarios: expected a list of scenario files, found a mapping {a: 1}"},
      {"trials_zero", "scenarios: [a.yaml]\ntrials: 0\n", "2: trials: expected a trial count from 1 to 1000000, found 0"},
      {"trials_fraction", "scenarios: [a.yaml]\ntrials: 2.5\n",
       "2: trials: expected a trial count from 1 to 1000000, found 2.5"},
      {"seed_negative", "scenarios: [a.yaml]\nseed: -1\n", "2: seed: expected a non-negative integer, found -1"},
      {"jitter_zero", "scenarios: [a.yaml]\nstart:\n  jitter_m: 0\n", "3: start.jitter_m: expected a number > 0, found 0"},
      {"start_unknown", "scenarios: [a.yaml]\nstart: {jitter: 1}\n",
       "2: start.jitter: expected one of jitter_m, random, found jitter"},
      {"start_both", "scenarios: [a.yaml]\nstart:\n  jitter_m: 0.3\n  random: {}\n",
       "4: start.random: expected start.jitter_m or start.random, found both"},
      {"random_reversed", "scenarios: [a.yaml]\nstart:\n  random:\n    x: [2, 1]\n",
       "4: start.random.x: expected [min, max] with min < max, found [2, 1]"},
      {"random_unknown", "scenarios: [a.yaml]\nstart: {random: {z: [0, 1]}}\n",
       "2: start.random.z: expected one of x, y, min_separation_m, found z"},
      {"controllers_nested", "scenarios: [a.yaml]\ncontrollers: [erc, [apf]]\n",
       "2: controllers[1]: expected a controller name, found a sequence [apf]"},
      {"syntax", "scenarios: [a.yaml\n", "2: yaml: expected valid YAML, found a syntax error (end of sequence flow not found, column 1)"},
  };
  expect_errors(cases, [](const std::string& path) { load_plan(path); });
  const Plan plan = load_plan(write("ok.yaml",
                                    "scenarios: a.yaml\ncontrollers: [erc, apf]\ntrials: 4\nseed: 9\n"
                                    "start: {random: {x: [0, 1], min_separation_m: 0.5}}\nset: [run.update=sequential]\n"));
  EXPECT_EQ(plan.scenarios, std::vector<std::string>{(dir_ / "a.yaml").string()});
  EXPECT_EQ(plan.controllers, (std::vector<std::string>{"erc", "apf"}));
  EXPECT_EQ(plan.trials, 4);
  EXPECT_EQ(plan.seed, 9u);
  EXPECT_EQ(plan.start.kind, StartPerturbation::Kind::kRandom);
  EXPECT_EQ(plan.start.x_max, 1.0);
  EXPECT_EQ(plan.start.y_max, 5.7);
  EXPECT_EQ(plan.start.min_separation_m, 0.5);
  EXPECT_EQ(plan.set, Overrides{"run.update=sequential"});
}

}  // namespace
}  // namespace erc::experiment

namespace erc::experiment {
namespace {

TEST(Sweep, ParsesValuesKeepingBracketsWhole) {
  const Sweep s = parse_sweep("faults.partitions[0].groups=[[0, 1], [2]],[[0], [1, 2]]");
  EXPECT_EQ(s.key, "faults.partitions[0].groups");
  EXPECT_EQ(s.values, (std::vector<std::string>{"[[0, 1], [2]]", "[[0], [1, 2]]"}));
  EXPECT_EQ(parse_sweep("a.b=1,2,3").values.size(), 3u);
  EXPECT_THROW(parse_sweep("a.b"), ScenarioError);
  EXPECT_THROW(parse_sweep("=1,2"), ScenarioError);
  EXPECT_THROW(parse_sweep("a.b=1,,2"), ScenarioError);
}

TEST(Sweep, CellsAreEveryCombinationFirstSweepSlowest) {
  const std::vector<Overrides> cells = sweep_cells({{"x.loss", {"0", "0.2"}}, {"x.delay_ms", {"0", "100", "300"}}});
  ASSERT_EQ(cells.size(), 6u);
  EXPECT_EQ(cells[0], (Overrides{"x.loss=0", "x.delay_ms=0"}));
  EXPECT_EQ(cells[2], (Overrides{"x.loss=0", "x.delay_ms=300"}));
  EXPECT_EQ(cells[3], (Overrides{"x.loss=0.2", "x.delay_ms=0"}));
  EXPECT_EQ(sweep_cells({}).size(), 1u);
}

TEST(Sweep, EveryGroupRunsOncePerCellWithItsOwnRowAndFolder) {
  Plan plan;
  plan.scenarios = {std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/paper-pentagon.yaml"};
  plan.trials = 2;
  plan.sweeps = {parse_sweep("faults.network[0].loss=0,0.5")};
  const auto presets = load_presets(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml");
  const std::vector<Trial> trials = expand(plan, presets);
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_EQ(trials[2].cell, Overrides{"faults.network[0].loss=0.5"});
  EXPECT_EQ(trials[2].cell_label(), "loss=0.5");
  EXPECT_NE(trials[0].id(), trials[2].id());
  EXPECT_EQ(trials[0].seed, trials[2].seed);  // the same starts in every cell
  EXPECT_EQ(trial_scenario(plan, presets, trials[2]).faults.network.links.at(0).loss, 0.5);
  // Without sweeps, trial folders keep their names (an older experiment resumes).
  plan.sweeps.clear();
  EXPECT_EQ(expand(plan, presets)[0].id().find("__c"), std::string::npos);
}

TEST(PlanFlags, TheCommandLineOverThePlan) {
  Plan plan;
  plan.scenarios = {"a.yaml"};
  plan.controllers = {"erc"};
  plan.trials = 4;
  plan.seed = 9;
  plan.set = {"run.update=sequential"};
  // Nothing given: the plan as it is.
  const Plan same = with_flags(plan, {});
  EXPECT_EQ(same.scenarios, plan.scenarios);
  EXPECT_EQ(same.trials, 4);
  EXPECT_EQ(same.seed, 9u);
  EXPECT_EQ(same.start.kind, StartPerturbation::Kind::kNone);
  PlanFlags f;
  f.scenarios = {"b.yaml", "c.yaml"};
  f.presets = {"fast"};
  f.trials = 2;
  f.seed = 0;
  f.jitter_m = 0.25;
  f.set = {"controller.lambda=8"};
  f.sweeps = {"faults.network[0].loss=0,0.5"};
  const Plan p = with_flags(plan, f);
  EXPECT_EQ(p.scenarios, f.scenarios);
  EXPECT_EQ(p.controllers, plan.controllers);
  EXPECT_EQ(p.presets, f.presets);
  EXPECT_EQ(p.trials, 2);
  EXPECT_EQ(p.seed, 0u);
  EXPECT_EQ(p.start.kind, StartPerturbation::Kind::kJitter);
  EXPECT_EQ(p.start.jitter_m, 0.25);
  EXPECT_EQ(p.set, (Overrides{"run.update=sequential", "controller.lambda=8"}));
  ASSERT_EQ(p.sweeps.size(), 1u);
  EXPECT_EQ(p.sweeps[0].values, (std::vector<std::string>{"0", "0.5"}));
  f.random_starts = true;
  EXPECT_EQ(with_flags(plan, f).start.kind, StartPerturbation::Kind::kRandom);
  try {
    with_flags(Plan{}, {});
    FAIL() << "no throw";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "no scenario: give a plan file or --scenario FILE");
  }
}

TEST(Progress, BarCountsRateAndEta) {
  EXPECT_EQ(progress_line(0, 40, 0, 40, 5.0, true), "\r[..............................] 0/40 trials  0.0/min  ETA ?  ");
  // 10 of 40 in 60 s: 10/min, 30 left, 3 min to go; 2 taken over before.
  EXPECT_EQ(progress_line(10, 40, 2, 42, 60.0, false), "[#######.......................] 12/42 trials  10.0/min  ETA 3:00\n");
  EXPECT_EQ(progress_line(0, 0, 5, 5, 1.0, false), "[##############################] 5/5 trials  0.0/min  ETA ?\n");
  EXPECT_EQ(progress_end(42, 42, true), "\r[##############################] 42/42 trials\n");
  EXPECT_EQ(progress_end(3, 42, false), "[##############################] 3/42 trials\n");
}

}  // namespace
}  // namespace erc::experiment
