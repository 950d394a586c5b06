// A scenario: everything one run needs, loaded from YAML and validated before anything starts.
#pragma once

#include <any>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/fault_model.h"
#include "common/geometry.h"
#include "common/presets.h"
#include "common/yaml_reader.h"  // ScenarioError

namespace erc {

enum class ObstacleKind { kPolygon, kBox, kCylinder, kSphere };

struct Obstacle {
  ObstacleKind kind = ObstacleKind::kPolygon;
  std::string name;
  // kPolygon: convex polygon in the xy plane, vertices in the order given (either orientation),
  // extruded over z.
  std::vector<Vec2> polygon;
  double z_min_m = -1.0;
  double z_max_m = 3.0;
  // kBox: axis-aligned, center and full edge lengths. kCylinder: axis along z, center is the
  // middle of the axis. kSphere: center and radius.
  Vec3 center = Vec3::Zero();
  Vec3 size_m = Vec3::Zero();
  double radius_m = 0.0;
  double height_m = 0.0;
};

struct MapSpec {
  double x_min_m = -20.0, x_max_m = 25.0;  // arena, for plots and the monitor
  double y_min_m = 0.0, y_max_m = 6.5;
  // The arena's edges are walls (sensed and collided with) instead of a drawing: a swarm can no
  // longer go around the passage. Off in the paper's map, which has none.
  bool arena_walls = false;
  std::vector<Obstacle> obstacles;
};

// What the world senses and collides with: the obstacles, then with arena_walls four slabs 1 m
// thick just outside the arena's edges (named arena-bottom, arena-top, arena-left, arena-right).
std::vector<Obstacle> solid_obstacles(const MapSpec& map);

struct RobotSpec {
  int id = 0;
  Vec3 start = Vec3::Zero();
};

// Task configuration: offsets delta*_i, one per robot in the order of Scenario::robots.
enum class TaskShape { kPolygon, kVshape, kLine, kOffsets };

struct TaskSpec {
  TaskShape shape = TaskShape::kPolygon;
  double radius_m = 1.0;          // polygon
  double spacing_m = 1.0;         // vshape, line
  std::vector<Vec3> offsets;      // resolved, whatever the shape
};

enum class ControllerKind { kErc, kApf, kIapf, kExternal };

// The controllers every program has, by name: the one list of them.
struct BuiltinController {
  ControllerKind kind;
  std::string_view name;
};
inline constexpr std::array<BuiltinController, 3> kBuiltinControllers = {
    {{ControllerKind::kErc, "erc"}, {ControllerKind::kApf, "apf"}, {ControllerKind::kIapf, "iapf"}}};
std::string builtin_controller_names();  // "erc, apf, iapf"

// controller.name: a built-in controller, or "external:NAME" for one that a program built on
// the agent library registers itself (NAME of a-z, 0-9, _ and -).
struct ControllerName {
  ControllerKind kind = ControllerKind::kErc;
  std::string external;  // kExternal: NAME

  // "erc", "apf", "iapf" or "external:NAME"; nullopt for anything else.
  static std::optional<ControllerName> parse(std::string_view text);
  std::string text() const;
  bool operator==(const ControllerName&) const = default;
};

struct ControllerTable;     // common/controller_keys.h
class ControllerCatalog;

// The controller section: every controller's name and migration, and the controller's own
// parameters, as the table it registers describes them (common/controller_keys.h; the built-in
// controllers' are agent/controller_params.h).
struct ControllerSettings {
  ControllerName name;
  double v_ref_mps = 1.0;
  Vec3 u_ref = Vec3(1.0, 0.0, 0.0);  // unit after loading
  // The table the parameters were read with, and the parameters, of the type it declares; no
  // table: none were given. A program that does not have the controller's table (one it does
  // not run) keeps its keys as the file gives them: the program that runs it checks them.
  std::shared_ptr<const ControllerTable> table;
  std::any params;

  template <class P>
  P& params_as() {
    return std::any_cast<P&>(params);
  }
  template <class P>
  const P& params_as() const {
    return std::any_cast<const P&>(params);
  }
};

enum class ClockMode { kLockstep, kRealtime };
enum class UpdateOrder { kSimultaneous, kSequential };
// What the watchdog does with a robot's newest command once it is older than the step's own,
// until run.command_timeout_s: keep applying it (a motor controller's zero-order hold), or brake
// at u_max at once. A controller's command is chosen to be safe for one step followed by a
// brake (the speed cap's straight stop); held for longer it can drive a robot whose agent has
// stopped into a neighbour that counted on that brake.
enum class StaleCommand { kHold, kBrake };

struct RunSpec {
  ClockMode clock = ClockMode::kLockstep;
  UpdateOrder update = UpdateOrder::kSimultaneous;
  double time_scale = 1.0;        // realtime: sim seconds per wall second
  // The world's command watchdog, in simulated seconds: a robot whose newest command is older
  // brakes to rest at u_max, as a motor controller does when its commands stop. 5 steps of the
  // paper's tau: a late realtime tick or two passes, while a robot at v_max goes at most 0.5 m
  // on a stale command. Lockstep commands are never late; only a lost robot's stop.
  double command_timeout_s = 0.25;
  StaleCommand stale_command = StaleCommand::kHold;
  // No command for this long (wall time): the robot is lost and stays braked in place; the run
  // ends (agent_lost) only once every robot is lost.
  double agent_timeout_s = 5.0;
  double startup_timeout_s = 30.0;  // all agents must join within this
  double start_delay_s = 0.0;  // lockstep: wait this long (wall) before publishing the start,
                               // so that monitors and tools can attach to a fast run
  double lockstep_pace = 0.0;  // lockstep: at most this many sim seconds per wall second, to
                               // watch a run; 0: as fast as the machine allows
  // A secure swarm's directory (certificates, governance, permissions: common/security); empty:
  // a plain swarm. The in-process runner (erc-sim) has no network and ignores it.
  std::string security;
};

// Process faults: what happens to one robot's agent (or the world) at a simulated time.
enum class ProcessAction {
  kKill,     // SIGKILL; the robot's agent stays dead
  kPause,    // SIGSTOP for for_s, then SIGCONT
  kRestart,  // SIGKILL, then for_s later a new agent process (a new incarnation) for the robot
};
const char* to_string(ProcessAction action);

struct ProcessFault {
  int target = 0;  // a robot id, or faults::kWorld (only kill)
  ProcessAction action = ProcessAction::kKill;
  double at_s = 0.0;
  double for_s = 0.0;  // pause: how long stopped; restart: how long dead
};

// A host of the swarm's hosts file cut off from the other hosts (loss 1), or that share of its
// packets to and from them dropped at random, for a time window of the run. erc-launch --hosts
// carries it out in realtime runs (erc-fault cut-host and heal-host at those simulated times).
struct HostFault {
  std::string host;  // its name in the hosts file
  double loss = 1.0;
  faults::TimeWindow window;
};

// The scenario's `faults:` section: network faults (common/fault_model.h), process faults and
// host faults.
struct FaultSpec {
  faults::NetworkFaults network;  // network.seed is faults.seed
  std::vector<ProcessFault> processes;
  std::vector<HostFault> hosts;

  bool empty() const { return network.empty() && processes.empty() && hosts.empty(); }
};

struct Scenario {
  std::string name;           // from the file name unless given
  std::string source_path;    // the file it came from
  std::uint64_t seed = 1;
  double radius_m = 0.3;      // r, every robot
  std::vector<RobotSpec> robots;
  TaskSpec task;
  ControllerSettings controller;
  double sensing_range_m = 3.0;
  // The range sensor also returns the nearest point of every other robot's body within
  // sensing_range_m, apart from the obstacle points (World::scan).
  bool detect_robots = false;
  // The radio's range: a robot receives the states of the peers within this distance of it (true
  // positions, World::heard_by) and its controller uses those whose newest state puts them within
  // it; 0: every peer, wherever it is.
  double comm_range_m = 0.0;
  // With a range, how much farther an agent's DDS subscriptions to peers' states reach, so that
  // a peer coming into range is already matched (agent/agent_node.cpp).
  double comm_margin_m = 1.0;
  double v_max_mps = 2.0;
  double u_max_mps2 = 2.0;
  MapSpec map;
  double goal_x_m = 22.0;     // success: every robot past this along u_ref (x)
  double step_s = 0.05;       // tau
  double time_limit_s = 60.0;
  RunSpec run;
  FaultSpec faults;

  int robot_count() const { return static_cast<int>(robots.size()); }
  // Every key of the description equal (source_path, where it came from, is not compared).
  bool operator==(const Scenario& other) const;
  // Index of robot `id` in `robots`, or -1.
  int index_of(int id) const;
  // The robots' ids, in order.
  std::vector<int> robot_ids() const;
  int steps_limit() const;
};

// "key.sub=value" overrides applied on top of the file, in order. Keys use the YAML paths.
using Overrides = std::vector<std::string>;

// What a scenario file may name beyond itself, as the program that reads it knows it.
struct ScenarioSources {
  // The presets its `preset:` key names one of; none: naming one is an error.
  PresetsSource presets;
  // The parameter tables of the controllers the program knows (agent::controller_catalog());
  // a controller's keys without its table are kept as given.
  const ControllerCatalog* controllers = nullptr;
};

// Loads, applies overrides, then the preset it names below them, resolves the task offsets and
// validates. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const Overrides& overrides = {}, const ScenarioSources& sources = {});
// The same from YAML text; `origin` names it in error messages.
Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin,
                            const Overrides& overrides = {}, const ScenarioSources& sources = {});
// The resolved scenario as YAML that load_scenario_text accepts and that gives the same run.
std::string to_yaml(const Scenario& scenario);

// The `faults:` section of `scenario` alone, as to_yaml writes it ("" when it has none).
std::string faults_yaml(const Scenario& scenario);
// Reads a document holding only a `faults:` section (as faults_yaml writes it) for the robots
// of `scenario`, with the checks of a scenario file; `origin` names it in errors. Throws
// ScenarioError. (Live faults travel in this form: one syntax for planned and live faults.)
FaultSpec read_faults_yaml(const Scenario& scenario, const std::string& yaml_text, const std::string& origin);

// The keys that differ between two scenarios, one "KEY: A vs B" line each, in file order;
// empty when they give the same run.
std::vector<std::string> scenario_differences(const Scenario& a, const Scenario& b);

// One key of a scenario file as its description states it.
struct ScenarioKey {
  std::string path;           // "controller.lambda"; list items as "map.obstacles[].box.size"
  std::string type;           // "number", "true | false", "lockstep | realtime", "[x, y, z]", ...
  std::string default_value;  // as to_yaml writes it; "" when there is none
  std::string bounds;         // "> 0", ">= 0", "(0, 1]"; "" when any value of the type goes
  std::string doc;            // one line
};
// Every key, in file order, with the keys of every controller table of `controllers`.
std::vector<ScenarioKey> scenario_keys(const ControllerCatalog* controllers = nullptr);
// The keys as a Markdown table (key, type, default, bounds, doc), as README's Scenarios has it.
std::string scenario_keys_markdown(const ControllerCatalog* controllers = nullptr);

const char* to_string(ClockMode mode);
const char* to_string(UpdateOrder order);
const char* to_string(StaleCommand policy);
const char* to_string(TaskShape shape);

}  // namespace erc
