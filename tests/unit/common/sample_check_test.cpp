#include "common/sample_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/scenario.h"
#include "tests/unit/shipped_sources.h"

namespace erc::checks {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

Scenario pentagon() { return load_scenario(std::string(ERC_SCENARIO_DIR) + "/safe-pentagon.yaml", {},
                                           test::shipped_sources()); }

TEST(SampleCheck, EnvelopeFromTheScenario) {
  const Envelope e = Envelope::of(pentagon());
  EXPECT_EQ(e.robot_ids, (std::vector<int>{0, 1, 2, 3, 4}));
  // The arena reaches x = 25 m; at 2 m/s for 60 s a body goes 120 m more; r = 0.3 m and 1 m of room.
  EXPECT_DOUBLE_EQ(e.max_abs_coordinate_m, 25.0 + 120.0 + 0.3 + 1.0);
  EXPECT_NEAR(e.max_speed_mps, 2.0, 1e-8);
  EXPECT_DOUBLE_EQ(e.max_command_accel_mps2, 2000.0);
  EXPECT_EQ(e.last_step, 1200);
}

TEST(SampleCheck, StateChecksInOrder) {
  const Envelope e = Envelope::of(pentagon());
  const Vec3 p(1, 2, 0), v(1, 1, 0);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, 0.5, -1), std::nullopt);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, 0.5, 4), std::nullopt);
  EXPECT_EQ(check_state(e, 7, 10, 10, p, v, 0.5, -1), Reason::kUnknownRobot);
  EXPECT_EQ(check_state(e, -1, 10, 10, p, v, 0.5, -1), Reason::kUnknownRobot);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, 0.5, 9), Reason::kUnknownRobot);  // leader
  EXPECT_EQ(check_state(e, 3, 1201, 1201, p, v, 0.5, -1), Reason::kFutureStep);
  EXPECT_EQ(check_state(e, 3, 0xFFFFFFFFll, 0xFFFFFFFFll, p, v, 0.5, -1), Reason::kFutureStep);
  EXPECT_EQ(check_state(e, 3, 10, 10, Vec3(kNaN, 0, 0), v, 0.5, -1), Reason::kNonFinite);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, Vec3(0, kInf, 0), 0.5, -1), Reason::kNonFinite);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, kNaN, -1), Reason::kNonFinite);
  EXPECT_EQ(check_state(e, 3, 10, 10, Vec3(0, 9.2e18, 0), v, 0.5, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_state(e, 3, 10, 10, Vec3(0, 0, -147), v, 0.5, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_state(e, 3, 10, 10, Vec3(0, 0, -146), v, 0.5, -1), std::nullopt);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, Vec3(1e6, 0, 0), 0.5, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, Vec3(2.0, 0, 0), 0.5, -1), std::nullopt);  // v_max exactly
  EXPECT_EQ(check_state(e, 3, 10, 10, p, Vec3(2.01, 0, 0), 0.5, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, 1.5, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_state(e, 3, 10, 10, p, v, -0.1, -1), Reason::kOutOfBounds);
  // The first failing check names the reason: an unknown robot with a NaN is an unknown robot.
  EXPECT_EQ(check_state(e, 9, 10, 10, Vec3(kNaN, 0, 0), v, 0.5, -1), Reason::kUnknownRobot);
  // A state of an older odometry is fine, one of a later one or of none is not.
  EXPECT_EQ(check_state(e, 3, 10, 7, p, v, 0.5, -1), std::nullopt);
  EXPECT_EQ(check_state(e, 3, 10, 11, p, v, 0.5, -1), Reason::kFutureStep);
  EXPECT_EQ(check_state(e, 3, 10, -1, p, v, 0.5, -1), Reason::kFutureStep);
}

TEST(SampleCheck, OtherMessages) {
  const Envelope e = Envelope::of(pentagon());
  EXPECT_EQ(check_sensors(e, 0, 5, Vec3(-18, 3, 0), Vec3::Zero(), 3.0), std::nullopt);
  EXPECT_EQ(check_sensors(e, 0, 5, Vec3(-18, 3, 0), Vec3(0, 0, kNaN), 3.0), Reason::kNonFinite);
  EXPECT_EQ(check_sensors(e, 5, 5, Vec3(-18, 3, 0), Vec3::Zero(), 3.0), Reason::kUnknownRobot);
  EXPECT_EQ(check_sensors(e, 0, 5, Vec3(-18, 3, 0), Vec3::Zero(), kInf), std::nullopt);  // unlimited range
  EXPECT_EQ(check_sensors(e, 0, 5, Vec3(-18, 3, 0), Vec3::Zero(), kNaN), Reason::kNonFinite);
  EXPECT_EQ(check_sensors(e, 0, 5, Vec3(-18, 3, 0), Vec3::Zero(), -2.0), Reason::kOutOfBounds);
  EXPECT_EQ(check_command(e, 1, 5, Vec3(3, 0, 0), 1.0, -1), std::nullopt);  // the world clips it to u_max
  EXPECT_EQ(check_command(e, 1, 5, Vec3(1e308, 0, 0), 1.0, -1), Reason::kOutOfBounds);
  EXPECT_EQ(check_command(e, 1, 5, Vec3(kInf, 0, 0), 1.0, -1), Reason::kNonFinite);
  EXPECT_EQ(check_command(e, 1, 0xFFFFFFFFll, Vec3::Zero(), 1.0, -1), Reason::kFutureStep);
  EXPECT_EQ(check_status(e, 1200), std::nullopt);
  EXPECT_EQ(check_status(e, 1201), Reason::kFutureStep);
}

TEST(SampleCheck, StepWindows) {
  // Lockstep: a peer's (predicted) state of the step after next may come before our odometry of
  // the next, never one later.
  const StepWindow lockstep = peer_state_window(100, true, 0.05, 0.5);
  EXPECT_EQ(check_step(lockstep, 102), std::nullopt);
  EXPECT_EQ(check_step(lockstep, 103), Reason::kFutureStep);
  EXPECT_EQ(check_step(lockstep, 90), std::nullopt);   // 0.5 s old: still of use
  EXPECT_EQ(check_step(lockstep, 89), Reason::kPastStep);
  // Realtime: a second of steps ahead; remembering peers for ever keeps every old state.
  const StepWindow realtime = peer_state_window(100, false, 0.05, kInf);
  EXPECT_EQ(check_step(realtime, 120), std::nullopt);
  EXPECT_EQ(check_step(realtime, 121), Reason::kFutureStep);
  EXPECT_EQ(check_step(realtime, 0), std::nullopt);
}

TEST(SampleCheck, SenderFromGuidPrefix) {
  const std::uint8_t robot3[12] = {0x01, 0x0f, 1, 2, 3, 4, 5, 6, 0x03, 0x00, 0x00, 0x01};
  const Sender a = Sender::of(robot3);
  EXPECT_TRUE(a.is_robot(3));
  EXPECT_FALSE(a.is_robot(2));
  EXPECT_FALSE(a.is_world());
  EXPECT_EQ(a.label(), "robot 3");
  const std::uint32_t world = ids::encode(ids::Identity{ids::Role::kWorld});
  const std::uint8_t world_prefix[12] = {0x01, 0x0f, 1, 2, 3, 4, 5, 6, static_cast<std::uint8_t>(world),
                                         static_cast<std::uint8_t>(world >> 8), static_cast<std::uint8_t>(world >> 16),
                                         static_cast<std::uint8_t>(world >> 24)};
  EXPECT_TRUE(Sender::of(world_prefix).is_world());
  // A plain Fast DDS participant: its participant id (here 0) where the identity would be.
  const std::uint8_t foreign[12] = {0x01, 0x0f, 0xab, 0xcd, 0x10, 0x20, 0x30, 0x40, 0, 0, 0, 0};
  const Sender f = Sender::of(foreign);
  EXPECT_FALSE(f.identity.has_value());
  EXPECT_FALSE(f.is_world());
  EXPECT_EQ(f.label(), "participant 01.0f.ab.cd.10.20.30.40.00.00.00.00");
}

TEST(SampleCheck, RejectionsCountBySenderAndReason) {
  Rejections r;
  const std::uint8_t foreign[12] = {0x01, 0x0f, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0};
  const std::uint8_t robot4[12] = {0x01, 0x0f, 0, 0, 0, 0, 0, 0, 4, 0, 0, 1};
  EXPECT_FALSE(r.changed_since_last_look());
  r.count(Sender::of(foreign), Reason::kWrongSender);
  r.count(Sender::of(foreign), Reason::kWrongSender);
  r.count(Sender::of(robot4), Reason::kNonFinite);
  r.count(Sender::of(foreign), Reason::kFutureStep);
  EXPECT_EQ(r.total(), 4u);
  EXPECT_TRUE(r.changed_since_last_look());
  EXPECT_FALSE(r.changed_since_last_look());
  const std::string f = Sender::of(foreign).label();
  EXPECT_EQ(r.of(f, Reason::kWrongSender), 2u);
  EXPECT_EQ(r.of("robot 4", Reason::kNonFinite), 1u);
  EXPECT_EQ(r.of("robot 4", Reason::kWrongSender), 0u);
  ASSERT_EQ(r.rows().size(), 3u);
  EXPECT_EQ(r.rows()[0], (Rejections::Row{f, Reason::kFutureStep, 1}));
  EXPECT_EQ(r.describe(), "4 samples refused: 3 from " + f + " (future_step 1, wrong_sender 2), 1 from robot 4 (non_finite 1)");
}

TEST(SampleCheck, ReasonNamesRoundTrip) {
  for (int i = 0; i < kReasonCount; ++i) {
    const auto reason = static_cast<Reason>(i);
    EXPECT_EQ(reason_from_name(reason_name(reason)), reason);
  }
  EXPECT_EQ(reason_from_name("bogus"), std::nullopt);
}

}  // namespace
}  // namespace erc::checks
