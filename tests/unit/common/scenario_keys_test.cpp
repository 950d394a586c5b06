// The description of the scenario's keys (common/scenario_keys.h): every key read, written,
// compared and listed from one entry, and the manual's key table (docs/scenarios.md) generated from it.
#include "common/scenario_keys.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/unit/shipped_sources.h"

namespace erc {
namespace {

Scenario load(const std::string& text, const Overrides& overrides = {}) {
  return load_scenario_text(text, "test.yaml", overrides, test::shipped_sources());
}

std::string format_double_for_test(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// The controller's keys in the description's order.
std::string controller_keys() {
  std::string out;
  for (const ScenarioKey& k : scenario_keys(&test::builtin_catalog())) {
    if (k.path.starts_with("controller.")) out += (out.empty() ? "" : ", ") + k.path.substr(11);
  }
  return out;
}

TEST(ScenarioDescription, EveryKeyHasATypeAndOneDocLine) {
  const std::vector<ScenarioKey> keys = scenario_keys(&test::builtin_catalog());
  ASSERT_GT(keys.size(), 50u);
  for (const ScenarioKey& k : keys) {
    SCOPED_TRACE(k.path);
    EXPECT_FALSE(k.type.empty());
    EXPECT_FALSE(k.doc.empty());
    EXPECT_EQ(k.doc.find('\n'), std::string::npos);
    EXPECT_EQ(std::count_if(keys.begin(), keys.end(), [&](const ScenarioKey& o) { return o.path == k.path; }), 1);
  }
}

const std::string kTwoRobots = "robots:\n  starts: [[0, 0], [1, 1]]\n";

// Plain keys: those an override can give directly (not inside list items).
bool plain_key(const ScenarioKey& k) { return k.path.find("[]") == std::string::npos; }

TEST(ScenarioDescription, EveryDefaultReadsBackAsTheDefault) {
  const Scenario base = load(kTwoRobots);
  int checked = 0;
  for (const ScenarioKey& k : scenario_keys(&test::builtin_catalog())) {
    if (!plain_key(k) || k.default_value.empty()) continue;
    SCOPED_TRACE(k.path);
    const Scenario given = load(kTwoRobots, {k.path + "=" + k.default_value});
    EXPECT_EQ(scenario_differences(given, base), std::vector<std::string>{});
    ++checked;
  }
  EXPECT_GT(checked, 40);
  // And the defaults are what to_yaml writes for a scenario that gives none.
  const std::string yaml = to_yaml(base);
  EXPECT_NE(yaml.find("  lambda: 8\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  arena: {x: [-20, 25], y: [0, 6.5]}\n"), std::string::npos) << yaml;
}

// Another value a key may take than the one in `s`: for numbers, flags and choices it is
// derived from the description, so a new key of these kinds needs nothing here.
std::string other_value(const ScenarioKey& k) {
  if (k.type == "number") {
    const double d = std::stod(k.default_value);
    return d == 0.0 ? "1" : format_double_for_test(d * 0.5);
  }
  if (k.type == "true | false") return k.default_value == "true" ? "false" : "true";
  if (k.type.find(" | ") != std::string::npos) {
    const std::string first = k.type.substr(0, k.type.find(" | "));
    const std::size_t second_start = k.type.find(" | ") + 3;
    const std::string second = k.type.substr(second_start, k.type.find(" | ", second_start) - second_start);
    return k.default_value == first ? second : first;
  }
  return "";
}

TEST(ScenarioDescription, EqualityDetectsAChangeOfEveryKey) {
  const std::string text =
      kTwoRobots + "task: {shape: offsets, offsets: [[0, 0], [1, 0]]}\n"
      "map: {obstacles: [{name: a, box: {center: [5, 2, 0], size: [1, 1, 1]}}]}\n";
  const Scenario base = load(text);
  // The keys whose other value is not a number, flag or choice of the default.
  const std::map<std::string, std::function<void(Scenario&)>> special = {
      {"name", [](Scenario& s) { s.name = "other"; }},
      {"seed", [](Scenario& s) { s.seed = 2; }},
      {"robots.count", [](Scenario& s) { s.robots.push_back({2, Vec3(2, 2, 0)}); }},
      {"robots.starts", [](Scenario& s) { s.robots[1].start.z() = 1.0; }},
      {"robots.list", [](Scenario& s) { s.robots[1].id = 5; }},
      {"task.shape", [](Scenario& s) { s.task.shape = TaskShape::kLine; }},
      {"task.offsets", [](Scenario& s) { s.task.offsets[1].y() = 0.5; }},
      {"controller.name", [](Scenario& s) { s.controller.name = ControllerName{ControllerKind::kExternal, "x"}; }},
      {"controller.u_ref", [](Scenario& s) { s.controller.u_ref = Vec3(0, 1, 0); }},
      {"map.arena.x", [](Scenario& s) { s.map.x_max_m = 30.0; }},
      {"map.arena.y", [](Scenario& s) { s.map.y_min_m = -1.0; }},
      {"map.obstacles", [](Scenario& s) { s.map.obstacles[0].size_m.z() = 2.0; }},
      {"faults.seed", [](Scenario& s) { s.faults.network.seed = 2; }},
      {"faults.network", [](Scenario& s) { s.faults.network.links.push_back({}); }},
      {"faults.partitions", [](Scenario& s) { s.faults.network.partitions.push_back({{{0}, {1}}, {}}); }},
      {"faults.processes", [](Scenario& s) { s.faults.processes.push_back({}); }},
      {"faults.hosts", [](Scenario& s) { s.faults.hosts.push_back({}); }},
      {"run.security", [](Scenario& s) { s.run.security = "certs"; }},
  };
  int checked = 0;
  for (const ScenarioKey& k : scenario_keys(&test::builtin_catalog())) {
    // A preset is no part of the resolved scenario: its settings are (ScenarioPreset tests).
    if (!plain_key(k) || k.path == "preset") continue;
    SCOPED_TRACE(k.path);
    Scenario changed = base;
    if (const auto it = special.find(k.path); it != special.end()) {
      it->second(changed);
    } else {
      const std::string other = other_value(k);
      ASSERT_FALSE(other.empty()) << "give " << k.path << " a changed value in `special`";
      changed = load(text, {k.path + "=" + other});
    }
    EXPECT_FALSE(changed == base);
    const std::vector<std::string> diff = scenario_differences(base, changed);
    EXPECT_TRUE(std::any_of(diff.begin(), diff.end(), [&](const std::string& d) { return d.starts_with(k.path + ": "); }))
        << ::testing::PrintToString(diff);
    ++checked;
  }
  EXPECT_GT(checked, 45);
  // Where a scenario came from is not what it is.
  Scenario moved = base;
  moved.source_path = "elsewhere.yaml";
  EXPECT_TRUE(moved == base);
}

TEST(ScenarioDescription, ControllerKeysKeepTheirFileOrder) {
  // The shipped keys, in the order files and to_yaml give them; new keys go after these.
  EXPECT_EQ(controller_keys().substr(0, controller_keys().find(", slot_assignment") + 17),
            "name, v_ref_mps, u_ref, d_ref_m, lambda, alert_radius_m, k_f, k_t, k_o, k_i, "
            "obstacle_term_scale, inter_agent_term_scale, random_gain, apply_kappa, width_range, "
            "inter_agent_peer_velocity, brake_aware_alert, speed_cap, speed_cap_margin_m, "
            "speed_cap_decel_fraction, peer_velocity_approach_only, slot_assignment");
}

TEST(ScenarioDescription, DifferencesNameKeyAndBothValues) {
  const Scenario a = load(kTwoRobots);
  Scenario b = a;
  agent::mutable_builtin_params(b).lambda = 9.5;
  b.map.arena_walls = true;
  EXPECT_EQ(scenario_differences(a, b),
            (std::vector<std::string>{"controller.lambda: 8 vs 9.5", "map.arena.walls: false vs true"}));
  b = a;
  b.robots[1].start.x() = 3;
  EXPECT_EQ(scenario_differences(a, b),
            (std::vector<std::string>{"robots.starts: [[0, 0, 0], [1, 1, 0]] vs [[0, 0, 0], [3, 1, 0]]",
                                      "robots.list: [{id: 0, start: [0, 0, 0]}, {id: 1, start: [1, 1, 0]}] vs "
                                      "[{id: 0, start: [0, 0, 0]}, {id: 1, start: [3, 1, 0]}]"}));
}

// The manual's table of every key (docs/scenarios.md, between its keys markers) is the generated one.
TEST(ScenarioDescription, DocsKeyTableIsTheGeneratedOne) {
  std::ifstream in(std::string(ERC_SOURCE_DIR) + "/docs/scenarios.md");
  ASSERT_TRUE(in) << "docs/scenarios.md not found";
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open = "<!-- keys -->\n", close = "<!-- /keys -->";
  const std::size_t begin = readme.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = readme.find(close, begin);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(readme.substr(begin + open.size(), end - begin - open.size()), scenario_keys_markdown(&test::builtin_catalog()))
      << "regenerate it: erc-sim --describe-keys";
}

TEST(ScenarioDescription, MarkdownRowsEscapeBars) {
  const std::string md = scenario_keys_markdown(&test::builtin_catalog());
  EXPECT_EQ(md.substr(0, md.find('\n')), "| key | type | default | bounds | doc |");
  EXPECT_NE(md.find("| `run.clock` | lockstep \\| realtime | `lockstep` |  | "), std::string::npos) << md;
  EXPECT_NE(md.find("| `controller.speed_cap_decel_fraction` | number | `0.9` | (0, 1] | "), std::string::npos);
  EXPECT_NE(md.find("| `map.obstacles[].box.size` | "), std::string::npos);
}

}  // namespace
}  // namespace erc
