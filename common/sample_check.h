// What every receiver checks before a sample reaches a controller, the world or a monitor, and
// the count of what it refused, by sender and reason. Pure: the DDS edge says who wrote a sample
// (the identity in its participant's GUID prefix, common/participant_ids.h) and which step the
// receiver is at; nothing here knows a wire type.
//
// The checks come in a fixed order, and a refused sample is counted under the first that fails:
// first what is wrong with the sample itself (a robot the scenario does not have, a step past the
// run's end, a number that is not finite or that no body can reach), then who sent it, then what
// the receiver knows and holds (a step it cannot have reached, an old sequence number, an older
// incarnation's state). The sender comes before the receiver's own view, so that one sample gets
// the same reason at every receiver, however far behind it is. Message stamps (the
// sender's wall clock) are never checked: no receiver uses them, and hosts' clocks differ.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "common/participant_ids.h"

namespace erc {
struct Scenario;
}

namespace erc::checks {

enum class Reason {
  kUnknownRobot,      // a robot id (or a leader) the scenario does not have
  kFutureStep,        // a step the receiver cannot have reached yet, or past the run's end
  kPastStep,          // older than what the receiver holds or can still use
  kNonFinite,         // NaN or infinity
  kOutOfBounds,       // beyond what a body of this scenario can reach: position, speed, acceleration
  kWrongSender,       // not written by the participant the sample speaks for
  kOldSequence,       // a sequence number of this incarnation not above one already taken: a
                      // duplicate, a replay, or one that a newer sample overtook
  kStaleIncarnation,  // another incarnation of the robot, not newer than the one the receiver holds
};
inline constexpr int kReasonCount = 8;
// "unknown_robot", "non_finite", ... (as summaries and the monitor write them); nullopt for
// another text.
const char* reason_name(Reason reason);
std::optional<Reason> reason_from_name(const std::string& name);

// Who wrote a sample: the identity its participant's GUID prefix carries
// (ids::identity_in_prefix), or none for a participant no swarm process runs. label() names it
// either way: "robot 3", "the world", "a tool", or "participant 01.0f.12.34.56.78.9a.bc.de.f0.00.00"
// for a foreign one (made only when asked: every received sample has a Sender, few a label).
struct Sender {
  std::optional<ids::Identity> identity;
  std::array<std::uint8_t, 12> prefix{};

  static Sender of(const std::uint8_t (&guid_prefix)[12]);
  bool is_world() const;
  bool is_robot(int robot_id) const;
  std::string label() const;
};

// What bodies of one scenario can do: the limits a sample's numbers must keep.
struct Envelope {
  std::vector<int> robot_ids;  // sorted
  // No body can be farther than this from the origin along any axis: the box of the arena, the
  // starts and the goal, widened by the distance a robot covers at v_max in the whole run.
  double max_abs_coordinate_m = 0.0;
  double max_speed_mps = 0.0;  // v_max (the world clips every velocity to it), with rounding room
  // Commands: the world clips every acceleration to u_max, so a larger one is harmless; one
  // beyond kCommandAccelFactor u_max is no command any controller means.
  double max_command_accel_mps2 = 0.0;
  std::int64_t last_step = 0;  // the run's last step (time limit / step)

  static Envelope of(const Scenario& scenario);
  bool has_robot(int id) const;
};
inline constexpr double kCommandAccelFactor = 1000.0;

// The content checks, the same for every receiver; nullopt: the sample may pass on to the
// sender and history checks. A state's leader is -1 or a robot of the scenario, and the step of
// its odometry is not after the step it speaks at (kFutureStep).
std::optional<Reason> check_state(const Envelope& envelope, int robot_id, std::int64_t step, std::int64_t odometry_step,
                                  const Vec3& position, const Vec3& velocity, double kappa, int leader);
// A robot's sensors: its body and the scan's range (the scan's points are checked by the wire
// decoding, which drops non-finite ones).
std::optional<Reason> check_sensors(const Envelope& envelope, int robot_id, std::int64_t step, const Vec3& position,
                                    const Vec3& velocity, double range_m);
std::optional<Reason> check_command(const Envelope& envelope, int robot_id, std::int64_t step,
                                    const Vec3& acceleration, double kappa, int leader);
std::optional<Reason> check_status(const Envelope& envelope, std::int64_t step);

// Where a receiver stands in the run, for the step checks: `step` is the newest step it knows
// of (its odometry's, or the world's own); a sample may be at most `ahead` steps later and, when
// `behind` >= 0, at most `behind` steps older.
struct StepWindow {
  std::int64_t step = 0;
  std::int64_t ahead = 0;
  std::int64_t behind = -1;
};
std::optional<Reason> check_step(const StepWindow& window, std::int64_t step);

// The peers' states an agent accepts ahead of the newest step the world told it of: in lockstep
// two steps (a peer can have its odometry of the next step first and, with the sequential update,
// publish the state it predicts for the step after), in realtime a second of steps (a receiver's
// odometry can be late by network delay and scheduling); and, when peers are forgotten, none
// older than the receiver keeps them.
StepWindow peer_state_window(std::int64_t own_step, bool lockstep, double step_s, double forget_after_s);

// Refused samples, by sender and reason; safe to use from several threads.
class Rejections {
 public:
  void count(const Sender& sender, Reason reason);
  std::uint64_t total() const;
  std::uint64_t of(const std::string& sender_label, Reason reason) const;
  struct Row {
    std::string sender;
    Reason reason = Reason::kUnknownRobot;
    std::uint64_t count = 0;
    bool operator==(const Row&) const = default;
  };
  // Sorted by sender, then reason.
  std::vector<Row> rows() const;
  // A count that changed since the last call (for reports that go out only when there is news).
  bool changed_since_last_look();
  // "3 samples refused: 2 from a tool (wrong_sender 2), 1 from robot 4 (non_finite 1)".
  std::string describe() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, Reason>, std::uint64_t> counts_;
  std::uint64_t total_ = 0;
  std::uint64_t looked_at_total_ = 0;
};

}  // namespace erc::checks
