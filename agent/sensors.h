// One robot's sensors of one step as the world sends them (erc/sensors): odometry, the range
// sensor's scan and, with a communication range, the radio's lists. What the agent's loops read.
#pragma once

#include <cstdint>
#include <vector>

#include "common/dynamics.h"
#include "common/geometry.h"

namespace erc::agent {

struct Sensors {
  std::int64_t step = 0;
  BodyState body;
  std::vector<int> in_range;  // with a communication range: whose states reach this robot
  std::vector<int> nearby;    // and who is just beyond it
  std::vector<Vec3> points, robot_points;
  // The step of this robot's command the world held when it integrated into this body (-1: none
  // yet): how late the robot's commands take effect.
  std::int64_t command_step = -1;
};

}  // namespace erc::agent
