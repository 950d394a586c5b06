#include "common/dynamics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc {
namespace {

struct IntegrateCase {
  const char* name;
  Vec3 velocity;   // before
  Vec3 command;
  double dt_s;
  BodyLimits limits;
  Vec3 applied;    // expected
  Vec3 velocity_after;
};

class Integrate : public ::testing::TestWithParam<IntegrateCase> {};

TEST_P(Integrate, ClipsTheCommandThenTheVelocityThenMoves) {
  const IntegrateCase& c = GetParam();
  BodyState body{Vec3(1.0, 2.0, 0.0), c.velocity};
  const Vec3 applied = integrate(body, c.command, c.dt_s, c.limits);
  EXPECT_NEAR((applied - c.applied).norm(), 0.0, 1e-12) << applied.transpose();
  EXPECT_NEAR((body.velocity - c.velocity_after).norm(), 0.0, 1e-12) << body.velocity.transpose();
  // Semi-implicit Euler: the position moves with the new (clipped) velocity.
  EXPECT_NEAR((body.position - (Vec3(1.0, 2.0, 0.0) + c.velocity_after * c.dt_s)).norm(), 0.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Dynamics, Integrate,
    ::testing::Values(
        IntegrateCase{"within_bounds", Vec3(1, 0, 0), Vec3(0, 1, 0), 0.1, {2.0, 2.0}, Vec3(0, 1, 0), Vec3(1, 0.1, 0)},
        IntegrateCase{"rest_stays", Vec3::Zero(), Vec3::Zero(), 0.05, {2.0, 2.0}, Vec3::Zero(), Vec3::Zero()},
        // 10 m/s^2 along (3, 4)/5 is cut to u_max = 2 along the same direction.
        IntegrateCase{"command_clipped", Vec3::Zero(), Vec3(6, 8, 0), 0.5, {2.0, 2.0}, Vec3(1.2, 1.6, 0), Vec3(0.6, 0.8, 0)},
        // At v_max the velocity is scaled back to v_max along the sum, the command stays whole.
        IntegrateCase{"velocity_clipped", Vec3(2, 0, 0), Vec3(0, 2, 0), 1.0, {2.0, 2.0}, Vec3(0, 2, 0),
                      Vec3(std::sqrt(2.0), std::sqrt(2.0), 0)},
        IntegrateCase{"braking_to_rest", Vec3(0.1, 0, 0), Vec3(-2, 0, 0), 0.05, {2.0, 2.0}, Vec3(-2, 0, 0), Vec3::Zero()},
        IntegrateCase{"other_limits", Vec3(0, 0, 0), Vec3(0, 0, 9), 1.0, {0.5, 3.0}, Vec3(0, 0, 3), Vec3(0, 0, 0.5)}),
    [](const ::testing::TestParamInfo<IntegrateCase>& info) { return std::string(info.param.name); });

TEST(Dynamics, CommandAtTheBoundPassesBitForBit) {
  // A norm a rounding hair above u_max: not clipped again, so its bits stay as the controller
  // computed them (the published figures depend on them).
  const Vec3 command = Vec3(1.0, 1.0, 0.0).normalized() * 2.0 * (1.0 + 1e-15);
  ASSERT_GT(command.norm(), 2.0);
  BodyState body;
  const Vec3 applied = integrate(body, command, 0.05, {2.0, 2.0});
  EXPECT_EQ(applied, command);
  // Clearly above the bound it is clipped.
  BodyState other;
  const Vec3 clipped = integrate(other, Vec3(3.0, 0.0, 0.0), 0.05, {2.0, 2.0});
  EXPECT_EQ(clipped, Vec3(2.0, 0.0, 0.0));
}

TEST(Dynamics, RepeatedStepsReachAndHoldVMax) {
  BodyState body;
  double travelled = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double x0 = body.position.x();
    integrate(body, Vec3(5.0, 0.0, 0.0), 0.05, {2.0, 2.0});
    travelled += body.position.x() - x0;
    EXPECT_LE(body.velocity.norm(), 2.0 + 1e-12);
  }
  // 2 m/s^2 for 1 s reaches v_max = 2 at step 20 exactly, then holds it.
  EXPECT_NEAR(body.velocity.x(), 2.0, 1e-12);
  // sum over k = 1..20 of 0.1 k * 0.05, then 20 steps at 2 m/s.
  EXPECT_NEAR(travelled, 0.05 * 0.1 * 210 + 20 * 0.1, 1e-9);
}

}  // namespace
}  // namespace erc
