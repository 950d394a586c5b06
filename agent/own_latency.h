// How late a robot's own control loop is, from what it sent and what the world says it applied.
// Each odometry the robot measures says which of its commands the world held when it integrated
// into that body (Sensors::command_step): held for the integration into the odometry of step m,
// the command of step c says that the next one the robot sent, of step c' <= m - 1, had not
// arrived: it takes at least m - c' steps to take effect (0 on time: the command of step k drives
// the integration of step k). A lost command shows as a longer delay (the one before it is held).
// The robot knows this without any clock shared with the world. It expects its next
// command to take as long as the longest delay it saw lately, and its odometry to be as old as
// it is: until its command takes effect the world integrates from that odometry on, with the
// commands the robot sent before.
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

  // The robot sends its command of `step` (the step it speaks at). A step sent again replaces it.
  void sent(std::int64_t step, const Vec3& acceleration);
  // The robot measures its odometry of `odometry_step`, into which the world integrated with its
  // command of `command_step` held (-1: none yet). An odometry measured before says nothing new,
  // nor one whose command was the newest the robot had sent by then.
  void measured(std::int64_t odometry_step, std::int64_t command_step);

  // How many steps after its step a command takes effect, at most, lately.
  int command_delay_steps() const;

  // What the world applies, as far as the robot can tell, from the integration of its odometry
  // of `odometry_step` until the command it decides at `step` takes effect
  // (step - odometry_step + command_delay_steps() integrations).
  struct Pending {
    // At each, the newest command sent at least the longest delay before it.
    std::vector<Vec3> accelerations;
    // What the world may apply instead at each: any command sent between the longest and the
    // shortest delay seen lately before it, as differences a' - a.
    std::vector<std::vector<Vec3>> instead;
    double step_s = 0.0;
    // How far, along the unit vector n, the robot's velocity and position when the command takes
    // effect can be from what `accelerations` give: the sums over the integrations of the
    // largest |(a' - a) . n| tau, and of it tau^2 times the steps left. Without n: of |a' - a|.
    double velocity_spread_mps(const Vec3* n = nullptr) const;
    double position_spread_m(const Vec3* n = nullptr) const;
  };
  Pending pending(std::int64_t step, std::int64_t odometry_step, double step_s, double u_max_mps2) const;

 private:
  std::map<std::int64_t, Vec3> sent_;  // by the step the command speaks at; the recent ones
  std::deque<int> delays_;             // of the last kWindow measurements
  std::int64_t newest_measured_ = -1;  // odometry step
};

}  // namespace erc::agent
