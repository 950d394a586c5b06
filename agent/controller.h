// What a robot's controller sees and decides. Pure values: no middleware types.
#pragma once

#include <any>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/controller_params.h"
#include "common/dynamics.h"
#include "common/geometry.h"
#include "common/run_record.h"
#include "common/scenario.h"

namespace erc::agent {

// A peer whose newest state is older than this many control periods is lost rather than late:
// without controller.remember_peers it leaves the robot's view, with it the robot stops when the
// peer could be upon it (agent/behaviors.h).
constexpr int kLostPeerSteps = 10;
// The age past which a peer is lost, in the controller's time.
inline double lost_peer_age_s(double step_s) { return kLostPeerSteps * step_s; }

struct PeerState {
  int id = 0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double age_s = 0.0;  // how much older than the observation the peer's state is, in the
                       // controller's time (simulated s; 0 in lockstep)
};

// A robot's odometry as the world sent it: the body of a step, and which of the robot's own
// commands the world held when it integrated into it.
struct Odometry {
  std::int64_t step = 0;
  BodyState body;
  std::int64_t command_step = -1;  // ControlInput step; -1: none yet (the start)
};

struct Observation {
  std::int64_t step = 0;         // the step the robot decides at
  Vec3 position = Vec3::Zero();  // own odometry
  Vec3 velocity = Vec3::Zero();
  // The odometry's own step: the decision's step, or with faults on the link from the world an
  // earlier one; and the command the world held for it (Odometry).
  std::int64_t odometry_step = 0;
  std::int64_t command_step = -1;
  std::vector<PeerState> peers;            // sorted by id, self excluded
  std::vector<Vec3> obstacle_points;       // own range sensor: nearest point of each obstacle
  // The same sensor's returns from other robots' bodies (sensing.detect_robots; else empty):
  // the nearest point of each body within range, nearest first. Which robot it is, and how fast
  // it moves, the sensor does not say.
  std::vector<Vec3> robot_points;
  // The controller's own estimate of each sensed body's velocity, parallel to robot_points
  // (controller.track_sensed_robots: the body's centre now less where it was one step before,
  // over the step); none where the body was not seen then. Empty: not tracked.
  std::vector<std::optional<Vec3>> robot_velocities;
};

// The one way an observation is put together (the agent node and the in-process runner): the
// robot's own body and scan, and its peers sorted by id; with `comm_range_m` > 0 only the peers
// within it (sensing.comm_range_m).
Observation make_observation(std::int64_t step, const Odometry& odometry, std::vector<Vec3> obstacle_points,
                             std::vector<Vec3> robot_points, std::vector<PeerState> peers, double comm_range_m = 0.0);

struct Decision {
  Vec3 acceleration = Vec3::Zero();     // command, already within u_max
  Vec3 desired_velocity = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
};

// Everything a controller knows before the run: its id and the swarm's task, from the scenario.
struct ControllerContext {
  int self_id = 0;
  std::map<int, Vec3> task_offsets;  // delta*_j by robot id
  std::vector<Vec3> slots;           // the same offsets in scenario order, for slot agreement
  double formation_width_m = 0.0;    // w_f
  double formation_spacing_m = 0.0;  // d_min: the smallest distance between two task offsets
  double formation_depth_m = 0.0;    // the task offsets' extent along u_ref
  double radius_m = 0.3;
  double step_s = 0.05;
  double u_max_mps2 = 2.0;
  double v_max_mps = 2.0;            // what a robot of unknown velocity may approach at
  double goal_x_m = std::numeric_limits<double>::infinity();  // the run ends with every robot past it
  double sensing_range_m = 3.0;  // the range sensor's (sensing.range_m)
  std::uint64_t seed = 1;
  // The built-in controllers' parameters with the scenario's controller name and migration
  // (v_ref_mps, u_ref): every controller's; for a controller of another table, the built-in
  // defaults stand in for its own.
  ControllerParams params;
  // The scenario's controller's own parameters, of the type its table declares
  // (register_controller): own_params<P>().
  std::any own;

  template <class P>
  const P& own_params() const {
    return std::any_cast<const P&>(own);
  }
};

ControllerContext make_context(const Scenario& scenario, int robot_id);

class Controller {
 public:
  virtual ~Controller() = default;
  // Pure in the observation, but a controller with a random term advances its own generator.
  virtual Decision compute(const Observation& obs) = 0;
};

// A controller from outside the project, registered by name before the run starts (a program
// built on agent_main, agent/agent_main.h). A scenario selects it as `external:NAME`, and gives
// the keys of its `parameters` (common/controller_keys.h; none: it has no keys of its own) in
// its controller section, which this program then reads and checks.
using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;
void register_controller(const std::string& name, ControllerFactory factory,
                         std::shared_ptr<const ControllerTable> parameters = nullptr);

// `erc`, `apf`, `iapf`, or `external:NAME` of a registered controller; anything else throws
// std::invalid_argument listing the names there are.
std::unique_ptr<Controller> make_controller(const ControllerContext& context);

// With params.slot_assignment: once the robot sees every peer (at the start, all at rest), it
// replaces task_offsets by the agreed assignment of slots (agent/slot_assignment.h). Returns
// true once the offsets are final (always true without the option).
bool settle_slots(ControllerContext& ctx, const Observation& obs, bool& settled);
// The built-in names, then `external:NAME` of every registered controller (sorted by name).
std::vector<std::string> controller_names();

}  // namespace erc::agent
