#include "agent/stall_escape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agent/behaviors.h"

namespace erc::agent {

int escape_side(const Observation& obs, const ControllerContext& ctx) {
  const WidthEstimate est = estimate_width(obs.position, obs.obstacle_points, ctx.params.u_ref);
  if (est.left && est.right) {
    return (*est.left - obs.position).norm() >= (*est.right - obs.position).norm() ? 1 : -1;
  }
  if (est.left) return -1;
  return 1;
}

namespace {

struct Nearest {
  const Vec3* point = nullptr;
  double distance_m = std::numeric_limits<double>::infinity();
};

// The obstacle point nearest to the robot in the xy plane among those `accept` takes (given the
// offset to it, z dropped); none is the robot's own position.
template <class Accept>
Nearest nearest_point(const Observation& obs, Accept accept) {
  Nearest n;
  for (const Vec3& o : obs.obstacle_points) {
    Vec3 rel = o - obs.position;
    rel.z() = 0.0;
    const double d = rel.norm();
    if (d > 0.0 && d < n.distance_m && accept(rel)) n = {&o, d};
  }
  return n;
}

// Unit, in the xy plane, from `point` toward the robot.
Vec3 away_from(const Observation& obs, const Vec3& point) {
  Vec3 away = obs.position - point;
  away.z() = 0.0;
  return away / away.norm();
}

}  // namespace

Vec3 boundary_tangent(const Observation& obs, const ControllerContext& ctx, int side) {
  const Vec3& u = ctx.params.u_ref;
  const Vec3 toward = static_cast<double>(side) * left_of(u);
  const Nearest nearest = nearest_point(obs, [](const Vec3&) { return true; });
  if (!nearest.point) return toward;
  Vec3 tangent = left_of(away_from(obs, *nearest.point));
  // The tangent's sign: toward the side; where it is square to the side, forward.
  const double pick = tangent.dot(toward) + 1e-6 * tangent.dot(u);
  return pick >= 0.0 ? tangent : Vec3(-tangent);
}

Vec3 boundary_hand_tangent(const Observation& obs, const ControllerContext& ctx, int hand, const Vec3& heading) {
  // The boundary on the hand's side of the heading, or ahead of it (a concave corner); the
  // other side's boundary (across a narrow pocket, as near) is not the one followed.
  const Vec3 hand_side = -static_cast<double>(hand) * left_of(heading);
  Nearest nearest =
      nearest_point(obs, [&](const Vec3& rel) { return rel.dot(hand_side) > 0.0 || rel.dot(heading) > 0.0; });
  if (!nearest.point) nearest = nearest_point(obs, [](const Vec3&) { return true; });
  if (!nearest.point) return ctx.params.u_ref;
  const Vec3 away = away_from(obs, *nearest.point);
  Vec3 direction = -static_cast<double>(hand) * left_of(away);
  // Drawn back toward the boundary beyond the follow distance: around a convex corner the
  // tangent alone would leave it.
  const double best = nearest.distance_m;
  if (best > kFollowDistanceM) direction -= std::min(1.0, kOpeningGain * (best - kFollowDistanceM)) * away;
  return direction / direction.norm();
}

bool enclosed(const Observation& obs, const ControllerContext& ctx) {
  if (clear_ahead(obs, ctx)) return false;
  const Vec3& u = ctx.params.u_ref;
  bool left = false, right = false;
  for (const Vec3& o : obs.obstacle_points) {
    const Vec3 rel = o - obs.position;
    const double ahead = rel.dot(u), across = rel.dot(left_of(u));
    if (std::abs(ahead) > ctx.radius_m || std::abs(across) < ctx.radius_m || std::abs(across) > kPocketSideM) continue;
    (across > 0.0 ? left : right) = true;
  }
  return left && right;
}

int side_of_peers_ahead(const Observation& obs, const ControllerContext& ctx, int fallback) {
  const Vec3& u = ctx.params.u_ref;
  const double along = obs.position.dot(u);
  double across = 0.0;
  int ahead = 0;
  for (const PeerState& peer : obs.peers) {
    if (peer.position.dot(u) > along + 2.0 * ctx.radius_m) across += (peer.position - obs.position).dot(left_of(u)), ++ahead;
  }
  if (ahead == 0 || across == 0.0) return fallback;
  return across > 0.0 ? 1 : -1;
}

bool clear_ahead(const Observation& obs, const ControllerContext& ctx) {
  const Vec3& u = ctx.params.u_ref;
  const double half = ctx.radius_m + ctx.params.speed_cap_margin_m;
  for (const Vec3& o : obs.obstacle_points) {
    const Vec3 rel = o - obs.position;
    const double ahead = rel.dot(u);
    if (ahead > 0.0 && ahead < kEscapeLookaheadM && std::abs(rel.dot(left_of(u))) < half) return false;
  }
  return true;
}

namespace {
bool peer_within(const Observation& obs, double distance_m) {
  return std::any_of(obs.peers.begin(), obs.peers.end(),
                     [&](const PeerState& peer) { return (peer.position - obs.position).norm() < distance_m; });
}
}  // namespace

bool StallEscape::in_dead_end_lane(double across_m, const ControllerContext& ctx) const {
  const double lane = 2.0 * ctx.radius_m + ctx.params.speed_cap_margin_m;  // a body and the margin
  return std::any_of(dead_end_lanes_.begin(), dead_end_lanes_.end(),
                     [&](double across) { return std::abs(across_m - across) < lane; });
}

void StallEscape::end(const Sample& now) {
  escaping_ = following_ = false;
  dead_ends_ = 0;
  dead_end_lanes_.clear();
  opening_.reset();
  best_along_m_ = now.along_m;
  history_.assign(1, now);
}

std::optional<EscapeStep> StallEscape::update(const Observation& obs, const ControllerContext& ctx) {
  const ControllerParams& p = ctx.params;
  if (!p.stall_escape) return std::nullopt;
  const Vec3& u = p.u_ref;
  const Sample now{static_cast<double>(obs.step) * ctx.step_s, obs.position.dot(u), obs.position.dot(left_of(u))};
  history_.push_back(now);
  // Keep the newest sample at least a window old, and none older.
  while (history_.size() > 1 && history_[1].t_s <= now.t_s - p.stall_window_s) history_.pop_front();
  const Sample oldest = history_.front();
  const bool full = now.t_s - oldest.t_s >= p.stall_window_s;
  const auto restart = [&] { history_.assign(1, now); };
  if (p.wait_past_narrow && obs.position.x() > ctx.goal_x_m) {
    // Arrived: it waits there for the others (ErcController), a wait that is no stall.
    end(now);
    return std::nullopt;
  }
  if (!escaping_) {
    best_along_m_ = std::max(best_along_m_, now.along_m);
    if (full && now.along_m - oldest.along_m < p.stall_progress_m) {
      escaping_ = true;
      side_ = escape_side(obs, ctx);
      restart();
    } else {
      return std::nullopt;
    }
  } else if (now.along_m >= best_along_m_ + p.escape_exit_m) {
    end(now);
    return std::nullopt;
  } else if (following_) {
    if (!in_dead_end_lane(now.across_m, ctx)) {
      // Out of the pocket's lane: the sweep again, toward the side it went.
      following_ = false;
      dead_ends_ = 0;
      restart();
    } else if (full && std::hypot(now.along_m - oldest.along_m, now.across_m - oldest.across_m) < p.stall_progress_m) {
      // Held where the hand leads: the other hand, unless a peer is what holds it (it waits).
      if (!peer_within(obs, kPeerHoldM)) side_ = -side_, heading_ = -heading_;
      restart();
    }
  } else if (full && std::abs(now.across_m - oldest.across_m) < p.stall_progress_m) {
    // Dead ends count toward a pocket only where the obstacles close the robot in: one where
    // its peers crowd an opening is not one.
    const bool pocket_end = p.pocket_escape && enclosed(obs, ctx);
    if (pocket_end) dead_end_lanes_.push_back(now.across_m);
    if (pocket_end && ++dead_ends_ >= 2) {
      // Both sides are dead ends: a pocket. Out along its sides, toward the peers that got past.
      following_ = true;
      side_ = side_of_peers_ahead(obs, ctx, side_);
      heading_ = static_cast<double>(side_) * left_of(u);
    } else {
      side_ = -side_;
    }
    restart();
  }
  if (!in_dead_end_lane(now.across_m, ctx) && clear_ahead(obs, ctx)) opening_ = Opening{now.t_s, now.across_m};
  if (opening_ && now.t_s - opening_->seen_s <= kOpeningHoldS) {
    // Hold the lane where the way was clear: a robot sweeping along the boundary is past a
    // narrow opening before it has braked across.
    const double back = std::clamp(kOpeningGain * (opening_->across_m - now.across_m), -p.v_ref_mps, p.v_ref_mps);
    return EscapeStep{migration(p.v_ref_mps, u) + back * left_of(u), true};
  }
  opening_.reset();
  if (following_) {
    heading_ = boundary_hand_tangent(obs, ctx, side_, heading_);
    return EscapeStep{0.5 * p.v_ref_mps * heading_, false};
  }
  return EscapeStep{p.v_ref_mps * boundary_tangent(obs, ctx, side_) + 0.5 * migration(p.v_ref_mps, u), false};
}

}  // namespace erc::agent
