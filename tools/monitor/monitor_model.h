// What erc-monitor knows of a running swarm, from the robots' published states and the world's
// status: per-robot health (age, rate, loss, restarts), the swarm's order and safety, events.
// Pure: the DDS edge feeds it, the terminal and JSON views read snapshots.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/fault_model.h"
#include "common/geometry.h"
#include "common/run_record.h"
#include "tools/monitor/network_view.h"

namespace erc::monitor {

struct StateSample {
  int id = 0;
  std::uint64_t incarnation = 0, seq = 0;
  std::int64_t step = 0;
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
};

enum class Phase { kUnknown, kWaiting, kRunning, kEnded };
const char* to_string(Phase phase);

struct StatusSample {
  std::string scenario;
  bool realtime = false;
  std::int64_t step = 0;
  double sim_time_s = 0.0, step_s = 0.05;
  Phase phase = Phase::kUnknown;
  Outcome outcome = Outcome::kRunning;
  int robots_expected = 0, robots_alive = 0;
  double min_robot_distance_m = 0, min_obstacle_clearance_m = 0;
  double run_min_robot_distance_m = 0, run_min_obstacle_clearance_m = 0;
  double order_polarization = 0, order_pairwise = 0;          // the world's, at its step
  double run_order_polarization = 0, run_order_pairwise = 0;  // the world's, over the run
  std::vector<CollisionEvent> collisions;
  std::vector<int> lost_robots;
};

struct MonitorConfig {
  std::vector<int> expected_ids;    // from the scenario; empty: whoever shows up
  std::map<int, Vec3> task_offsets; // for the formation error; empty: not computed
  double radius_m = 0.3;
  double lost_after_s = 1.0;        // no state for this long: the robot is lost
  double stale_after_s = 0.25;      // no state for this long (but not lost): stale
  // The run's scheduled network faults, for the header, and the fault events to log when the
  // world's sim time reaches them (live: the scenario's schedule; replay: faults.csv).
  std::vector<FaultWindow> fault_windows;
  std::vector<faults::Partition> partitions;  // the scenario's: their links show as cut while open
  std::vector<faults::FaultEvent> fault_events;
  double history_s = 30.0;          // order sparkline, by wall time
  std::size_t trail_points = 40;
  std::size_t event_log = 200;
};

struct RobotView {
  int id = 0;
  bool alive = false;
  bool stale = false;  // alive, but no state for stale_after_s
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
  double speed_mps = 0.0;
  Vec3 position = Vec3::Zero();
  double age_ms = 0.0;
  double rate_hz = 0.0;
  double loss = 0.0;  // fraction of samples missing by sequence gaps, this incarnation
  int restarts = 0;
  std::int64_t step = 0;
  std::deque<Vec2> trail;
};

struct Event {
  double wall_s = 0.0;
  double sim_s = 0.0;
  std::string text;
  std::uint64_t number = 0;  // 1, 2, ... in the order logged
};

// One receiver's report of its incoming links (erc/links).
struct LinkReportSample {
  int receiver = 0;  // robot id or faults::kWorld
  std::uint64_t incarnation = 0, seq = 0;
  std::vector<LinkSample> links;
};

// erc-fault's live faults as a whole (erc/fault_control); the highest revision counts.
struct FaultControlSample {
  std::uint32_t revision = 0;
  std::string change;  // what this revision changed
  std::vector<LiveFault> active;
  std::vector<faults::Partition> partitions;  // the live ones, as erc-fault set them
};

// One participant's refused samples as a whole (erc/rejected, or the monitor's own): what its
// checks dropped before use, by sender and reason (common/sample_check.h).
inline constexpr int kThisMonitor = -2;  // the receiver of the monitor's own refusals
struct RefusedCount {
  std::string sender;
  std::string reason;
  std::uint64_t count = 0;
};
struct RefusedSample {
  int receiver = 0;  // robot id, faults::kWorld, or kThisMonitor
  std::uint64_t incarnation = 0, seq = 0;
  std::vector<RefusedCount> counts;
};

struct Snapshot {
  double wall_s = 0.0;
  std::optional<StatusSample> status;
  std::int64_t step = 0;           // newest step seen
  double sim_time_s = 0.0;
  int robots_alive = 0, robots_expected = 0;
  // The world's when a world status is known; else from the newest complete step of states.
  double order_polarization = 0.0, order_pairwise = 0.0;
  double order_polarization_run = 0.0, order_pairwise_run = 0.0;  // mean over the run
  long steps_complete = 0;         // steps for which every live robot's state was seen
  double min_robot_distance_m = 0.0;      // the world's, else from the newest complete step
  double run_min_robot_distance_m = 0.0;  // over the run: the world's ground truth when known
  double min_obstacle_clearance_m = 0.0, run_min_obstacle_clearance_m = 0.0;  // world's
  int collisions = 0;
  double formation_error_m = 0.0;  // mean |(p_i - c) - kappa (d_i - d_c)| over live robots
  std::map<Mode, int> modes;
  double kappa_min = 0.0, kappa_mean = 0.0;
  std::vector<RobotView> robots;   // by id
  std::vector<double> order_history;  // polarization, oldest first
  std::vector<Event> events;          // oldest first
  // Network faults: whether the run has any (scheduled, or live ones seen), those open now.
  bool has_faults = false;
  std::vector<std::string> faults_active;
  std::vector<LinkView> links;        // by (to, from); the world's end is faults::kWorld
  // Samples refused by every receiver heard from (each incarnation's newest report), in all,
  // by reason, and the senders refused, in the order first seen.
  std::uint64_t refused = 0;
  std::map<std::string, std::uint64_t> refused_by_reason;
  std::vector<std::string> refused_senders;
};

class MonitorModel {
 public:
  explicit MonitorModel(MonitorConfig config);

  // `now_s`: the monitor's monotonic clock.
  void on_state(const StateSample& s, double now_s);
  void on_status(const StatusSample& s, double now_s);
  void on_links(const LinkReportSample& r, double now_s);
  void on_fault_control(const FaultControlSample& c, double now_s);
  void on_refused(const RefusedSample& r, double now_s);
  // Ages robots out (events for lost ones); call before a snapshot.
  void tick(double now_s);
  Snapshot snapshot(double now_s) const;
  bool ended() const { return status_ && status_->phase == Phase::kEnded; }
  bool has_data() const { return !robots_.empty() || status_.has_value(); }

 private:
  struct Robot {
    RobotView view;
    std::uint64_t incarnation = 0;
    std::uint64_t first_seq = 0, last_seq = 0, received = 0;
    double last_wall_s = 0.0;
    std::deque<double> arrivals;  // wall times in the last 2 s
    bool seen = false;
  };
  void event(double now_s, std::string text);
  void event_at(double now_s, double sim_s, std::string text);
  void complete_steps(double now_s);
  // Logs the fault events the world's sim time has reached.
  void log_fault_events(double now_s);

  // The two newest reports of one receiver (same reporter incarnation), counts by sender.
  struct Links {
    std::uint64_t incarnation = 0, seq = 0;
    std::map<int, LinkSample> newest;
    std::map<int, faults::LinkCounts> previous;
  };

  MonitorConfig config_;
  std::map<int, Robot> robots_;
  std::optional<StatusSample> status_;
  std::size_t collisions_seen_ = 0;
  // Per step, the velocities and positions seen, until every live robot has reported.
  std::map<std::int64_t, std::map<int, std::pair<Vec3, Vec3>>> pending_;
  std::int64_t newest_step_ = 0;
  std::int64_t last_complete_step_ = -1;
  double polarization_sum_ = 0.0, pairwise_sum_ = 0.0;
  long steps_complete_ = 0;
  double last_polarization_ = 0.0, last_pairwise_ = 0.0, last_min_distance_ = 0.0;
  double run_min_distance_ = 0.0;
  std::deque<std::pair<double, double>> history_;  // (wall s, polarization)
  std::deque<Event> events_;
  std::uint64_t events_logged_ = 0;
  std::size_t fault_events_logged_ = 0;
  std::map<int, Links> links_;  // by receiver
  std::map<std::pair<int, std::uint64_t>, RefusedSample> refused_;  // by (receiver, incarnation)
  std::vector<std::string> refused_senders_;
  std::optional<std::uint32_t> live_revision_;
  std::vector<LiveFault> live_faults_;
  std::vector<faults::Partition> live_partitions_;
};

// One JSON object (one line) with the documented fields; "events" holds those numbered above
// `events_after` (0: all the snapshot has).
std::string to_json_line(const Snapshot& s, std::uint64_t events_after = 0);
// CSV: one row per robot per snapshot.
std::string csv_header();
std::string to_csv_rows(const Snapshot& s);

}  // namespace erc::monitor
