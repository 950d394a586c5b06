#include "agent/behaviors.h"

#include <limits>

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
// published figures depend on it to the last bit (PAPER_SETUP.md re-run values).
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

ModeChoice choose_mode(const Vec3& position, const std::vector<Vec3>& points,
                       const ControllerContext& ctx) {
  ModeChoice choice;
  const WidthEstimate est = estimate_width(position, points, ctx.params.u_ref);
  if (!est.left || !est.right) return choice;  // open on one side: formation, kappa 1
  choice.width_m = est.width_m;
  const double r = ctx.radius_m;
  if (est.width_m <= ctx.params.lambda * r) {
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

}  // namespace erc::agent
