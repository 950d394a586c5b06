#include "common/dynamics.h"

namespace erc {

Vec3 integrate(BodyState& body, const Vec3& commanded_accel, double dt_s, const BodyLimits& limits) {
  // A command the controller already bounded passes unchanged: clipping it a second time would
  // move its last bits whenever rounding left its norm a hair above u_max.
  const Vec3 u = commanded_accel.norm() <= limits.u_max_mps2 * (1.0 + 1e-12)
                     ? commanded_accel
                     : clip_norm(commanded_accel, limits.u_max_mps2);
  body.velocity = clip_norm(body.velocity + u * dt_s, limits.v_max_mps);
  body.position = body.position + body.velocity * dt_s;
  return u;
}

}  // namespace erc
