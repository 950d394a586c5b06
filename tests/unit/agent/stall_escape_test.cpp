#include "agent/stall_escape.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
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

TEST(BoundaryHandTangent, KeepsTheBoundaryOnItsHandAcrossANarrowPocket) {
  const ControllerContext ctx = context();
  // At the bottom of a pocket 1.16 m wide: its two sides 0.58 m to the left and right (the left
  // one listed first), its end wall 0.6 m ahead.
  const Observation bottom = at(0, Vec3::Zero(), {Vec3(0, 0.58, 0), Vec3(0, -0.58, 0), Vec3(0.6, 0, 0)});
  // Hand -1 (the boundary on the robot's left) turned toward the right of u_ref along the end
  // wall: the right side is ahead, the left one behind its hand; back out along the right side.
  const Vec3 out = boundary_hand_tangent(bottom, ctx, -1, Vec3(0, -1, 0));
  EXPECT_NEAR(out.x(), -1.0, 1e-12);
  EXPECT_NEAR(out.y(), 0.0, 1e-12);
  // Going back out: the same side still (the nearest point of all would be the left one, which
  // would send it back in).
  const Vec3 on = boundary_hand_tangent(bottom, ctx, -1, Vec3(-1, 0, 0));
  EXPECT_NEAR(on.x(), -1.0, 1e-12);
  EXPECT_NEAR(on.y(), 0.0, 1e-12);
  // The other hand keeps the left side.
  EXPECT_NEAR(boundary_hand_tangent(bottom, ctx, 1, Vec3(0, 1, 0)).x(), -1.0, 1e-12);
}

TEST(BoundaryHandTangent, TurnsAroundACornerAndIsDrawnBackBeyondTheFollowDistance) {
  const ControllerContext ctx = context();
  // Past the end of a side (its corner at the origin, the side along +x below the robot's path),
  // going back (-x) with it on the left: turning down around it.
  const Vec3 around = boundary_hand_tangent(at(0, Vec3(-0.3, 0.7, 0), {Vec3::Zero()}), ctx, -1, Vec3(-1, 0, 0));
  EXPECT_LT(around.x(), 0.0);
  EXPECT_LT(around.y(), 0.0);
  EXPECT_NEAR(around.norm(), 1.0, 1e-12);
  // 1.5 m from the corner (beyond kFollowDistanceM = 0.9): the tangent (down) and toward it.
  const Vec3 back = boundary_hand_tangent(at(0, Vec3(-1.5, 0, 0), {Vec3::Zero()}), ctx, -1, Vec3(0, -1, 0));
  EXPECT_NEAR(back.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(back.y(), -std::sqrt(0.5), 1e-12);
  // Nothing in range: along u_ref.
  EXPECT_NEAR(boundary_hand_tangent(at(0, Vec3::Zero()), ctx, 1, Vec3(0, 1, 0)).x(), 1.0, 1e-12);
}

TEST(SideOfPeersAhead, TheAverageSideOfThePeersFurtherAlong) {
  const ControllerContext ctx = context();
  Observation obs = at(0, Vec3(0, 5, 0));
  EXPECT_EQ(side_of_peers_ahead(obs, ctx, 1), 1);  // no peer: the fallback
  obs.peers = {PeerState{1, Vec3(0.5, 0, 0)}};     // ahead by less than the body (0.6 m)
  EXPECT_EQ(side_of_peers_ahead(obs, ctx, 1), 1);
  obs.peers.push_back(PeerState{2, Vec3(3, 2, 0)});   // 3 m to the right
  obs.peers.push_back(PeerState{3, Vec3(3, 7.5, 0)});  // 2.5 m to the left
  EXPECT_EQ(side_of_peers_ahead(obs, ctx, 1), -1);
  obs.peers.push_back(PeerState{4, Vec3(-3, 9, 0)});  // behind: not counted
  EXPECT_EQ(side_of_peers_ahead(obs, ctx, 1), -1);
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

// Held at the bottom of a pocket: two dead ends (one per side), then with pocket_escape the
// robot follows the boundary with the hand toward the peers that got past, at half v_ref; an
// opening straight ahead in the pocket's own lane (beyond the scan) does not count then.
TEST(StallEscape, FollowsTheBoundaryOutOfAPocketAfterADeadEndOnEachSide) {
  for (const bool pocket : {false, true}) {
    ControllerContext ctx = context();
    ctx.params.pocket_escape = pocket;
    StallEscape escape;
    Observation held = at(0, Vec3::Zero(), {Vec3(0, 0.58, 0), Vec3(0, -0.58, 0), Vec3(0.6, 0, 0)});
    held.peers = {PeerState{1, Vec3(3, -4, 0)}};  // past the wall, to the right
    std::int64_t step = 0;
    for (; step <= 80; ++step) held.step = step, escape.update(held, ctx);
    ASSERT_TRUE(escape.escaping());
    const int first = escape.side();
    for (; step <= 161; ++step) held.step = step, escape.update(held, ctx);
    EXPECT_EQ(escape.side(), -first);
    EXPECT_FALSE(escape.following());
    for (; step <= 242; ++step) held.step = step, escape.update(held, ctx);
    EXPECT_EQ(escape.following(), pocket);
    held.step = step++;
    const auto out = escape.update(held, ctx);
    ASSERT_TRUE(out);
    if (!pocket) {
      EXPECT_EQ(escape.side(), first);  // the sides in turn, for good
      continue;
    }
    EXPECT_EQ(escape.side(), -1);  // toward the peer
    EXPECT_FALSE(out->through_opening);
    EXPECT_NEAR(out->velocity.x(), -0.65, 1e-12);  // back out along the right side
    EXPECT_NEAR(out->velocity.y(), 0.0, 1e-12);
    // Back at the pocket's mouth, the scan no longer reaching the end wall: still not an opening.
    const auto mouth = escape.update(at(step++, Vec3(-2, 0.1, 0), {Vec3(-1.9, -0.58, 0)}), ctx);
    ASSERT_TRUE(mouth);
    EXPECT_FALSE(mouth->through_opening);
    // Clear ahead in another lane: an opening.
    const auto beside = escape.update(at(step++, Vec3(-1.9, -1.5, 0), {Vec3(-1.9, -0.58, 0)}), ctx);
    ASSERT_TRUE(beside);
    EXPECT_TRUE(beside->through_opening);
  }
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

// Three robots before a wall whose only opening (1.4 m) is low on it; robot 0 starts at the bottom
// of a pocket 1.0 m wide and 2 m deep, two fins against the wall's face, with another pocket of
// 1.6 m between the upper fin and the arena wall and a cul-de-sac of 1.4 m between the lower fin
// and the opening. The safe preset without pocket_escape leaves robot 0 there for good (its
// escape turns from side to side at the bottom); with it, all three reach the goal.
constexpr const char* kPocket = R"(name: pocket
seed: 1
preset: safe
robots:
  radius_m: 0.3
  starts: [[7.3, 5.6, 0], [4, 2.7, 0], [2.5, 2.7, 0]]
task: {shape: polygon, radius_m: 1}
map:
  arena: {x: [0, 20], y: [0, 8], walls: true}
  obstacles:
    - {name: wall_lower, box: {center: [8.25, 1.0, 1], size: [0.5, 2.0, 4]}}
    - {name: wall_upper, box: {center: [8.25, 5.7, 1], size: [0.5, 4.6, 4]}}
    - {name: fin_lower, box: {center: [7.0, 4.95, 1], size: [2.0, 0.3, 4]}}
    - {name: fin_upper, box: {center: [7.0, 6.25, 1], size: [2.0, 0.3, 4]}}
goal: {x: 14}
time: {step_s: 0.05, limit_s: 90}
)";

TEST(StallEscape, ARobotStartingInAPocketGetsOutWithThePocketEscape) {
  const RunSummary stuck = runner::run_inprocess(
      load_scenario_text(kPocket, "pocket.yaml", {"controller.pocket_escape=false"}, test::shipped_sources()));
  EXPECT_EQ(stuck.outcome, Outcome::kTimeout);
  EXPECT_TRUE(stuck.collisions.empty());
  const RunSummary out = runner::run_inprocess(load_scenario_text(kPocket, "pocket.yaml", {}, test::shipped_sources()));
  EXPECT_EQ(out.outcome, Outcome::kSuccess);
  EXPECT_TRUE(out.collisions.empty());
}

// The same map, robot 0 left in its pocket (no pocket escape) and the other two starting before
// the opening. Once through it, without controller.wait_past_narrow the formation draws them
// back toward robot 0, over the goal line and up to the wall; with it they fall back no more
// than the formation is deep (a triangle of radius 1 m: 1.5 m) and wait past the goal.
TEST(WaitPastNarrow, RobotsPastTheOpeningDoNotGoBackForAStraggler) {
  std::string straggler = kPocket;
  const std::string starts = "[[7.3, 5.6, 0], [4, 2.7, 0], [2.5, 2.7, 0]]";
  straggler.replace(straggler.find(starts), starts.size(), "[[7.3, 5.6, 0], [7.2, 2.7, 0], [6.0, 2.7, 0]]");
  const auto furthest_retreat = [&](bool wait) {
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("wait-past-narrow-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    runner::InprocessOptions options;
    options.record_dir = dir.string();
    const RunSummary s = runner::run_inprocess(
        load_scenario_text(straggler, "straggler.yaml",
                           {"controller.pocket_escape=false", "controller.wait_past_narrow=" + std::string(wait ? "true" : "false")},
                           test::shipped_sources()),
        options);
    EXPECT_EQ(s.outcome, Outcome::kTimeout);  // robot 0 stays in its pocket
    EXPECT_TRUE(s.collisions.empty());
    // Per robot 1 and 2: how far it went back along x from the furthest point it had reached,
    // once past the wall (its far face at x = 8.5, a body beyond); and whether it got past the goal.
    std::map<int, double> furthest, retreat;
    std::ifstream csv(dir / "steps.csv");
    std::string line;
    std::getline(csv, line);  // header: robot,step,t,px,...
    while (std::getline(csv, line)) {
      std::stringstream cells(line);
      std::string robot, step, t, px;
      std::getline(cells, robot, ','), std::getline(cells, step, ','), std::getline(cells, t, ','), std::getline(cells, px, ',');
      const int id = std::stoi(robot);
      const double x = std::stod(px);
      if (id == 0 || (!furthest.count(id) && x <= 8.8)) continue;
      furthest[id] = std::max(furthest.count(id) ? furthest[id] : x, x);
      retreat[id] = std::max(retreat[id], furthest[id] - x);
    }
    std::filesystem::remove_all(dir);
    EXPECT_EQ(furthest.size(), 2u);
    for (const auto& [id, x] : furthest) EXPECT_GT(x, 14.0) << "robot " << id << " did not reach the goal line";
    return std::max(retreat[1], retreat[2]);
  };
  EXPECT_GT(furthest_retreat(false), 5.0);  // back to the wall
  EXPECT_LT(furthest_retreat(true), 1.5 + 0.05);
}

}  // namespace
}  // namespace erc::agent
