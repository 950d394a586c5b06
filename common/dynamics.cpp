#include "common/dynamics.h"

namespace erc {

Vec3 integrate(BodyState& body, const Vec3& commanded_accel, double dt_s, const BodyLimits& limits) {
  const Vec3 u = clip_norm(commanded_accel, limits.u_max_mps2);
  body.velocity = clip_norm(body.velocity + u * dt_s, limits.v_max_mps);
  body.position = body.position + body.velocity * dt_s;
  return u;
}

}  // namespace erc
