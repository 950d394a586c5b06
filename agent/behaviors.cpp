#include "agent/behaviors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "agent/body_track.h"

namespace erc::agent {

Vec3 migration(double v_ref_mps, const Vec3& u_ref) { return v_ref_mps * u_ref; }

Vec3 formation(const Observation& obs, const ControllerContext& ctx, double kappa) {
  const auto self = ctx.task_offsets.find(ctx.self_id);
  if (self == ctx.task_offsets.end()) return Vec3::Zero();
  Vec3 sum = Vec3::Zero();
  for (const PeerState& peer : obs.peers) {
    const auto offset = ctx.task_offsets.find(peer.id);
    if (offset == ctx.task_offsets.end()) continue;
    sum += peer.position - obs.position - kappa * (offset->second - self->second);
  }
  return ctx.params.k_f * sum;
}

int select_leader(const Observation& obs, const Vec3& u_ref) {
  int leader = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const PeerState& peer : obs.peers) {  // sorted by id: the first of equals wins
    const double ahead = (peer.position - obs.position).dot(u_ref);
    if (ahead > 0.0 && ahead < best) {
      best = ahead;
      leader = peer.id;
    }
  }
  return leader;
}

Vec3 tailgating(const Observation& obs, const ControllerContext& ctx, int leader) {
  for (const PeerState& peer : obs.peers) {
    if (peer.id != leader) continue;
    const double speed = peer.velocity.norm();
    const Vec3 heading = speed > 0.0 ? Vec3(peer.velocity / speed) : ctx.params.u_ref;
    return ctx.params.k_t * (peer.position - obs.position - ctx.params.d_ref_m * heading) +
           peer.velocity;
  }
  return Vec3::Zero();
}

namespace {

// scale (1/d - 1/r_a) / d^2 * p_hat for a threat at relative position rel (threat to robot).
// Evaluated in the published implementation's order, ((s (1/d - 1/r_a)) / d^2) rel / d: the
// published figures depend on it to the last bit (docs/paper-reference.md, note 7).
Vec3 repulsion(const Vec3& rel, double d, double alert_radius_m, double scale) {
  const double magnitude = scale * (1.0 / d - 1.0 / alert_radius_m) / (d * d);
  return Vec3(magnitude * rel) / d;
}

}  // namespace

Vec3 obstacle_avoidance(const Observation& obs, const ControllerParams& params) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& o : obs.obstacle_points) {
    const Vec3 rel = obs.position - o;
    const double d = rel.norm();
    if (d < params.alert_radius_m && d > 0.0) {
      sum += repulsion(rel, d, params.alert_radius_m, params.obstacle_term_scale);
    }
  }
  return params.k_o * sum;
}

Vec3 inter_agent_avoidance(const Observation& obs, const ControllerParams& params) {
  Vec3 sum = Vec3::Zero();
  for (const PeerState& peer : obs.peers) {
    const Vec3 rel = obs.position - peer.position;
    const double d = rel.norm();
    if (d < params.alert_radius_m && d > 0.0) {
      sum += repulsion(rel, d, params.alert_radius_m, params.inter_agent_term_scale);
      if (params.inter_agent_peer_velocity) sum += peer.velocity;
    }
  }
  return params.k_i * sum;
}

WidthEstimate estimate_width(const Vec3& position, const std::vector<Vec3>& points,
                             const Vec3& u_ref) {
  WidthEstimate est;
  const Vec3 left = left_of(u_ref);
  double best_left = std::numeric_limits<double>::infinity();
  double best_right = best_left;
  for (const Vec3& o : points) {
    const Vec3 rel = o - position;
    if (rel.dot(u_ref) < 0.0) continue;  // behind the robot
    const double d = rel.norm();
    if (rel.dot(left) > 0.0) {
      if (d < best_left) best_left = d, est.left = o;
    } else if (d < best_right) {
      best_right = d, est.right = o;
    }
  }
  if (est.left && est.right) est.width_m = std::abs((*est.right - *est.left).dot(left));
  return est;
}

double smallest_kappa(const ControllerContext& ctx) {
  if (!(ctx.formation_spacing_m > 0.0)) return 0.0;
  return (2.0 * ctx.radius_m + ctx.params.speed_cap_margin_m) / ctx.formation_spacing_m;
}

double tailgating_width(const ControllerContext& ctx) {
  const double paper = ctx.params.lambda * ctx.radius_m;
  if (!ctx.params.fit_trigger) return paper;
  return std::max(paper, 2.0 * ctx.radius_m + smallest_kappa(ctx) * ctx.formation_width_m);
}

ModeChoice choose_mode(const Vec3& position, const std::vector<Vec3>& points,
                       const ControllerContext& ctx) {
  ModeChoice choice;
  const WidthEstimate est = estimate_width(position, points, ctx.params.u_ref);
  if (!est.left || !est.right) return choice;  // open on one side: formation, kappa 1
  choice.width_m = est.width_m;
  const double r = ctx.radius_m;
  if (est.width_m <= tailgating_width(ctx)) {
    choice.mode = Mode::kTailgating;
    choice.kappa = 0.0;
  } else if (est.width_m - 2.0 * r <= ctx.formation_width_m && ctx.formation_width_m > 0.0) {
    choice.kappa = (est.width_m - 2.0 * r) / ctx.formation_width_m;
  }
  return choice;
}

Vec3 acceleration_toward(const Vec3& desired_velocity, const Vec3& velocity, double step_s,
                         double u_max_mps2) {
  return clip_norm((desired_velocity - velocity) / step_s, u_max_mps2);
}

Observation extrapolate_peers(const Observation& obs) {
  Observation out = obs;
  for (PeerState& peer : out.peers) {
    if (peer.age_s > 0.0) peer.position += peer.velocity * peer.age_s;
  }
  return out;
}

Observation behaviour_view(const Observation& obs, const ControllerContext& ctx) {
  Observation out = ctx.params.extrapolate_peers ? extrapolate_peers(obs) : obs;
  if (ctx.params.remember_peers) {
    const double lost_s = lost_peer_age_s(ctx.step_s);
    std::erase_if(out.peers, [lost_s](const PeerState& p) { return p.age_s > lost_s; });
  }
  return out;
}

BodyState own_prediction(const Observation& obs, const std::vector<Vec3>& pending, const ControllerContext& ctx) {
  BodyState body{obs.position, obs.velocity};
  const BodyLimits limits{ctx.v_max_mps, ctx.u_max_mps2};
  for (const Vec3& a : pending) integrate(body, a, ctx.step_s, limits);
  return body;
}

Observation odometry_view(const Observation& obs, const ControllerContext& ctx) {
  Observation out = obs;
  const double earlier_s = static_cast<double>(obs.step - obs.odometry_step) * ctx.step_s;
  for (PeerState& peer : out.peers) peer.age_s -= earlier_s;
  return out;
}

double closing_speed(const Vec3& to_threat, const Vec3& relative_velocity) {
  const double d = to_threat.norm();
  if (!(d > 0.0)) return 0.0;
  return std::max(0.0, relative_velocity.dot(to_threat) / d);
}

double threat_alert_radius(const ControllerParams& params, double contact_m, double closing_mps,
                           double step_s, double u_max_mps2) {
  if (!params.brake_aware_alert) return params.alert_radius_m;
  const double needed =
      contact_m + closing_mps * step_s + closing_mps * closing_mps / (2.0 * u_max_mps2);
  return std::max(params.alert_radius_m, needed);
}

std::vector<SensedRobot> sensed_robots(const Observation& obs, const ControllerContext& ctx) {
  std::vector<SensedRobot> bodies;
  if (!ctx.params.avoid_sensed_robots) return bodies;
  for (std::size_t i = 0; i < obs.robot_points.size(); ++i) {
    SensedRobot b;
    b.point = obs.robot_points[i];
    b.centre = body_centre(b.point, obs.position, ctx.radius_m);
    if (i < obs.robot_velocities.size()) b.velocity = obs.robot_velocities[i];
    bodies.push_back(b);
  }
  // Candidate pairs within tolerance, nearest first; then one to one.
  struct Pair {
    double distance_m;
    std::size_t body, peer;
  };
  std::vector<Pair> pairs;
  for (std::size_t j = 0; j < obs.peers.size(); ++j) {
    const PeerState& peer = obs.peers[j];
    const double age = std::max(0.0, peer.age_s);
    const Vec3 expected = peer.position + age * peer.velocity;
    const double tolerance = ctx.radius_m + 0.5 * ctx.u_max_mps2 * age * age;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const double off = (bodies[b].centre - expected).norm();
      if (off <= tolerance) pairs.push_back({off, b, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return std::tie(x.distance_m, x.body, x.peer) < std::tie(y.distance_m, y.body, y.peer);
  });
  std::vector<bool> peer_taken(obs.peers.size(), false);
  for (const Pair& pair : pairs) {
    if (bodies[pair.body].peer >= 0 || peer_taken[pair.peer]) continue;
    bodies[pair.body].peer = static_cast<int>(pair.peer);
    peer_taken[pair.peer] = true;
  }
  return bodies;
}

Vec3 obstacle_avoidance(const Observation& obs, const ControllerContext& ctx) {
  const ControllerParams& params = ctx.params;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& o : obs.obstacle_points) {
    const Vec3 rel = obs.position - o;
    const double d = rel.norm();
    const double radius = threat_alert_radius(params, ctx.radius_m, closing_speed(-rel, obs.velocity),
                                              ctx.step_s, ctx.u_max_mps2);
    if (d < radius && d > 0.0) sum += repulsion(rel, d, radius, params.obstacle_term_scale);
  }
  return params.k_o * sum;
}

Vec3 inter_agent_avoidance(const Observation& obs, const ControllerContext& ctx) {
  const ControllerParams& params = ctx.params;
  Vec3 sum = Vec3::Zero();
  for (const PeerState& peer : obs.peers) {
    const Vec3 rel = obs.position - peer.position;
    const double d = rel.norm();
    const double radius =
        threat_alert_radius(params, 2.0 * ctx.radius_m,
                            closing_speed(-rel, obs.velocity - peer.velocity), ctx.step_s,
                            ctx.u_max_mps2);
    if (d < radius && d > 0.0) {
      sum += repulsion(rel, d, radius, params.inter_agent_term_scale);
      if (params.inter_agent_peer_velocity) {
        if (params.peer_velocity_approach_only) {
          const Vec3 away = rel / d;  // p_hat_ij, from j to i
          sum += std::max(0.0, peer.velocity.dot(away)) * away;
        } else {
          sum += peer.velocity;
        }
      }
    }
  }
  for (const SensedRobot& body : sensed_robots(obs, ctx)) {
    if (body.peer >= 0) continue;  // its peer's term above counts it
    const Vec3 rel = obs.position - body.centre;
    const double d = rel.norm();
    const double radius = threat_alert_radius(params, 2.0 * ctx.radius_m, closing_speed(-rel, obs.velocity),
                                              ctx.step_s, ctx.u_max_mps2);
    if (d < radius && d > 0.0) sum += repulsion(rel, d, radius, params.inter_agent_term_scale);
  }
  return params.k_i * sum;
}

double braking_envelope(double gap_m, double decel_mps2, double step_s) {
  if (!(gap_m > 0.0)) return 0.0;
  return decel_mps2 * (std::sqrt(step_s * step_s + 2.0 * gap_m / decel_mps2) - step_s);
}

double straight_stop_cap(double gap_m, double speed_bound_mps, double decel_mps2, double step_s) {
  if (!(gap_m > 0.0)) return 0.0;
  return std::min(braking_envelope(gap_m, decel_mps2, step_s),
                  gap_m / (step_s + speed_bound_mps / (2.0 * decel_mps2)));
}

namespace {

// A cap along the line from the robot at `position` toward `point`, with the gap left before
// `contact_m` and the margin; none when the point is the robot's own position (no direction).
std::optional<SpeedLimit> limit_toward(const Vec3& point, const Vec3& position, double contact_m, double margin_m,
                                       bool from_obstacle) {
  const Vec3 to = point - position;
  const double d = to.norm();
  if (!(d > 0.0)) return std::nullopt;
  SpeedLimit l;
  l.normal = to / d;
  l.from_obstacle = from_obstacle;
  l.gap_m = d - contact_m - margin_m;
  return l;
}

}  // namespace

std::vector<SpeedLimit> speed_limits(const Observation& obs, const ControllerContext& ctx, const OwnSlack& slack) {
  const ControllerParams& p = ctx.params;
  const double a = p.speed_cap_decel_fraction * ctx.u_max_mps2;
  const double T = slack.unknown_s;
  const bool late = slack.prediction || T > 0.0 || slack.spread != nullptr || slack.others_age_s > 0.0;
  const Vec3 moved = slack.prediction ? Vec3(slack.prediction->position - obs.position) : Vec3::Zero();
  const Vec3 velocity = slack.prediction ? slack.prediction->velocity : obs.velocity;
  // The robot's own motion until its command takes effect, toward n: the gap it takes, and the
  // approach speed it may have beyond `velocity`.
  const auto own_travel = [&](const Vec3& n) {
    return moved.dot(n) + obs.velocity.dot(n) * T + 0.5 * ctx.u_max_mps2 * T * T + slack.position_spread_m(&n);
  };
  const auto own_gain = [&](const Vec3& n) { return ctx.u_max_mps2 * T + slack.velocity_spread_mps(&n); };
  // No next velocity is faster than this: the caps can then bound a straight stop from it.
  const double reach = velocity.norm() + ctx.u_max_mps2 * ctx.step_s + ctx.u_max_mps2 * T + slack.velocity_spread_mps();
  std::vector<SpeedLimit> limits;
  const bool tracked = p.avoid_sensed_robots && p.track_sensed_robots && !obs.robot_velocities.empty() && !late;
  // A velocity tracked over the last step is off by at most u_max tau / 2 now, as a state half a
  // step old is: a peer's state at most that old is the better bound, an older one is not.
  const double track_age_s = 0.5 * ctx.step_s;
  // How old a peer's state is by the time this robot's command takes effect.
  const auto state_age = [&](const PeerState& peer) { return std::max(0.0, peer.age_s + slack.others_age_s); };
  // The gap a threat leaves once it has stopped, from its approach w along the normal (w < 0:
  // approaching): a receding one (w > 0) may stop at u_max and still adds w^2 / (2 u_max); an
  // approaching one stops at a by its own cap and takes w^2 / (2 a). This robot must stop in
  // what remains. Each robot bounds only its own approach, so standing still satisfies every
  // cap, even when squeezed between two threats. A late threat (a peer whose loop is as late as
  // this robot's, T_o) begins to brake only T_o on: it comes -w T_o closer first.
  const double threat_late_s = slack.others_age_s;
  const auto stop_of = [&](double w) {
    return w >= 0.0 ? w * w / (2.0 * ctx.u_max_mps2) : -w * w / (2.0 * a) + w * threat_late_s;
  };
  // A peer's velocity along the normal, `age` after its state said w: at worst approaching
  // faster by u_max age, never faster than v_max.
  const auto worst_approach = [&](double w, double age) {
    return age > 0.0 ? std::max(w - ctx.u_max_mps2 * age, -ctx.v_max_mps) : w;
  };
  for (const Vec3& o : obs.obstacle_points) {
    std::optional<SpeedLimit> l = limit_toward(o, obs.position, ctx.radius_m, p.speed_cap_margin_m, true);
    if (!l) continue;
    if (late) l->gap_m -= own_travel(l->normal);
    l->max_mps = straight_stop_cap(l->gap_m, reach, a, ctx.step_s) - own_gain(l->normal);
    limits.push_back(*l);
  }
  // Each peer's own cap (+infinity: none), for the sensed bodies it explains.
  std::vector<double> peer_cap(obs.peers.size(), std::numeric_limits<double>::infinity());
  std::vector<Vec3> peer_normal(obs.peers.size(), Vec3::Zero());
  for (std::size_t j = 0; j < obs.peers.size(); ++j) {
    const PeerState& peer = obs.peers[j];
    const std::optional<SpeedLimit> toward = limit_toward(peer.position, obs.position, 2.0 * ctx.radius_m,
                                                          p.speed_cap_margin_m, false);
    if (!toward) continue;
    SpeedLimit l = *toward;
    // A state `age` old (late or lost messages): since then the peer may have come closer by up
    // to -w_seen age + u_max age^2 / 2, and be approaching faster by u_max age, though never
    // faster than v_max: past that its possible positions grow at v_max.
    const double age = state_age(peer);
    const bool lost = age > lost_peer_age_s(ctx.step_s);
    if (p.avoid_sensed_robots && lost) continue;  // the sensor stands for it
    // A state older than a track, of a peer surely within the sensor's range (every position the
    // state allows): the peer is one of the bodies the scan returns, each capped by its motion as
    // tracked.
    if (tracked && age > track_age_s &&
        (peer.position - obs.position).norm() + ctx.v_max_mps * age <= ctx.sensing_range_m) {
      continue;
    }
    if (late) l.gap_m -= own_travel(l.normal);
    const double w_seen = peer.velocity.dot(l.normal);
    const double to_v_max_s = (ctx.v_max_mps + w_seen) / ctx.u_max_mps2;  // until it approaches at v_max
    if (age > 0.0 && age <= to_v_max_s) {
      l.gap_m += w_seen * age - 0.5 * ctx.u_max_mps2 * age * age;
    } else if (age > 0.0) {
      const double t1 = std::max(0.0, to_v_max_s);
      l.gap_m += w_seen * t1 - 0.5 * ctx.u_max_mps2 * t1 * t1 - ctx.v_max_mps * (age - t1);
    }
    l.max_mps = straight_stop_cap(l.gap_m + stop_of(worst_approach(w_seen, age)), reach, a, ctx.step_s) - own_gain(l.normal);
    peer_cap[j] = l.max_mps;
    peer_normal[j] = l.normal;
    limits.push_back(l);
    if (p.remember_peers && lost && !(l.gap_m > 0.0)) {
      // A lost peer (not a late one) may by now be anywhere in a disc that reaches this robot:
      // no direction is known to be safe, so the robot stops (caps of 0 all round) until it
      // hears from the peer again. The peer, in the same position, stops too.
      const Vec3 side(-l.normal.y(), l.normal.x(), 0.0);
      for (const Vec3& n : {Vec3(-l.normal), side, Vec3(-side)}) {
        SpeedLimit stop = l;
        stop.normal = n;
        stop.max_mps = 0.0;
        limits.push_back(stop);
      }
    }
  }
  // Sensed bodies: the gap is the sensor's, of now; the motion is the explaining peer's state
  // (worst since its age), or, for a body nobody explains, an approach at v_max by a robot that
  // stops within one step and a brake at a (behaviors.h says why that is enough).
  const double unknown_stop = -(ctx.v_max_mps * ctx.step_s + ctx.v_max_mps * ctx.v_max_mps / (2.0 * a));
  for (const SensedRobot& body : sensed_robots(obs, ctx)) {
    const std::optional<SpeedLimit> toward = limit_toward(body.point, obs.position, ctx.radius_m, p.speed_cap_margin_m, false);
    if (!toward) continue;
    SpeedLimit l = *toward;
    double body_stop = unknown_stop;
    // Since the scan, a body nobody explains may have come v_max T_b closer, one a peer explains
    // as far as that peer's state lets it (its approach growing at u_max).
    double body_travel = ctx.v_max_mps * slack.others_age_s;
    const bool fresh_peer = body.peer >= 0 && state_age(obs.peers[body.peer]) <= track_age_s;
    if (tracked && body.velocity && !fresh_peer) {
      body_stop = stop_of(worst_approach(body.velocity->dot(l.normal), track_age_s));
    } else if (body.peer >= 0) {
      const PeerState& peer = obs.peers[body.peer];
      const double w = peer.velocity.dot(l.normal), tb = slack.others_age_s;
      body_stop = stop_of(worst_approach(w, state_age(peer)));
      body_travel = std::min(body_travel, std::max(0.0, -w * tb + 0.5 * ctx.u_max_mps2 * tb * tb));
    }
    if (late) l.gap_m -= own_travel(l.normal) + body_travel;
    l.max_mps = straight_stop_cap(l.gap_m + body_stop, reach, a, ctx.step_s) - own_gain(l.normal);
    // Where the peer's own cap is as tight (to rounding) along the same normal, this one would
    // only repeat it. Along another normal it is another constraint, however loose its bound: a
    // late state places the peer off its body's bearing, and with both caps at 0 the body's was
    // dropped, letting the robot close on the body at 0.2-0.4 m/s (contacts at the start of
    // 11-robot map-suite runs under 20 % loss and 100 ms delay).
    if (body.peer >= 0 && l.max_mps >= peer_cap[body.peer] - 1e-9 &&
        l.normal.dot(peer_normal[body.peer]) >= 1.0 - 1e-9) {
      continue;
    }
    limits.push_back(l);
  }
  return limits;
}

Vec3 acceleration_with_limits(const Vec3& desired_velocity, const Vec3& velocity,
                              const std::vector<SpeedLimit>& limits, double step_s,
                              double u_max_mps2) {
  // The next velocity is chosen in the disk the robot can reach in one step, |w - v| <= u_max
  // tau (planar: the robots move in the xy plane, z keeps the plain bound). Among the reachable
  // velocities that respect every cap, the one nearest to the desired velocity; if none does,
  // the reachable one that exceeds the caps least. The optimum of a convex problem in the plane
  // lies at the unconstrained point, on one constraint boundary or at the crossing of two, so
  // those candidates are enough (exact); the fallback also tries a ring of samples.
  constexpr double kTol = 1e-9;
  const double reach = u_max_mps2 * step_s;
  const Vec3 target(desired_velocity.x(), desired_velocity.y(), velocity.z());
  auto excess = [&](const Vec3& w) {
    double worst = 0.0;
    for (const SpeedLimit& l : limits) worst = std::max(worst, w.dot(l.normal) - l.max_mps);
    return worst;
  };
  auto reachable = [&](const Vec3& w) { return (w - velocity).norm() <= reach * (1.0 + 1e-9) + 1e-12; };
  Vec3 best = velocity;
  double best_dist = std::numeric_limits<double>::infinity();
  bool found = false;
  auto consider = [&](const Vec3& w) {
    if (!reachable(w) || excess(w) > kTol) return;
    const double dist = (w - target).squaredNorm();
    if (dist < best_dist) best = w, best_dist = dist, found = true;
  };
  // Planar geometry helpers: a cap's boundary line {w : w . n = c}, the reach circle.
  auto n2 = [](const SpeedLimit& l) { return Vec3(l.normal.x(), l.normal.y(), 0.0); };
  consider(target);
  consider(velocity + clip_norm(target - velocity, reach));
  for (const SpeedLimit& l : limits) {
    const Vec3 n = n2(l);
    const double nn = n.squaredNorm();
    if (nn < 1e-12) continue;
    const double off = target.dot(l.normal) - l.max_mps;
    consider(target - off / nn * n);  // projection of the target onto the line
    // The line's crossings with the reach circle.
    const double dc = (velocity.dot(l.normal) - l.max_mps) / std::sqrt(nn);  // signed distance
    if (std::abs(dc) <= reach) {
      const Vec3 u = n / std::sqrt(nn);
      const Vec3 t(-u.y(), u.x(), 0.0);
      const Vec3 foot = velocity - dc * u;
      const double half = std::sqrt(std::max(0.0, reach * reach - dc * dc));
      consider(foot + half * t);
      consider(foot - half * t);
    }
  }
  for (std::size_t i = 0; i < limits.size(); ++i) {
    for (std::size_t j = i + 1; j < limits.size(); ++j) {
      const Vec3 a = n2(limits[i]), b = n2(limits[j]);
      const double det = a.x() * b.y() - a.y() * b.x();
      if (std::abs(det) < 1e-12) continue;
      // Solve a . w = ca, b . w = cb in the plane (z as in velocity).
      const double ca = limits[i].max_mps - velocity.z() * limits[i].normal.z();
      const double cb = limits[j].max_mps - velocity.z() * limits[j].normal.z();
      consider(Vec3((ca * b.y() - cb * a.y()) / det, (a.x() * cb - b.x() * ca) / det, velocity.z()));
    }
  }
  if (!found) {
    // No reachable velocity respects every cap: the one that exceeds the obstacles' caps least
    // (obstacles cannot make room), then the caps of the peers the robot could close on within
    // this step least, then the other peers' caps least, then the nearest. One largest excess
    // over every peer let a robot braking for a peer coming at it from 1.3 m press 0.04 m/s
    // into one already at its margin, step after step, until they touched (a bent corridor
    // of 15 robots with 20 % loss and 100 ms delay).
    const double near_gap_m = (std::hypot(velocity.x(), velocity.y()) + reach) * step_s;
    enum Tier { kObstacles, kNearPeers, kFarPeers };
    auto tier_of = [&](const SpeedLimit& l) {
      return l.from_obstacle ? kObstacles : l.gap_m <= near_gap_m ? kNearPeers : kFarPeers;
    };
    auto excess_of = [&](const Vec3& w, Tier tier) {
      double worst = 0.0;
      for (const SpeedLimit& l : limits) {
        if (tier_of(l) == tier) worst = std::max(worst, w.dot(l.normal) - l.max_mps);
      }
      return worst;
    };
    auto better = [&](const Vec3& w, const Vec3& than) {
      for (const Tier tier : {kObstacles, kNearPeers, kFarPeers}) {
        const double e = excess_of(w, tier), t = excess_of(than, tier);
        if (e < t - kTol) return true;
        if (e > t + kTol) return false;
      }
      return (w - target).squaredNorm() < (than - target).squaredNorm();
    };
    best = velocity;
    auto fallback = [&](const Vec3& w) {
      if (reachable(w) && better(w, best)) best = w;
    };
    fallback(velocity + clip_norm(target - velocity, reach));
    for (const SpeedLimit& l : limits) {
      const Vec3 n = n2(l);
      if (n.norm() > 1e-12) fallback(velocity - reach * n.normalized());
    }
    for (int k = 0; k < 64; ++k) {
      const double ang = 2.0 * M_PI * k / 64.0;
      for (double f : {0.5, 1.0}) fallback(velocity + f * reach * Vec3(std::cos(ang), std::sin(ang), 0.0));
    }
  }
  Vec3 u = (best - velocity) / step_s;
  u.z() = clip_norm(Vec3(0, 0, (desired_velocity.z() - velocity.z()) / step_s), u_max_mps2).z();
  return clip_norm(u, u_max_mps2);  // rounding only
}

}  // namespace erc::agent
