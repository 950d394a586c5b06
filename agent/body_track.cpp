#include "agent/body_track.h"

namespace erc::agent {

Vec3 body_centre(const Vec3& point, const Vec3& position, double radius_m) {
  const Vec3 sight = point - position;
  const double d = sight.norm();
  // A point at the robot's own centre (inside a body: contact) has no line of sight.
  return d > 0.0 ? Vec3(point + (radius_m / d) * sight) : point;
}

std::vector<std::optional<Vec3>> BodyTrack::update(const Observation& obs, const ControllerContext& ctx) {
  std::vector<Vec3> centres;
  centres.reserve(obs.robot_points.size());
  for (const Vec3& q : obs.robot_points) centres.push_back(body_centre(q, obs.position, ctx.radius_m));
  std::vector<std::optional<Vec3>> velocities(centres.size());
  if (obs.step == step_ + 1) {
    const double reach = ctx.v_max_mps * ctx.step_s * (1.0 + 1e-6) + 1e-9;
    for (std::size_t i = 0; i < centres.size(); ++i) {
      for (const Vec3& before : centres_) {
        if ((centres[i] - before).norm() <= reach) {
          velocities[i] = (centres[i] - before) / ctx.step_s;
          break;
        }
      }
    }
  }
  centres_ = std::move(centres);
  step_ = obs.step;
  return velocities;
}

}  // namespace erc::agent
