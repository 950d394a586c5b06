// How late a robot's own control loop is, from what it sent and what the world says it applied.
// Each command the robot sends is decided on its odometry of some step; each odometry it
// measures says which of its commands the world held when it integrated into that body
// (Sensors::command_step). From the two the robot knows, without any clock shared with the world,
// how many steps past its odometry its commands took effect: the loop's delay, 0 with no delay on
// its links to and from the world (the command decided on the odometry of step k drives the
// integration of step k, into the odometry of step k + 1). It expects the next command to take
// as long as the longest delay it saw lately, and the world to apply until then its earlier
// commands, each that long after its odometry.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include "common/geometry.h"

namespace erc::agent {

class OwnLatency {
 public:
  // The delay is the most seen in the last this many measurements.
  static constexpr int kWindow = 20;

  // The robot sends its command of `step` (the step it speaks at), decided on its odometry of
  // `odometry_step`. A step sent again replaces the earlier one.
  void sent(std::int64_t step, std::int64_t odometry_step, const Vec3& acceleration);
  // The robot measures its odometry of `odometry_step`, into which the world integrated with its
  // command of `command_step` held (-1: none yet). An odometry measured before says nothing new.
  void measured(std::int64_t odometry_step, std::int64_t command_step);

  // The loop's delay in steps: how long after its odometry a command takes effect.
  int delay_steps() const;
  // What the world applies, as far as the robot can tell, at the delay_steps() integrations
  // from the odometry of `odometry_step` on, before the command decided on it takes effect.
  struct Pending {
    // At each, the newest command decided at least the delay before it.
    std::vector<Vec3> accelerations;
    // How far the robot's velocity and position when the command takes effect can be from what
    // `accelerations` give, if the world applied instead at each integration any command decided
    // between the longest and the shortest delay seen lately before it: the sums of the largest
    // differences, |a' - a| tau and |a' - a| tau^2 times the steps left.
    double velocity_spread_mps = 0.0;
    double position_spread_m = 0.0;
  };
  Pending pending(std::int64_t odometry_step, double step_s, double u_max_mps2) const;

 private:
  struct Sent {
    std::int64_t odometry_step = 0;
    Vec3 acceleration = Vec3::Zero();
  };
  std::map<std::int64_t, Sent> sent_;  // by the step the command speaks at; the recent ones
  std::deque<int> delays_;             // of the last kWindow measurements
  std::int64_t newest_measured_ = -1;  // odometry step
};

}  // namespace erc::agent
