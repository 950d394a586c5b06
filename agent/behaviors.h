// The ERC behaviours (paper section 3.1) and the mode logic (section 3.2, Algorithm 1), as free
// functions so each can be tested alone.
#pragma once

#include <optional>
#include <vector>

#include "agent/controller.h"
#include "agent/own_latency.h"

namespace erc::agent {

// v^m = v_ref * u_ref
Vec3 migration(double v_ref_mps, const Vec3& u_ref);

// v^f (eq. 6) = k_f * sum_j (p_j - p_i - kappa (delta*_j - delta*_i)); peers without an offset
// are skipped.
Vec3 formation(const Observation& obs, const ControllerContext& ctx, double kappa);

// Eq. 8: the peer with the smallest positive projection of (p_j - p_i) on u_ref; -1 if none.
// Ties go to the lowest id.
int select_leader(const Observation& obs, const Vec3& u_ref);

// Eq. 9. A leader at rest has no heading: fall back to u_ref (docs/paper-reference.md, note 4).
Vec3 tailgating(const Observation& obs, const ControllerContext& ctx, int leader);

// Eq. 11 summed over the points within r_a, times k_o and the published scale.
Vec3 obstacle_avoidance(const Observation& obs, const ControllerParams& params);
// Eq. 10 summed over the peers within r_a, times k_i and the published scale; with
// params.inter_agent_peer_velocity each such peer also adds its velocity (the paper's "+ v_j").
Vec3 inter_agent_avoidance(const Observation& obs, const ControllerParams& params);

// The nearest obstacle points ahead of the robot (along u_ref) on its left and right.
struct WidthEstimate {
  std::optional<Vec3> left, right;
  double width_m = 0.0;  // eq. 12, valid when both sides are present
};
WidthEstimate estimate_width(const Vec3& position, const std::vector<Vec3>& points,
                             const Vec3& u_ref);

struct ModeChoice {
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  double width_m = -1.0;  // < 0: not estimated
};
// The smallest formation scale at which the task's two nearest robots (d_min apart at kappa 1)
// keep the contact distance and the speed cap's margin: kappa_min = (2r + m) / d_min; 0 without
// two offsets.
double smallest_kappa(const ControllerContext& ctx);
// The estimated width at or below which the robot tailgates: lambda r (the paper); with
// params.fit_trigger at least 2r + kappa_min w_f, the width the formation needs at kappa_min
// (below it eq. 13 would squeeze the robots closer than 2r + m).
double tailgating_width(const ControllerContext& ctx);
// Algorithm 1 with eq. 13: tailgating (kappa 0) when w_e <= tailgating_width, formation otherwise
// with kappa = (w_e - 2r) / w_f when the formation does not fit, else 1.
ModeChoice choose_mode(const Vec3& position, const std::vector<Vec3>& points,
                       const ControllerContext& ctx);

// u = (v_desired - v) / tau, bounded by u_max (eqs. 14-15).
Vec3 acceleration_toward(const Vec3& desired_velocity, const Vec3& velocity, double step_s,
                         double u_max_mps2);

// ---- Safety additions. Each is a ControllerParams switch, off in the paper's algorithm; with
// every switch off the functions below return what the paper's ones above return, bit for bit.

// The observation with every peer moved on by its velocity times its age (dead reckoning):
// a state that arrives late, or is the last one heard, is where the peer was, and a formation
// steered by stale positions drags backward by v age per peer (params.extrapolate_peers).
Observation extrapolate_peers(const Observation& obs);
// What the behaviours steer by: with params.remember_peers without the lost peers (older than
// kLostPeerSteps periods: where they are now is anyone's guess, and a formation pulled toward
// a guess stalls), with params.extrapolate_peers extrapolated.
Observation behaviour_view(const Observation& obs, const ControllerContext& ctx);

// A control loop that is late (faults on the robot's own links to and from the world): its
// odometry is (step - odometry_step) tau old, and a command decided now takes effect that plus
// the command delay later (agent/own_latency.h), while the world applies the robot's earlier
// commands, `pending` (one an integration until then).
// The robot's own body when the command takes effect (params.own_state_prediction): its
// odometry integrated over `pending`, as the world integrates it.
BodyState own_prediction(const Observation& obs, const std::vector<Vec3>& pending, const ControllerContext& ctx);
// The observation as of its odometry: every peer's age counted from the odometry's step.
Observation odometry_view(const Observation& obs, const ControllerContext& ctx);

// Speed at which a threat closes in on the robot: the component of the robot's velocity
// relative to the threat along the direction to it, 0 when it is not closing.
double closing_speed(const Vec3& to_threat, const Vec3& relative_velocity);

// The alert radius for one threat (params.brake_aware_alert). Off: r_a. On: r_a grown to cover
// the contact distance d_c plus what a closing speed v_c covers in one control step and while
// braking at u_max:  r_a' = max(r_a, d_c + v_c tau + v_c^2 / (2 u_max)).
double threat_alert_radius(const ControllerParams& params, double contact_m, double closing_mps,
                           double step_s, double u_max_mps2);

// A robot body the range sensor returned (Observation::robot_points), as the controller reads
// it (params.avoid_sensed_robots). The sensor says neither which robot it is nor how it moves.
struct SensedRobot {
  Vec3 point = Vec3::Zero();   // the body's nearest point
  Vec3 centre = Vec3::Zero();  // that point pushed r further along the line of sight
  int peer = -1;               // index into obs.peers of the peer whose state explains it; -1: none
  std::optional<Vec3> velocity;  // as tracked from the previous scan (obs.robot_velocities)
};
// Every robot point with its body's centre, matched one to one with the peers: a body matches
// a peer when its centre lies within r + u_max t^2 / 2 of the peer's position extrapolated by
// the state's age t (p_j + v_j t), nearest pairs first. Bodies are at least 2r apart when
// nothing touches, so within r a body is explained by at most one peer; u_max t^2 / 2 is how
// far a peer may have strayed from its straight line since. A peer state ahead in time (the
// sequential update) is within v_max tau < r of its body. Empty without
// params.avoid_sensed_robots.
std::vector<SensedRobot> sensed_robots(const Observation& obs, const ControllerContext& ctx);

// Eqs. 11 and 10 with the per-threat alert radius above (d_c = r for obstacles, 2r for peers).
// With params.peer_velocity_approach_only the "+ v_j" keeps only the part of v_j that points
// at robot i: max(0, v_j . p_hat_ij) p_hat_ij.
// With params.avoid_sensed_robots every sensed body no peer explains repels like a peer at its
// centre, taken at rest: no "+ v_j" and an alert radius from the robot's own closing speed. Its
// velocity is unknown, and assuming v_max here would push the robot off every silent neighbour
// at formation distances; the speed cap (speed_limits) is what assumes the worst. A body a peer
// explains adds nothing: that peer's term already counts it.
Vec3 obstacle_avoidance(const Observation& obs, const ControllerContext& ctx);
Vec3 inter_agent_avoidance(const Observation& obs, const ControllerContext& ctx);

// Braking-envelope speed caps (params.speed_cap). A constraint v . normal <= max_mps.
struct SpeedLimit {
  Vec3 normal = Vec3::UnitX();  // unit, from the robot toward the threat
  double max_mps = 0.0;
  double gap_m = 0.0;           // distance left before the contact distance and the margin
  bool from_obstacle = true;    // an obstacle point (cannot make room) or a peer
};
// The largest speed v toward a threat at gap s that can still be cancelled at deceleration a
// after one control step at v:  v tau + v^2 / (2 a) = s  ->  v = a (sqrt(tau^2 + 2 s / a) - tau);
// 0 for s <= 0.
double braking_envelope(double gap_m, double decel_mps2, double step_s);
// The envelope above lets the robot cancel each approach by braking along that threat's normal,
// but it cannot brake along two normals at once: between a wall and a peer, or in a converging
// passage, every cap held alone and together they could not. A stop along the robot's own
// velocity v (one step at v, then braking at a) always can, and covers (v . n)(tau + |v| / (2a))
// toward each threat. With |v| <= s (the speed the robot can reach in one step) the cap
//   v . n <= min(B(g), g / (tau + s / (2a)))
// makes that stop fit every gap g at once; 0 for g <= 0.
double straight_stop_cap(double gap_m, double speed_bound_mps, double decel_mps2, double step_s);
// One cap per sensed obstacle point: v_i . n_io <= C(d_io - r - m), and one per peer, for
// robot i to stop in the gap the peer leaves once it has stopped too:
// v_i . n_ij <= C(d_ij - 2r - m + s_j),  w = v_j . n_ij,  C = straight_stop_cap with
// s = |v_i| + u_max tau,
// s_j = w^2 / (2 u_max) if the peer recedes (w >= 0, it may brake at up to u_max),
// s_j = -w^2 / (2 a) if it approaches (it brakes at a under its own cap).
// n = unit vector from robot i toward the threat, m = speed_cap_margin_m,
// a = speed_cap_decel_fraction * u_max. Every cap is >= 0, so v = 0 always satisfies them all.
// A peer state of age t > 0 is taken at its worst since: the gap less -w t + u_max t^2 / 2,
// and w less u_max t, with the peer's approach speed never above v_max (past that the gap
// shrinks by v_max t). With params.remember_peers, a peer lost for more than kLostPeerSteps
// periods whose possible positions reach the robot (gap <= 0) adds caps of 0 in four directions:
// the robot stops until it hears from the peer again; with params.avoid_sensed_robots a lost
// peer has no cap of its own instead: the sensed bodies below stand for it (in range, or not
// near at all).
// With params.avoid_sensed_robots, one cap per sensed body (sensed_robots), on the gap to its
// surface as sensed now: v_i . n <= C(d - r - m + s_b). A body a peer explains moves as that
// peer's state says (s_b = s_j with w from the state, less u_max t); its cap is left out only
// where it would repeat the peer's own (the same normal, no tighter), so the worse of the two
// binds; a late state that places the peer off its body's bearing leaves two constraints. A
// body no peer explains may be approaching at up to v_max, and a robot that runs this same rule
// stops within one step and a brake at a:
// s_b = -(v_max tau + v_max^2 / (2 a)). Two robots that only sense each other then never close
// the gap: with E(v) = v tau + v^2 / (2 a) the extent of a stop from approach speed v, each cap
// keeps E(v_i) <= g - E(v_max) <= g - E(v_j), so E(v_i) + E(v_j) <= g, the gap g after the step
// stays >= v_i^2 / (2a) + v_j^2 / (2a) >= 0; and when a cap cannot be met the robot brakes at
// u_max >= a, which keeps that sum within the gap (exact along the line of centres; a turning
// line of sight is left to the margin). The sum must hold when the two first sense each other:
// the sensing range less r and m at least 2 E(v_max) (2.6 m against 2.42 m at the defaults).
//
// A late control loop (obs as of its odometry, odometry_view): the robot moves on under commands
// it already gave until the new one takes effect, as OwnSlack says. Toward each threat it comes
// (p^ - p) . n closer as predicted (params.own_state_prediction), or up to
// (v . n) T + u_max T^2 / 2 without a prediction, and dp more for what the prediction may miss;
// every gap is that much smaller. The caps bound the velocity reached from v^ (the predicted
// one, else v), which may be off by dv, or u_max T: every cap is that much lower (below 0 the
// robot must back off), and the speed bound s is |v^| + u_max tau + that much. The peers' states
// and the scan are T_o older when the command takes effect: a sensed body may have come v_max
// T_o closer (one a peer explains: as far as that peer's state lets it). All zero: as above.
struct OwnSlack {
  std::optional<BodyState> prediction;  // p^, v^
  double unknown_s = 0.0;               // T: without a prediction, commands taken at their worst
  // dp and dv along each threat's normal: what the world may apply instead of the prediction
  // (params.latency_cap); none: 0.
  const OwnLatency::Pending* spread = nullptr;
  double others_age_s = 0.0;            // T_o (params.latency_cap)
  // dv and dp along n (without n: of the whole offsets); 0 without a spread.
  double velocity_spread_mps(const Vec3* n = nullptr) const { return spread ? spread->velocity_spread_mps(n) : 0.0; }
  double position_spread_m(const Vec3* n = nullptr) const { return spread ? spread->position_spread_m(n) : 0.0; }
};
std::vector<SpeedLimit> speed_limits(const Observation& obs, const ControllerContext& ctx, const OwnSlack& slack = {});
// The acceleration toward the velocity that the robot can reach in one step (|w - v| <= u_max
// tau) nearest to the desired velocity among those that respect every cap; if no reachable
// velocity does, toward the reachable one that exceeds the obstacles' caps least, then the
// peers' caps least. Replaces eqs. 14-15's
// plain bound when the speed cap is on (in the xy plane; z keeps the plain bound).
Vec3 acceleration_with_limits(const Vec3& desired_velocity, const Vec3& velocity,
                              const std::vector<SpeedLimit>& limits, double step_s,
                              double u_max_mps2);

}  // namespace erc::agent
