// The built-in controllers' parameters (erc, apf and iapf share them): their struct and their
// table of keys (controller.lambda, ...; common/controller_keys.h), and the catalog of every
// controller table a program knows, which the programs that read scenarios pass to the loader.
// Pure, with no controller in it: erc-world and the tools link it to check the keys.
#pragma once

#include <memory>
#include <string>

#include "common/controller_keys.h"
#include "common/scenario.h"

namespace erc::agent {

// How the width estimate (eq. 12) picks its points.
enum class WidthRange {
  kSensing,    // the paper: only points within the sensing range
  kUnlimited,  // published implementation: every obstacle's nearest point, however far
};
const char* to_string(WidthRange range);

// The keys of the built-in controllers' table, after controller.name, v_ref_mps and u_ref.
struct BuiltinParams {
  double d_ref_m = 1.0;
  double lambda = 8.0;               // tailgating when w_e <= lambda * r
  double alert_radius_m = 0.9;       // r_a
  double k_f = 1.0, k_t = 1.0, k_o = 8.0, k_i = 8.0;
  double obstacle_term_scale = 0.5;  // published implementation multiplies v^o by 0.5 ...
  double inter_agent_term_scale = 2.0;  // ... and v^i by 2
  double random_gain = 0.02;         // apf, iapf: random term 0.02 * U[0,1)^2
  // Fidelity options (docs/paper-reference.md, notes 1, 2, 5). Paper: true, kSensing, true.
  bool apply_kappa = true;
  WidthRange width_range = WidthRange::kSensing;
  bool inter_agent_peer_velocity = true;  // the paper's "+ v_j" in v_ij
  // Safety additions to ERC (not in the paper; all off reproduces it). Each can be measured
  // alone; the safe preset turns them all on. See agent/behaviors.h for the equations.
  // Alert radius of each threat grown with its closing speed to cover the braking distance.
  bool brake_aware_alert = false;
  // Braking-envelope caps on the velocity component toward every sensed obstacle point and
  // every peer, so that the robot can always stop short of contact (r, 2r) plus a margin; the
  // next velocity is the reachable one (within u_max tau) nearest to ERC's that meets them.
  bool speed_cap = false;
  double speed_cap_margin_m = 0.1;    // kept on top of the contact distance (r, 2r)
  double speed_cap_decel_fraction = 0.9;  // of u_max: the deceleration a robot plans with
  // The "+ v_j" term keeps only the part of v_j pointing at robot i (an approaching peer
  // pushes, a peer moving alongside or away does not drag).
  bool peer_velocity_approach_only = false;
  // Project option: the swarm agrees at the start on who takes which formation slot (least
  // squared distance, computed alike by every robot) instead of slot i for robot i.
  bool slot_assignment = false;
  // A peer the robot no longer hears from stays in its view however old its newest state is;
  // the speed cap then takes its worst possible position (agent/behaviors.h). Off: a peer
  // unheard for 10 control periods is left out (agent/peer_table.h).
  bool remember_peers = false;
  // The behaviours (formation, tailgating, avoidance) use each peer's state moved on by its
  // velocity times its age: late states no longer drag the formation backward.
  bool extrapolate_peers = false;
  // Safety addition: ERC also avoids the robot bodies its range sensor returns
  // (Observation::robot_points, with sensing.detect_robots), so that a robot it hears nothing
  // from is still never touched. See agent/behaviors.h, sensed_robots() and speed_limits().
  bool avoid_sensed_robots = false;
  // Safety additions for a late control loop (faults on the robot's own links to and from the
  // world): the robot measures how long after its odometry its commands take effect
  // (agent/own_latency.h). With own_state_prediction it steers, and caps its speed, from its
  // state as of then (its odometry integrated over the commands the world still applies); with
  // latency_cap the speed cap takes that state as uncertain: moved by its own commands at their
  // worst (without the prediction: at u_max) until then, its scan and its peers' states older
  // by as much (agent/behaviors.h, OwnSlack). Without faults on those links the loop is not late
  // and neither changes anything.
  bool own_state_prediction = false;
  bool latency_cap = false;
  // Liveness additions to ERC (not in the paper; all off reproduces it), measured alone like the
  // safety additions. See agent/behaviors.h.
  // Tailgating also when the free width cannot hold the formation at the smallest scale at which
  // its two nearest robots still keep 2r + speed_cap_margin_m apart: the trigger lambda r was
  // tuned for five robots, while w_f grows with the robot count.
  bool fit_trigger = false;
  // A robot that has made less than stall_progress_m of progress along u_ref in stall_window_s
  // follows the boundary of the obstacle in front of it until it is escape_exit_m past the
  // furthest point it had reached (agent/stall_escape.h).
  bool stall_escape = false;
  double stall_window_s = 4.0;
  double stall_progress_m = 0.5;
  double escape_exit_m = 1.0;
  // With the stall escape: a robot whose escape met a dead end on both sides (a pocket) follows
  // the boundary on one hand, back out along the pocket's sides, toward the peers that got past
  // (agent/stall_escape.h). Nothing without stall_escape.
  bool pocket_escape = false;
  // Once a robot has gone from tailgating back to formation (it is past a narrow space), the
  // formation draws it backward along u_ref no further than the task formation is deep behind
  // the furthest point it reached (enough to re-form): it waits for a straggler instead of going
  // back through the narrow space to it, and re-forms as the others arrive. Past the goal line
  // it does not escape a stall either (agent/stall_escape.h).
  bool wait_past_narrow = false;
  // With avoid_sensed_robots: each sensed body tracked from one scan to the next, its velocity
  // measured (agent/body_track.h); its cap takes that velocity, off by at most u_max tau / 2,
  // instead of its peer's late state; and a peer that must be within the sensor's range (its
  // state's possible positions are) has no cap of its own: its body's stands for it.
  bool track_sensed_robots = false;
};

// What a built-in controller reads: its name and the scenario's migration (every controller's
// keys), and the built-in parameters.
struct ControllerParams : BuiltinParams {
  ControllerName name;
  double v_ref_mps = 1.0;
  Vec3 u_ref = Vec3(1.0, 0.0, 0.0);  // unit
};

// The built-in controllers' table.
const std::shared_ptr<const ControllerTable>& builtin_table();

// `scenario`'s: its built-in parameters when its controller is erc, apf or iapf (the defaults
// when it gave none), with its controller's name and migration; for another controller, the
// built-in defaults with them. Throws std::logic_error for a built-in controller whose keys
// were read without the built-in table (kept as given: a program that forgot the catalog).
ControllerParams builtin_params(const Scenario& scenario);
// The built-in parameters of `scenario`, to change (a scenario made in code gets the table).
BuiltinParams& mutable_builtin_params(Scenario& scenario);

// Every controller table of this program: the built-in controllers', then those registered
// with register_controller (agent/controller.h) under external:NAME.
const ControllerCatalog& controller_catalog();
void add_controller_table(const std::string& name, std::shared_ptr<const ControllerTable> table);

// What this program reads scenarios with: the presets of `presets_file` (read only when a
// scenario names one; programs give data_path("presets.yaml")) and controller_catalog().
ScenarioSources scenario_sources(std::string presets_file);

}  // namespace erc::agent
