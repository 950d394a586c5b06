#include "common/presets.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace erc {
namespace {

std::string error_of(const std::string& text) {
  try {
    read_presets(text, "presets.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "read without error:\n" << text;
  return "";
}

TEST(Presets, ReadTheirDescriptionsAndSettings) {
  const Presets ok = read_presets("a:\n  description: d\n  set: [x.y=1, z=2]\nb: {set: w=3}\n", "presets.yaml");
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok.at("a").name, "a");
  EXPECT_EQ(ok.at("a").description, "d");
  EXPECT_EQ(ok.at("a").set, (std::vector<std::string>{"x.y=1", "z=2"}));
  EXPECT_EQ(ok.at("b").set, (std::vector<std::string>{"w=3"}));
  ASSERT_EQ(ok.at("a").set_locs.size(), 2u);
  EXPECT_EQ(ok.at("a").set_locs[1].origin, "presets.yaml");
  EXPECT_EQ(ok.at("a").set_locs[1].line, 3);
  EXPECT_EQ(setting_key(" controller.lambda =8"), "controller.lambda");
}

// A base's settings, less the dropped keys, with the preset's own changing those of the same key
// in place (and keeping their own line) and adding the others after them; through any number of
// bases, in any order of the file.
TEST(Presets, ABaseGivesItsSettingsLessTheDroppedOnesWithTheOwnOnesChangingOrAdding) {
  const Presets p = read_presets(
      "c:\n  base: b\n  drop: [k.y]\n  set: [k.z=30, k.w=4]\n"
      "a:\n  set:\n    - k.x=1\n    - k.y=2\n    - k.z=3\n"
      "b:\n  base: a\n  set: k.v=5\n",
      "presets.yaml");
  EXPECT_EQ(p.at("b").set, (std::vector<std::string>{"k.x=1", "k.y=2", "k.z=3", "k.v=5"}));
  EXPECT_EQ(p.at("c").set, (std::vector<std::string>{"k.x=1", "k.z=30", "k.v=5", "k.w=4"}));
  EXPECT_EQ(p.at("c").set_locs[0].line, 7);  // a's
  EXPECT_EQ(p.at("c").set_locs[1].line, 4);  // c's own
  const Presets drop_all = read_presets("a: {set: [x=1]}\nb: {base: a, drop: x}\n", "presets.yaml");
  EXPECT_TRUE(drop_all.at("b").set.empty());
}

TEST(Presets, ErrorsNameFileLineAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"- a\n", "presets.yaml:1: (top level): expected a mapping of preset names, found a sequence [a]"},
      {"safe:\n  set: []\n  sett: [a=1]\n",
       "presets.yaml:3: safe.sett: expected one of description, base, drop, set, found sett"},
      {"safe:\n  set: {a: 1}\n", "presets.yaml:2: safe.set: expected a list of overrides, found a mapping {a: 1}"},
      {"safe:\n  set:\n    - a=1\n    - [b]\n",
       "presets.yaml:4: safe.set[1]: expected an override key=value, found a sequence [b]"},
      {"safe: 3\n", "presets.yaml:1: safe: expected a mapping of description, base, drop, set, found \"3\""},
      {"safe: {description: [a]}\n", "presets.yaml:1: safe.description: expected a string, found a sequence [a]"},
      {"safe: {}\nsafe: {}\n", "presets.yaml:2: safe: expected each preset at most once, found safe again"},
      // Bases.
      {"a: {set: [x=1]}\nb:\n  base: nope\n",
       "presets.yaml:3: b.base: expected a preset of this file (a, b), found nope"},
      {"a: {base: [b]}\n", "presets.yaml:1: a.base: expected a preset's name, found a sequence [b]"},
      {"a:\n  base: a\n", "presets.yaml:2: a.base: expected a chain of bases that ends, found a -> a"},
      {"a:\n  base: b\nb:\n  base: c\nc:\n  base: a\n",
       "presets.yaml:2: a.base: expected a chain of bases that ends, found a -> b -> c -> a"},
      {"x:\n  base: a\na:\n  base: b\nb:\n  base: a\n",
       "presets.yaml:2: x.base: expected a chain of bases that ends, found x -> a -> b -> a"},
      {"a: {set: [x=1, y=2]}\nb:\n  base: a\n  drop:\n    - y\n    - z\n",
       "presets.yaml:6: b.drop[1]: expected a key that a sets, found z"},
      {"a: {set: [x=1]}\nb:\n  drop: [x]\n", "presets.yaml:3: b.drop: expected drop only with a base, found no base"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_EQ(error_of(text), message);
  }
}

TEST(Presets, AFileSourceReadsTheFileOnlyWhenAskedAndOnce) {
  const std::string path = ::testing::TempDir() + "/presets-" + std::to_string(::getpid()) + ".yaml";
  const PresetsSource missing = presets_file(path);  // not there yet: not read yet
  std::ofstream(path) << "a: {set: [x=1]}\n";
  const PresetsSource source = presets_file(path);
  EXPECT_EQ(source().at("a").set, (std::vector<std::string>{"x=1"}));
  std::ofstream(path) << "b: {}\n";
  EXPECT_EQ(source().count("a"), 1u);  // read once
  std::filesystem::remove(path);
  try {
    presets_file(path)();
    ADD_FAILURE() << "read a file that is not there";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot read: ", 0), 0u) << e.what();
  }
}

// Each ablation of the shipped file is `safe` less one setting (safe-no-stall-escape less the
// pocket escape too, safe-no-liveness less every liveness addition), and
// safe-slots is `safe` and the slot agreement.
TEST(ShippedPresets, AblationsAreSafeLessWhatTheyDrop) {
  const Presets p = load_presets(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml");
  const std::vector<std::string>& safe = p.at("safe").set;
  ASSERT_EQ(safe.size(), 14u);
  const auto less = [&](std::vector<std::string> keys) {
    std::vector<std::string> out;
    for (const std::string& s : safe) {
      if (std::find(keys.begin(), keys.end(), setting_key(s)) == keys.end()) out.push_back(s);
    }
    return out;
  };
  EXPECT_EQ(p.at("safe-no-speed-cap").set, less({"controller.speed_cap"}));
  EXPECT_EQ(p.at("safe-at-1mps").set, less({"controller.v_ref_mps"}));
  std::vector<std::string> late = safe;
  late.push_back("controller.own_state_prediction=true");
  late.push_back("controller.latency_cap=true");
  EXPECT_EQ(p.at("safe-late-loop").set, late);
  std::vector<std::string> no_prediction = safe;
  no_prediction.push_back("controller.latency_cap=true");
  EXPECT_EQ(p.at("safe-late-loop-no-prediction").set, no_prediction);
  EXPECT_EQ(p.at("safe-no-liveness").set, less({"controller.fit_trigger", "controller.stall_escape",
                                                "controller.pocket_escape", "controller.wait_past_narrow"}));
  EXPECT_EQ(p.at("safe-no-stall-escape").set, less({"controller.stall_escape", "controller.pocket_escape"}));
  EXPECT_EQ(p.at("safe-no-pocket-escape").set, less({"controller.pocket_escape"}));
  EXPECT_EQ(p.at("safe-no-wait-past-narrow").set, less({"controller.wait_past_narrow"}));
  EXPECT_EQ(p.at("safe-no-tracking").set, less({"controller.track_sensed_robots"}));
  std::vector<std::string> slots = safe;
  slots.push_back("controller.slot_assignment=true");
  EXPECT_EQ(p.at("safe-slots").set, slots);
  std::vector<std::string> sequential = p.at("published").set;
  sequential.push_back("run.update=sequential");
  EXPECT_EQ(p.at("published-sequential").set, sequential);
}

}  // namespace
}  // namespace erc
