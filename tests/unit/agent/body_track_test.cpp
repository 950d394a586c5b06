#include "agent/body_track.h"

#include <gtest/gtest.h>

namespace erc::agent {
namespace {

ControllerContext context() {
  ControllerContext ctx;
  ctx.radius_m = 0.3;
  ctx.step_s = 0.05;
  ctx.v_max_mps = 2.0;
  return ctx;
}

Observation scan(std::int64_t step, std::vector<Vec3> points) {
  Observation obs;
  obs.step = step;
  obs.robot_points = std::move(points);
  return obs;
}

TEST(BodyCentre, TheNearestPointPushedOneRadiusAlongTheLineOfSight) {
  const Vec3 c = body_centre(Vec3(1.7, 0, 0), Vec3::Zero(), 0.3);
  EXPECT_NEAR(c.x(), 2.0, 1e-12);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
}

TEST(BodyTrack, AVelocityFromTwoScansAStepApart) {
  const ControllerContext ctx = context();
  BodyTrack track;
  // Two bodies, centres at (2, 0) and (0, 2); the robot at the origin.
  auto first = track.update(scan(10, {Vec3(1.7, 0, 0), Vec3(0, 1.7, 0)}), ctx);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_FALSE(first[0]);  // first seen: no velocity yet
  // A step on: the first moved 0.05 m toward the robot (1 m/s), the second 0.08 m along +x
  // (1.6 m/s); listed the other way round.
  const Vec3 second_point = Vec3(0.08, 2.0, 0) - 0.3 * Vec3(0.08, 2.0, 0).normalized();
  auto next = track.update(scan(11, {second_point, Vec3(1.65, 0, 0)}), ctx);
  ASSERT_EQ(next.size(), 2u);
  ASSERT_TRUE(next[0] && next[1]);
  EXPECT_NEAR(next[0]->x(), 1.6, 1e-9);
  EXPECT_NEAR(next[0]->y(), 0.0, 1e-9);
  EXPECT_NEAR(next[1]->x(), -1.0, 1e-9);
  // A body further than v_max tau (0.1 m) from every body of the step before is a new one.
  auto jump = track.update(scan(12, {Vec3(1.4, 0, 0)}), ctx);
  EXPECT_FALSE(jump[0]);
  // A missed step: nothing to compare with.
  auto gap = track.update(scan(14, {Vec3(1.4, 0, 0)}), ctx);
  EXPECT_FALSE(gap[0]);
}

}  // namespace
}  // namespace erc::agent
