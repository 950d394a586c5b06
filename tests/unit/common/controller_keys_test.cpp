// A controller's own keys (common/controller_keys.h): read, checked, written and listed with the
// scenario's key machinery when the program has the controller's table, kept as given otherwise.
#include "common/controller_keys.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace erc {
namespace {

struct TestParams {
  double gain = 2.0;
  bool on = false;
};

const std::shared_ptr<const ControllerTable>& test_table() {
  static const auto table = controller_table<TestParams>(
      {keys::number("gain", param(&TestParams::gain), yaml::kGain, "a gain"),
       keys::flag("on", param(&TestParams::on), "a switch")});
  return table;
}

const ControllerCatalog& test_catalog() {
  static const ControllerCatalog catalog = [] {
    ControllerCatalog c;
    c.add("external:test", test_table());
    return c;
  }();
  return catalog;
}

const std::string kRobots = "robots: {count: 2}\n";

Scenario load(const std::string& text, const ControllerCatalog* catalog = &test_catalog(), const Overrides& o = {}) {
  return load_scenario_text(kRobots + text, "test.yaml", o, {nullptr, catalog});
}

std::string error_of(const std::string& text, const Overrides& o = {}) {
  try {
    load(text, &test_catalog(), o);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ControllerKeys, ATablesKeysAreReadIntoItsParametersAndWrittenAfterTheCommonOnes) {
  const Scenario s = load("controller:\n  name: external:test\n  gain: 3\n");
  EXPECT_EQ(s.controller.table, test_table());
  EXPECT_EQ(s.controller.params_as<TestParams>().gain, 3.0);
  EXPECT_FALSE(s.controller.params_as<TestParams>().on);
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("controller:\n  name: external:test\n  v_ref_mps: 1\n  u_ref: [1, 0, 0]\n  gain: 3\n  on: false\n"),
            std::string::npos)
      << yaml;
  const Scenario back = load_scenario_text(yaml, "again.yaml", {}, {nullptr, &test_catalog()});
  EXPECT_EQ(scenario_differences(back, s), std::vector<std::string>{});
  Scenario changed = s;
  changed.controller.params_as<TestParams>().on = true;
  EXPECT_EQ(scenario_differences(s, changed), std::vector<std::string>{"controller.on: false vs true"});
}

TEST(ControllerKeys, ErrorsNameFileLineAndKeyAsForEveryKey) {
  EXPECT_EQ(error_of("controller:\n  name: external:test\n  lambda: 8\n"),
            "test.yaml:4: controller.lambda: expected one of name, v_ref_mps, u_ref, gain, on, found lambda");
  EXPECT_EQ(error_of("controller: {name: external:test}\n", {"controller.gain=-1"}),
            "--set controller.gain=-1: controller.gain: expected a number in [0, 1000000], found -1");
}

TEST(ControllerKeys, TheKeyTableListsEveryTablesKeys) {
  std::vector<std::string> paths;
  for (const ScenarioKey& k : scenario_keys(&test_catalog())) {
    if (k.path.starts_with("controller.")) paths.push_back(k.path + " = " + k.default_value);
  }
  EXPECT_EQ(paths, (std::vector<std::string>{"controller.name = erc", "controller.v_ref_mps = 1",
                                             "controller.u_ref = [1, 0, 0]", "controller.gain = 2",
                                             "controller.on = false"}));
}

// A program without the controller's table (one that does not run it) keeps its keys as the file
// gives them, writes them back so and leaves their check to the program that runs it.
TEST(ControllerKeys, WithoutTheTableTheKeysAreKeptAsGiven) {
  const std::string text = "controller:\n  name: external:other\n  gain: -3.50\n  list: [a, \"b, c\", {k: 1}]\n  none:\n";
  for (const ControllerCatalog* catalog : {&test_catalog(), static_cast<const ControllerCatalog*>(nullptr)}) {
    const Scenario s = load(text, catalog);
    const std::string yaml = to_yaml(s);
    EXPECT_NE(yaml.find("  u_ref: [1, 0, 0]\n  gain: -3.50\n  list: [a, \"b, c\", {k: 1}]\n  none:\n"), std::string::npos)
        << yaml;
    const Scenario back = load_scenario_text(yaml, "again.yaml", {}, {nullptr, catalog});
    EXPECT_EQ(scenario_differences(back, s), std::vector<std::string>{});
    EXPECT_EQ(to_yaml(back), yaml);
  }
  // A controller the program knows, read by one that does not: its keys as given, and only those.
  const Scenario given = load("controller: {name: external:test, gain: 3.0}\n", nullptr);
  const Scenario typed = load("controller: {name: external:test, gain: 3.0}\n");
  EXPECT_EQ(scenario_differences(given, typed),
            (std::vector<std::string>{"controller.gain: 3.0 vs 3", "controller.on: none vs false"}));
}

TEST(ControllerKeys, ACatalogFindsTablesByNameAndListsEachOnce) {
  ControllerCatalog c;
  const auto other = controller_table<TestParams>({});
  c.add("erc", test_table());
  c.add("apf", test_table());
  c.add("external:x", other);
  c.add("external:x", test_table());  // again: the newest
  EXPECT_EQ(c.find("apf"), test_table());
  EXPECT_EQ(c.find("external:x"), test_table());
  EXPECT_EQ(c.find("iapf"), nullptr);
  EXPECT_EQ(c.tables(), (std::vector<std::shared_ptr<const ControllerTable>>{test_table()}));
}

}  // namespace
}  // namespace erc
