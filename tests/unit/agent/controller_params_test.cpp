#include "agent/controller_params.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "agent/controller.h"

namespace erc::agent {
namespace {

const std::string kRobots = "robots: {count: 2}\n";

Scenario load(const std::string& text, const ControllerCatalog* catalog = &controller_catalog()) {
  return load_scenario_text(kRobots + text, "test.yaml", {}, {nullptr, catalog});
}

TEST(ControllerParams, TheBuiltInControllersShareOneTable) {
  for (const char* name : {"erc", "apf", "iapf"}) EXPECT_EQ(controller_catalog().find(name), builtin_table()) << name;
  const Scenario s = load("controller: {name: apf, lambda: 9, width_range: unlimited, v_ref_mps: 1.5}\n");
  EXPECT_EQ(s.controller.table, builtin_table());
  const ControllerParams p = builtin_params(s);
  EXPECT_EQ(p.lambda, 9.0);
  EXPECT_EQ(p.width_range, WidthRange::kUnlimited);
  EXPECT_EQ(p.name.text(), "apf");
  EXPECT_EQ(p.v_ref_mps, 1.5);  // every controller's, copied in
  EXPECT_EQ(p.u_ref, Vec3(1, 0, 0));
}

// The stall escape's settings are written with the escape off too when they are not the defaults
// (found by fuzz.scenario: a window set with the escape off read back as the default), and left
// out when they are, so that older recordings' scenario.yaml stay as they were.
TEST(ControllerParams, TheEscapesSettingsRoundTripWithTheEscapeOff) {
  const Scenario set = load("controller: {name: erc, stall_window_s: 0.9, escape_exit_m: 2}\n");
  const std::string text = to_yaml(set);
  EXPECT_NE(text.find("stall_window_s: 0.9"), std::string::npos) << text;
  EXPECT_EQ(text.find("stall_progress_m"), std::string::npos) << text;
  EXPECT_EQ(text.find("stall_escape"), std::string::npos) << text;
  EXPECT_TRUE(load_scenario_text(text, "again.yaml", {}, {nullptr, &controller_catalog()}) == set);
  EXPECT_EQ(to_yaml(load("controller: {name: erc}\n")).find("stall_"), std::string::npos);
}

TEST(ControllerParams, AnotherControllersScenarioHasTheDefaultsWithItsMigration) {
  Scenario s;
  s.controller.name = {ControllerKind::kExternal, "x"};
  s.controller.v_ref_mps = 0.5;
  const ControllerParams p = builtin_params(s);
  EXPECT_EQ(p.lambda, BuiltinParams{}.lambda);
  EXPECT_EQ(p.v_ref_mps, 0.5);
  EXPECT_EQ(builtin_params(Scenario{}).lambda, 8.0);  // made in code: the defaults
}

TEST(ControllerParams, BuiltInKeysReadWithoutTheTableAreAMistakeNotDefaults) {
  const Scenario s = load("controller: {lambda: 9}\n", nullptr);
  try {
    builtin_params(s);
    FAIL() << "no throw";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "controller erc: its keys were read without the built-in controllers' table");
  }
}

TEST(ControllerParams, AScenarioMadeInCodeGetsTheTableToSetItsParameters) {
  Scenario s = load("");
  Scenario made;
  made.name = s.name;
  made.robots = s.robots;
  made.task = s.task;
  mutable_builtin_params(made).speed_cap = true;
  EXPECT_EQ(made.controller.table, builtin_table());
  EXPECT_EQ(scenario_differences(s, made), std::vector<std::string>{"controller.speed_cap: false vs true"});
}

struct GainParams {
  double gain = 0.5;
};

// (Registered as "fixed", the name the controller registry's tests register, so that the
// names this program runs stay theirs.)
TEST(ControllerParams, ARegisteredControllerDeclaresKeysOfItsOwn) {
  const auto table = controller_table<GainParams>(
      {keys::number("gain", param(&GainParams::gain), yaml::kGain, "the registered controller's gain")});
  const ControllerFactory none = [](const ControllerContext&) -> std::unique_ptr<Controller> { return nullptr; };
  register_controller("fixed", none, table);
  EXPECT_EQ(controller_catalog().find("external:fixed"), table);
  const Scenario s = load("controller: {name: external:fixed, gain: 4}\n");
  const ControllerContext ctx = make_context(s, 0);
  EXPECT_EQ(ctx.own_params<GainParams>().gain, 4.0);
  EXPECT_EQ(ctx.params.name.text(), "external:fixed");
  try {
    load("controller: {name: external:fixed, lambda: 8}\n");
    FAIL() << "no throw";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "test.yaml:2: controller.lambda: expected one of name, v_ref_mps, u_ref, gain, found lambda");
  }
  // Registered without parameters: it has no keys of its own.
  register_controller("fixed", none);
  EXPECT_THROW(load("controller: {name: external:fixed, gain: 4}\n"), ScenarioError);
  EXPECT_NO_THROW(load("controller: {name: external:fixed, v_ref_mps: 2}\n"));
}

TEST(ControllerParams, ProgramsReadScenariosWithThePresetsFileAndThisCatalog) {
  const ScenarioSources sources = scenario_sources(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml");
  EXPECT_EQ(sources.controllers, &controller_catalog());
  ASSERT_TRUE(sources.presets);
  EXPECT_EQ(sources.presets().count("safe"), 1u);
}

}  // namespace
}  // namespace erc::agent
