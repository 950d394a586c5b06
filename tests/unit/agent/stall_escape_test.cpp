#include "agent/stall_escape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/scenario.h"
#include "tools/sim/inprocess_runner.h"
#include "tests/unit/shipped_sources.h"

namespace erc::agent {
namespace {

ControllerContext context() {
  ControllerContext ctx;
  ctx.self_id = 0;
  ctx.radius_m = 0.3;
  ctx.step_s = 0.05;
  ctx.params.v_ref_mps = 1.3;
  ctx.params.stall_escape = true;  // window 4 s, progress 0.5 m, exit 1 m
  return ctx;
}

Observation at(std::int64_t step, const Vec3& p, std::vector<Vec3> points = {}) {
  Observation obs;
  obs.step = step;
  obs.position = p;
  obs.obstacle_points = std::move(points);
  return obs;
}

TEST(EscapeSide, TowardTheFartherSideOrAwayFromTheOnlyOne) {
  const ControllerContext ctx = context();
  // Ahead and to the right at 1 m, ahead and to the left at 2.5 m: left.
  EXPECT_EQ(escape_side(at(0, Vec3::Zero(), {Vec3(1, -0.1, 0), Vec3(1.5, 2, 0)}), ctx), 1);
  EXPECT_EQ(escape_side(at(0, Vec3::Zero(), {Vec3(1, 0.1, 0), Vec3(1.5, -2, 0)}), ctx), -1);
  // A wall straight ahead counts as the right side (estimate_width): away from it, left.
  EXPECT_EQ(escape_side(at(0, Vec3::Zero(), {Vec3(0.9, 0, 0)}), ctx), 1);
  EXPECT_EQ(escape_side(at(0, Vec3::Zero(), {Vec3(0.9, 0.2, 0)}), ctx), -1);
  EXPECT_EQ(escape_side(at(0, Vec3::Zero()), ctx), 1);
}

TEST(ClearAhead, OnlyPointsInTheRobotsLaneWithinTheLookaheadBlock) {
  const ControllerContext ctx = context();  // lane half-width r + m = 0.4
  EXPECT_TRUE(clear_ahead(at(0, Vec3::Zero()), ctx));
  EXPECT_FALSE(clear_ahead(at(0, Vec3::Zero(), {Vec3(0.9, 0.0, 0)}), ctx));
  EXPECT_FALSE(clear_ahead(at(0, Vec3::Zero(), {Vec3(1.9, -0.39, 0)}), ctx));
  // The two corners of a 1.0 m opening centred on the robot: 0.5 m to each side.
  EXPECT_TRUE(clear_ahead(at(0, Vec3::Zero(), {Vec3(0.8, 0.5, 0), Vec3(0.8, -0.5, 0)}), ctx));
  EXPECT_TRUE(clear_ahead(at(0, Vec3::Zero(), {Vec3(2.1, 0.0, 0)}), ctx));   // beyond the lookahead
  EXPECT_TRUE(clear_ahead(at(0, Vec3::Zero(), {Vec3(-0.5, 0.0, 0)}), ctx));  // behind
}

TEST(BoundaryTangent, FollowsTheNearestPointsBoundaryTowardTheSide) {
  const ControllerContext ctx = context();
  // A wall face 0.9 m ahead: straight across, left or right as asked.
  const Observation face = at(0, Vec3::Zero(), {Vec3(0.9, 0, 0), Vec3(0.5, 5, 0)});
  const Vec3 left = boundary_tangent(face, ctx, 1), right = boundary_tangent(face, ctx, -1);
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), 1.0, 1e-12);
  EXPECT_NEAR(right.y(), -1.0, 1e-12);
  // Above a corner (the obstacle below the robot): the tangent is square to the side, so forward.
  const Vec3 around = boundary_tangent(at(0, Vec3(0, 0.9, 0), {Vec3(0, 0, 0)}), ctx, 1);
  EXPECT_NEAR(around.x(), 1.0, 1e-12);
  EXPECT_NEAR(around.y(), 0.0, 1e-12);
  // Nothing in range: straight toward the side.
  EXPECT_NEAR(boundary_tangent(at(0, Vec3::Zero()), ctx, -1).y(), -1.0, 1e-12);
}

TEST(StallEscape, StartsAfterAWindowWithoutProgressAndEndsPastTheBestPoint) {
  const ControllerContext ctx = context();
  StallEscape escape;
  const std::vector<Vec3> wall = {Vec3(1.4, 0, 0)};  // a wall face 0.9 m ahead of x = 0.5
  // 2 s of progress at 1 m/s, then stopped at x = 0.5 (the window is 4 s = 80 steps).
  std::int64_t step = 0;
  for (; step < 40; ++step) {
    EXPECT_FALSE(escape.update(at(step, Vec3(-1.5 + 0.05 * static_cast<double>(step), 0, 0), wall), ctx));
  }
  for (; step < 40 + 80; ++step) {
    // Less than 0.5 m of progress over the last 4 s only once the moving part leaves the window.
    const auto out = escape.update(at(step, Vec3(0.5, 0, 0), wall), ctx);
    if (step < 40 + 70) {
      EXPECT_FALSE(out) << "step " << step;
    }
  }
  ASSERT_TRUE(escape.escaping());
  EXPECT_EQ(escape.side(), 1);  // the face counts as the right side: away from it
  const auto out = escape.update(at(step++, Vec3(0.5, 0, 0), wall), ctx);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->through_opening);
  // v_ref along the face (left) and v_ref / 2 along u_ref.
  EXPECT_NEAR(out->velocity.x(), 0.65, 1e-12);
  EXPECT_NEAR(out->velocity.y(), 1.3, 1e-12);
  // An opening ahead: straight on, and the lane is held once the robot has moved past it.
  const auto through = escape.update(at(step++, Vec3(0.5, 2.0, 0), {Vec3(1.4, 1.4, 0), Vec3(1.4, 2.6, 0)}), ctx);
  ASSERT_TRUE(through && through->through_opening);
  EXPECT_NEAR(through->velocity.x(), 1.3, 1e-12);
  EXPECT_NEAR(through->velocity.y(), 0.0, 1e-12);
  const auto held = escape.update(at(step++, Vec3(0.5, 2.3, 0), {Vec3(1.4, 2.6, 0)}), ctx);
  ASSERT_TRUE(held && held->through_opening);
  EXPECT_NEAR(held->velocity.y(), -0.6, 1e-12);  // back toward y = 2 at 2/s
  // Still escaping 0.99 m past the best point before the stall (x = 0.5); done at 1 m.
  EXPECT_TRUE(escape.update(at(step++, Vec3(1.49, 2.0, 0)), ctx));
  EXPECT_FALSE(escape.update(at(step++, Vec3(1.5, 2.0, 0)), ctx));
  EXPECT_FALSE(escape.escaping());
}

TEST(StallEscape, TurnsBackAtADeadEnd) {
  const ControllerContext ctx = context();
  StallEscape escape;
  const std::vector<Vec3> wall = {Vec3(0.9, 0, 0)};
  std::int64_t step = 0;
  for (; step <= 80; ++step) escape.update(at(step, Vec3::Zero(), wall), ctx);
  ASSERT_TRUE(escape.escaping());
  const int first = escape.side();
  // Held in place (a corner): less than 0.5 m across in another window, so the other way.
  for (; step <= 161; ++step) escape.update(at(step, Vec3::Zero(), wall), ctx);
  EXPECT_EQ(escape.side(), -first);
}

TEST(StallEscape, OffDoesNothing) {
  ControllerContext ctx = context();
  ctx.params.stall_escape = false;
  StallEscape escape;
  for (std::int64_t step = 0; step < 400; ++step) EXPECT_FALSE(escape.update(at(step, Vec3::Zero()), ctx));
}

// One robot in a walled arena heading for a wall whose only opening (1.4 m) is 3.7 m to its left,
// out of its sensor's 3 m: the paper's controller stops in front of the wall for good; with the
// escape it follows the wall, finds the opening and reaches the goal without contact.
constexpr const char* kTrap = R"(name: trap
seed: 1
robots:
  radius_m: 0.3
  starts: [[2, 3, 0]]
task: {shape: polygon, radius_m: 1}
controller:
  name: erc
  v_ref_mps: 1.3
  speed_cap: true
  brake_aware_alert: true
  peer_velocity_approach_only: true
map:
  arena: {x: [0, 20], y: [0, 8], walls: true}
  obstacles:
    - {name: lower, box: {center: [8.25, 3, 1], size: [0.5, 6, 4]}}
    - {name: upper, box: {center: [8.25, 7.7, 1], size: [0.5, 0.6, 4]}}
goal: {x: 14}
time: {step_s: 0.05, limit_s: 60}
)";

TEST(StallEscape, ASingleRobotGetsOutOfTheTrapInFrontOfAWall) {
  const RunSummary stuck = runner::run_inprocess(load_scenario_text(kTrap, "trap.yaml", {}, test::shipped_sources()));
  EXPECT_EQ(stuck.outcome, Outcome::kTimeout);
  EXPECT_TRUE(stuck.collisions.empty());
  const RunSummary out =
      runner::run_inprocess(load_scenario_text(kTrap, "trap.yaml", {"controller.stall_escape=true"}, test::shipped_sources()));
  EXPECT_EQ(out.outcome, Outcome::kSuccess);
  EXPECT_TRUE(out.collisions.empty());
  EXPECT_GE(out.min_obstacle_clearance_m, 0.3);
}

}  // namespace
}  // namespace erc::agent
