// The ERC behaviours (paper section 3.1) and the mode logic (section 3.2, Algorithm 1), as free
// functions so each can be tested alone.
#pragma once

#include <optional>
#include <vector>

#include "agent/controller.h"

namespace erc::agent {

// v^m = v_ref * u_ref
Vec3 migration(double v_ref_mps, const Vec3& u_ref);

// v^f (eq. 6) = k_f * sum_j (p_j - p_i - kappa (delta*_j - delta*_i)); peers without an offset
// are skipped.
Vec3 formation(const Observation& obs, const ControllerContext& ctx, double kappa);

// Eq. 8: the peer with the smallest positive projection of (p_j - p_i) on u_ref; -1 if none.
// Ties go to the lowest id.
int select_leader(const Observation& obs, const Vec3& u_ref);

// Eq. 9. A leader at rest has no heading: fall back to u_ref (PAPER_SETUP.md note 4).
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
// Algorithm 1 with eq. 13: tailgating (kappa 0) when w_e <= lambda r, formation otherwise with
// kappa = (w_e - 2r) / w_f when the formation does not fit, else 1.
ModeChoice choose_mode(const Vec3& position, const std::vector<Vec3>& points,
                       const ControllerContext& ctx);

// u = (v_desired - v) / tau, bounded by u_max (eqs. 14-15).
Vec3 acceleration_toward(const Vec3& desired_velocity, const Vec3& velocity, double step_s,
                         double u_max_mps2);

}  // namespace erc::agent
