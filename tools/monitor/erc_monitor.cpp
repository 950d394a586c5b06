// erc-monitor: attaches read-only to a running swarm over DDS and shows its order and safety
// live, as a terminal dashboard, or as JSON lines / CSV for scripts; or plays a recorded run
// the same way (--replay, no DDS).
#include <CLI/CLI.hpp>
#include <ncurses.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>

#include "agent/controller_params.h"
#include "common/dds/dds_node.h"
#include "common/dds/rejected_reports.h"
#include "common/fault_model.h"
#include "common/fault_timeline.h"
#include "common/hosts.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "common/os/paths.h"
#include "common/scenario.h"
#include "common/wire/wire.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "common/wire/cdr_bytes.h"
#include "tools/monitor/dashboard.h"
#include "tools/monitor/foxglove_view.h"
#include "tools/monitor/monitor_model.h"
#include "tools/monitor/network_view.h"
#include "tools/monitor/replay.h"
#include "tools/monitor/session.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

erc::monitor::Phase to_monitor(erc::wire::WorldPhase p) {
  switch (p) {
    case erc::wire::WorldPhase::kWaiting: return erc::monitor::Phase::kWaiting;
    case erc::wire::WorldPhase::kRunning: return erc::monitor::Phase::kRunning;
    case erc::wire::WorldPhase::kEnded: return erc::monitor::Phase::kEnded;
    case erc::wire::WorldPhase::kUnknown: break;
  }
  return erc::monitor::Phase::kUnknown;
}

erc::monitor::StateSample to_monitor(const erc::wire::StateMessage& m) {
  return {m.robot_id, m.header.incarnation, m.header.seq, m.header.step,
          m.body.position, m.body.velocity, m.mode, m.kappa, m.leader};
}

erc::monitor::StatusSample to_monitor(erc::wire::StatusMessage m) {
  return {std::move(m.scenario), m.realtime, m.header.step, m.sim_time_s, m.step_s,
          to_monitor(m.phase), m.outcome, m.robots_expected, m.robots_alive,
          m.min_robot_distance_m, m.min_obstacle_clearance_m, m.run_min_robot_distance_m,
          m.run_min_obstacle_clearance_m, m.order_polarization, m.order_pairwise,
          m.run_order_polarization, m.run_order_pairwise, std::move(m.collisions), std::move(m.lost_robots)};
}

erc::monitor::LinkReportSample to_monitor(const erc::wire::LinkReportMessage& m) {
  erc::monitor::LinkReportSample r{m.receiver, m.header.incarnation, m.header.seq, {}};
  for (const erc::wire::LinkEntry& e : m.entries) r.links.push_back({e.from, e.counts, e.age_s});
  return r;
}

// `robots`: the scenario's robots, against which the live faults are read (without a scenario:
// every id a swarm's participants can have).
erc::monitor::FaultControlSample to_monitor(const erc::wire::FaultControlMessage& m, const erc::Scenario& robots) {
  erc::monitor::FaultControlSample c{m.revision, m.change, {}, {}};
  for (const erc::wire::LiveFaultLine& f : m.active) c.active.push_back({f.what, f.at_s, f.until_s});
  try {
    c.partitions = erc::read_faults_yaml(robots, m.network_yaml, "live faults").network.partitions;
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
  return c;
}

erc::monitor::RefusedSample to_monitor(const erc::wire::RejectedReportMessage& m) {
  erc::monitor::RefusedSample r{m.receiver, m.header.incarnation, m.header.seq, {}};
  for (const erc::wire::RejectedCountEntry& e : m.entries) r.counts.push_back({e.sender, erc::checks::reason_name(e.reason), e.count});
  return r;
}

// The monitor's checks of what it reads (common/sample_check.h): with a scenario all of them,
// without one the numbers and the senders; --accept-any-sender leaves the senders out (for
// erc-fake-swarm, which speaks for every robot and the world from one participant).
struct MonitorChecks {
  std::optional<erc::checks::Envelope> envelope;
  bool any_sender = false;
  erc::checks::Rejections refused;
  std::uint64_t reports = 0;  // of the refused counts to the model

  std::optional<erc::checks::Reason> state(const erc::wire::StateMessage& m, const erc::checks::Sender& from) const {
    if (envelope) {
      if (auto r = erc::checks::check_state(*envelope, m.robot_id, m.header.step, m.odometry_step, m.body.position, m.body.velocity,
                                            m.kappa, m.leader)) {
        return r;
      }
    } else if (!erc::wire::finite(m.body) || !std::isfinite(m.kappa)) {
      return erc::checks::Reason::kNonFinite;
    }
    if (!any_sender && !from.is_robot(m.robot_id)) return erc::checks::Reason::kWrongSender;
    return std::nullopt;
  }
  std::optional<erc::checks::Reason> status(const erc::wire::StatusMessage& m, const erc::checks::Sender& from) const {
    if (envelope) {
      if (auto r = erc::checks::check_status(*envelope, m.header.step)) return r;
    }
    if (!any_sender && !from.is_world()) return erc::checks::Reason::kWrongSender;
    return std::nullopt;
  }
  // A report (erc/links, erc/rejected) comes from the participant it is about.
  std::optional<erc::checks::Reason> report(int receiver, const erc::checks::Sender& from) const {
    if (envelope && receiver != erc::faults::kWorld && !envelope->has_robot(receiver)) return erc::checks::Reason::kUnknownRobot;
    const bool own = receiver == erc::faults::kWorld ? from.is_world() : from.is_robot(receiver);
    if (!any_sender && !own) return erc::checks::Reason::kWrongSender;
    return std::nullopt;
  }
  // Live faults come from erc-fault (a tool) or the world, which repeats them for late joiners.
  std::optional<erc::checks::Reason> fault_control(const erc::checks::Sender& from) const {
    const bool tool = from.identity && from.identity->role == erc::ids::Role::kTool;
    if (!any_sender && !tool && !from.is_world()) return erc::checks::Reason::kWrongSender;
    return std::nullopt;
  }
  // Counts a refusal; whether the sample may pass.
  bool pass(std::optional<erc::checks::Reason> reason, const erc::checks::Sender& from) {
    if (reason) refused.count(from, *reason);
    return !reason;
  }
  // The monitor's own refusals as a report for the model, when they changed since the last one.
  std::optional<erc::monitor::RefusedSample> own_report() {
    if (!refused.changed_since_last_look()) return std::nullopt;
    erc::monitor::RefusedSample own{erc::monitor::kThisMonitor, 0, ++reports, {}};
    for (const erc::checks::Rejections::Row& row : refused.rows()) {
      own.counts.push_back({row.sender, erc::checks::reason_name(row.reason), row.count});
    }
    return own;
  }
};

// What the scenario tells the monitor: the robots to expect, the formation, the fault windows.
void configure(erc::monitor::MonitorConfig& config, const erc::Scenario& scenario) {
  config.radius_m = scenario.radius_m;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    config.expected_ids.push_back(scenario.robots[i].id);
    config.task_offsets[scenario.robots[i].id] = scenario.task.offsets[i];
  }
  config.fault_windows = erc::monitor::fault_windows(scenario.faults.network);
  config.partitions = scenario.faults.network.partitions;
}

// erc-monitor's command line.
struct MonitorOptions {
  erc::cli::SwarmFlags swarm;
  std::string csv_path, replay_dir, foxglove;
  bool json = false, once = false, accept_any_sender = false;
  double interval_s = -1.0, timeout_s = 10.0, exit_after_end_s = -1.0, lost_after_s = 1.0;
  double stale_after_s = 0.25, speed = 1.0;
  erc::log::Level log_level = erc::log::Level::info;

  // Without a terminal, --foxglove alone serves the live view and shows nothing else.
  bool serve_only = false;

  bool dashboard() const { return !json && !once && !serve_only; }
};

void declare(CLI::App& app, MonitorOptions& o) {
  const erc::cli::SwarmOptions joined = erc::cli::add_swarm_options(
      app, o.swarm,
      erc::cli::kScenario | erc::cli::kSet | erc::cli::kSecure | erc::cli::kHosts | erc::cli::kHost | erc::cli::kDiscovery);
  app.add_flag("--json", o.json, "print one JSON object per interval to stdout, no dashboard; ends with the run");
  app.add_option("--interval", o.interval_s, "seconds between refreshes / JSON lines (default 0.1 dashboard, 1.0 JSON)")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--csv", o.csv_path, "also record what the monitor saw, one row per robot per interval");
  CLI::Option* once_option =
      app.add_flag("--once", o.once, "print one JSON snapshot as soon as the swarm is seen, and exit");
  app.add_option("--timeout", o.timeout_s, "--once / --json: give up (exit 1) if no swarm is seen this long")
      ->check(CLI::PositiveNumber);
  app.add_option("--exit-after-end", o.exit_after_end_s, "dashboard: leave this many seconds after the run ends");
  app.add_option("--lost-after", o.lost_after_s, "a robot silent this long is shown as lost")->check(CLI::PositiveNumber);
  app.add_flag("--accept-any-sender", o.accept_any_sender,
               "take states and status from any participant, not only from the one they speak for (for load tests "
               "with erc-fake-swarm); the numbers are still checked");
  app.add_option("--stale-after", o.stale_after_s, "a robot silent this long (not yet lost) is shown as stale (default 0.25)")
      ->check(CLI::PositiveNumber);
  CLI::Option* replay_option =
      app.add_option("--replay", o.replay_dir, "play this recorded run directory instead of attaching over DDS")
          ->excludes(joined.scenario)
          ->excludes(joined.set)
          ->excludes(once_option);
  app.add_option("--speed", o.speed, "--replay: this many times the recorded speed (default 1)")
      ->check(CLI::Range(1e-3, 1e6))
      ->needs(replay_option);
  app.add_option("--foxglove", o.foxglove,
                 "serve the live view to Foxglove on [ADDR:]PORT (WebSocket, 127.0.0.1 unless ADDR is given), "
                 "alongside the dashboard or --json; without a terminal, alone")
      ->excludes(replay_option)
      ->excludes(once_option);
  erc::cli::add_log_level_option(app, o.log_level);
}

// What the monitor reads before it looks at anything.
struct Inputs {
  erc::monitor::MonitorConfig config;
  std::optional<erc::Scenario> scenario;
  erc::Scenario robots;  // the robots live faults are checked against
  std::optional<erc::monitor::Recording> recording;
  std::ofstream csv;
  std::optional<erc::foxglove::ServerOptions> foxglove;
};

// The recording or the scenario, the fault events to log, the robots, the hosts file, the CSV
// file; false (said why) on bad input.
bool prepare(const MonitorOptions& options, Inputs& inputs) {
  const erc::cli::SwarmFlags& swarm = options.swarm;
  const std::string& replay_dir = options.replay_dir;
  const std::string& csv_path = options.csv_path;
  erc::monitor::MonitorConfig& config = inputs.config;
  std::optional<erc::Scenario>& scenario = inputs.scenario;
  erc::Scenario& robots = inputs.robots;
  std::optional<erc::monitor::Recording>& recording = inputs.recording;
  std::ofstream& csv = inputs.csv;
  config.lost_after_s = options.lost_after_s;
  config.stale_after_s = options.stale_after_s;
  try {
    if (!replay_dir.empty()) {
      recording = erc::monitor::read_recording(replay_dir);
      scenario = recording->scenario;
      configure(config, *scenario);
      config.fault_events = recording->fault_events;  // scheduled and live, as the run had them
    } else if (!swarm.scenario.empty()) {
      scenario = erc::load_scenario(swarm.scenario, swarm.scenario_overrides(),
                                    erc::agent::scenario_sources(erc::data_path("presets.yaml")));
      configure(config, *scenario);
      // Live runs carry out the scenario's network faults, and realtime ones its process faults.
      erc::FaultTimelineParts timeline;
      timeline.processes = scenario->run.clock == erc::ClockMode::kRealtime;
      config.fault_events = erc::fault_timeline(scenario->faults, timeline);
    }
    // The robots live faults name are checked against (without a scenario: any id).
    if (scenario) {
      robots = *scenario;
    } else {
      for (int id = 0; id < 256; ++id) robots.robots.push_back(erc::RobotSpec{id});
    }
    erc::tool_place_on(swarm.hosts_file, swarm.host, erc::ids::tool_slots().front());  // the file and host, checked now
    if (!options.foxglove.empty()) {
      inputs.foxglove = erc::foxglove::parse_address(options.foxglove);
      inputs.foxglove->name = "erc-monitor";
    }
    if (!csv_path.empty()) {
      csv.open(csv_path, std::ios::trunc);
      if (!csv) throw std::runtime_error(csv_path + ": cannot write");
      csv << erc::monitor::csv_header();
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return false;
  }
  return true;
}

// A live swarm's samples, checked and fed to the model as they come (on DDS's threads, under
// `mutex`, at `now_s` of the monitor's clock).
class LiveFeed {
 public:
  // `view`: the live view for Foxglove, or none; it gets every sample that passed the checks.
  LiveFeed(const MonitorOptions& o, const Inputs& in, erc::monitor::MonitorModel& model, std::mutex& mutex,
           MonitorChecks& checks, std::function<double()> now_s, erc::monitor::FoxgloveView* view)
      : model_(model), mutex_(mutex), checks_(checks), robots_(in.robots), now_s_(std::move(now_s)), view_(view) {
    const erc::cli::SwarmFlags& swarm = o.swarm;
    // A secure swarm's monitor authenticates as "monitor", whose permissions only read.
    const std::optional<erc::security::Files> secure =
        in.scenario ? erc::security::join_swarm(*in.scenario, erc::security::kMonitorMember) : std::nullopt;
    participant_ = std::make_unique<erc::dds::Participant>(swarm.domain, swarm.dds_profiles, "erc-monitor",
        erc::with_discovery(erc::tool_place_on(swarm.hosts_file, swarm.host, erc::dds::free_tool_slot(swarm.domain)),
                            swarm.discovery_mode(), swarm.hosts_file, swarm.domain),
        "erc_loopback", nullptr, erc::security::secure_or_null(secure));
    states_ = reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType>(
        erc::dds::kStateTopic, "monitor_reader",
        [this](const erc::wire::StateMessage& m, const erc::checks::Sender& from) { return checks_.state(m, from); },
        [](erc::wire::StateMessage m) { return to_monitor(m); },
        [this](const erc::monitor::StateSample& m, double t) { model_.on_state(m, t); },
        participant_->any_partition_subscriber(),  // every robot's, in whatever partition
        [this](const erc::msg::RobotState& w, const erc::wire::StateMessage& m) { view_->on_state(m, erc::wire::cdr_bytes(w)); });
    status_ = reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>(
        erc::dds::kWorldStatusTopic, "monitor_reader",
        [this](const erc::wire::StatusMessage& m, const erc::checks::Sender& from) { return checks_.status(m, from); },
        [](erc::wire::StatusMessage m) { return to_monitor(std::move(m)); },
        [this](const erc::monitor::StatusSample& m, double t) { model_.on_status(m, t); }, nullptr,
        [this](const erc::msg::WorldStatus& w, const erc::wire::StatusMessage& m) { view_->on_status(m, erc::wire::cdr_bytes(w)); });
    // Link reports and fault control are few and cumulative: reliable, and a late monitor
    // gets the newest ones (the profile the world reads erc/links with).
    links_ = reader<erc::msg::LinkReport, erc::msg::LinkReportPubSubType>(
        erc::wire::kLinksTopic, "lockstep_reader",
        [this](const erc::wire::LinkReportMessage& m, const erc::checks::Sender& from) { return checks_.report(m.receiver, from); },
        [](erc::wire::LinkReportMessage m) { return to_monitor(m); },
        [this](const erc::monitor::LinkReportSample& m, double t) { model_.on_links(m, t); }, nullptr,
        [this](const erc::msg::LinkReport& w, const erc::wire::LinkReportMessage& m) { view_->on_links(m, erc::wire::cdr_bytes(w)); });
    fault_control_ = reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType>(
        erc::wire::kFaultControlTopic, "lockstep_reader",
        [this](const erc::wire::FaultControlMessage&, const erc::checks::Sender& from) { return checks_.fault_control(from); },
        [this](erc::wire::FaultControlMessage m) { return to_monitor(m, robots_); },
        [this](const erc::monitor::FaultControlSample& m, double t) { model_.on_fault_control(m, t); });
    refused_ = reader<erc::msg::RejectedReport, erc::msg::RejectedReportPubSubType>(
        erc::wire::kRejectedTopic, "lockstep_reader",
        [this](const erc::wire::RejectedReportMessage& m, const erc::checks::Sender& from) { return checks_.report(m.receiver, from); },
        [](erc::wire::RejectedReportMessage m) { return to_monitor(m); },
        [this](const erc::monitor::RefusedSample& m, double t) { model_.on_refused(m, t); });
  }

 private:
  // A reader of `topic` whose samples pass `check` (the sample and its sender) before they are
  // converted for the model and `feed` gives them to it, under the lock; with a live view, `tap`
  // hands it each of them too, as received and as read.
  struct NoTap {};
  template <class Wire, class PubSub, class Check, class Convert, class Feed, class Tap = NoTap>
  std::unique_ptr<erc::dds::Reader<Wire, PubSub>> reader(const std::string& topic, const char* profile, Check check,
                                                         Convert convert, Feed feed,
                                                         erc::dds::fdds::Subscriber* subscriber = nullptr, Tap tap = {}) {
    return std::make_unique<erc::dds::Reader<Wire, PubSub>>(
        *participant_, topic, profile,
        [this, check, convert, feed, tap](const Wire& m, const erc::dds::fdds::SampleInfo& info) {
          auto message = erc::wire::from_wire(m);
          const erc::checks::Sender from = erc::dds::sender_of(info);
          if (!checks_.pass(check(message, from), from)) return;
          if constexpr (!std::is_same_v<Tap, NoTap>) {
            if (view_) tap(m, message);
          }
          const auto sample = convert(std::move(message));
          std::lock_guard<std::mutex> lock(mutex_);
          feed(sample, now_s_());
        },
        subscriber);
  }

  erc::monitor::MonitorModel& model_;
  std::mutex& mutex_;
  MonitorChecks& checks_;
  const erc::Scenario& robots_;
  const std::function<double()> now_s_;
  erc::monitor::FoxgloveView* view_;
  std::unique_ptr<erc::dds::Participant> participant_;
  std::unique_ptr<erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType>> states_;
  std::unique_ptr<erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>> status_;
  std::unique_ptr<erc::dds::Reader<erc::msg::LinkReport, erc::msg::LinkReportPubSubType>> links_;
  std::unique_ptr<erc::dds::Reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType>> fault_control_;
  std::unique_ptr<erc::dds::Reader<erc::msg::RejectedReport, erc::msg::RejectedReportPubSubType>> refused_;
};

// Shows, prints and records what the monitor sees until it leaves (Session); the exit code.
int watch(const MonitorOptions& o, Inputs& in) {
  const auto epoch = Clock::now();
  const std::function<double()> now_s = [epoch] { return std::chrono::duration<double>(Clock::now() - epoch).count(); };
  std::mutex mutex;
  erc::monitor::MonitorModel model(in.config);
  MonitorChecks checks;
  checks.any_sender = o.accept_any_sender;
  if (in.scenario && !in.recording) checks.envelope = erc::checks::Envelope::of(*in.scenario);
  // Live: the monitor's clock, the DDS readers feed the model. Replay: the recording's clock
  // and steps (ReplayCursor).
  std::optional<erc::monitor::ReplayCursor> replay;
  if (in.recording) replay.emplace(*in.recording, o.speed);
  auto replay_last = Clock::now();
  std::unique_ptr<erc::monitor::Dashboard> ui;
  try {
    std::unique_ptr<erc::monitor::FoxgloveView> view;
    if (in.foxglove) {
      view = std::make_unique<erc::monitor::FoxgloveView>(*in.foxglove, in.scenario ? &*in.scenario : nullptr);
      spdlog::info("foxglove: serving the live view on ws://{}:{}", in.foxglove->address, view->port());
    }
    std::unique_ptr<LiveFeed> live;
    if (!replay) live = std::make_unique<LiveFeed>(o, in, model, mutex, checks, now_s, view.get());
    if (o.dashboard()) {
      // The dashboard owns the terminal: lines logged meanwhile are written once it closes.
      erc::log::hold();
      char source[64] = "";
      if (replay) std::snprintf(source, sizeof source, "REPLAY x%g", o.speed);
      ui = std::make_unique<erc::monitor::Dashboard>(in.scenario ? &*in.scenario : nullptr, source);
    }
    erc::monitor::Session session({o.dashboard() || o.serve_only ? erc::monitor::Output::kDashboard
                                   : o.once                      ? erc::monitor::Output::kOnce
                                                                 : erc::monitor::Output::kJson,
                                   o.interval_s, o.timeout_s, o.exit_after_end_s});
    std::uint64_t events_printed = 0;
    int rc = 0;
    auto next = Clock::now();
    while (!g_stop) {
      erc::monitor::Snapshot snap;
      bool seen = false, ended = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        double model_now_s = now_s();
        if (replay) {
          const auto wall = Clock::now();
          model_now_s = replay->advance(std::chrono::duration<double>(wall - replay_last).count(), ui && ui->paused(), model);
          replay_last = wall;
        }
        if (const auto own = checks.own_report()) model.on_refused(*own, model_now_s);
        model.tick(model_now_s);
        snap = model.snapshot(model_now_s);
        seen = model.has_data();
        ended = model.ended();
      }
      if (ui && !ui->draw(snap)) break;  // q
      const erc::monitor::Session::Refresh refresh = session.refresh(now_s(), seen, ended);
      if (refresh.print_json) {
        std::cout << erc::monitor::to_json_line(snap, events_printed) << std::endl;
        if (!snap.events.empty()) events_printed = snap.events.back().number;
      }
      if (refresh.write_csv && in.csv) in.csv << erc::monitor::to_csv_rows(snap);
      if (refresh.no_swarm) {
        spdlog::error("no swarm seen on domain {} within {} s", o.swarm.domain, o.timeout_s);
        rc = 1;
      }
      if (refresh.leave) break;
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(session.period_s()));
      if (ui) {
        ui->wait_key_until(next);
      } else {
        std::this_thread::sleep_until(next);
      }
    }
    ui.reset();
    erc::log::release();
    live.reset();  // no sample reaches the view from here on
    if (view) {
      const erc::foxglove::ServerStats st = view->stats();
      spdlog::info("foxglove: {} clients connected, {} messages sent, {} dropped for slow clients", st.connected, st.sent, st.dropped);
    }
    return rc;
  } catch (const std::exception& e) {
    ui.reset();
    erc::log::release();
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{
      "erc-monitor: attaches read-only to a running swarm and shows, live, what the paper plots\n"
      "after the fact: order, distances against 2r and r, modes, kappa, each robot's health.\n"
      "Keys: q quit, p pause (a replay too), m map on/off, l link matrix on/off, ? help.\n"
      "--replay DIR plays a recorded run (erc-sim / erc-launch --record DIR) the same way, no DDS.\n"
      "Exit code: 0 normal end (q, end of run with --json, snapshot printed with --once),\n"
      "1 no swarm seen within --timeout (with --once or --json), 2 bad input."};
  MonitorOptions options;
  declare(app, options);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-monitor", options.log_level)) return *rc;
  if (options.interval_s < 0) options.interval_s = (options.json || options.once) ? 1.0 : 0.1;
  const bool terminal = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
  if (!options.foxglove.empty() && !terminal && !options.json && !options.once) options.serve_only = true;
  if (options.dashboard() && !terminal) {
    spdlog::error("the dashboard needs a terminal; use --json or --once");
    return 2;
  }
  Inputs inputs;
  if (!prepare(options, inputs)) return 2;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return watch(options, inputs);
}

// Past the participants' end, without Fast DDS's 100 ms at static teardown (dds_node.h).
int main(int argc, char** argv) { erc::dds::exit_process(run(argc, argv)); }
