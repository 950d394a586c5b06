// What a run leaves behind: per-step rows, collisions, the outcome and the summary metrics.
// The world and the in-process runner both fill these, so their outputs can be compared byte
// for byte.
#pragma once

#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/fault_model.h"
#include "common/geometry.h"

namespace erc {

enum class Outcome { kRunning, kSuccess, kCollision, kTimeout, kAgentLost, kInterrupted };
const char* to_string(Outcome outcome);

enum class Mode : std::uint8_t { kFormation = 0, kTailgating = 1, kNone = 2 };
const char* to_string(Mode mode);

// One robot at one step. Row k holds the state at step k and the acceleration applied from
// k-1 to k, with the mode, kappa and leader the controller chose then (row 0: the start, u = 0).
struct StepRow {
  int robot = 0;
  std::int64_t step = 0;
  double t_s = 0.0;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), u = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
  // The world's command watchdog braked the robot instead (no fresh command, or its agent lost):
  // no controller decided, so mode, kappa and leader are kNone, 1 and -1, and steps.csv's mode
  // column reads "braking".
  bool braking = false;
};

// Ground truth at one step as the world measures it: one row of metrics.csv. Row k is the state
// of step k with the decisions that produced it (row 0: the start, at rest, no decision yet).
struct StepMetrics {
  std::int64_t step = 0;
  double t_s = 0.0;
  double order_polarization = 0.0;  // polarization() of the step's velocities
  double order_pairwise = 0.0;      // pairwise_order() of them
  // Between robot centres; +infinity with fewer than two robots (ids -1).
  double min_robot_distance_m = std::numeric_limits<double>::infinity();
  int closest_robot_a = -1, closest_robot_b = -1;  // ids of that pair
  // Robot centre to obstacle surface over everything solid (the arena's walls included); the
  // robot's id and the obstacle's name. +infinity, -1 and "" without obstacles.
  double min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  int clearance_robot = -1;
  std::string nearest_obstacle;
  int formation = 0, tailgating = 0, none = 0;  // robots per mode
  // Mean kappa over the robots in formation; NaN when none is.
  double kappa_mean_formation = std::numeric_limits<double>::quiet_NaN();
};

enum class CollisionKind { kRobotRobot, kRobotObstacle };

struct CollisionEvent {
  double t_s = 0.0;
  std::int64_t step = 0;
  CollisionKind kind = CollisionKind::kRobotRobot;
  int robot = 0;
  int other = 0;  // robot id, or obstacle index
  std::string other_name;  // obstacle name when known
  double distance_m = 0.0;
};

// What one directed link did over a run (common/fault_model.h counts it), robot ids or
// faults::kWorld ("world" in summary.json).
struct LinkSummary {
  int from = 0;
  int to = 0;
  faults::LinkCounts counts;
};

// Samples one receiver (a robot id, or faults::kWorld) refused from one sender, for one reason
// (common/sample_check.h names the reasons).
struct RejectedSummary {
  int receiver = 0;
  std::string sender;
  std::string reason;
  std::uint64_t count = 0;
  bool operator==(const RejectedSummary&) const = default;
};

// Per-link counts (common/fault_model.h, keyed by (from, to)) as summary rows, sorted by link.
std::vector<LinkSummary> link_summaries(const std::map<std::pair<int, int>, faults::LinkCounts>& counts);

// A robot whose agent fell silent for run.agent_timeout_s: from `step` on it stood braked in the
// world, an obstacle to the others, until an agent (a restarted one) took it over again.
struct LossEvent {
  int robot = 0;
  std::int64_t step = 0;
  double t_s = 0.0;
  bool rejoined = false;
  std::int64_t rejoined_step = 0;  // when rejoined
  double rejoined_t_s = 0.0;
};

struct RunSummary {
  Outcome outcome = Outcome::kRunning;
  std::string reason;  // one line, e.g. "robot 3 sent no command for 5 s"
  std::int64_t steps = 0;
  double travel_time_s = 0.0;
  double order_polarization = 0.0;
  double order_pairwise = 0.0;
  double mean_speed_paper = 0.0;
  double mean_speed = 0.0;
  double energy_paper = 0.0;
  double min_robot_distance_m = 0.0;
  double min_obstacle_clearance_m = 0.0;
  std::vector<CollisionEvent> collisions;
  // Every robot lost at some point, in the order they were first lost (at start-up: the agents
  // that never joined); `losses` says when, and whether each came back, one event per loss.
  std::vector<int> lost_robots;
  std::vector<LossEvent> losses;
  // Robots whose body was wholly outside the arena (map.arena; centre more than r beyond it) at
  // some step, by id. The paper's success does not look at the arena: a swarm that goes around
  // the passage still succeeds.
  std::vector<int> left_arena;
  std::string controller;
  std::string scenario;
  std::uint64_t seed = 0;
  std::string clock;
  std::string update;
  double wall_time_s = 0.0;     // the world process's, from its start (the in-process runner's: its run)
  double startup_wall_s = 0.0;  // of wall_time_s: until every agent had sent its first command
  // Every fault that started or ended, scheduled or live, in time order (also faults.csv).
  // summary.json has `faults` and `links` only when they are not empty.
  std::vector<faults::FaultEvent> faults;
  // Per directed link with traffic under a fault model, sorted by (from, to); empty in a run
  // without network faults.
  std::vector<LinkSummary> links;
  // What the world and the agents refused before it reached them, sorted by receiver, sender and
  // reason (summary.json has `rejected` only when it is not empty).
  std::vector<RejectedSummary> rejected;
};

// steps.csv: robot,step,t,px,py,pz,vx,vy,vz,ux,uy,uz,mode,kappa,leader (mode: formation,
// tailgating, none, or braking for a row the watchdog braked).
void write_csv_header(std::ostream& out);
void write_csv_row(std::ostream& out, const StepRow& row);
// metrics.csv: the fields of StepMetrics in their order (t_s, then the names as above); numbers
// like summary.json's (non-finite: null), an obstacle name quoted when it holds , or ".
void write_metrics_header(std::ostream& out);
void write_metrics_row(std::ostream& out, const StepMetrics& row);

// JSON with every field of RunSummary: one field a line, one collision or loss a line; doubles
// with 17 significant digits, null when not finite.
std::string to_json(const RunSummary& summary);

// A summary that cannot be read. The message is one line: "SOURCE: KEY: expected X, found Y"
// (SOURCE:LINE when the text is not JSON).
class SummaryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The summary to_json wrote (every field required; others are ignored). null reads back as NaN,
// so a non-finite double returns as NaN. `source` names the text in errors.
RunSummary from_json(const std::string& text, const std::string& source = "summary.json");
// from_json of a file; a missing or unreadable file is a SummaryError naming it too.
RunSummary read_summary(const std::string& path);
// x with `significant` digits (17: the shortest text that reads back to the same double);
// "null" when not finite, as JSON has no NaN or infinity.
std::string json_number(double x, int significant = 17);
void append_number(std::string& out, double x, int significant = 17);  // json_number's text, onto `out`
// The human-readable result table printed at the end of a run.
std::string format_result_table(const RunSummary& summary);

}  // namespace erc

namespace erc {

// Writes a run directory: scenario.yaml first, steps.csv and metrics.csv as the run goes, then
// summary.json.
// A recording that cannot go on (a full disk, a removed directory): names the file and why.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunRecorder {
 public:
  // Creates `dir` (and parents). Throws RecordError naming the path on failure; add() and
  // finish() too, at the first write that fails.
  RunRecorder(const std::string& dir, const std::string& resolved_scenario_yaml);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // One step: every robot's row and the world's measurements.
  void add(const std::vector<StepRow>& rows, const StepMetrics& metrics);
  void finish(const RunSummary& summary);

 private:
  void check(std::ofstream& out, const char* file) const;

  std::string dir_;
  std::unique_ptr<std::ofstream> csv_;
  std::unique_ptr<std::ofstream> metrics_;
};

// Writes `text` to `path` through a temporary file and a rename, so readers never see half.
// Throws RecordError naming `path`; the temporary file is removed.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace erc
