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

Vec3 boundary_tangent(const Observation& obs, const ControllerContext& ctx, int side) {
  const Vec3& u = ctx.params.u_ref;
  const Vec3 toward = static_cast<double>(side) * left_of(u);
  const Vec3* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& o : obs.obstacle_points) {
    const double d = (o - obs.position).head<2>().norm();
    if (d > 0.0 && d < best) best = d, nearest = &o;
  }
  if (!nearest) return toward;
  Vec3 away = obs.position - *nearest;
  away.z() = 0.0;
  away /= away.norm();
  Vec3 tangent = left_of(away);
  // The tangent's sign: toward the side; where it is square to the side, forward.
  const double pick = tangent.dot(toward) + 1e-6 * tangent.dot(u);
  return pick >= 0.0 ? tangent : Vec3(-tangent);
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

std::optional<EscapeStep> StallEscape::update(const Observation& obs, const ControllerContext& ctx) {
  const ControllerParams& p = ctx.params;
  if (!p.stall_escape) return std::nullopt;
  const Vec3& u = p.u_ref;
  const Sample now{static_cast<double>(obs.step) * ctx.step_s, obs.position.dot(u), obs.position.dot(left_of(u))};
  history_.push_back(now);
  // Keep the newest sample at least a window old, and none older.
  while (history_.size() > 1 && history_[1].t_s <= now.t_s - p.stall_window_s) history_.pop_front();
  const bool full = now.t_s - history_.front().t_s >= p.stall_window_s;
  const auto restart = [&] { history_.assign(1, now); };
  if (!escaping_) {
    best_along_m_ = std::max(best_along_m_, now.along_m);
    if (full && now.along_m - history_.front().along_m < p.stall_progress_m) {
      escaping_ = true;
      side_ = escape_side(obs, ctx);
      restart();
    } else {
      return std::nullopt;
    }
  } else if (now.along_m >= best_along_m_ + p.escape_exit_m) {
    escaping_ = false;
    opening_.reset();
    best_along_m_ = now.along_m;
    restart();
    return std::nullopt;
  } else if (full && std::abs(now.across_m - history_.front().across_m) < p.stall_progress_m) {
    side_ = -side_;
    restart();
  }
  if (clear_ahead(obs, ctx)) opening_ = Opening{now.t_s, now.across_m};
  if (opening_ && now.t_s - opening_->seen_s <= kOpeningHoldS) {
    // Hold the lane where the way was clear: a robot sweeping along the boundary is past a
    // narrow opening before it has braked across.
    const double back = std::clamp(kOpeningGain * (opening_->across_m - now.across_m), -p.v_ref_mps, p.v_ref_mps);
    return EscapeStep{migration(p.v_ref_mps, u) + back * left_of(u), true};
  }
  opening_.reset();
  return EscapeStep{p.v_ref_mps * boundary_tangent(obs, ctx, side_) + 0.5 * migration(p.v_ref_mps, u), false};
}

}  // namespace erc::agent
