#include "tests/programs/rogue/attacks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/sample_check.h"
#include "tests/unit/shipped_sources.h"

namespace erc::rogue {
namespace {

Scenario pentagon() { return load_scenario(std::string(ERC_SCENARIO_DIR) + "/safe-pentagon.yaml", {},
                                           test::shipped_sources()); }

Sight sight_at(std::int64_t step) {
  Sight s;
  s.step = step;
  for (int id = 0; id < 5; ++id) s.states[id] = {77, 100, step, 5, Vec3(id, 1, 0), Vec3(1, 0, 0)};
  return s;
}

TEST(RogueAttacks, EveryKindInTurnThenTheNextRobot) {
  const Scenario sc = pentagon();
  const std::vector<Kind> all = kinds(false);
  EXPECT_EQ(all.size(), 16u);
  std::map<Topic, std::uint64_t> seq;
  for (std::uint64_t i = 0; i < all.size(); ++i) {
    const Attack a = make_attack(sc, sight_at(40), i, all, std::nullopt, 9, seq);
    EXPECT_EQ(a.kind, all[i]);
    EXPECT_TRUE(a.robot_id == 0 || a.kind == Kind::kUnknownId) << kind_name(a.kind);
  }
  EXPECT_EQ(make_attack(sc, sight_at(40), all.size(), all, std::nullopt, 9, seq).robot_id, 1);
  // The rogue numbers its own samples per topic; replays carry the robot's own numbers.
  std::map<Topic, std::uint64_t> fresh;
  const Attack replay = make_attack(sc, sight_at(40), 9, all, std::nullopt, 9, fresh);
  ASSERT_EQ(replay.kind, Kind::kReplay);
  EXPECT_EQ(replay.incarnation, 77u);
  EXPECT_EQ(replay.seq, 100u);
  EXPECT_TRUE(fresh.empty());
}

// The broken kinds fail the receivers' content checks by themselves; the plausible ones pass
// them (only the sender gives them away).
TEST(RogueAttacks, BrokenKindsFailTheContentChecksPlausibleOnesPassThem) {
  const Scenario sc = pentagon();
  const checks::Envelope e = checks::Envelope::of(sc);
  const std::vector<Kind> all = kinds(false), broken = kinds(true);
  std::map<Topic, std::uint64_t> seq;
  for (std::uint64_t i = 0; i < all.size(); ++i) {
    const Attack a = make_attack(sc, sight_at(40), i, all, std::nullopt, 9, seq);
    std::optional<checks::Reason> r;
    if (a.topic == Topic::kState) {
      r = checks::check_state(e, a.robot_id, a.step, a.step, a.position, a.velocity, a.kappa, a.leader);
      if (!r) r = checks::check_step(checks::peer_state_window(40, true, sc.step_s, 0.5), a.step);
    } else if (a.topic == Topic::kCommand) {
      r = checks::check_command(e, a.robot_id, a.step, a.acceleration, a.kappa, a.leader);
    }
    const bool is_broken = std::find(broken.begin(), broken.end(), a.kind) != broken.end();
    EXPECT_EQ(r.has_value(), is_broken) << kind_name(a.kind);
  }
}

TEST(RogueAttacks, AnImpersonatorSendsOnlyBrokenSamplesAboutItsRobot) {
  const Scenario sc = pentagon();
  const std::vector<Kind> broken = kinds(true);
  std::map<Topic, std::uint64_t> seq;
  for (std::uint64_t i = 0; i < 40; ++i) {
    const Attack a = make_attack(sc, sight_at(40), i, broken, 2, 9, seq);
    EXPECT_TRUE(a.robot_id == 2 || a.kind == Kind::kUnknownId);
    EXPECT_TRUE(a.topic == Topic::kState || a.topic == Topic::kCommand);
  }
}

// A secure swarm's member may write its own topics only: states and commands, every kind of them.
TEST(RogueAttacks, KindsOnTopicsKeepEveryKindOfThoseTopics) {
  const std::vector<Kind> on = kinds_on({Topic::kState, Topic::kCommand});
  EXPECT_EQ(on.size(), 13u);  // 10 on states, 3 on commands
  std::map<Topic, std::uint64_t> seq;
  for (std::uint64_t i = 0; i < on.size(); ++i) {
    const Attack a = make_attack(pentagon(), sight_at(40), i, on, 3, 9, seq);
    EXPECT_TRUE(a.topic == Topic::kState || a.topic == Topic::kCommand) << kind_name(a.kind);
    EXPECT_TRUE(a.robot_id == 3 || a.kind == Kind::kUnknownId) << kind_name(a.kind);
  }
}

TEST(RogueAttacks, RobotFlagsNameRobotsOfTheScenario) {
  const Scenario s = pentagon();
  EXPECT_NO_THROW(check_robot_flags(s, -1, -1));
  EXPECT_NO_THROW(check_robot_flags(s, 4, 0));
  try {
    check_robot_flags(s, 1, 9);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--about: expected one of the robot ids 0, 1, 2, 3, 4, found 9");
  }
  try {
    check_robot_flags(s, 5, -1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--as-robot: expected one of the robot ids 0, 1, 2, 3, 4, found 5");
  }
}

TEST(RogueAttacks, TallyAsJson) {
  Tally t;
  EXPECT_EQ(t.json("rogue"), "{\"sender\": \"rogue\", \"sent\": 0, \"by_topic\": {}, \"by_kind\": {}, \"sensors\": {}}");
  Attack a;
  a.kind = Kind::kNaN;
  t.count(a);
  t.count(a);
  a.kind = Kind::kOdometry;
  a.topic = Topic::kSensors;
  a.robot_id = 3;
  t.count(a);
  EXPECT_EQ(t.sent, 3u);
  EXPECT_EQ(t.json("robot 2"),
            "{\"sender\": \"robot 2\", \"sent\": 3, \"by_topic\": {\"sensors\": 1, \"state\": 2}, "
            "\"by_kind\": {\"nan\": 2, \"odometry\": 1}, \"sensors\": {\"3\": 1}}");
}

}  // namespace
}  // namespace erc::rogue
