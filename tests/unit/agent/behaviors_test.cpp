#include "agent/behaviors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc::agent {
namespace {

ControllerContext context() {
  ControllerContext ctx;
  ctx.self_id = 0;
  ctx.task_offsets = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(0, 1, 0)}};
  ctx.formation_width_m = 2.0 * std::sin(2.0 * M_PI / 5.0);  // the pentagon's
  ctx.radius_m = 0.3;
  ctx.step_s = 0.05;
  ctx.u_max_mps2 = 2.0;
  return ctx;
}

Observation at(const Vec3& p, std::vector<PeerState> peers = {}, std::vector<Vec3> points = {}) {
  Observation obs;
  obs.position = p;
  obs.peers = std::move(peers);
  obs.obstacle_points = std::move(points);
  return obs;
}

void expect_vec(const Vec3& actual, const Vec3& expected, double tol = 1e-12) {
  EXPECT_NEAR(actual.x(), expected.x(), tol);
  EXPECT_NEAR(actual.y(), expected.y(), tol);
  EXPECT_NEAR(actual.z(), expected.z(), tol);
}

TEST(Migration, IsPreferredSpeedAlongGoalDirection) {
  expect_vec(migration(1.5, Vec3(0, 1, 0)), Vec3(0, 1.5, 0));
}

TEST(Formation, PullsTowardOffsetsScaledByKappa) {
  const ControllerContext ctx = context();
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(2, 0, 0), Vec3::Zero(), 0}});
  expect_vec(formation(obs, ctx, 1.0), Vec3(1, 0, 0));    // 2 - 1*(1 - 0)
  expect_vec(formation(obs, ctx, 0.5), Vec3(1.5, 0, 0));  // 2 - 0.5*(1 - 0)
  expect_vec(formation(obs, ctx, 0.0), Vec3(2, 0, 0));
}

TEST(Formation, SumsOverPeersAndSkipsUnknownOnes) {
  ControllerContext ctx = context();
  ctx.params.k_f = 2.0;
  const Observation obs = at(Vec3(1, 1, 0), {{1, Vec3(2, 1, 0), Vec3::Zero(), 0},
                                             {2, Vec3(1, 3, 0), Vec3::Zero(), 0},
                                             {9, Vec3(50, 50, 0), Vec3::Zero(), 0}});
  // (1,0) - (1,0) + (0,2) - (0,1) = (0,1), times k_f = 2
  expect_vec(formation(obs, ctx, 1.0), Vec3(0, 2, 0));
}

TEST(SelectLeader, NearestAheadWithPositiveProjection) {
  struct Case {
    std::vector<double> peer_x;  // peers 1..n at these x, y = 0
    int expected;
  };
  const std::vector<Case> cases = {
      {{1.0, 0.5, -1.0}, 2},  // the nearest ahead
      {{-1.0, -0.5}, -1},     // nobody ahead: the robot leads
      {{0.0, 2.0}, 2},        // level with the robot is not ahead
      {{0.5, 0.5}, 1},        // a tie goes to the lowest id
  };
  for (const Case& c : cases) {
    std::vector<PeerState> peers;
    for (std::size_t i = 0; i < c.peer_x.size(); ++i) {
      peers.push_back({static_cast<int>(i) + 1, Vec3(c.peer_x[i], 3.0 * i, 0), Vec3::Zero(), 0});
    }
    EXPECT_EQ(select_leader(at(Vec3::Zero(), peers), Vec3(1, 0, 0)), c.expected);
  }
}

TEST(Tailgating, FollowsLeaderAtDistanceBehindItsHeading) {
  const ControllerContext ctx = context();
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(1, 0, 0), Vec3(0, 2, 0), 0}});
  // k_t (p_l - p - d_ref v_l/|v_l|) + v_l = (1,0) - (0,1) + (0,2)
  expect_vec(tailgating(obs, ctx, 1), Vec3(1, 1, 0));
}

TEST(Tailgating, LeaderAtRestFallsBackToGoalDirection) {
  const ControllerContext ctx = context();
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(3, 0.5, 0), Vec3::Zero(), 0}});
  const Vec3 v = tailgating(obs, ctx, 1);
  ASSERT_TRUE(v.allFinite());
  expect_vec(v, Vec3(2, 0.5, 0));
}

TEST(Tailgating, NoLeaderGivesZero) {
  expect_vec(tailgating(at(Vec3::Zero()), context(), -1), Vec3::Zero());
}

TEST(ObstacleAvoidance, RepulsionInsideAlertRadiusOnly) {
  ControllerParams p;  // k_o 8, scale 0.5, r_a 0.9
  const Vec3 near = obstacle_avoidance(at(Vec3::Zero(), {}, {Vec3(0, -0.5, 0)}), p);
  const double magnitude = 8.0 * 0.5 * (1.0 / 0.5 - 1.0 / 0.9) / 0.25;
  expect_vec(near, Vec3(0, magnitude, 0), 1e-12);
  expect_vec(obstacle_avoidance(at(Vec3::Zero(), {}, {Vec3(0, -0.95, 0)}), p), Vec3::Zero());
}

TEST(InterAgentAvoidance, RepulsionAndOptionalPeerVelocity) {
  ControllerParams p;  // k_i 8, scale 2
  p.inter_agent_peer_velocity = false;
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(0.6, 0, 0), Vec3(1, 0, 0), 0},
                                            {2, Vec3(0, 2, 0), Vec3(1, 0, 0), 0}});
  const double magnitude = 16.0 * (1.0 / 0.6 - 1.0 / 0.9) / 0.36;
  expect_vec(inter_agent_avoidance(obs, p), Vec3(-magnitude, 0, 0), 1e-12);
  p.inter_agent_peer_velocity = true;  // the paper's + v_j, for the peer within r_a only
  expect_vec(inter_agent_avoidance(obs, p), Vec3(-magnitude + 8.0, 0, 0), 1e-12);  // k_i v_j
}

// ---- Safety additions

TEST(SafetyAdditions, AllOffGivesThePapersTerms) {
  ControllerContext ctx = context();  // every addition off by default
  Observation obs = at(Vec3::Zero(), {{1, Vec3(0.5, 0.2, 0), Vec3(-1, 0.3, 0), 0}},
                       {Vec3(0.1, -0.6, 0), Vec3(-0.7, 0.1, 0)});
  obs.velocity = Vec3(1.5, -0.5, 0);
  EXPECT_EQ(obstacle_avoidance(obs, ctx), obstacle_avoidance(obs, ctx.params));
  EXPECT_EQ(inter_agent_avoidance(obs, ctx), inter_agent_avoidance(obs, ctx.params));
  EXPECT_EQ(threat_alert_radius(ctx.params, 0.6, 2.0, 0.05, 2.0), 0.9);
}

TEST(SafetyAdditions, AlertRadiusCoversTheBrakingDistance) {
  ControllerParams p;
  p.brake_aware_alert = true;
  EXPECT_EQ(threat_alert_radius(p, 0.6, 0.0, 0.05, 2.0), 0.9);  // never below r_a
  EXPECT_NEAR(threat_alert_radius(p, 0.6, 2.0, 0.05, 2.0), 0.6 + 0.1 + 1.0, 1e-12);
  EXPECT_NEAR(threat_alert_radius(p, 0.3, 1.0, 0.05, 2.0), std::max(0.9, 0.3 + 0.05 + 0.25), 1e-12);
  EXPECT_DOUBLE_EQ(closing_speed(Vec3(2, 0, 0), Vec3(1, 5, 0)), 1.0);
  EXPECT_DOUBLE_EQ(closing_speed(Vec3(2, 0, 0), Vec3(-1, 0, 0)), 0.0);  // moving away

  // An obstacle point at 1.2 m, outside r_a: ignored at rest, repelled when closing at 2 m/s
  // (r_a' = r + v tau + v^2 / (2 u_max) = 0.3 + 0.1 + 1 = 1.4 m).
  ControllerContext ctx = context();
  ctx.params.brake_aware_alert = true;
  Observation obs = at(Vec3::Zero(), {}, {Vec3(1.2, 0, 0)});
  expect_vec(obstacle_avoidance(obs, ctx), Vec3::Zero());
  obs.velocity = Vec3(2, 0, 0);
  const double magnitude = 8.0 * 0.5 * (1.0 / 1.2 - 1.0 / 1.4) / (1.2 * 1.2);
  expect_vec(obstacle_avoidance(obs, ctx), Vec3(-magnitude, 0, 0), 1e-12);
}

TEST(SafetyAdditions, PeerVelocityApproachOnlyKeepsThePartPointingAtTheRobot) {
  ControllerContext ctx = context();
  ctx.params.inter_agent_peer_velocity = true;
  ctx.params.peer_velocity_approach_only = true;
  ctx.params.inter_agent_term_scale = 0.0;  // the + v_j part alone
  auto with_peer_velocity = [&](const Vec3& vj) {
    return inter_agent_avoidance(at(Vec3::Zero(), {{1, Vec3(0.6, 0, 0), vj, 0}}), ctx);
  };
  expect_vec(with_peer_velocity(Vec3(-1, 0.5, 0)), Vec3(-8, 0, 0));  // k_i (v_j . p_hat) p_hat
  expect_vec(with_peer_velocity(Vec3(1, 0, 0)), Vec3::Zero());       // moving away
  expect_vec(with_peer_velocity(Vec3(0, 1, 0)), Vec3::Zero());       // alongside
}

TEST(SafetyAdditions, BrakingEnvelopeStopsInTheGap) {
  EXPECT_EQ(braking_envelope(0.0, 2.0, 0.05), 0.0);
  EXPECT_EQ(braking_envelope(-0.1, 2.0, 0.05), 0.0);
  for (double s : {0.01, 0.3, 1.0, 4.0}) {
    const double v = braking_envelope(s, 1.8, 0.05);
    EXPECT_NEAR(v * 0.05 + v * v / (2.0 * 1.8), s, 1e-12) << s;
  }
}

TEST(SafetyAdditions, StraightStopCapFitsAStopAlongTheVelocity) {
  // Slow: the per-threat envelope binds first.
  EXPECT_DOUBLE_EQ(straight_stop_cap(0.5, 0.1, 1.8, 0.05), braking_envelope(0.5, 1.8, 0.05));
  // Fast and oblique: at |v| <= 2.1 a stop along v covers (v . n)(0.05 + 2.1 / 3.6) toward the
  // threat; the cap keeps that within the gap.
  const double cap = straight_stop_cap(0.2, 2.1, 1.8, 0.05);
  EXPECT_NEAR(cap, 0.2 / (0.05 + 2.1 / 3.6), 1e-12);
  EXPECT_LT(cap, braking_envelope(0.2, 1.8, 0.05));
  EXPECT_EQ(straight_stop_cap(0.0, 2.0, 1.8, 0.05), 0.0);
  EXPECT_EQ(straight_stop_cap(-0.1, 2.0, 1.8, 0.05), 0.0);
}

TEST(SafetyAdditions, SpeedCapHoldsTheMarginBetweenAWallAndAPeer) {
  // Robot 0 runs at 1.3 m/s under a wall that comes down at 14 degrees, a peer alongside it
  // just below, pinned on a floor and keeping pace (the squeeze that reached contact with the
  // per-threat envelopes alone). It takes the capped command every step; neither the wall nor
  // the peer may come closer than contact plus the margin.
  ControllerContext ctx = context();
  ctx.params.speed_cap = true;
  ctx.params.speed_cap_margin_m = 0.15;
  ctx.params.speed_cap_decel_fraction = 0.9;
  const Vec3 n = Vec3(std::tan(14.0 * M_PI / 180.0), 1, 0).normalized();  // the wall's normal
  auto wall_point = [&](const Vec3& p) { return Vec3(p + (Vec3(0, 4.6, 0) - p).dot(n) * n); };
  Vec3 p(0, 3.8, 0), v(1.3, 0, 0);
  double min_wall = 1e9, min_peer = 1e9;
  for (int k = 0; k < 80; ++k) {
    const Vec3 peer(p.x(), 3.0, 0), peer_v(v.x(), 0, 0);
    Observation obs = at(p, {{1, peer, peer_v, 0}}, {wall_point(p)});
    obs.velocity = v;
    const Vec3 u = acceleration_with_limits(Vec3(1.3, 0, 0), v, speed_limits(obs, ctx), 0.05, 2.0);
    v += u * 0.05;
    p += v * 0.05;
    min_wall = std::min(min_wall, (wall_point(p) - p).norm());
    min_peer = std::min(min_peer, p.y() - 3.0);
  }
  EXPECT_GE(min_wall, 0.3 + 0.15 - 1e-9);
  EXPECT_GE(min_peer, 0.6 + 0.15 - 1e-9);
  EXPECT_LT(v.norm(), 0.05);  // the wedge closes: it has to stop
}

TEST(SafetyAdditions, SpeedLimitsPerObstacleAndPeer) {
  ControllerContext ctx = context();  // r 0.3, tau 0.05, u_max 2
  ctx.params.speed_cap_margin_m = 0.1;
  ctx.params.speed_cap_decel_fraction = 0.5;  // a = 1
  const std::vector<SpeedLimit> receding = speed_limits(
      at(Vec3::Zero(), {{1, Vec3(1.5, 0, 0), Vec3(1, 0, 0), 0}}, {Vec3(0, -1, 0)}), ctx);
  ASSERT_EQ(receding.size(), 2u);
  expect_vec(receding[0].normal, Vec3(0, -1, 0));
  EXPECT_TRUE(receding[0].from_obstacle);
  EXPECT_NEAR(receding[0].max_mps, braking_envelope(1.0 - 0.3 - 0.1, 1.0, 0.05), 1e-12);
  expect_vec(receding[1].normal, Vec3(1, 0, 0));
  EXPECT_FALSE(receding[1].from_obstacle);
  // A receding peer leaves its stopping distance at u_max: + 1 / 4 m.
  EXPECT_NEAR(receding[1].max_mps, braking_envelope(1.5 - 0.6 - 0.1 + 0.25, 1.0, 0.05), 1e-12);
  // An approaching one takes its own stopping distance at a: - 1 / 2 m; caps never go below 0.
  const std::vector<SpeedLimit> approaching =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(1.5, 0, 0), Vec3(-1, 0, 0), 0}}), ctx);
  EXPECT_NEAR(approaching[0].max_mps, braking_envelope(1.5 - 0.6 - 0.1 - 0.5, 1.0, 0.05), 1e-12);
  const std::vector<SpeedLimit> ramming =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(0.8, 0, 0), Vec3(-2, 0, 0), 0}}), ctx);
  EXPECT_EQ(ramming[0].max_mps, 0.0);
  // A state 0.2 s old of a peer approaching at 1 m/s: it may be 0.2 + 0.04 m closer and
  // approach at 1.4 m/s (stopping in 1.96 / 2 m).
  const std::vector<SpeedLimit> stale =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(3, 0, 0), Vec3(-1, 0, 0), 0.2}}), ctx);
  EXPECT_NEAR(stale[0].gap_m, 3 - 0.6 - 0.1 - 0.24, 1e-12);
  EXPECT_NEAR(stale[0].max_mps, braking_envelope(3 - 0.6 - 0.1 - 0.24 - 0.98, 1.0, 0.05), 1e-12);
  const std::vector<SpeedLimit> fresh =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(3, 0, 0), Vec3(-1, 0, 0), 0}}), ctx);
  EXPECT_LT(stale[0].max_mps, fresh[0].max_mps);
}

TEST(SafetyAdditions, AStalePeersPossiblePositionsGrowAtMostAtVmax) {
  ControllerContext ctx = context();  // u_max 2
  ctx.v_max_mps = 2.0;
  ctx.params.speed_cap_decel_fraction = 0.5;  // a = 1
  // Approaching at 1 m/s, 2 s old: it reaches v_max after 0.5 s (1 * 0.5 + 0.25 = 0.75 m), then
  // covers 2 m/s * 1.5 s = 3 m more; it now approaches at v_max (stops in 4 / 2 m at a).
  const std::vector<SpeedLimit> old =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(10, 0, 0), Vec3(-1, 0, 0), 2.0}}), ctx);
  EXPECT_NEAR(old[0].gap_m, 10 - 0.6 - 0.1 - 0.75 - 3.0, 1e-12);
  EXPECT_NEAR(old[0].max_mps, straight_stop_cap(old[0].gap_m - 2.0, 0.1, 1.0, 0.05), 1e-12);
  // Already at v_max toward the robot: the gap shrinks by v_max t from the start.
  const std::vector<SpeedLimit> fast =
      speed_limits(at(Vec3::Zero(), {{1, Vec3(10, 0, 0), Vec3(-2, 0, 0), 1.0}}), ctx);
  EXPECT_NEAR(fast[0].gap_m, 10 - 0.6 - 0.1 - 2.0, 1e-12);
}

TEST(SafetyAdditions, ALostPeerThatCouldBeUponTheRobotStopsIt) {
  ControllerContext ctx = context();
  ctx.v_max_mps = 2.0;
  ctx.params.remember_peers = true;
  // 1 s unheard (20 periods), last seen at rest 1.5 m away: it could be anywhere within 1.5 m.
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(1.5, 0, 0), Vec3::Zero(), 1.0}});
  const std::vector<SpeedLimit> lost = speed_limits(obs, ctx);
  ASSERT_EQ(lost.size(), 4u);
  for (const SpeedLimit& l : lost) EXPECT_EQ(l.max_mps, 0.0);
  // Whatever the robot wanted, it brakes toward rest.
  Observation moving = obs;
  moving.velocity = Vec3(0, 0.05, 0);
  const Vec3 u = acceleration_with_limits(Vec3(0, 1, 0), moving.velocity, speed_limits(moving, ctx), 0.05, 2.0);
  expect_vec(moving.velocity + u * 0.05, Vec3::Zero(), 1e-9);
  // Late (below kLostPeerSteps periods), or without the option, or far enough: only the cap
  // toward it.
  EXPECT_EQ(speed_limits(at(Vec3::Zero(), {{1, Vec3(0.75, 0, 0), Vec3::Zero(), 0.1}}), ctx).size(), 1u);
  ctx.params.remember_peers = false;
  EXPECT_EQ(speed_limits(obs, ctx).size(), 1u);
  ctx.params.remember_peers = true;
  EXPECT_EQ(speed_limits(at(Vec3::Zero(), {{1, Vec3(5, 0, 0), Vec3::Zero(), 1.0}}), ctx).size(), 1u);
}

TEST(SafetyAdditions, ExtrapolatePeersMovesEachByVelocityTimesAge) {
  const Observation obs = at(Vec3::Zero(), {{1, Vec3(1, 0, 0), Vec3(1, 2, 0), 0.5}, {2, Vec3(0, 3, 0), Vec3(1, 0, 0), 0}});
  const Observation moved = extrapolate_peers(obs);
  expect_vec(moved.peers[0].position, Vec3(1.5, 1, 0));
  expect_vec(moved.peers[1].position, Vec3(0, 3, 0));
  EXPECT_EQ(moved.peers[0].age_s, 0.5);  // the age stays: the speed cap still needs it
}

TEST(SafetyAdditions, AccelerationWithLimitsKeepsThePlainCommandWhenNoCapBinds) {
  const std::vector<SpeedLimit> none;
  const std::vector<SpeedLimit> loose = {{Vec3(1, 0, 0), 5.0, 3.0, true}};
  for (const Vec3& desired : {Vec3(0.5, 0.2, 0), Vec3(3, -4, 0)}) {
    const Vec3 v(0.4, 0.1, 0);
    expect_vec(acceleration_with_limits(desired, v, none, 0.05, 2.0),
               acceleration_toward(desired, v, 0.05, 2.0), 1e-9);
    expect_vec(acceleration_with_limits(desired, v, loose, 0.05, 2.0),
               acceleration_toward(desired, v, 0.05, 2.0), 1e-9);
  }
}

TEST(SafetyAdditions, AccelerationWithLimitsBrakesFirstAndSlidesAlong) {
  // Heading for a wall ahead (+x) at 1 m/s with a cap of 0.95 m/s toward it, desired velocity
  // straight in and sideways: the next velocity meets the cap, the rest of u_max goes sideways.
  const std::vector<SpeedLimit> wall = {{Vec3(1, 0, 0), 0.95, 0.2, true}};
  const Vec3 u = acceleration_with_limits(Vec3(5, 5, 0), Vec3(1, 0, 0), wall, 0.05, 2.0);
  EXPECT_LE(u.norm(), 2.0 + 1e-12);
  EXPECT_NEAR(1.0 + u.x() * 0.05, 0.95, 1e-9);
  EXPECT_NEAR(u.y(), std::sqrt(4.0 - 1.0), 1e-9);
  // A cap out of reach this step: brake along it at u_max.
  const std::vector<SpeedLimit> tight = {{Vec3(1, 0, 0), 0.0, 0.0, true}};
  expect_vec(acceleration_with_limits(Vec3(5, 5, 0), Vec3(1, 0, 0), tight, 0.05, 2.0),
             Vec3(-2, 0, 0), 1e-9);
}

TEST(SafetyAdditions, AccelerationWithLimitsPutsObstaclesBeforePeers) {
  // Squeezed: a wall below (no approach allowed) and a peer ahead (cap exceeded by 1 m/s);
  // moving at (1, -0.5). No reachable velocity meets both: the wall's cap is met first.
  const std::vector<SpeedLimit> caps = {{Vec3(0, -1, 0), 0.0, 0.0, true},
                                        {Vec3(1, 0, 0), 0.0, 0.0, false}};
  const Vec3 v(1, -0.05, 0);
  const Vec3 u = acceleration_with_limits(Vec3(2, -1, 0), v, caps, 0.05, 2.0);
  EXPECT_LE(u.norm(), 2.0 + 1e-12);
  EXPECT_LE((v + 0.05 * u).dot(Vec3(0, -1, 0)), 1e-9);  // not toward the wall any more
  EXPECT_LT((v + 0.05 * u).x(), 1.0);                    // and braking on the peer
}

TEST(SafetyAdditions, AccelerationWithLimitsDoesNotPressIntoAPeerAtItsMarginToBrakeForAFarOne) {
  // From a bent corridor of 15 robots under 20 % loss and 100 ms delay: robot 0 backs out at
  // about 1.2 m/s while a peer comes at it from behind (two caps of 0.50-0.54 m/s along -x,
  // 1.3 m left before the margin), and another peer is at its margin beside it (cap 0, 1.4 cm
  // left). Braking along -x at u_max cannot meet the far caps this step. Traded against each
  // other by their excess alone, the caps let the robot turn its 0.03 m/s away from the near
  // peer into 0.04 m/s toward it, step after step, until they touched; weighed by the room
  // each leaves, the near one is kept and the robot still brakes on the far ones.
  const Vec3 near_n = Vec3(0.551, 0.835, 0).normalized();
  const std::vector<SpeedLimit> caps = {{Vec3(-0.998, -0.070, 0).normalized(), 0.498, 1.317, false},
                                        {near_n, 0.0, 0.014, false},
                                        {Vec3(-0.999, -0.036, 0).normalized(), 0.536, 1.333, false}};
  const Vec3 v(-1.022, 0.645, 0);
  ASSERT_LT(v.dot(near_n), 0.0);  // moving away from the near peer
  const Vec3 w = v + 0.05 * acceleration_with_limits(Vec3(-5, 10, 0), v, caps, 0.05, 2.0);
  EXPECT_LE(w.dot(near_n), 1e-9);                           // still not toward it
  EXPECT_LT(w.dot(caps[0].normal), v.dot(caps[0].normal));  // braking on the far ones
  EXPECT_LT(w.dot(caps[2].normal), v.dot(caps[2].normal));
}

TEST(SafetyAdditions, SpeedCapStopsAtTheMarginWhatTheAlertRadiusCannot) {
  // A robot at v_max with the migration term driving it into a wall 3 m ahead: the paper's
  // repulsion acts only within r_a = 0.9 m, too late to stop from 2 m/s (1 m at u_max). With
  // the cap the robot stops before r + margin.
  for (bool cap : {false, true}) {
    SCOPED_TRACE(cap);
    ControllerContext ctx = context();
    ctx.params.v_ref_mps = 2.0;
    ctx.params.speed_cap = cap;
    ctx.params.speed_cap_margin_m = 0.1;
    auto c = make_controller(ctx);
    Vec3 p = Vec3::Zero(), v(2, 0, 0);
    double closest = 1e9;
    for (int k = 0; k < 100; ++k) {
      const Observation obs = [&] {
        Observation o = at(p, {}, {Vec3(3.0, p.y(), 0)});
        o.velocity = v;
        return o;
      }();
      const Decision d = c->compute(obs);
      v = clip_norm(v + d.acceleration * ctx.step_s, 2.0);
      p += v * ctx.step_s;
      closest = std::min(closest, 3.0 - p.x());
    }
    if (cap) {
      EXPECT_GE(closest, 0.3 + 0.1 - 1e-9);
    } else {
      EXPECT_LT(closest, 0.3);  // contact
    }
  }
}

// ---- Sensed robots (controller.avoid_sensed_robots)

Observation sensing(const Vec3& p, std::vector<PeerState> peers, std::vector<Vec3> robot_points) {
  Observation obs = at(p, std::move(peers));
  obs.robot_points = std::move(robot_points);
  return obs;
}

void expect_same_limits(const std::vector<SpeedLimit>& a, const std::vector<SpeedLimit>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].normal, b[i].normal) << i;
    EXPECT_EQ(a[i].max_mps, b[i].max_mps) << i;
    EXPECT_EQ(a[i].gap_m, b[i].gap_m) << i;
    EXPECT_EQ(a[i].from_obstacle, b[i].from_obstacle) << i;
  }
}

TEST(SensedRobots, CentresAndOneToOneMatchesWithThePeers) {
  ControllerContext ctx = context();  // r 0.3, u_max 2
  // Bodies (nearest points) at 1 m ahead, 2 m to the left and 3 m behind.
  const std::vector<Vec3> points = {Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(-3, 0, 0)};
  const std::vector<PeerState> peers = {
      {1, Vec3(1.3, 0, 0), Vec3::Zero(), 0.0},     // exactly the first body's centre
      {2, Vec3(1.2, 0.1, 0), Vec3::Zero(), 0.0},   // near it too, but farther: no second match
      {3, Vec3(-0.5, 2.0, 0), Vec3(1, 0, 0), 0.5}, // 0.5 s old at 1 m/s: now at (0, 2.3)
      {4, Vec3(-2, 0, 0), Vec3::Zero(), 0.0}};     // 1.3 m from the third body's centre
  EXPECT_TRUE(sensed_robots(sensing(Vec3::Zero(), peers, points), ctx).empty());  // option off
  ctx.params.avoid_sensed_robots = true;
  const std::vector<SensedRobot> bodies = sensed_robots(sensing(Vec3::Zero(), peers, points), ctx);
  ASSERT_EQ(bodies.size(), 3u);
  expect_vec(bodies[0].centre, Vec3(1.3, 0, 0));
  expect_vec(bodies[1].centre, Vec3(0, 2.3, 0));
  expect_vec(bodies[2].centre, Vec3(-3.3, 0, 0));
  EXPECT_EQ(bodies[0].peer, 0);
  EXPECT_EQ(bodies[1].peer, 2);
  EXPECT_EQ(bodies[2].peer, -1);  // no peer state explains it: an unknown robot
  // Without the age, peer 3's state is 0.5 m off the body: too far to explain it.
  std::vector<PeerState> fresh = peers;
  fresh[2].age_s = 0.0;
  EXPECT_EQ(sensed_robots(sensing(Vec3::Zero(), fresh, points), ctx)[1].peer, -1);
}

TEST(SensedRobots, UnknownBodyIsCappedAsIfApproachingAtVmax) {
  ControllerContext ctx = context();  // r 0.3, tau 0.05, u_max 2, v_max 2
  ctx.params.speed_cap_margin_m = 0.1;
  ctx.params.speed_cap_decel_fraction = 0.5;  // a = 1
  const Observation obs = sensing(Vec3::Zero(), {}, {Vec3(2.7, 0, 0)});  // centre 3 m ahead
  EXPECT_TRUE(speed_limits(obs, ctx).empty());  // option off: the body is ignored
  ctx.params.avoid_sensed_robots = true;
  const std::vector<SpeedLimit> limits = speed_limits(obs, ctx);
  ASSERT_EQ(limits.size(), 1u);
  expect_vec(limits[0].normal, Vec3(1, 0, 0));
  EXPECT_FALSE(limits[0].from_obstacle);
  EXPECT_NEAR(limits[0].gap_m, 3 - 0.6 - 0.1, 1e-12);
  // It may come at 2 m/s and stop within a step and a brake at a: 0.1 + 4 / 2 m.
  EXPECT_NEAR(limits[0].max_mps, straight_stop_cap(2.3 - 2.1, 0.1, 1.0, 0.05), 1e-12);
  EXPECT_GT(limits[0].max_mps, 0.0);
  // The same body known as a peer at rest leaves this robot the whole gap.
  ctx.params.avoid_sensed_robots = false;
  EXPECT_LT(limits[0].max_mps, speed_limits(at(Vec3::Zero(), {{1, Vec3(3, 0, 0), Vec3::Zero(), 0}}), ctx)[0].max_mps);
  // Nearer than contact + margin + that stop: no approach at all.
  ctx.params.avoid_sensed_robots = true;
  EXPECT_EQ(speed_limits(sensing(Vec3::Zero(), {}, {Vec3(2.2, 0, 0)}), ctx)[0].max_mps, 0.0);
}

TEST(SensedRobots, BodyAPeerExplainsAddsOnlyATighterCap) {
  ControllerContext ctx = context();
  ctx.params.speed_cap_margin_m = 0.1;
  ctx.params.speed_cap_decel_fraction = 0.5;  // a = 1
  ctx.params.avoid_sensed_robots = true;
  const PeerState approaching{1, Vec3(3, 0, 0), Vec3(-1, 0, 0), 0.0};
  // The sensor sees the body where the state says: the peer's cap alone, bit for bit.
  expect_same_limits(speed_limits(sensing(Vec3::Zero(), {approaching}, {Vec3(2.7, 0, 0)}), ctx),
                     speed_limits(at(Vec3::Zero(), {approaching}), ctx));
  // A state 0.2 m too far (still within r of the body): the sensed gap binds, with the state's
  // velocity (an approach at 1 m/s, stopping in 1 / 2 m) rather than v_max.
  const PeerState too_far{1, Vec3(3.2, 0, 0), Vec3(-1, 0, 0), 0.0};
  const std::vector<SpeedLimit> limits = speed_limits(sensing(Vec3::Zero(), {too_far}, {Vec3(2.7, 0, 0)}), ctx);
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_NEAR(limits[0].max_mps, braking_envelope(3.2 - 0.6 - 0.1 - 0.5, 1.0, 0.05), 1e-12);  // the peer's
  EXPECT_NEAR(limits[1].max_mps, braking_envelope(2.7 - 0.3 - 0.1 - 0.5, 1.0, 0.05), 1e-12);  // the body's
  // A state 0.4 s old puts the peer in the right place, but it may approach faster since:
  // the peer's own aged cap is the tighter one, and the body adds none.
  const PeerState stale{1, Vec3(3.4, 0, 0), Vec3(-1, 0, 0), 0.4};
  ASSERT_EQ(speed_limits(sensing(Vec3::Zero(), {stale}, {Vec3(2.7, 0, 0)}), ctx).size(), 1u);
}

// controller.track_sensed_robots: a peer 0.3 s late ahead, its body sensed 3 m ahead and
// tracked coming at 1 m/s. The peer's aged cap goes (every position its state allows is within
// the sensor's range), and the body's takes the tracked velocity, off by u_max tau / 2, instead
// of the state's, off by u_max 0.3 s: a higher cap.
TEST(SensedRobots, ATrackedBodyStandsForAPeerSurelyInRange) {
  ControllerContext ctx = context();  // r 0.3, tau 0.05, u_max 2, v_max 2
  ctx.params.speed_cap_margin_m = 0.1;
  ctx.params.speed_cap_decel_fraction = 0.5;  // a = 1
  ctx.params.avoid_sensed_robots = true;
  ctx.sensing_range_m = 6.0;
  const PeerState late{1, Vec3(3.3, 0, 0), Vec3(-1, 0, 0), 0.3};  // now at (3, 0) at 1 m/s
  Observation obs = sensing(Vec3::Zero(), {late}, {Vec3(2.7, 0, 0)});
  const std::vector<SpeedLimit> untracked = speed_limits(obs, ctx);
  ASSERT_EQ(untracked.size(), 1u);  // the peer's aged cap; the body's repeats it
  obs.robot_velocities = {Vec3(-1, 0, 0)};
  EXPECT_EQ(speed_limits(obs, ctx).size(), 1u);  // the option off: the velocities are not used
  ctx.params.track_sensed_robots = true;
  const std::vector<SpeedLimit> tracked = speed_limits(obs, ctx);
  ASSERT_EQ(tracked.size(), 1u);
  // The body's: the sensed gap, an approach at 1 + 2 x 0.025 m/s that brakes at a.
  const double w = -1.0 - 2.0 * 0.025;
  EXPECT_NEAR(tracked[0].max_mps, straight_stop_cap(2.7 - 0.3 - 0.1 - w * w / 2.0, 0.1, 1.0, 0.05), 1e-12);
  EXPECT_GT(tracked[0].max_mps, untracked[0].max_mps + 0.2);
  // A peer that may be beyond the range keeps its own cap, the tighter one here: the body's
  // only repeats it along the same normal and is left out.
  ctx.sensing_range_m = 3.0;
  expect_same_limits(speed_limits(obs, ctx), untracked);
  // A body first seen now (no velocity yet) takes its peer's velocity at its worst since the
  // state, as untracked, on the gap the sensor measures.
  ctx.sensing_range_m = 6.0;
  obs.robot_velocities = {std::nullopt};
  const std::vector<SpeedLimit> first_seen = speed_limits(obs, ctx);
  ASSERT_EQ(first_seen.size(), 1u);
  EXPECT_NEAR(first_seen[0].gap_m, 2.7 - 0.3 - 0.1, 1e-12);
  EXPECT_LT(first_seen[0].max_mps, tracked[0].max_mps);
}

TEST(SensedRobots, BodyOffTheLateStatesBearingKeepsItsCapEvenWhenNotTighter) {
  // A late state puts the peer 0.65 m straight ahead (+y), its body is sensed 17 degrees to the
  // right (its centre 0.2 m from the state's place: the peer explains it), both within contact +
  // margin: both caps are 0, along different normals. The body's is another constraint, not a repeat of the peer's: dropping it (as a
  // first version did, comparing the bounds only) let a robot move at (1, 0) straight into the
  // body while keeping v . n = 0 toward the late state.
  ControllerContext ctx = context();
  ctx.params.avoid_sensed_robots = true;
  const PeerState late{1, Vec3(0, 0.65, 0), Vec3::Zero(), 0.15};
  const Vec3 bearing(0.3, std::sqrt(1.0 - 0.09), 0);
  const Observation obs = sensing(Vec3::Zero(), {late}, {0.32 * bearing});
  ASSERT_EQ(sensed_robots(obs, ctx).at(0).peer, 0);
  const std::vector<SpeedLimit> limits = speed_limits(obs, ctx);
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_EQ(limits[0].max_mps, 0.0);
  EXPECT_EQ(limits[1].max_mps, 0.0);
  expect_vec(limits[1].normal, bearing, 1e-12);
  const Vec3 v = Vec3(1, 0, 0);
  EXPECT_LE(v.dot(limits[0].normal), limits[0].max_mps);  // the late state's cap alone allows it
  EXPECT_GT(v.dot(limits[1].normal), limits[1].max_mps);  // the body's does not
}

TEST(SensedRobots, UnknownBodyRepelsLikeAPeerAtRestAndAKnownOneNotTwice) {
  ControllerContext ctx = context();
  ctx.params.peer_velocity_approach_only = true;
  ctx.params.brake_aware_alert = true;
  Observation unknown = sensing(Vec3::Zero(), {}, {Vec3(0.5, 0, 0)});  // centre 0.8 m ahead
  unknown.velocity = Vec3(0.5, 0, 0);
  EXPECT_EQ(inter_agent_avoidance(unknown, ctx), Vec3::Zero());  // option off
  ctx.params.avoid_sensed_robots = true;
  Observation as_peer = at(Vec3::Zero(), {{1, Vec3(0.8, 0, 0), Vec3::Zero(), 0}});
  as_peer.velocity = unknown.velocity;
  const Vec3 push = inter_agent_avoidance(unknown, ctx);
  EXPECT_LT(push.x(), 0.0);
  expect_vec(push, inter_agent_avoidance(as_peer, ctx), 1e-12);
  // Known as a peer (moving, here) and sensed: the peer's term only.
  Observation both = sensing(Vec3::Zero(), {{1, Vec3(0.8, 0, 0), Vec3(-1, 0, 0), 0}}, {Vec3(0.5, 0, 0)});
  Observation peer_only = at(Vec3::Zero(), {{1, Vec3(0.8, 0, 0), Vec3(-1, 0, 0), 0}});
  EXPECT_EQ(inter_agent_avoidance(both, ctx), inter_agent_avoidance(peer_only, ctx));
}

TEST(SensedRobots, ErcDecidesAlikeWhenEveryBodyIsAKnownPeer) {
  // Lockstep: the sensor sees every peer where its state says. The sensed bodies then change
  // nothing in the decision, to the last bit.
  ControllerContext ctx = context();
  ctx.params.speed_cap = true;
  ctx.params.brake_aware_alert = true;
  ctx.params.peer_velocity_approach_only = true;
  ctx.params.avoid_sensed_robots = true;
  const std::vector<PeerState> peers = {{1, Vec3(0.9, 0.2, 0), Vec3(0.3, -0.4, 0), 0},
                                        {2, Vec3(-0.3, 1.0, 0), Vec3(1.1, 0.1, 0), 0}};
  std::vector<Vec3> points;
  const Vec3 p(0.1, 0.05, 0);
  for (const PeerState& peer : peers) points.push_back(peer.position + 0.3 * (p - peer.position).normalized());
  Observation with = sensing(p, peers, points), without = at(p, peers, {Vec3(0.4, -0.6, 0)});
  with.obstacle_points = without.obstacle_points;
  with.velocity = without.velocity = Vec3(1.2, 0.3, 0);
  const Decision a = make_controller(ctx)->compute(with), b = make_controller(ctx)->compute(without);
  EXPECT_EQ(a.acceleration, b.acceleration);
  EXPECT_EQ(a.desired_velocity, b.desired_velocity);
}

TEST(EstimateWidth, NearestAheadOnEachSide) {
  const Vec3 p(0, 3, 0);
  const std::vector<Vec3> points = {Vec3(1, 4, 0), Vec3(2, 5, 0), Vec3(2, 1.5, 0),
                                    Vec3(-1, 3.2, 0) /* behind */};
  const WidthEstimate w = estimate_width(p, points, Vec3(1, 0, 0));
  ASSERT_TRUE(w.left && w.right);
  expect_vec(*w.left, Vec3(1, 4, 0));
  expect_vec(*w.right, Vec3(2, 1.5, 0));
  EXPECT_DOUBLE_EQ(w.width_m, 2.5);
}

TEST(EstimateWidth, OneSideOnlyHasNoWidth) {
  const WidthEstimate w = estimate_width(Vec3(0, 3, 0), {Vec3(1, 4, 0)}, Vec3(1, 0, 0));
  EXPECT_TRUE(w.left.has_value());
  EXPECT_FALSE(w.right.has_value());
}

TEST(ChooseMode, Algorithm1) {
  const ControllerContext ctx = context();  // lambda 8, r 0.3: tailgating at <= 2.4 m
  const double wf = ctx.formation_width_m;
  struct Case {
    double width;  // points at y = 3 +- width/2, 1 m ahead
    Mode mode;
    double kappa;
  };
  const std::vector<Case> cases = {
      {2.39, Mode::kTailgating, 0.0},
      {2.3, Mode::kTailgating, 0.0},
      {2.5, Mode::kFormation, (2.5 - 0.6) / wf},
      {wf + 0.6, Mode::kFormation, 1.0},
      {5.0, Mode::kFormation, 1.0},
  };
  for (const Case& c : cases) {
    const ModeChoice m = choose_mode(Vec3(0, 3, 0), {Vec3(1, 3 + c.width / 2, 0), Vec3(1, 3 - c.width / 2, 0)}, ctx);
    EXPECT_EQ(m.mode, c.mode) << "width " << c.width;
    EXPECT_NEAR(m.kappa, c.kappa, 1e-12) << "width " << c.width;
    EXPECT_NEAR(m.width_m, c.width, 1e-12);
  }
  const ModeChoice open = choose_mode(Vec3(0, 3, 0), {}, ctx);
  EXPECT_EQ(open.mode, Mode::kFormation);
  EXPECT_EQ(open.kappa, 1.0);
  const ModeChoice one_wall = choose_mode(Vec3(0, 3, 0), {Vec3(1, 3.5, 0)}, ctx);
  EXPECT_EQ(one_wall.mode, Mode::kFormation);
  EXPECT_EQ(one_wall.kappa, 1.0);
}

// ---- Liveness: the fit trigger (controller.fit_trigger)

TEST(FitTrigger, SmallestKappaKeepsTheNearestTwoAtContactPlusMargin) {
  ControllerContext ctx = context();
  ctx.formation_spacing_m = 1.2;  // r 0.3, margin 0.1: (0.6 + 0.1) / 1.2
  EXPECT_NEAR(smallest_kappa(ctx), 0.7 / 1.2, 1e-12);
  ctx.params.speed_cap_margin_m = 0.0;
  EXPECT_NEAR(smallest_kappa(ctx), 0.5, 1e-12);
  ctx.formation_spacing_m = 0.0;  // one robot: no pair to squeeze
  EXPECT_EQ(smallest_kappa(ctx), 0.0);
}

TEST(FitTrigger, PaperFormationsKeepLambdaR) {
  // The paper's pentagon (radius 1: d_min 2 sin 36 deg = 1.1756, w_f 1.9021) needs
  // 0.6 + 0.7 / 1.1756 * 1.9021 = 1.7326 m, and its V (spacing 1: d_min 1, w_f 2) 0.6 + 0.7 * 2 =
  // 2.0 m: both below lambda r = 2.4 m, so the trigger changes nothing on the paper's map.
  ControllerContext ctx = context();
  ctx.params.fit_trigger = true;
  ctx.formation_spacing_m = 2.0 * std::sin(M_PI / 5.0);
  ctx.formation_width_m = 2.0 * std::sin(2.0 * M_PI / 5.0);
  EXPECT_NEAR(0.6 + 0.7 / ctx.formation_spacing_m * ctx.formation_width_m, 1.7326, 1e-4);
  EXPECT_DOUBLE_EQ(tailgating_width(ctx), 2.4);
  ctx.formation_spacing_m = 1.0;
  ctx.formation_width_m = 2.0;
  EXPECT_DOUBLE_EQ(tailgating_width(ctx), 2.4);
}

TEST(FitTrigger, ElevenRobotVTailgatesWhereItCannotFit) {
  // An 11-robot V, spacing 1.2: w_f = 5 arm points * 0.6 * 2 = 6 m, d_min 1.2 m, so it needs
  // 0.6 + 0.7 / 1.2 * 6 = 4.1 m. At 4.0 m the paper's rule squeezes it to kappa 0.567 (its
  // nearest two 0.68 m apart, 8 cm from contact); the fit trigger makes it tailgate.
  ControllerContext ctx = context();
  ctx.formation_spacing_m = 1.2;
  ctx.formation_width_m = 6.0;
  const std::vector<Vec3> walls = {Vec3(1, 3 + 2.0, 0), Vec3(1, 3 - 2.0, 0)};
  const ModeChoice paper = choose_mode(Vec3(0, 3, 0), walls, ctx);
  EXPECT_EQ(paper.mode, Mode::kFormation);
  EXPECT_NEAR(paper.kappa, (4.0 - 0.6) / 6.0, 1e-12);
  ctx.params.fit_trigger = true;
  EXPECT_NEAR(tailgating_width(ctx), 4.1, 1e-12);
  const ModeChoice fit = choose_mode(Vec3(0, 3, 0), walls, ctx);
  EXPECT_EQ(fit.mode, Mode::kTailgating);
  EXPECT_EQ(fit.kappa, 0.0);
  // Just wider than it needs: formation, at a kappa no smaller than kappa_min.
  const ModeChoice wider = choose_mode(Vec3(0, 3, 0), {Vec3(1, 3 + 2.06, 0), Vec3(1, 3 - 2.06, 0)}, ctx);
  EXPECT_EQ(wider.mode, Mode::kFormation);
  EXPECT_GE(wider.kappa, smallest_kappa(ctx));
}

TEST(AccelerationToward, BoundedByUmax) {
  expect_vec(acceleration_toward(Vec3(0.05, 0, 0), Vec3::Zero(), 0.05, 2.0), Vec3(1, 0, 0));
  expect_vec(acceleration_toward(Vec3(3, 4, 0), Vec3::Zero(), 0.05, 2.0), Vec3(1.2, 1.6, 0));
}

TEST(Controllers, UnregisteredExternalNameListsKnownOnes) {
  ControllerContext ctx = context();
  ctx.params.name = ControllerName{ControllerKind::kExternal, "pid"};
  try {
    make_controller(ctx);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown controller 'external:pid': expected one of erc, apf, iapf");
  }
}

TEST(Controllers, ErcTailgatesInANarrowGapAndReportsLeader) {
  ControllerContext ctx = context();
  auto erc = make_controller(ctx);
  Observation obs = at(Vec3(0, 3, 0), {{1, Vec3(1.5, 3, 0), Vec3(1, 0, 0), 0}},
                       {Vec3(1, 4, 0), Vec3(1, 2, 0)});  // 2 m wide
  const Decision d = erc->compute(obs);
  EXPECT_EQ(d.mode, Mode::kTailgating);
  EXPECT_EQ(d.leader, 1);
  EXPECT_EQ(d.kappa, 0.0);
  // migration (1,0) + tailgating (1.5-1, 0) + (1,0): desired (2.5, 0)
  expect_vec(d.desired_velocity, Vec3(2.5, 0, 0));
  expect_vec(d.acceleration, Vec3(2, 0, 0));
}

TEST(Controllers, BaselinesHaveNoModeAndARandomTermInRange) {
  for (const char* name : {"apf", "iapf"}) {
    ControllerContext ctx = context();
    ctx.params.name = ControllerName::parse(name).value();
    ctx.step_s = 1.0;  // acceleration = desired velocity - velocity, unclipped below
    ctx.u_max_mps2 = 100.0;
    auto c = make_controller(ctx);
    const Decision d = c->compute(at(Vec3::Zero()));
    EXPECT_EQ(d.mode, Mode::kNone);
    const Vec3 random = d.desired_velocity - Vec3(1, 0, 0);
    EXPECT_GE(random.x(), 0.0);
    EXPECT_LT(random.x(), 0.02);
    EXPECT_GE(random.y(), 0.0);
    EXPECT_LT(random.y(), 0.02);
    EXPECT_EQ(random.z(), 0.0);
  }
}

// A baseline without its random term, whose acceleration does not clip the desired velocity.
std::unique_ptr<Controller> plain_baseline(const char* name, bool peer_velocity = false) {
  ControllerContext ctx = context();
  ctx.params.name = ControllerName::parse(name).value();
  ctx.params.random_gain = 0.0;
  ctx.params.inter_agent_peer_velocity = peer_velocity;
  ctx.step_s = 1.0;
  ctx.u_max_mps2 = 1000.0;
  return make_controller(ctx);
}

TEST(Controllers, ApfObstacleTermIsLinearInDepth) {
  auto c = plain_baseline("apf");
  const Decision d = c->compute(at(Vec3::Zero(), {}, {Vec3(0, -0.6, 0)}));
  // k_o 2 (r_a - d)/(r_a - r) = 8 * 2 * 0.3 / 0.6 = 8, pointing away (+y)
  expect_vec(d.desired_velocity, Vec3(1, 8, 0), 1e-12);
}


TEST(Controllers, ApfInterAgentTermIsLinearInDepth) {
  auto c = plain_baseline("apf");
  // Peer 2 (offset (0,1)) at (0.75, 0): k_i (r_a - d)/(r_a - 2r) = 8 * 0.15 / 0.3 = 4, away (-x);
  // formation: (0.75, 0) - (0, 1) = (0.75, -1).
  const Decision d = c->compute(at(Vec3::Zero(), {{2, Vec3(0.75, 0, 0), Vec3(1, 0, 0), 0}}));
  expect_vec(d.desired_velocity, Vec3(1 + 0.75 - 4, -1, 0), 1e-12);
}

TEST(Controllers, IapfUsesTheErcRepulsionWithoutThePeerVelocity) {
  auto c = plain_baseline("iapf", /*peer_velocity=*/true);  // ignored by the baselines
  const Decision d = c->compute(at(Vec3::Zero(), {{2, Vec3(0.6, 0, 0), Vec3(1, 0, 0), 0}}, {Vec3(0, -0.5, 0)}));
  const double peer = 16.0 * (1.0 / 0.6 - 1.0 / 0.9) / 0.36;
  const double wall = 4.0 * (1.0 / 0.5 - 1.0 / 0.9) / 0.25;
  // migration (1,0) + formation (0.6, -1) + wall (0, +wall) + peer (-peer, 0)
  expect_vec(d.desired_velocity, Vec3(1 + 0.6 - peer, -1 + wall, 0), 1e-9);
}

}  // namespace
}  // namespace erc::agent
