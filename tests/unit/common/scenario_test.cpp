#include "common/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "common/formation.h"
#include "tests/unit/shipped_sources.h"

namespace erc {
namespace {

namespace fs = std::filesystem;

const std::string kScenarioDir = std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/";
const std::string kTopKeys =
    "preset, name, seed, robots, task, controller, sensing, limits, map, goal, time, run, faults";
// The controller's keys in the description's order: the list every unknown-key message gives.
std::string controller_keys() {
  std::string out;
  for (const ScenarioKey& k : scenario_keys(&test::builtin_catalog())) {
    if (k.path.starts_with("controller.")) out += (out.empty() ? "" : ", ") + k.path.substr(11);
  }
  return out;
}
const std::string kControllerKeys = controller_keys();
const std::string kNoRobots =
    "at least one robot (robots.starts, robots.list or robots.count), found none";
const std::string kConvex = "expected a convex polygon of at least 3 points, found ";

Scenario load(const std::string& text, const Overrides& overrides = {}) {
  return load_scenario_text(text, "test.yaml", overrides, test::shipped_sources());
}

// The ScenarioError message of loading `text`, or "" (and a test failure) if it loads.
std::string error_of(const std::string& text, const Overrides& overrides = {}) {
  try {
    load(text, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error:\n" << text;
  return "";
}

std::string error_of_file(const std::string& path) {
  try {
    load_scenario(path, {}, test::shipped_sources());
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded without error: " << path;
  return "";
}

void expect_vec(const Vec3& a, const Vec3& b, const std::string& what) {
  EXPECT_EQ(a.x(), b.x()) << what;
  EXPECT_EQ(a.y(), b.y()) << what;
  EXPECT_EQ(a.z(), b.z()) << what;
}

// Every key of the description, exact (source_path, where it came from, is not compared).
void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(scenario_differences(a, b), std::vector<std::string>{});
  EXPECT_TRUE(a == b);
}

double signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

// A directory of its own for the tests that need real files.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("erc-scenario-test-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------------------------
// Loading what is there

TEST(Scenario, MinimalFileGivesTheDefaults) {
  const Scenario s = load("robots:\n  starts: [[0, 0], [1, 2, 3]]\n");
  const Scenario defaults;
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.source_path, "test.yaml");
  EXPECT_EQ(s.seed, defaults.seed);
  EXPECT_EQ(s.radius_m, defaults.radius_m);
  ASSERT_EQ(s.robot_count(), 2);
  EXPECT_EQ(s.robots[0].id, 0);
  EXPECT_EQ(s.robots[1].id, 1);
  expect_vec(s.robots[0].start, Vec3(0, 0, 0), "2-d start");
  expect_vec(s.robots[1].start, Vec3(1, 2, 3), "3-d start");
  EXPECT_EQ(s.task.shape, TaskShape::kPolygon);
  ASSERT_EQ(s.task.offsets.size(), 2u);
  expect_vec(s.task.offsets[0], Vec3(1, 0, 0), "offset 0");
  EXPECT_NEAR(s.task.offsets[1].x(), -1.0, 1e-15);
  EXPECT_EQ(s.controller.name.text(), "erc");
  EXPECT_EQ(agent::builtin_params(s).lambda, agent::builtin_params(defaults).lambda);
  expect_vec(s.controller.u_ref, Vec3(1, 0, 0), "u_ref");
  EXPECT_EQ(s.sensing_range_m, defaults.sensing_range_m);
  EXPECT_EQ(s.map.x_min_m, -20.0);
  EXPECT_EQ(s.map.y_max_m, 6.5);
  EXPECT_TRUE(s.map.obstacles.empty());
  EXPECT_EQ(s.goal_x_m, defaults.goal_x_m);
  EXPECT_EQ(s.step_s, defaults.step_s);
  EXPECT_EQ(s.time_limit_s, defaults.time_limit_s);
  EXPECT_EQ(s.run.clock, ClockMode::kLockstep);
  EXPECT_EQ(s.run.update, UpdateOrder::kSimultaneous);
  EXPECT_EQ(s.steps_limit(), 1200);
}

TEST(Scenario, EmptySectionsMeanDefaults) {
  const Scenario s = load("robots: {count: 1}\ncontroller:\nrun: {}\nmap:\n  obstacles:\n");
  EXPECT_EQ(agent::builtin_params(s).lambda, 8.0);
  EXPECT_TRUE(s.map.obstacles.empty());
}

TEST(Scenario, NameDefaultsToTheFileNameWithoutExtension) {
  const std::string text = "robots: {count: 1}\n";
  EXPECT_EQ(load_scenario_text(text, "/some/dir/narrow-gap.yaml", {}, test::shipped_sources()).name, "narrow-gap");
  EXPECT_EQ(load_scenario_text(text, "other.yml", {}, test::shipped_sources()).name, "other");
  EXPECT_EQ(load_scenario_text(text, "plain", {}, test::shipped_sources()).name, "plain");
  EXPECT_EQ(load_scenario_text("name: given\n" + text, "x.yaml", {}, test::shipped_sources()).name, "given");
}

TEST(Scenario, CountAlonePlacesAColumnAtTheArenaEdge) {
  const Scenario s = load("map:\n  arena: {x: [-10, 10], y: [0, 8]}\nrobots:\n  count: 4\n");
  ASSERT_EQ(s.robot_count(), 4);
  const double ys[] = {1.0, 3.0, 5.0, 7.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.robots[i].id, i);
    expect_vec(s.robots[i].start, Vec3(-8.0, ys[i], 0.0), "robot " + std::to_string(i));
  }
}

TEST(Scenario, CountMayAccompanyStarts) {
  EXPECT_EQ(load("robots:\n  count: 2\n  starts: [[0, 0], [1, 1]]\n").robot_count(), 2);
}

TEST(Scenario, ListKeepsIdsAndOrder) {
  const Scenario s = load(
      "robots:\n  list:\n    - {id: 7, start: [1, 2]}\n    - {id: 0, start: [3, 4, 5]}\n"
      "    - {id: 3, start: [6, 7]}\n");
  ASSERT_EQ(s.robot_count(), 3);
  EXPECT_EQ(s.robots[0].id, 7);
  EXPECT_EQ(s.robots[1].id, 0);
  expect_vec(s.robots[1].start, Vec3(3, 4, 5), "id 0");
  EXPECT_EQ(s.index_of(7), 0);
  EXPECT_EQ(s.index_of(0), 1);
  EXPECT_EQ(s.index_of(3), 2);
  EXPECT_EQ(s.index_of(1), -1);
  EXPECT_EQ(s.index_of(-1), -1);
}

TEST(Scenario, TaskShapesResolveToOffsets) {
  const std::string robots = "robots: {count: 5}\n";
  const Scenario v = load(robots + "task: {shape: vshape, spacing_m: 2}\n");
  const std::vector<Vec3> vs = vshape_offsets(5, 2.0);
  ASSERT_EQ(v.task.offsets.size(), 5u);
  for (int i = 0; i < 5; ++i) expect_vec(v.task.offsets[i], vs[i], "vshape");

  const Scenario l = load(robots + "task: {shape: line, spacing_m: 1.5}\n");
  expect_vec(l.task.offsets[4], Vec3(-6, 0, 0), "line");

  const Scenario p = load(robots + "task: {shape: polygon, radius_m: 2}\n");
  const std::vector<Vec3> ps = polygon_offsets(5, 2.0);
  for (int i = 0; i < 5; ++i) expect_vec(p.task.offsets[i], ps[i], "polygon");

  const Scenario o = load(
      "robots: {count: 2}\ntask:\n  shape: offsets\n  offsets: [[1, 2], [3, 4, 5]]\n");
  expect_vec(o.task.offsets[0], Vec3(1, 2, 0), "offsets 0");
  expect_vec(o.task.offsets[1], Vec3(3, 4, 5), "offsets 1");
}

TEST(Scenario, UrefIsNormalised) {
  const Scenario s = load("robots: {count: 1}\ncontroller: {u_ref: [3, 4]}\n");
  EXPECT_DOUBLE_EQ(s.controller.u_ref.x(), 0.6);
  EXPECT_DOUBLE_EQ(s.controller.u_ref.y(), 0.8);
  EXPECT_EQ(s.controller.u_ref.z(), 0.0);
  EXPECT_NEAR(s.controller.u_ref.norm(), 1.0, 1e-15);
}

TEST(Scenario, PolygonsKeepTheirVertexOrder) {
  const Scenario s = load(
      "robots: {count: 1}\nmap:\n  obstacles:\n"
      "    - {name: cw, polygon: [[0, 0], [0, 1], [1, 1], [1, 0]]}\n"
      "    - {name: ccw, polygon: [[0, 0], [1, 0], [1, 1], [0, 1]], z: [0, 2]}\n");
  ASSERT_EQ(s.map.obstacles.size(), 2u);
  for (const Obstacle& o : s.map.obstacles) {
    SCOPED_TRACE(o.name);
    EXPECT_EQ(o.kind, ObstacleKind::kPolygon);
    ASSERT_EQ(o.polygon.size(), 4u);
  }
  EXPECT_LT(signed_area(s.map.obstacles[0].polygon), 0.0);  // clockwise, as given
  EXPECT_EQ(s.map.obstacles[0].polygon[1], Vec2(0, 1));
  const Obstacle& ccw = s.map.obstacles[1];
  EXPECT_EQ(ccw.polygon[1], Vec2(1, 0));
  EXPECT_EQ(ccw.z_min_m, 0.0);
  EXPECT_EQ(ccw.z_max_m, 2.0);
  EXPECT_EQ(s.map.obstacles[0].z_min_m, -1.0);  // default z range
  EXPECT_EQ(s.map.obstacles[0].z_max_m, 3.0);
}

TEST(Scenario, ReadsBoxCylinderAndSphere) {
  const Scenario s = load(
      "robots: {count: 1}\nmap:\n  obstacles:\n"
      "    - {name: crate, box: {center: [1, 2, 0], size: [1, 1, 2]}}\n"
      "    - {name: pole, cylinder: {center: [3, 3], radius_m: 0.2, height_m: 3}}\n"
      "    - {name: ball, sphere: {center: [3, 3, 1], radius_m: 0.25}}\n");
  ASSERT_EQ(s.map.obstacles.size(), 3u);
  const Obstacle& box = s.map.obstacles[0];
  EXPECT_EQ(box.kind, ObstacleKind::kBox);
  EXPECT_EQ(box.name, "crate");
  expect_vec(box.center, Vec3(1, 2, 0), "box center");
  expect_vec(box.size_m, Vec3(1, 1, 2), "box size");
  const Obstacle& pole = s.map.obstacles[1];
  EXPECT_EQ(pole.kind, ObstacleKind::kCylinder);
  expect_vec(pole.center, Vec3(3, 3, 0), "cylinder center");
  EXPECT_EQ(pole.radius_m, 0.2);
  EXPECT_EQ(pole.height_m, 3.0);
  const Obstacle& ball = s.map.obstacles[2];
  EXPECT_EQ(ball.kind, ObstacleKind::kSphere);
  expect_vec(ball.center, Vec3(3, 3, 1), "sphere center");
  EXPECT_EQ(ball.radius_m, 0.25);
}

TEST(Scenario, StepsLimitRounds) {
  struct Case {
    double step, limit;
    int steps;
  };
  for (const Case& c : {Case{0.05, 60.0, 1200}, Case{0.3, 1.0, 3}, Case{0.4, 1.0, 3},
                        Case{0.1, 0.04, 0}, Case{1.0, 7.0, 7}}) {
    Scenario s;
    s.step_s = c.step;
    s.time_limit_s = c.limit;
    EXPECT_EQ(s.steps_limit(), c.steps) << c.step << " " << c.limit;
  }
}

TEST(Scenario, ToStringNamesMatchTheYamlWords) {
  EXPECT_STREQ(to_string(ClockMode::kLockstep), "lockstep");
  EXPECT_STREQ(to_string(ClockMode::kRealtime), "realtime");
  EXPECT_STREQ(to_string(UpdateOrder::kSimultaneous), "simultaneous");
  EXPECT_STREQ(to_string(UpdateOrder::kSequential), "sequential");
  EXPECT_STREQ(to_string(StaleCommand::kHold), "hold");
  EXPECT_STREQ(to_string(StaleCommand::kBrake), "brake");
  EXPECT_STREQ(agent::to_string(agent::WidthRange::kSensing), "sensing");
  EXPECT_STREQ(agent::to_string(agent::WidthRange::kUnlimited), "unlimited");
}

// ---------------------------------------------------------------------------------------------
// Overrides

TEST(Scenario, OverridesSetValuesAtTheirPaths) {
  const std::string text =
      "robots:\n  starts: [[0, 0], [1, 0], [2, 0]]\ncontroller: {lambda: 5}\n"
      "map:\n  obstacles:\n    - {polygon: [[0, 0], [1, 0], [0, 1]]}\n";
  const Scenario s = load(text, {"controller.lambda=8", "run.update=sequential",
                                 "controller.apply_kappa=false", "robots.starts=[[0,0],[1,1]]",
                                 "sensing.range_m=4.5", "map.obstacles[0].z=[0, 2]",
                                 "controller.width_range=unlimited", "name=from-override",
                                 "seed=42", "controller.lambda=9"});
  EXPECT_EQ(agent::builtin_params(s).lambda, 9.0);  // later overrides win
  EXPECT_EQ(s.run.update, UpdateOrder::kSequential);
  EXPECT_FALSE(agent::builtin_params(s).apply_kappa);
  EXPECT_EQ(agent::builtin_params(s).width_range, agent::WidthRange::kUnlimited);
  ASSERT_EQ(s.robot_count(), 2);
  expect_vec(s.robots[1].start, Vec3(1, 1, 0), "overridden start");
  ASSERT_EQ(s.task.offsets.size(), 2u);  // offsets follow the overridden robots
  EXPECT_EQ(s.sensing_range_m, 4.5);
  EXPECT_EQ(s.map.obstacles[0].z_max_m, 2.0);
  EXPECT_EQ(s.name, "from-override");
  EXPECT_EQ(s.seed, 42u);
}

TEST(Scenario, OverrideMayReachIntoListsAndStartFromNothing) {
  const Scenario s = load("", {"robots.count=3", "robots.radius_m=0.25"});
  EXPECT_EQ(s.robot_count(), 3);
  EXPECT_EQ(s.radius_m, 0.25);
  const Scenario t = load("robots:\n  starts: [[0, 0], [1, 0]]\n", {"robots.starts[1]=[5, 6]"});
  expect_vec(t.robots[1].start, Vec3(5, 6, 0), "indexed override");
}

// ---------------------------------------------------------------------------------------------
// A preset named by the scenario: under the file's keys and the overrides

const Presets& test_presets() {
  static const Presets presets = read_presets(
      "fast:\n"
      "  set:\n"
      "    - controller.v_ref_mps=1.5\n"
      "    - controller.lambda=9\n"
      "    - sensing.detect_robots=true\n"
      "    - faults.network[0].loss=0.1\n"
      "typo:\n"
      "  set:\n"
      "    - controller.lamda=9\n",
      "presets.yaml");
  return presets;
}
const ScenarioSources kWithPresets{[]() -> const Presets& { return test_presets(); }, &agent::controller_catalog()};

TEST(ScenarioPreset, ItsSettingsGoUnderTheFileAndTheOverrides) {
  const std::string text = "preset: fast\nrobots: {count: 2}\ncontroller: {lambda: 10}\n";
  const Scenario s = load_scenario_text(text, "test.yaml", {"controller.v_ref_mps=2"}, kWithPresets);
  EXPECT_EQ(agent::builtin_params(s).lambda, 10.0);    // the file's
  EXPECT_EQ(s.controller.v_ref_mps, 2.0);  // the override's
  EXPECT_TRUE(s.detect_robots);            // the preset's, in a section the file does not have
  ASSERT_EQ(s.faults.network.links.size(), 1u);
  EXPECT_EQ(s.faults.network.links[0].loss, 0.1);
  // A list the file gives is the file's.
  const Scenario own = load_scenario_text(text + "faults: {network: [{loss: 0.3}]}\n", "test.yaml", {}, kWithPresets);
  ASSERT_EQ(own.faults.network.links.size(), 1u);
  EXPECT_EQ(own.faults.network.links[0].loss, 0.3);
  // The resolved scenario holds the settings, not the preset: it reads back alike without it.
  const std::string yaml = to_yaml(s);
  EXPECT_EQ(yaml.find("preset"), std::string::npos) << yaml;
  expect_same(load_scenario_text(yaml, "again.yaml", {}, test::shipped_sources()), s);
  // Named by an override as well.
  expect_same(load_scenario_text("robots: {count: 2}\ncontroller: {lambda: 10}\n", "test.yaml",
                                 {"preset=fast", "controller.v_ref_mps=2"}, kWithPresets),
              s);
}

TEST(ScenarioPreset, ErrorsNameTheScenarioOrThePresetsFile) {
  const auto error = [](const std::string& text, const ScenarioSources& sources) {
    try {
      load_scenario_text(text, "test.yaml", {}, sources);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string robots = "robots: {count: 2}\n";
  EXPECT_EQ(error(robots + "preset: slow\n", kWithPresets),
            "test.yaml:2: preset: expected one of fast, typo, found \"slow\"");
  EXPECT_EQ(error(robots + "preset: [fast]\n", kWithPresets),
            "test.yaml:2: preset: expected a preset's name, found a sequence [fast]");
  EXPECT_EQ(error(robots + "preset: fast\n", {}),
            "test.yaml:2: preset: expected no preset (this program reads no presets), found \"fast\"");
  // A bad setting of the preset is reported where the presets file gives it.
  EXPECT_EQ(error(robots + "preset: typo\n", kWithPresets),
            "presets.yaml:9: controller.lamda: expected one of " + kControllerKeys + ", found lamda");
}

// ---------------------------------------------------------------------------------------------
// Errors: the whole message, file, line, key, expected and found.

struct ErrorCase {
  const char* name;
  std::string yaml;
  Overrides overrides;
  std::string message;  // exact, unless `prefix` is set
  bool prefix = false;
};

const std::string kBase = "robots:\n  count: 2\n";  // two lines, so a case's own text starts on 3

std::string one_obstacle(const std::string& item) {
  return "robots: {count: 1}\nmap:\n  obstacles:\n    - " + item + "\n";  // the item on line 4
}

const std::vector<ErrorCase>& error_cases() {
  static const std::vector<ErrorCase> cases = {
      // Unknown keys, at every level.
      {"unknown_top_level_key", kBase + "robot: 1\n", {},
       "test.yaml:3: robot: expected one of " + kTopKeys + ", found robot"},
      {"unknown_controller_key",
       "name: x\nseed: 2\nrobots:\n  count: 2\ncontroller:\n  lambda: 8\n  lamda: 8\n", {},
       "test.yaml:7: controller.lamda: expected one of " + kControllerKeys + ", found lamda"},
      {"unknown_obstacle_key",
       "robots: {count: 1}\nmap:\n  obstacles:\n    - {box: {center: [0, 0, 0], size: [1, 1, 1]}}\n"
       "    - cylinder:\n        center: [0, 0]\n        radius_m: 1\n        height: 2\n",
       {},
       "test.yaml:8: map.obstacles[1].cylinder.height: expected one of center, radius_m, "
       "height_m, found height"},
      {"unknown_robot_list_key", "robots:\n  list:\n    - {id: 0, start: [0, 0], heading: 1}\n", {},
       "test.yaml:3: robots.list[0].heading: expected one of id, start, found heading"},
      {"unknown_key_in_small_section", kBase + "goal: {y: 3}\n", {},
       "test.yaml:3: goal.y: expected one of x, found y"},
      {"duplicate_key", "robots: {count: 1}\ngoal: {x: 1}\ngoal: {x: 2}\n", {},
       "test.yaml:3: goal: expected each key at most once, found goal again (first on line 2)"},
      // Wrong types.
      {"number_found_string", kBase + "controller:\n  lambda: abc\n", {},
       "test.yaml:4: controller.lambda: expected a number, found \"abc\""},
      {"number_found_quoted_number", kBase + "time: {step_s: \"0.1\"}\n", {},
       "test.yaml:3: time.step_s: expected a number, found \"0.1\""},
      {"number_found_sequence", kBase + "sensing:\n  range_m: [3]\n", {},
       "test.yaml:4: sensing.range_m: expected a number, found a sequence [3]"},
      {"number_found_empty_value", kBase + "controller:\n  lambda:\n  k_f: 1\n", {},
       "test.yaml:4: controller.lambda: expected a number, found null"},
      {"number_found_infinity", kBase + "goal: {x: .inf}\n", {},
       "test.yaml:3: goal.x: expected a number, found \".inf\""},
      {"bool_found_yes", kBase + "controller: {apply_kappa: yes}\n", {},
       "test.yaml:3: controller.apply_kappa: expected true or false, found \"yes\""},
      {"section_found_scalar", kBase + "controller: 5\n", {},
       "test.yaml:3: controller: expected a mapping of " + kControllerKeys + ", found \"5\""},
      {"top_level_not_a_mapping", "- a\n- b\n", {},
       "test.yaml:1: (top level): expected a mapping of name, seed, robots, task, ..., found a "
       "sequence [a, b]"},
      {"seed_negative", kBase + "seed: -1\n", {},
       "test.yaml:3: seed: expected a non-negative integer, found -1"},
      {"seed_fraction", kBase + "seed: 1.5\n", {},
       "test.yaml:3: seed: expected a non-negative integer, found 1.5"},
      {"name_empty", kBase + "name: \"\"\n", {}, "test.yaml:3: name: expected a non-empty name, found \"\""},
      {"name_not_a_string", kBase + "name: [a]\n", {},
       "test.yaml:3: name: expected a string, found a sequence [a]"},
      {"obstacles_not_a_list", "robots: {count: 1}\nmap:\n  obstacles: {a: 1}\n", {},
       "test.yaml:3: map.obstacles: expected a list of obstacles, found a mapping {a: 1}"},
      // Unknown names.
      {"unknown_controller_name", kBase + "controller:\n  name: pid\n", {},
       "test.yaml:4: controller.name: expected one of erc, apf, iapf, found \"pid\""},
      {"unknown_width_range", kBase + "controller: {width_range: all}\n", {},
       "test.yaml:3: controller.width_range: expected one of sensing, unlimited, found \"all\""},
      {"unknown_shape", kBase + "task: {shape: circle}\n", {},
       "test.yaml:3: task.shape: expected one of polygon, vshape, line, offsets, found \"circle\""},
      {"unknown_clock", kBase + "run:\n  clock: fast\n", {},
       "test.yaml:4: run.clock: expected one of lockstep, realtime, found \"fast\""},
      {"unknown_update", kBase + "run: {update: parallel}\n", {},
       "test.yaml:3: run.update: expected one of simultaneous, sequential, found \"parallel\""},
      {"unknown_stale_command", kBase + "run: {stale_command: coast}\n", {},
       "test.yaml:3: run.stale_command: expected one of hold, brake, found \"coast\""},
      // Out of range.
      {"lambda_not_above_2", kBase + "controller:\n  lambda: 2\n", {},
       "test.yaml:4: controller.lambda: expected a number in (2, 10000], found 2"},
      {"range_zero", kBase + "sensing: {range_m: 0}\n", {},
       "test.yaml:3: sensing.range_m: expected a number in (0, 10000], found 0"},
      {"gain_negative", kBase + "controller: {k_o: -0.5}\n", {},
       "test.yaml:3: controller.k_o: expected a number in [0, 1000000], found -0.5"},
      {"robot_radius_negative", "robots:\n  radius_m: -0.3\n  count: 2\n", {},
       "test.yaml:2: robots.radius_m: expected a number in (0, 10000], found -0.3"},
      {"step_zero", kBase + "time:\n  step_s: 0\n", {},
       "test.yaml:4: time.step_s: expected a number in (0, 10], found 0"},
      {"z_reversed", one_obstacle("{polygon: [[0, 0], [1, 0], [0, 1]], z: [3, -1]}"), {},
       "test.yaml:4: map.obstacles[0].z: expected [min, max] with min < max, found [3, -1]"},
      {"z_empty_range", one_obstacle("{polygon: [[0, 0], [1, 0], [0, 1]], z: [1, 1]}"), {},
       "test.yaml:4: map.obstacles[0].z: expected [min, max] with min < max, found [1, 1]"},
      {"arena_reversed", "robots: {count: 1}\nmap:\n  arena: {x: [5, 1]}\n", {},
       "test.yaml:3: map.arena.x: expected [min, max] with min < max, found [5, 1]"},
      {"box_edge_zero", one_obstacle("{box: {center: [0, 0, 0], size: [1, 0, 1]}}"), {},
       "test.yaml:4: map.obstacles[0].box.size[1]: expected a number in (0, 10000], found 0"},
      {"uref_zero", kBase + "controller:\n  u_ref: [0, 0, 0]\n", {},
       "test.yaml:4: controller.u_ref: expected a non-zero direction, found [0, 0, 0]"},
      {"uref_vertical", kBase + "controller:\n  u_ref: [0, 0, 1]\n", {},
       "test.yaml:4: controller.u_ref: expected a direction with a non-zero x or y component, "
       "found [0, 0, 1]"},
      // Robots.
      {"no_robots_section", "seed: 3\n", {}, "test.yaml:1: robots: expected " + kNoRobots},
      {"empty_file", "", {}, "test.yaml:1: robots: expected " + kNoRobots},
      {"robots_without_any", "seed: 3\nrobots:\n  radius_m: 0.2\n", {},
       "test.yaml:3: robots: expected " + kNoRobots},
      {"starts_empty", "robots:\n  starts: []\n", {},
       "test.yaml:2: robots.starts: expected at least one robot, found an empty sequence"},
      {"count_zero", "robots: {count: 0}\n", {},
       "test.yaml:1: robots.count: expected a robot count from 1 to 1000, found 0"},
      {"count_not_integer", "robots: {count: 2.5}\n", {},
       "test.yaml:1: robots.count: expected a robot count from 1 to 1000, found 2.5"},
      {"count_disagrees_with_starts", "robots:\n  count: 3\n  starts: [[0, 0], [1, 1]]\n", {},
       "test.yaml:2: robots.count: expected 2 (the number of robots.starts), found 3"},
      {"count_disagrees_with_list", "robots:\n  list: [{id: 0, start: [0, 0]}]\n  count: 2\n", {},
       "test.yaml:3: robots.count: expected 1 (the number of robots.list entries), found 2"},
      {"starts_and_list", "robots:\n  starts: [[0, 0]]\n  list: [{id: 0, start: [0, 0]}]\n", {},
       "test.yaml:3: robots.list: expected robots.starts or robots.list, found both"},
      {"duplicate_robot_id",
       "robots:\n  list:\n    - {id: 4, start: [0, 0]}\n    - {id: 7, start: [1, 0]}\n"
       "    - {id: 4, start: [2, 0]}\n",
       {},
       "test.yaml:5: robots.list[2].id: expected a unique robot id, found 4 (already used by "
       "robots.list[0])"},
      {"missing_robot_start", "robots:\n  list:\n    - {id: 0, start: [0, 0]}\n    - id: 1\n", {},
       "test.yaml:4: robots.list[1].start: expected a start point [x, y] or [x, y, z], found "
       "nothing"},
      {"missing_robot_id", "robots:\n  list:\n    - {start: [0, 0]}\n", {},
       "test.yaml:3: robots.list[0].id: expected a robot id from 0 to 2147483647, found nothing"},
      {"negative_robot_id", "robots:\n  list:\n    - {id: -1, start: [0, 0]}\n", {},
       "test.yaml:3: robots.list[0].id: expected a robot id from 0 to 2147483647, found -1"},
      {"start_too_short", "robots:\n  starts: [[0, 0], [1]]\n", {},
       "test.yaml:2: robots.starts[1]: expected a point [x, y] or [x, y, z], found a sequence [1]"},
      {"start_coordinate_not_a_number", "robots:\n  starts:\n    - [0, 0]\n    - [1, y]\n", {},
       "test.yaml:4: robots.starts[1][1]: expected a number, found \"y\""},
      // Task offsets.
      {"offsets_count_wrong",
       "robots: {count: 3}\ntask:\n  shape: offsets\n  offsets:\n    - [1, 0, 0]\n    - [0, 1]\n", {},
       "test.yaml:5: task.offsets: expected 3 offsets (one per robot), found 2 offsets"},
      {"offsets_missing", "robots: {count: 3}\ntask: {shape: offsets}\n", {},
       "test.yaml:2: task.offsets: expected 3 offsets (one per robot), found none"},
      {"offsets_with_another_shape", "robots: {count: 1}\ntask:\n  shape: line\n  offsets: [[0, 0]]\n",
       {}, "test.yaml:4: task.offsets: expected offsets only with task.shape: offsets, found "
           "task.shape: line"},
      // Polygons.
      {"polygon_non_convex", one_obstacle("{polygon: [[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon: " + kConvex + "a non-convex corner at [2, 1] (index 3)"},
      {"polygon_collinear", one_obstacle("{polygon: [[0, 0], [1, 0], [2, 0], [1, 1]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon: " + kConvex + "collinear points at [1, 0] (index 1)"},
      {"polygon_all_on_a_line", one_obstacle("{polygon: [[0, 0], [1, 1], [2, 2]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon: " + kConvex + "collinear points at [0, 0] (index 0)"},
      {"polygon_repeated_point", one_obstacle("{polygon: [[0, 0], [1, 0], [1, 0], [0, 1]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon: " + kConvex + "a repeated point [1, 0] at index 2"},
      {"polygon_two_points", one_obstacle("{polygon: [[0, 0], [1, 1]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon: " + kConvex + "2 points"},
      {"polygon_star",
       one_obstacle("{polygon: [[0, 10], [5.88, -8.09], [-9.51, 3.09], [9.51, 3.09], "
                    "[-5.88, -8.09]]}"),
       {}, "test.yaml:4: map.obstacles[0].polygon: " + kConvex +
               "a self-intersecting outline winding 2 times"},
      {"polygon_point_with_z", one_obstacle("{polygon: [[0, 0], [1, 0, 0], [0, 1]]}"), {},
       "test.yaml:4: map.obstacles[0].polygon[1]: expected a point [x, y], found a sequence "
       "[1, 0, 0]"},
      {"polygon_in_a_later_obstacle",
       "robots: {count: 1}\nmap:\n  obstacles:\n    - {polygon: [[0, 0], [1, 0], [0, 1]]}\n"
       "    - {polygon: [[0, 0], [1, 0], [0, 1]]}\n    - name: bad\n"
       "      polygon: [[0, 0], [1, 0], [1, 1], [0.9, 0.2], [0, 1]]\n",
       {},
       "test.yaml:7: map.obstacles[2].polygon: " + kConvex +
           "a non-convex corner at [0.9, 0.2] (index 3)"},
      // Obstacle kinds.
      {"obstacle_without_kind", one_obstacle("{name: x}"), {},
       "test.yaml:4: map.obstacles[0]: expected exactly one of polygon, box, cylinder, sphere, "
       "found none"},
      {"obstacle_with_two_kinds",
       one_obstacle("{polygon: [[0, 0], [1, 0], [0, 1]], box: {center: [0, 0], size: [1, 1, 1]}}"),
       {},
       "test.yaml:4: map.obstacles[0]: expected exactly one of polygon, box, cylinder, sphere, "
       "found polygon and box"},
      {"z_with_box", one_obstacle("{box: {center: [0, 0, 0], size: [1, 1, 1]}, z: [0, 1]}"), {},
       "test.yaml:4: map.obstacles[0].z: expected z only with polygon, found box"},
      {"sphere_without_radius", one_obstacle("{sphere: {center: [0, 0, 1]}}"), {},
       "test.yaml:4: map.obstacles[0].sphere.radius_m: expected a number in (0, 10000], found nothing"},
      {"cylinder_without_center", one_obstacle("{cylinder: {radius_m: 1, height_m: 1}}"), {},
       "test.yaml:4: map.obstacles[0].cylinder.center: expected a point [x, y] or [x, y, z], found "
       "nothing"},
      // YAML itself.
      {"syntax_error", "robots: {count: 1}\ncontroller: [1,\n", {},
       "test.yaml:3: yaml: expected valid YAML, found a syntax error (", true},
      {"two_documents", "robots: {count: 1}\n---\nseed: 2\n", {},
       "test.yaml:3: yaml: expected one YAML document, found 2 documents"},
      // Overrides.
      {"override_unknown_key", kBase, {"controller.lamda=8"},
       "--set controller.lamda=8: controller.lamda: expected one of " + kControllerKeys +
           ", found lamda"},
      {"override_unknown_section", kBase, {"foo.bar=1"},
       "--set foo.bar=1: foo: expected one of " + kTopKeys + ", found foo"},
      {"override_bad_number", kBase, {"controller.lambda=abc"},
       "--set controller.lambda=abc: controller.lambda: expected a number, found \"abc\""},
      {"override_out_of_range", kBase + "controller: {lambda: 8}\n", {"controller.lambda=1.5"},
       "--set controller.lambda=1.5: controller.lambda: expected a number in (2, 10000], found 1.5"},
      {"override_bad_bool", kBase, {"controller.apply_kappa=maybe"},
       "--set controller.apply_kappa=maybe: controller.apply_kappa: expected true or false, found "
       "\"maybe\""},
      {"override_empty_value", kBase, {"time.step_s="},
       "--set time.step_s=: time.step_s: expected a number, found null"},
      {"override_bad_list", kBase, {"robots.starts=[[0, 0], [1]]"},
       "--set robots.starts=[[0, 0], [1]]: robots.starts[1]: expected a point [x, y] or [x, y, z], "
       "found a sequence [1]"},
      {"override_not_key_value", kBase, {"controller.lambda"},
       "--set controller.lambda: controller.lambda: expected key=value, found no \"=\""},
      {"override_empty_path_part", kBase, {"controller..lambda=8"},
       "--set controller..lambda=8: controller..lambda: expected a key path such as "
       "controller.lambda or map.obstacles[0].z, found \"controller..lambda\""},
      {"override_empty_key", kBase, {"=8"},
       "--set =8: (key): expected a key path such as controller.lambda or map.obstacles[0].z, "
       "found \"\""},
      {"override_bad_yaml", kBase, {"robots.starts=[[0, 0]"},
       "--set robots.starts=[[0, 0]: robots.starts: expected a YAML value, found a syntax error (",
       true},
      {"override_index_out_of_range", one_obstacle("{polygon: [[0, 0], [1, 0], [0, 1]]}"),
       {"map.obstacles[3].z=[0, 1]"},
       "--set map.obstacles[3].z=[0, 1]: map.obstacles[3]: expected an index up to 1 (1 adds an item), found 3"},
      {"override_through_a_scalar", kBase, {"robots.count.x=1"},
       "--set robots.count.x=1: robots.count: expected a mapping, found \"2\""},
      {"override_index_into_a_mapping", kBase, {"robots[0]=1"},
       "--set robots[0]=1: robots: expected a sequence, found a mapping {count: 2}"},
      {"override_count_disagrees", "robots:\n  starts: [[0, 0], [1, 1]]\n", {"robots.count=3"},
       "--set robots.count=3: robots.count: expected 2 (the number of robots.starts), found 3"},
      {"override_error_after_good_one", kBase, {"controller.lambda=9", "run.clock=wall"},
       "--set run.clock=wall: run.clock: expected one of lockstep, realtime, found \"wall\""},
      {"file_error_still_names_file_line", kBase + "controller:\n  k_f: -1\n", {"controller.k_t=2"},
       "test.yaml:4: controller.k_f: expected a number in [0, 1000000], found -1"},
  };
  return cases;
}

class ScenarioErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ScenarioErrorTest, GivesOneLineNamingWhereWhatAndWhy) {
  const ErrorCase& c = GetParam();
  const std::string message = error_of(c.yaml, c.overrides);
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  if (c.prefix) {
    EXPECT_EQ(message.substr(0, c.message.size()), c.message) << message;
  } else {
    EXPECT_EQ(message, c.message);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenario, ScenarioErrorTest, ::testing::ValuesIn(error_cases()),
                         [](const auto& info) { return std::string(info.param.name); });

// Every range rule, through an override so the message is predictable.
struct RangeCase {
  const char* key;
  const char* bad;
  const char* expected;
  const char* boundary_ok;  // a value just inside the range
  const char* absurd;       // far above it: refused too, not run
};

class ScenarioRangeTest : public ::testing::TestWithParam<RangeCase> {};

TEST_P(ScenarioRangeTest, RejectsOutsideAcceptsInside) {
  const RangeCase& c = GetParam();
  for (const char* value : {c.bad, c.absurd}) {
    const std::string bad = std::string(c.key) + "=" + value;
    EXPECT_EQ(error_of(kBase, {bad}), "--set " + bad + ": " + c.key + ": expected " + c.expected + ", found " + value);
  }
  EXPECT_NO_THROW(load(kBase, {std::string(c.key) + "=" + c.boundary_ok}));
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, ScenarioRangeTest,
    ::testing::Values(RangeCase{"robots.radius_m", "0", "a number in (0, 10000]", "0.01", "1e308"},
                      RangeCase{"time.step_s", "0", "a number in (0, 10]", "0.001", "1e308"},
                      RangeCase{"time.limit_s", "-1", "a number in (0, 10000000]", "1", "1e12"},
                      RangeCase{"controller.lambda", "2", "a number in (2, 10000]", "2.001", "1e308"},
                      RangeCase{"controller.v_ref_mps", "0", "a number in (0, 1000]", "0.1", "1e308"},
                      RangeCase{"controller.d_ref_m", "0", "a number in (0, 10000]", "0.1", "1e308"},
                      RangeCase{"controller.alert_radius_m", "0", "a number in (0, 10000]", "0.1", "1e308"},
                      RangeCase{"controller.k_f", "-1", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.k_t", "-0.1", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.k_o", "-8", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.k_i", "-8", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.obstacle_term_scale", "-1", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.inter_agent_term_scale", "-1", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"controller.random_gain", "-0.02", "a number in [0, 1000000]", "0", "1e308"},
                      RangeCase{"sensing.range_m", "0", "a number in (0, 10000]", "0.5", "1e308"},
                      RangeCase{"sensing.comm_range_m", "-1", "a number in [0, 10000]", "0", "1e308"},
                      RangeCase{"limits.v_max_mps", "0", "a number in (0, 1000]", "0.5", "1e308"},
                      RangeCase{"limits.u_max_mps2", "-2", "a number in (0, 10000]", "0.5", "1e308"},
                      RangeCase{"goal.x", "-2e6", "a number in [-1000000, 1000000]", "-1000000", "9.2e18"},
                      RangeCase{"run.time_scale", "0", "a number in (0, 1000000]", "10", "1e308"},
                      RangeCase{"run.command_timeout_s", "0", "a number in (0, 10000000]", "0.06", "1e308"},
                      RangeCase{"run.agent_timeout_s", "0", "a number in (0, 10000000]", "0.5", "1e308"},
                      RangeCase{"run.startup_timeout_s", "-30", "a number in (0, 10000000]", "0.5", "1e308"},
                      RangeCase{"run.start_delay_s", "-1", "a number in [0, 10000000]", "0", "1e308"},
                      RangeCase{"run.lockstep_pace", "-2", "a number in [0, 1000000000]", "0", "1e308"}),
    [](const auto& info) {
      std::string name = info.param.key;
      for (char& ch : name) {
        if (ch == '.') ch = '_';
      }
      return name;
    });

// A realtime command comes once a step: a watchdog timeout of a step or less would brake every
// robot between two commands, whichever key makes it so.
TEST(ScenarioRun, CommandTimeoutMustExceedTheStep) {
  EXPECT_EQ(load(kBase).run.command_timeout_s, 0.25);
  EXPECT_EQ(error_of(kBase, {"run.command_timeout_s=0.05"}),
            "--set run.command_timeout_s=0.05: run.command_timeout_s: expected a number > time.step_s (0.05), "
            "found 0.05");
  EXPECT_EQ(error_of(kBase + "time: {step_s: 0.1}\nrun: {command_timeout_s: 0.1}\n"),
            "test.yaml:4: run.command_timeout_s: expected a number > time.step_s (0.1), found 0.1");
  EXPECT_EQ(error_of(kBase + "time: {step_s: 0.3}\n"),
            "test.yaml:1: run.command_timeout_s: expected a number > time.step_s (0.3), found the default 0.25");
  EXPECT_EQ(error_of(kBase + "time: {step_s: 0.3}\nrun: {clock: realtime}\n"),
            "test.yaml:4: run.command_timeout_s: expected a number > time.step_s (0.3), found the default 0.25");
  EXPECT_EQ(load(kBase + "time: {step_s: 0.3}\n", {"run.command_timeout_s=0.31"}).run.command_timeout_s, 0.31);
}

// run.security names a secure swarm's directory; a plain run's scenario.yaml has no such line.
TEST(ScenarioRun, SecurityIsAPathWrittenOnlyWhenSet) {
  EXPECT_EQ(load(kBase).run.security, "");
  EXPECT_EQ(to_yaml(load(kBase)).find("security"), std::string::npos);
  const Scenario secure = load(kBase, {"run.security=/srv/swarm certs"});
  EXPECT_EQ(secure.run.security, "/srv/swarm certs");
  const std::string yaml = to_yaml(secure);
  EXPECT_NE(yaml.find("security: \"/srv/swarm certs\""), std::string::npos) << yaml;
  EXPECT_EQ(load_scenario_text(yaml, "again.yaml", {}, test::shipped_sources()).run.security, "/srv/swarm certs");
  EXPECT_EQ(error_of(kBase + "run: {security: \"\"}\n"), "test.yaml:3: run.security: expected a directory's path, found \"\"");
}

TEST(ScenarioFile, UnreadableFileSaysWhy) {
  EXPECT_EQ(error_of_file("/nonexistent-dir/missing.yaml"),
            "/nonexistent-dir/missing.yaml: cannot read: No such file or directory");
  const TempDir dir;
  EXPECT_EQ(error_of_file(dir.path()), dir.path() + ": cannot read: Is a directory");
}

TEST(ScenarioFile, ErrorsNameTheFilePath) {
  const TempDir dir;
  const std::string path = dir.write("broken.yaml", "robots:\n  count: 2\ntime: {step_s: -1}\n");
  EXPECT_EQ(error_of_file(path), path + ":3: time.step_s: expected a number in (0, 10], found -1");
}

TEST(ScenarioFile, LoadsFromAFileWithOverrides) {
  const TempDir dir;
  const std::string path = dir.write("small-run.yaml", "robots:\n  count: 2\n");
  const Scenario s = load_scenario(path, {"controller.name=apf"}, test::shipped_sources());
  EXPECT_EQ(s.name, "small-run");
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.controller.name.text(), "apf");
}

// ---------------------------------------------------------------------------------------------
// The shipped scenarios

const char* const kShipped[] = {"paper-pentagon", "paper-vshape", "published-pentagon",
                                "published-vshape", "safe-pentagon", "safe-vshape",
                                "safe-pentagon-lossy", "safe-vshape-partition", "safe-vshape-restart"};

TEST(ShippedScenarios, AllLoad) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    Scenario s;
    ASSERT_NO_THROW(s = load_scenario(kScenarioDir + name + ".yaml", {}, test::shipped_sources()));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.robot_count(), 5);
    EXPECT_EQ(s.map.obstacles.size(), 6u);
    EXPECT_EQ(s.task.offsets.size(), 5u);
  }
}

TEST(ShippedScenarios, PaperPentagonIsThePaperSetup) {
  const Scenario s = load_scenario(kScenarioDir + "paper-pentagon.yaml", {}, test::shipped_sources());
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.radius_m, 0.3);
  const Vec3 starts[] = {Vec3(-18.0, 3, 0), Vec3(-18.1, 5, 0), Vec3(-18.2, 4, 0),
                         Vec3(-18.3, 2, 0), Vec3(-18.4, 1, 0)};
  ASSERT_EQ(s.robot_count(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.robots[i].id, i);
    expect_vec(s.robots[i].start, starts[i], "start " + std::to_string(i));
  }
  // The pentagon of radius 1, listed as numpy computes it: within 4e-16 of ours.
  EXPECT_EQ(s.task.shape, TaskShape::kOffsets);
  const std::vector<Vec3> pentagon = polygon_offsets(5, 1.0);
  ASSERT_EQ(s.task.offsets.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_LT((s.task.offsets[i] - pentagon[i]).norm(), 4e-16) << i;
  EXPECT_NEAR(formation_width(s.task.offsets, s.controller.u_ref),
              2.0 * std::sin(72.0 * std::numbers::pi / 180.0), 1e-12);

  const agent::ControllerParams c = agent::builtin_params(s);
  EXPECT_EQ(c.name.text(), "erc");
  EXPECT_EQ(c.v_ref_mps, 1.0);
  expect_vec(c.u_ref, Vec3(1, 0, 0), "u_ref");
  EXPECT_EQ(c.d_ref_m, 1.0);
  EXPECT_EQ(c.lambda, 8.0);
  EXPECT_EQ(c.alert_radius_m, 0.9);
  EXPECT_EQ(c.k_f, 1.0);
  EXPECT_EQ(c.k_t, 1.0);
  EXPECT_EQ(c.k_o, 8.0);
  EXPECT_EQ(c.k_i, 8.0);
  EXPECT_EQ(c.obstacle_term_scale, 0.5);
  EXPECT_EQ(c.inter_agent_term_scale, 2.0);
  EXPECT_TRUE(c.apply_kappa);
  EXPECT_EQ(c.width_range, agent::WidthRange::kSensing);
  EXPECT_TRUE(c.inter_agent_peer_velocity);
  // The paper's algorithm: no safety addition.
  EXPECT_FALSE(c.brake_aware_alert);
  EXPECT_FALSE(c.speed_cap);
  EXPECT_FALSE(c.peer_velocity_approach_only);
  EXPECT_EQ(s.sensing_range_m, 3.0);
  EXPECT_EQ(s.v_max_mps, 2.0);
  EXPECT_EQ(s.u_max_mps2, 2.0);
  EXPECT_EQ(s.step_s, 0.05);
  EXPECT_EQ(s.time_limit_s, 60.0);
  EXPECT_EQ(s.steps_limit(), 1200);
  EXPECT_EQ(s.goal_x_m, 22.0);
  EXPECT_EQ(s.run.update, UpdateOrder::kSimultaneous);
  EXPECT_EQ(s.run.clock, ClockMode::kLockstep);

  EXPECT_EQ(s.map.x_min_m, -20.0);
  EXPECT_EQ(s.map.x_max_m, 25.0);
  EXPECT_EQ(s.map.y_min_m, 0.0);
  EXPECT_EQ(s.map.y_max_m, 6.5);
  // The paper's polygons, exactly as listed.
  const std::vector<std::vector<Vec2>> polygons = {
      {Vec2(-5, 3), Vec2(-5.5, 3.5), Vec2(-4.5, 4), Vec2(-4, 3)},
      {Vec2(-10, 0.7), Vec2(-9.5, 1.5), Vec2(-8.5, 1.9), Vec2(-9, 0.7)},
      {Vec2(-12, 5), Vec2(-11.5, 4.5), Vec2(-10.5, 4.7), Vec2(-11.5, 5.5)},
      {Vec2(-3, 0.5), Vec2(-2.5, 1), Vec2(-1.5, 1.2), Vec2(-2, 0.1)},
      {Vec2(0, 0), Vec2(5, 3), Vec2(15, 3), Vec2(20, 0)},
      {Vec2(0, 6.5), Vec2(10, 4), Vec2(15, 4), Vec2(20, 6.5)},
  };
  ASSERT_EQ(s.map.obstacles.size(), polygons.size());
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    SCOPED_TRACE("obstacle " + std::to_string(k));
    const Obstacle& o = s.map.obstacles[k];
    EXPECT_EQ(o.kind, ObstacleKind::kPolygon);
    EXPECT_EQ(o.z_min_m, -1.0);
    EXPECT_EQ(o.z_max_m, 3.0);
    EXPECT_EQ(o.polygon, polygons[k]);
  }
}

TEST(ShippedScenarios, VariantsDifferOnlyWhereTheyShould) {
  const Scenario paper = load_scenario(kScenarioDir + "paper-pentagon.yaml", {}, test::shipped_sources());
  const Scenario paper_v = load_scenario(kScenarioDir + "paper-vshape.yaml", {}, test::shipped_sources());
  EXPECT_EQ(paper_v.task.shape, TaskShape::kVshape);
  EXPECT_EQ(paper_v.task.spacing_m, 1.0);
  const std::vector<Vec3> v = vshape_offsets(5, 1.0);
  for (int i = 0; i < 5; ++i) expect_vec(paper_v.task.offsets[i], v[i], "vshape offset");

  for (const char* name : {"published-pentagon", "published-vshape"}) {
    SCOPED_TRACE(name);
    const Scenario pub = load_scenario(kScenarioDir + name + ".yaml", {}, test::shipped_sources());
    EXPECT_FALSE(agent::builtin_params(pub).apply_kappa);
    EXPECT_EQ(agent::builtin_params(pub).width_range, agent::WidthRange::kUnlimited);
    EXPECT_FALSE(agent::builtin_params(pub).inter_agent_peer_velocity);
    EXPECT_EQ(pub.run.update, UpdateOrder::kSequential);
    // Everything else is the paper's.
    Scenario same = std::string(name) == "published-pentagon" ? paper : paper_v;
    same.name = pub.name;
    agent::mutable_builtin_params(same).apply_kappa = false;
    agent::mutable_builtin_params(same).width_range = agent::WidthRange::kUnlimited;
    agent::mutable_builtin_params(same).inter_agent_peer_velocity = false;
    same.run.update = UpdateOrder::kSequential;
    expect_same(pub, same);
  }
}

TEST(ShippedScenarios, SafeVariantsAreThePaperWithTheSafetyAndLivenessAdditionsOnAtTheirCruiseSpeed) {
  for (const char* shape : {"pentagon", "vshape"}) {
    SCOPED_TRACE(shape);
    const Scenario paper = load_scenario(kScenarioDir + "paper-" + shape + ".yaml", {}, test::shipped_sources());
    const Scenario safe = load_scenario(kScenarioDir + "safe-" + shape + ".yaml", {}, test::shipped_sources());
    EXPECT_TRUE(agent::builtin_params(safe).speed_cap);
    EXPECT_EQ(agent::builtin_params(safe).speed_cap_margin_m, 0.1);
    EXPECT_EQ(agent::builtin_params(safe).speed_cap_decel_fraction, 0.9);
    EXPECT_TRUE(agent::builtin_params(safe).peer_velocity_approach_only);
    EXPECT_TRUE(agent::builtin_params(safe).brake_aware_alert);
    EXPECT_EQ(safe.controller.v_ref_mps, 1.3);
    EXPECT_TRUE(agent::builtin_params(safe).remember_peers);
    EXPECT_TRUE(agent::builtin_params(safe).extrapolate_peers);
    EXPECT_TRUE(safe.detect_robots);
    EXPECT_TRUE(agent::builtin_params(safe).avoid_sensed_robots);
    EXPECT_FALSE(agent::builtin_params(safe).own_state_prediction);  // safe-late-loop
    EXPECT_FALSE(agent::builtin_params(safe).latency_cap);
    EXPECT_EQ(safe.run.stale_command, StaleCommand::kBrake);
    EXPECT_TRUE(agent::builtin_params(safe).fit_trigger);
    EXPECT_TRUE(agent::builtin_params(safe).stall_escape);
    EXPECT_TRUE(agent::builtin_params(safe).pocket_escape);
    EXPECT_TRUE(agent::builtin_params(safe).wait_past_narrow);
    EXPECT_TRUE(agent::builtin_params(safe).track_sensed_robots);
    EXPECT_FALSE(agent::builtin_params(paper).track_sensed_robots);
    EXPECT_FALSE(agent::builtin_params(paper).fit_trigger);
    EXPECT_FALSE(agent::builtin_params(paper).stall_escape);
    EXPECT_FALSE(agent::builtin_params(paper).pocket_escape);
    EXPECT_FALSE(agent::builtin_params(paper).wait_past_narrow);
    Scenario same = paper;
    same.name = safe.name;
    same.controller.v_ref_mps = 1.3;
    agent::mutable_builtin_params(same).speed_cap = true;
    agent::mutable_builtin_params(same).peer_velocity_approach_only = true;
    agent::mutable_builtin_params(same).brake_aware_alert = true;
    agent::mutable_builtin_params(same).remember_peers = true;
    agent::mutable_builtin_params(same).extrapolate_peers = true;
    same.detect_robots = true;
    agent::mutable_builtin_params(same).avoid_sensed_robots = true;
    same.run.stale_command = StaleCommand::kBrake;
    agent::mutable_builtin_params(same).fit_trigger = true;
    agent::mutable_builtin_params(same).stall_escape = true;
    agent::mutable_builtin_params(same).pocket_escape = true;
    agent::mutable_builtin_params(same).wait_past_narrow = true;
    agent::mutable_builtin_params(same).track_sensed_robots = true;
    expect_same(safe, same);
  }
}

TEST(ScenarioErrors, SpeedCapDecelerationIsAFractionOfUmax) {
  const std::string base = "robots: {starts: [[0, 0, 0]]}\n";
  EXPECT_NO_THROW(load(base, {"controller.speed_cap_decel_fraction=1"}));
  try {
    load(base, {"controller.speed_cap_decel_fraction=1.5"});
    FAIL() << "accepted 1.5";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a number in (0, 1], found 1.5"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load(base, {"controller.speed_cap_decel_fraction=0"}), ScenarioError);
}

TEST(ScenarioMap, ArenaWallsAreFourSlabsOutsideTheArena) {
  const std::string text =
      "robots: {starts: [[1, 1, 0]]}\n"
      "map: {arena: {x: [0, 10], y: [0, 5], walls: true}, obstacles: [{name: crate, box: {center: [5, 2, 0], size: [1, 1, 1]}}]}\n";
  const Scenario s = load(text);
  EXPECT_TRUE(s.map.arena_walls);
  EXPECT_FALSE(load("robots: {starts: [[1, 1, 0]]}\n").map.arena_walls);
  const std::vector<Obstacle> solid = solid_obstacles(s.map);
  ASSERT_EQ(solid.size(), 5u);
  EXPECT_EQ(solid[0].name, "crate");
  EXPECT_EQ(solid[1].name, "arena-bottom");
  expect_vec(solid[1].center, Vec3(5, -0.5, 1), "bottom centre");
  expect_vec(solid[1].size_m, Vec3(12, 1, 4), "bottom size");
  EXPECT_EQ(solid[2].name, "arena-top");
  expect_vec(solid[2].center, Vec3(5, 5.5, 1), "top centre");
  EXPECT_EQ(solid[3].name, "arena-left");
  expect_vec(solid[3].center, Vec3(-0.5, 2.5, 1), "left centre");
  expect_vec(solid[3].size_m, Vec3(1, 5, 4), "left size");
  EXPECT_EQ(solid[4].name, "arena-right");
  EXPECT_EQ(solid_obstacles(load("robots: {starts: [[1, 1, 0]]}\n").map).size(), 0u);
  // The flag survives the resolved scenario, and can be set from the command line.
  EXPECT_TRUE(load_scenario_text(to_yaml(s), "resolved.yaml", {}, test::shipped_sources()).map.arena_walls);
  EXPECT_TRUE(load("robots: {starts: [[1, 1, 0]]}\n", {"map.arena.walls=true"}).map.arena_walls);
  EXPECT_NE(error_of("robots: {starts: [[1, 1, 0]]}\nmap: {arena: {walls: 3}}\n").find("map.arena.walls"),
            std::string::npos);
}

TEST(ScenarioSensing, RobotDetectionAndItsUseAreOffByDefaultAndWrittenOnlyWhenOn) {
  const std::string text = "robots: {starts: [[1, 1, 0]]}\n";
  const Scenario plain = load(text);
  EXPECT_FALSE(plain.detect_robots);
  EXPECT_FALSE(agent::builtin_params(plain).avoid_sensed_robots);
  // Off: the resolved scenario reads as before the keys existed (recordings stay the same).
  EXPECT_EQ(to_yaml(plain).find("detect_robots"), std::string::npos);
  EXPECT_EQ(to_yaml(plain).find("avoid_sensed_robots"), std::string::npos);
  const Scenario on = load("robots: {starts: [[1, 1, 0]]}\nsensing: {range_m: 2, detect_robots: true}\n",
                           {"controller.avoid_sensed_robots=true"});
  EXPECT_TRUE(on.detect_robots);
  EXPECT_TRUE(agent::builtin_params(on).avoid_sensed_robots);
  EXPECT_EQ(on.sensing_range_m, 2.0);
  const Scenario back = load_scenario_text(to_yaml(on), "resolved.yaml", {}, test::shipped_sources());
  EXPECT_TRUE(back.detect_robots);
  EXPECT_TRUE(agent::builtin_params(back).avoid_sensed_robots);
  EXPECT_EQ(scenario_differences(plain, load(text, {"sensing.detect_robots=true"})),
            (std::vector<std::string>{"sensing.detect_robots: false vs true"}));
  EXPECT_NE(error_of(text + "sensing: {detect_robots: 2}\n").find("sensing.detect_robots"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// to_yaml round trip

TEST(ScenarioYaml, ShippedScenariosRoundTrip) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(kScenarioDir + name + ".yaml", {}, test::shipped_sources());
    const std::string yaml = to_yaml(s);
    Scenario back;
    ASSERT_NO_THROW(back = load_scenario_text(yaml, "round-trip", {}, test::shipped_sources())) << yaml;
    expect_same(back, s);
    EXPECT_EQ(to_yaml(back), yaml);
  }
}

TEST(ScenarioYaml, EverythingRoundTrips) {
  const std::string text = R"(name: "odd \"name\": with # and\ttab"
seed: 18446744073709551615
robots:
  radius_m: 0.123456789
  list:
    - {id: 9, start: [0.1, -0.2, 0.3]}
    - {id: 2, start: [1e-7, 12345.678]}
    - {id: 5, start: [-3, 2]}
task:
  shape: offsets
  radius_m: 1.25
  spacing_m: 0.75
  offsets: [[0.1, 0.2, 0.3], [1, 0], [-2, 1.5]]
controller:
  name: iapf
  v_ref_mps: 0.7
  u_ref: [1, 1, 0]
  d_ref_m: 1.1
  lambda: 2.5
  alert_radius_m: 0.3
  k_f: 0
  k_t: 2
  k_o: 3
  k_i: 4
  obstacle_term_scale: 0.1
  inter_agent_term_scale: 0.2
  random_gain: 0.0
  apply_kappa: false
  width_range: unlimited
  inter_agent_peer_velocity: false
sensing: {range_m: 2.2}
limits: {v_max_mps: 1.7, u_max_mps2: 0.9}
map:
  arena: {x: [-1, 1], y: [-2, 3.3]}
  obstacles:
    - {name: tri, polygon: [[0, 0], [0, 1], [1, 0]], z: [0.5, 1.5]}
    - {box: {center: [1, 2, 0.5], size: [1, 0.5, 2]}}
    - {name: pole, cylinder: {center: [3, 3, 1], radius_m: 0.2, height_m: 3}}
    - {name: ball, sphere: {center: [3, 3, 0], radius_m: 0.2}}
goal: {x: -3.5}
time: {step_s: 0.01, limit_s: 12.5}
run:
  clock: realtime
  update: sequential
  time_scale: 3
  command_timeout_s: 0.125
  stale_command: brake
  agent_timeout_s: 0.5
  startup_timeout_s: 7
)";
  const Scenario s = load(text);
  EXPECT_EQ(s.name, "odd \"name\": with # and\ttab");
  EXPECT_EQ(s.seed, 18446744073709551615u);
  const std::string yaml = to_yaml(s);
  Scenario back;
  ASSERT_NO_THROW(back = load_scenario_text(yaml, "round-trip", {}, test::shipped_sources())) << yaml;
  expect_same(back, s);
  EXPECT_EQ(to_yaml(back), yaml);
}

TEST(ScenarioYaml, GeneratedRobotsAndShapesRoundTrip) {
  for (const char* shape : {"polygon", "vshape", "line"}) {
    SCOPED_TRACE(shape);
    const Scenario s = load("robots: {count: 7}\ncontroller: {u_ref: [0.3, -0.7, 0.1]}\n",
                            {std::string("task.shape=") + shape, "task.spacing_m=0.3",
                             "task.radius_m=2.7"});
    const Scenario back = load_scenario_text(to_yaml(s), "round-trip", {}, test::shipped_sources());
    expect_same(back, s);
  }
}

// ---------------------------------------------------------------------------------------------
// Controller names

const std::string kTwoRobots = "robots:\n  starts: [[0, 0], [1, 1]]\n";

TEST(ScenarioControllerName, ExternalNamesAreStoredAndWrittenBack) {
  const Scenario s = load(kTwoRobots, {"controller.name=external:my_ctl-2"});
  EXPECT_EQ(s.controller.name.kind, ControllerKind::kExternal);
  EXPECT_EQ(s.controller.name.external, "my_ctl-2");
  EXPECT_EQ(s.controller.name.text(), "external:my_ctl-2");
  const Scenario back = load_scenario_text(to_yaml(s), "round-trip", {}, test::shipped_sources());
  EXPECT_EQ(back.controller.name, s.controller.name);
  EXPECT_EQ(load(kTwoRobots, {"controller.name=iapf"}).controller.name.kind, ControllerKind::kIapf);
  EXPECT_EQ(builtin_controller_names(), "erc, apf, iapf");
}

TEST(ScenarioControllerName, BadExternalNamesSayWhatIsAllowed) {
  for (const char* bad : {"external:My", "external:a b", "external:x.y"}) {
    SCOPED_TRACE(bad);
    const std::string set = std::string("controller.name=") + bad;
    EXPECT_EQ(error_of(kTwoRobots, {set}), "--set " + set +
                                               ": controller.name: expected external:NAME with NAME of a-z, 0-9, "
                                               "_ and -, found \"" + bad + "\"");
  }
  EXPECT_FALSE(ControllerName::parse("external:"));  // in YAML, a mapping {external: null}
  EXPECT_FALSE(ControllerName::parse("ERC"));
  EXPECT_FALSE(ControllerName::parse("externalx"));
}

}  // namespace
}  // namespace erc

namespace erc {
namespace {

const std::string kFaultsBase = "robots:\n  count: 3\n";

TEST(ScenarioFaults, AbsentMeansNoneAndWritesNoSection) {
  const Scenario s = load(kFaultsBase);
  EXPECT_TRUE(s.faults.empty());
  EXPECT_EQ(to_yaml(s).find("faults"), std::string::npos);
}

TEST(ScenarioFaults, ReadsLinksPartitionsAndProcesses) {
  const Scenario s = load(kFaultsBase + R"(faults:
  seed: 7
  network:
    - {from: "*", to: [1, world], loss: 0.2, delay_ms: 100, jitter_ms: 20}
    - {from: 2, to: 0, burst_len: 4, loss: 0.5, duplicate: 0.1, bandwidth_kbps: 64, at_s: 3, until_s: 9}
  partitions:
    - {groups: [[0, 1], [2, world]], at_s: 10, until_s: 20}
  processes:
    - {robot: 1, action: restart, at_s: 12, for_s: 3}
    - {robot: world, action: kill, at_s: 30}
)");
  const faults::NetworkFaults& n = s.faults.network;
  EXPECT_EQ(n.seed, 7u);
  ASSERT_EQ(n.links.size(), 2u);
  EXPECT_EQ(n.links[0].from.kind, faults::EndpointSet::Kind::kAll);
  EXPECT_EQ(n.links[0].to.kind, faults::EndpointSet::Kind::kList);
  EXPECT_EQ(n.links[0].to.ids, (std::vector<int>{1, faults::kWorld}));
  EXPECT_DOUBLE_EQ(n.links[0].delay_ms, 100);
  EXPECT_TRUE(std::isinf(n.links[0].window.until_s));
  EXPECT_EQ(n.links[1].from.ids, std::vector<int>{2});
  EXPECT_DOUBLE_EQ(n.links[1].burst_len, 4);
  EXPECT_DOUBLE_EQ(n.links[1].window.at_s, 3);
  EXPECT_DOUBLE_EQ(n.links[1].window.until_s, 9);
  ASSERT_EQ(n.partitions.size(), 1u);
  EXPECT_EQ(n.partitions[0].groups[1], (std::vector<int>{2, faults::kWorld}));
  ASSERT_EQ(s.faults.processes.size(), 2u);
  EXPECT_EQ(s.faults.processes[0].action, ProcessAction::kRestart);
  EXPECT_DOUBLE_EQ(s.faults.processes[0].for_s, 3);
  EXPECT_EQ(s.faults.processes[1].target, faults::kWorld);
  // And back: to_yaml gives the same faults.
  const Scenario again = load_scenario_text(to_yaml(s), "again.yaml", {}, test::shipped_sources());
  EXPECT_TRUE(scenario_differences(s, again).empty()) << to_yaml(s);
}

TEST(ScenarioFaults, OverridesReachIntoTheLists) {
  const Scenario s = load(kFaultsBase, {"faults.network[0].loss=0.3", "faults.network[0].delay_ms=50"});
  ASSERT_EQ(s.faults.network.links.size(), 1u);
  EXPECT_DOUBLE_EQ(s.faults.network.links[0].loss, 0.3);
  EXPECT_EQ(s.faults.network.links[0].from.kind, faults::EndpointSet::Kind::kAll);
  const Scenario a = load(kFaultsBase, {"faults.seed=5"});
  EXPECT_EQ(a.faults.network.seed, 5u);
  EXPECT_NE(to_yaml(a).find("faults:"), std::string::npos);  // a non-default seed is written
}

TEST(ScenarioFaults, TheFaultsSectionAloneGoesThereAndBack) {
  const Scenario s = load(kFaultsBase + R"(faults:
  seed: 3
  network: [{from: 0, to: "*", loss: 0.25, at_s: 4}]
  partitions: [{groups: [[0], [1, 2]], at_s: 5, until_s: 8}]
)");
  const std::string text = faults_yaml(s);
  EXPECT_EQ(text.rfind("faults:\n", 0), 0u) << text;
  EXPECT_EQ(text.find("robots"), std::string::npos) << text;
  Scenario plain = load(kFaultsBase);
  EXPECT_EQ(faults_yaml(plain), "");
  plain.faults = read_faults_yaml(plain, text, "live");
  EXPECT_TRUE(scenario_differences(s, plain).empty());
  EXPECT_TRUE(read_faults_yaml(plain, "", "live").empty());
}

// Each number of a link rule is read, bounded and written by the fault model's one table.
TEST(ScenarioFaults, EveryLinkNumberIsReadBoundedAndWrittenFromTheFieldTable) {
  for (const faults::LinkField& f : faults::link_fields()) {
    const std::string key = "faults.network[0]." + std::string(f.key);
    SCOPED_TRACE(key);
    const Scenario s = load(kFaultsBase, {"faults.network[0].loss=1", key + "=" + yaml::format_double(f.high)});
    ASSERT_EQ(s.faults.network.links.size(), 1u);
    EXPECT_EQ(s.faults.network.links[0].*f.member, f.high);
    expect_same(load_scenario_text(to_yaml(s), "again.yaml", {}, test::shipped_sources()), s);
    const std::string above = key + "=" + yaml::format_double(f.high * 2);
    EXPECT_EQ(error_of(kFaultsBase, {above}),
              "--set " + above + ": " + key + ": expected " + yaml::within(f.low, f.high).expected() + ", found " +
                  yaml::format_double(f.high * 2));
  }
}

// "*" is every endpoint, the world's links too; "robots" every robot and not the world.
TEST(ScenarioFaults, RobotsIsEveryRobotAndNotTheWorld) {
  const Scenario s = load(kFaultsBase + "faults:\n  network: [{from: robots, to: \"*\", loss: 0.1}]\n");
  const faults::LinkRule& r = s.faults.network.links.at(0);
  EXPECT_EQ(r.from.kind, faults::EndpointSet::Kind::kRobots);
  EXPECT_TRUE(r.from.contains(2));
  EXPECT_FALSE(r.from.contains(faults::kWorld));
  EXPECT_TRUE(r.to.contains(faults::kWorld));
  expect_same(load_scenario_text(to_yaml(s), "again.yaml", {}, test::shipped_sources()), s);
  EXPECT_NE(faults_yaml(s).find("from: robots"), std::string::npos) << faults_yaml(s);
}

TEST(ScenarioFaults, AFaultsSectionAloneIsCheckedAgainstTheRobots) {
  const Scenario s = load(kFaultsBase);
  try {
    read_faults_yaml(s, "faults:\n  network: [{from: 7, to: 0, loss: 0.1}]\n", "live");
    FAIL() << "robot 7 accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("live:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_faults_yaml(s, "robots: {count: 2}\n", "live"), ScenarioError);
  EXPECT_THROW(read_faults_yaml(s, "- 1\n", "live"), ScenarioError);
}

struct FaultErrorCase {
  const char* name;
  std::string faults;
  std::string message;
};

class ScenarioFaultErrorTest : public ::testing::TestWithParam<FaultErrorCase> {};

TEST_P(ScenarioFaultErrorTest, NamesLineKeyExpectedAndFound) {
  const FaultErrorCase& c = GetParam();
  EXPECT_EQ(error_of(kFaultsBase + "faults:\n" + c.faults), c.message);
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, ScenarioFaultErrorTest,
    ::testing::Values(
        FaultErrorCase{"loss_above_one", "  network: [{loss: 1.5}]\n",
                       "test.yaml:4: faults.network[0].loss: expected a number in [0, 1], found 1.5"},
        FaultErrorCase{"unknown_robot", "  network: [{from: 7, loss: 0.1}]\n",
                       "test.yaml:4: faults.network[0].from: expected a robot id of the scenario (0, 1, 2) or "
                       "world, found 7"},
        FaultErrorCase{"burst_too_short", "  network: [{loss: 0.5, burst_len: 1.5}]\n",
                       "test.yaml:4: faults.network[0].burst_len: expected 1 or at least 1 / (1 - loss) = 2, "
                       "found 1.5"},
        FaultErrorCase{"until_before_at", "  network: [{loss: 0.1, at_s: 5, until_s: 5}]\n",
                       "test.yaml:4: faults.network[0].until_s: expected a number > 5, found 5"},
        FaultErrorCase{"unknown_key", "  network: [{los: 0.1}]\n",
                       "test.yaml:4: faults.network[0].los: expected one of from, to, loss, burst_len, delay_ms, "
                       "jitter_ms, duplicate, bandwidth_kbps, at_s, until_s, found los"},
        FaultErrorCase{"link_to_itself", "  network: [{from: 1, to: [1], loss: 0.1}]\n",
                       "test.yaml:4: faults.network[0].to: expected a receiver other than the only sender 1 (a link "
                       "joins two endpoints), found a sequence [1]"},
        FaultErrorCase{"world_to_world", "  network: [{from: world, to: world, loss: 0.1}]\n",
                       "test.yaml:4: faults.network[0].to: expected a receiver other than the only sender world (a "
                       "link joins two endpoints), found \"world\""},
        FaultErrorCase{"one_group", "  partitions: [{groups: [[0, 1, 2]]}]\n",
                       "test.yaml:4: faults.partitions[0].groups: expected at least 2 groups of endpoints "
                       "[[ids], ...], found a sequence [[0, 1, 2]]"},
        FaultErrorCase{"robot_in_two_groups", "  partitions:\n    - groups: [[0, 1], [1, 2]]\n",
                       "test.yaml:5: faults.partitions[0].groups[1][0]: expected each endpoint in one group, "
                       "found 1 (already in faults.partitions[0].groups[0])"},
        FaultErrorCase{"pause_without_duration", "  processes:\n    - {robot: 1, action: pause, at_s: 3}\n",
                       "test.yaml:5: faults.processes[0].for_s: expected how long, for pause, found none"},
        FaultErrorCase{"pause_the_world", "  processes:\n    - {robot: world, action: pause, at_s: 3, for_s: 1}\n",
                       "test.yaml:5: faults.processes[0].action: expected kill for the world, found pause"},
        FaultErrorCase{"bad_action", "  processes:\n    - {robot: 1, action: freeze, at_s: 3}\n",
                       "test.yaml:5: faults.processes[0].action: expected one of kill, pause, restart, found "
                       "\"freeze\""}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace erc

namespace erc {
namespace {

// Values and sizes no robot, arena or run has are errors naming the key, not runs that take the
// machine's memory or time, or end wrong (each case was once run).
TEST(ScenarioLimits, AbsurdValuesAndSizesAreRefused) {
  EXPECT_EQ(error_of("robots:\n  starts: [[0, 9.2e18, 0]]\n"),
            "test.yaml:2: robots.starts[0][1]: expected a number in [-1000000, 1000000], found 9.2e18");
  EXPECT_EQ(error_of("robots: {count: 10000}\n"), "test.yaml:1: robots.count: expected a robot count from 1 to 1000, found 10000");
  EXPECT_EQ(error_of(kBase, {"time.limit_s=1e12"}),
            "--set time.limit_s=1e12: time.limit_s: expected a number in (0, 10000000], found 1e12");
  // Within both ranges, but more steps than a run counts: once the count wrapped and the run
  // ended as a timeout after one step.
  EXPECT_EQ(error_of("robots: {count: 2}\ntime: {step_s: 0.00001, limit_s: 10000000}\n"),
            "test.yaml:2: time.limit_s: expected at most 100000000 steps of time.step_s = 1e-05 s, found 1e+07 s "
            "(1e+12 steps)");
  std::string starts = "robots:\n  starts: [";
  for (int i = 0; i < 1001; ++i) starts += (i ? ", [" : "[") + std::to_string(i) + ", 1]";
  EXPECT_EQ(error_of(starts + "]\n"), "test.yaml:2: robots.starts: expected at most 1000 robots, found 1001");
  std::string obstacles = "robots: {count: 1}\nmap:\n  obstacles:\n";
  for (int i = 0; i < 10001; ++i) obstacles += "    - {name: o, sphere: {center: [0, 0, 0], radius_m: 1}}\n";
  EXPECT_EQ(error_of(obstacles), "test.yaml:4: map.obstacles: expected at most 10000 obstacles, found 10001");
  std::string polygon = "{name: p, polygon: [";
  for (int i = 0; i < 1001; ++i) {
    const double a = 2 * M_PI * i / 1001;
    polygon += (i ? ", [" : "[") + yaml::format_double(std::cos(a)) + ", " + yaml::format_double(std::sin(a)) + "]";
  }
  EXPECT_EQ(error_of(one_obstacle(polygon + "]}")),
            "test.yaml:4: map.obstacles[0].polygon: expected a polygon of at most 1000 points, found 1001 points");
}

TEST(ScenarioLimits, AFileLargerThan16MiBIsRefusedUnread) {
  const std::string path = ::testing::TempDir() + "/huge.yaml";
  {
    std::ofstream out(path);
    out << "robots: {count: 1}\n# " << std::string(17 * 1024 * 1024, 'x') << "\n";
  }
  EXPECT_EQ(error_of_file(path), path + ": expected a file of at most 16 MiB, found a larger one");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace erc
