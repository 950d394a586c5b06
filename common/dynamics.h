// The paper's double integrator (eq. 1) with the bounds of eqs. 15-16, as the published
// implementation applies them: clip u, integrate v, clip v, integrate p.
#pragma once

#include "common/geometry.h"

namespace erc {

struct BodyState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
};

struct BodyLimits {
  double v_max_mps = 2.0;
  double u_max_mps2 = 2.0;
};

// Advances `body` by dt under the commanded acceleration; returns the acceleration applied
// (the command clipped to u_max). Agents use the same function to predict their next state.
Vec3 integrate(BodyState& body, const Vec3& commanded_accel, double dt_s, const BodyLimits& limits);

}  // namespace erc
