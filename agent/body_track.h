// Sensed bodies followed from one scan to the next (controller.track_sensed_robots): a robot's
// own range sensor says where each body near it is now, however late its peers' states are;
// two scans a step apart say how fast it moves. Pure: positions in, velocities out.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "agent/controller.h"

namespace erc::agent {

class BodyTrack {
 public:
  // Each body of `obs.robot_points` (its centre: the point pushed r along the line of sight)
  // with the velocity from the previous scan's body it continues, over the step: a body of the
  // previous step within v_max tau of it (bodies are at least 2r apart, so at most one is, as
  // long as v_max tau < r). None for a body first seen now, or after a step without a scan.
  std::vector<std::optional<Vec3>> update(const Observation& obs, const ControllerContext& ctx);

 private:
  std::vector<Vec3> centres_;  // of the last scan
  std::int64_t step_ = -2;
};

// The centre of the body whose nearest point the sensor at `position` returned.
Vec3 body_centre(const Vec3& point, const Vec3& position, double radius_m);

}  // namespace erc::agent
