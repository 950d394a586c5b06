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
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "agent/controller_params.h"
#include "common/dds/dds_node.h"
#include "common/os/paths.h"
#include "common/dds/rejected_reports.h"
#include "common/fault_model.h"
#include "common/hosts.h"
#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/process_faults.h"
#include "common/scenario.h"
#include "common/dds/wire.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tools/monitor/dashboard.h"
#include "tools/monitor/monitor_model.h"
#include "tools/monitor/network_view.h"
#include "tools/monitor/replay.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

erc::monitor::Phase to_monitor(erc::dds::WorldPhase p) {
  switch (p) {
    case erc::dds::WorldPhase::kWaiting: return erc::monitor::Phase::kWaiting;
    case erc::dds::WorldPhase::kRunning: return erc::monitor::Phase::kRunning;
    case erc::dds::WorldPhase::kEnded: return erc::monitor::Phase::kEnded;
    case erc::dds::WorldPhase::kUnknown: break;
  }
  return erc::monitor::Phase::kUnknown;
}

erc::monitor::StateSample to_monitor(const erc::dds::StateMessage& m) {
  return {m.robot_id, m.header.incarnation, m.header.seq, m.header.step,
          m.body.position, m.body.velocity, m.mode, m.kappa, m.leader};
}

erc::monitor::StatusSample to_monitor(erc::dds::StatusMessage m) {
  return {std::move(m.scenario), m.realtime, m.header.step, m.sim_time_s, m.step_s,
          to_monitor(m.phase), m.outcome, m.robots_expected, m.robots_alive,
          m.min_robot_distance_m, m.min_obstacle_clearance_m, m.run_min_robot_distance_m,
          m.run_min_obstacle_clearance_m, m.order_polarization, m.order_pairwise,
          m.run_order_polarization, m.run_order_pairwise, std::move(m.collisions), std::move(m.lost_robots)};
}

erc::monitor::LinkReportSample to_monitor(const erc::dds::LinkReportMessage& m) {
  erc::monitor::LinkReportSample r{m.receiver, m.header.incarnation, m.header.seq, {}};
  for (const erc::dds::LinkEntry& e : m.links) r.links.push_back({e.from, e.counts, e.age_s});
  return r;
}

// `robots`: the scenario's robots, against which the live faults are read (without a scenario:
// every id a swarm's participants can have).
erc::monitor::FaultControlSample to_monitor(const erc::dds::FaultControlMessage& m, const erc::Scenario& robots) {
  erc::monitor::FaultControlSample c{m.revision, m.change, {}, {}};
  for (const erc::dds::LiveFaultLine& f : m.active) c.active.push_back({f.what, f.at_s, f.until_s});
  try {
    c.partitions = erc::read_faults_yaml(robots, m.network_yaml, "live faults").network.partitions;
  } catch (const std::exception& e) {
    spdlog::warn("{}", e.what());
  }
  return c;
}

erc::monitor::RefusedSample to_monitor(const erc::dds::RejectedReportMessage& m) {
  erc::monitor::RefusedSample r{m.receiver, m.header.incarnation, m.header.seq, {}};
  for (const erc::dds::RejectedCountEntry& e : m.counts) r.counts.push_back({e.sender, erc::checks::reason_name(e.reason), e.count});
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

  std::optional<erc::checks::Reason> state(const erc::dds::StateMessage& m, const erc::checks::Sender& from) const {
    if (envelope) {
      if (auto r = erc::checks::check_state(*envelope, m.robot_id, m.header.step, m.body.position, m.body.velocity,
                                            m.kappa, m.leader)) {
        return r;
      }
    } else if (!erc::dds::finite(m.body) || !std::isfinite(m.kappa)) {
      return erc::checks::Reason::kNonFinite;
    }
    if (!any_sender && !from.is_robot(m.robot_id)) return erc::checks::Reason::kWrongSender;
    return std::nullopt;
  }
  std::optional<erc::checks::Reason> status(const erc::dds::StatusMessage& m, const erc::checks::Sender& from) const {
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

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{
      "erc-monitor: attaches read-only to a running swarm and shows, live, what the paper plots\n"
      "after the fact: order, distances against 2r and r, modes, kappa, each robot's health.\n"
      "Keys: q quit, p pause (a replay too), m map on/off, l link matrix on/off, ? help.\n"
      "--replay DIR plays a recorded run (erc-sim / erc-launch --record DIR) the same way, no DDS.\n"
      "Exit code: 0 normal end (q, end of run with --json, snapshot printed with --once),\n"
      "1 no swarm seen within --timeout (with --once or --json), 2 bad input."};
  std::string scenario_path, csv_path, replay_dir, profiles = erc::default_dds_profiles();
  int domain = 0;
  bool json = false, once = false;
  double interval_s = -1.0, timeout_s = 10.0, exit_after_end_s = -1.0, lost_after_s = 1.0;
  double stale_after_s = 0.25, speed = 1.0;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("--domain", domain, "DDS domain id of the swarm")->check(CLI::Range(0, 231));
  CLI::Option* scenario_option =
      app.add_option("--scenario", scenario_path, "the swarm's scenario: map, expected robots, task offsets, faults");
  app.add_option("--dds-profiles", profiles, "Fast DDS XML profiles file")->check(CLI::ExistingFile);
  std::string hosts_file, host_name;
  app.add_option("--hosts", hosts_file, "hosts file of a swarm on several hosts (with --host)")->check(CLI::ExistingFile);
  app.add_option("--host", host_name, "the host of the hosts file this program runs on");
  std::string discovery = "simple";
  app.add_option("--discovery", discovery, erc::ids::kDiscoveryHelp)->check(CLI::IsMember(erc::ids::kDiscoveryNames));
  app.add_flag("--json", json, "print one JSON object per interval to stdout, no dashboard; ends with the run");
  app.add_option("--interval", interval_s, "seconds between refreshes / JSON lines (default 0.1 dashboard, 1.0 JSON)")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--csv", csv_path, "also record what the monitor saw, one row per robot per interval");
  erc::Overrides overrides;
  CLI::Option* set_option =
      app.add_option("--set", overrides, "with --scenario: override a scenario key as the swarm was started with; repeatable")
          ->needs(scenario_option);
  CLI::Option* once_option =
      app.add_flag("--once", once, "print one JSON snapshot as soon as the swarm is seen, and exit");
  app.add_option("--timeout", timeout_s, "--once / --json: give up (exit 1) if no swarm is seen this long")
      ->check(CLI::PositiveNumber);
  app.add_option("--exit-after-end", exit_after_end_s, "dashboard: leave this many seconds after the run ends");
  app.add_option("--lost-after", lost_after_s, "a robot silent this long is shown as lost")->check(CLI::PositiveNumber);
  std::string secure_dir;
  app.add_option("--secure", secure_dir, "join a secure swarm with the certificates in this directory (deploy/security/make-certs.sh); the same as --set run.security=DIR; needs --scenario")
      ->needs(scenario_option);
  bool accept_any_sender = false;
  app.add_flag("--accept-any-sender", accept_any_sender,
               "take states and status from any participant, not only from the one they speak for (for load tests "
               "with erc-fake-swarm); the numbers are still checked");
  app.add_option("--stale-after", stale_after_s, "a robot silent this long (not yet lost) is shown as stale (default 0.25)")
      ->check(CLI::PositiveNumber);
  CLI::Option* replay_option =
      app.add_option("--replay", replay_dir, "play this recorded run directory instead of attaching over DDS")
          ->excludes(scenario_option)
          ->excludes(set_option)
          ->excludes(once_option);
  app.add_option("--speed", speed, "--replay: this many times the recorded speed (default 1)")
      ->check(CLI::Range(1e-3, 1e6))
      ->needs(replay_option);
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-monitor", log_level);
  if (interval_s < 0) interval_s = (json || once) ? 1.0 : 0.1;
  const bool dashboard = !json && !once;
  if (dashboard && (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))) {
    spdlog::error("the dashboard needs a terminal; use --json or --once");
    return 2;
  }

  erc::monitor::MonitorConfig config;
  config.lost_after_s = lost_after_s;
  config.stale_after_s = stale_after_s;
  std::optional<erc::Scenario> scenario;
  erc::Scenario robots;
  std::optional<erc::monitor::Recording> recording;
  std::unique_ptr<erc::monitor::Dashboard> ui;
  std::ofstream csv;
  try {
    if (!replay_dir.empty()) {
      recording = erc::monitor::read_recording(replay_dir);
      scenario = recording->scenario;
      configure(config, *scenario);
      config.fault_events = recording->fault_events;  // scheduled and live, as the run had them
    } else if (!scenario_path.empty()) {
      if (!secure_dir.empty()) overrides.push_back("run.security=" + secure_dir);
      scenario = erc::load_scenario(scenario_path, overrides,
                                    erc::agent::scenario_sources(erc::data_path("presets.yaml")));
      configure(config, *scenario);
      // Live runs carry out the scenario's network faults, and realtime ones its process faults.
      config.fault_events = erc::faults::FaultModel(scenario->faults.network).schedule();
      if (scenario->run.clock == erc::ClockMode::kRealtime) {
        for (const erc::faults::FaultEvent& e : erc::process_fault_events(scenario->faults.processes)) {
          config.fault_events.push_back(e);
        }
        std::stable_sort(config.fault_events.begin(), config.fault_events.end(),
                         [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
      }
    }
    // The robots live faults name are checked against (without a scenario: any id).
    if (scenario) {
      robots = *scenario;
    } else {
      for (int id = 0; id < 256; ++id) robots.robots.push_back(erc::RobotSpec{id});
    }
    erc::tool_place_on(hosts_file, host_name, erc::ids::tool_slots().front());  // the file and host, checked now
    if (!csv_path.empty()) {
      csv.open(csv_path, std::ios::trunc);
      if (!csv) throw std::runtime_error(csv_path + ": cannot write");
      csv << erc::monitor::csv_header();
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto epoch = Clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(Clock::now() - epoch).count(); };
  std::mutex mutex;
  erc::monitor::MonitorModel model(config);
  MonitorChecks checks;
  checks.any_sender = accept_any_sender;
  if (scenario && !recording) checks.envelope = erc::checks::Envelope::of(*scenario);
  int rc = 0;
  // Live: the monitor's clock, the DDS readers feed the model. Replay: the model's clock is the
  // recording's (simulated s), so ages, rates and staleness read as they did in the run; the
  // steps due by the replay position are fed at their own times.
  double replay_position_s = recording ? recording->steps.front().t_s : 0.0, model_now_s = replay_position_s;
  std::size_t replay_next = 0;
  auto replay_last = Clock::now();
  auto advance = [&] {
    if (!recording) {
      model_now_s = now_s();
      return;
    }
    const auto wall = Clock::now();
    if (!(ui && ui->paused())) replay_position_s += std::chrono::duration<double>(wall - replay_last).count() * speed;
    replay_last = wall;
    for (; replay_next < recording->steps.size() && recording->steps[replay_next].t_s <= replay_position_s; ++replay_next) {
      const erc::monitor::ReplayStep& step = recording->steps[replay_next];
      // The world's status first, so that events of the step carry its sim time.
      model.tick(step.t_s);
      model.on_status(step.status, step.t_s);
      for (const erc::monitor::StateSample& st : step.states) model.on_state(st, step.t_s);
      for (const erc::monitor::LinkReportSample& r : step.link_reports) model.on_links(r, step.t_s);
      model_now_s = step.t_s;
    }
  };
  std::uint64_t events_printed = 0;
  auto print_json = [&](const erc::monitor::Snapshot& snap) {
    std::cout << erc::monitor::to_json_line(snap, events_printed) << std::endl;
    if (!snap.events.empty()) events_printed = snap.events.back().number;
  };
  try {
    std::unique_ptr<erc::dds::Participant> participant;
    std::unique_ptr<erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType>> states;
    std::unique_ptr<erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>> status;
    std::unique_ptr<erc::dds::Reader<erc::msg::LinkReport, erc::msg::LinkReportPubSubType>> links;
    std::unique_ptr<erc::dds::Reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType>> fault_control;
    std::unique_ptr<erc::dds::Reader<erc::msg::RejectedReport, erc::msg::RejectedReportPubSubType>> refused;
    if (!recording) {
      // A secure swarm's monitor authenticates as "monitor", whose permissions only read.
      const std::optional<erc::security::Files> secure =
          scenario ? erc::security::join_swarm(*scenario, erc::security::kMonitorMember) : std::nullopt;
      participant = std::make_unique<erc::dds::Participant>(domain, profiles, "erc-monitor",
          erc::with_discovery(erc::tool_place_on(hosts_file, host_name, erc::dds::free_tool_slot(domain)),
                              erc::ids::parse_discovery(discovery), hosts_file, domain),
          "erc_loopback", nullptr, erc::security::secure_or_null(secure));
      states = std::make_unique<erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType>>(
          *participant, erc::dds::kStateTopic, "monitor_reader",
          [&](const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo& info) {
            const erc::dds::StateMessage state = erc::dds::from_wire(m);
            const erc::checks::Sender from = erc::dds::sender_of(info);
            if (!checks.pass(checks.state(state, from), from)) return;
            const erc::monitor::StateSample s = to_monitor(state);
            std::lock_guard<std::mutex> lock(mutex);
            model.on_state(s, now_s());
          },
          participant->any_partition_subscriber());  // every robot's, in whatever partition
      status = std::make_unique<erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>>(
          *participant, erc::dds::kWorldStatusTopic, "monitor_reader",
          [&](const erc::msg::WorldStatus& m, const erc::dds::fdds::SampleInfo& info) {
            erc::dds::StatusMessage status_message = erc::dds::from_wire(m);
            const erc::checks::Sender from = erc::dds::sender_of(info);
            if (!checks.pass(checks.status(status_message, from), from)) return;
            const erc::monitor::StatusSample s = to_monitor(std::move(status_message));
            std::lock_guard<std::mutex> lock(mutex);
            model.on_status(s, now_s());
          });
      // Link reports and fault control are few and cumulative: reliable, and a late monitor
      // gets the newest ones (the profile the world reads erc/links with).
      links = std::make_unique<erc::dds::Reader<erc::msg::LinkReport, erc::msg::LinkReportPubSubType>>(
          *participant, erc::dds::kLinksTopic, "lockstep_reader",
          [&](const erc::msg::LinkReport& m, const erc::dds::fdds::SampleInfo& info) {
            const erc::dds::LinkReportMessage report = erc::dds::from_wire(m);
            const erc::checks::Sender from = erc::dds::sender_of(info);
            if (!checks.pass(checks.report(report.receiver, from), from)) return;
            const erc::monitor::LinkReportSample r = to_monitor(report);
            std::lock_guard<std::mutex> lock(mutex);
            model.on_links(r, now_s());
          });
      fault_control = std::make_unique<erc::dds::Reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType>>(
          *participant, erc::dds::kFaultControlTopic, "lockstep_reader",
          [&](const erc::msg::FaultControl& m, const erc::dds::fdds::SampleInfo& info) {
            const erc::checks::Sender from = erc::dds::sender_of(info);
            if (!checks.pass(checks.fault_control(from), from)) return;
            const erc::monitor::FaultControlSample c = to_monitor(erc::dds::from_wire(m), robots);
            std::lock_guard<std::mutex> lock(mutex);
            model.on_fault_control(c, now_s());
          });
      refused = std::make_unique<erc::dds::Reader<erc::msg::RejectedReport, erc::msg::RejectedReportPubSubType>>(
          *participant, erc::dds::kRejectedTopic, "lockstep_reader",
          [&](const erc::msg::RejectedReport& m, const erc::dds::fdds::SampleInfo& info) {
            const erc::dds::RejectedReportMessage report = erc::dds::from_wire(m);
            const erc::checks::Sender from = erc::dds::sender_of(info);
            if (!checks.pass(checks.report(report.receiver, from), from)) return;
            const erc::monitor::RefusedSample r = to_monitor(report);
            std::lock_guard<std::mutex> lock(mutex);
            model.on_refused(r, now_s());
          });
    }

    if (dashboard) {
      // The dashboard owns the terminal: lines logged meanwhile are written once it closes.
      erc::log::hold();
      char source[64] = "";
      if (recording) std::snprintf(source, sizeof source, "REPLAY x%g", speed);
      ui = std::make_unique<erc::monitor::Dashboard>(scenario ? &*scenario : nullptr, source);
    }
    std::optional<double> ended_at, first_seen;
    auto next = Clock::now();
    while (!g_stop) {
      erc::monitor::Snapshot snap;
      bool seen = false, ended = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        advance();
        if (checks.refused.changed_since_last_look()) {
          erc::monitor::RefusedSample own{erc::monitor::kThisMonitor, 0, ++checks.reports, {}};
          for (const erc::checks::Rejections::Row& row : checks.refused.rows()) {
            own.counts.push_back({row.sender, erc::checks::reason_name(row.reason), row.count});
          }
          model.on_refused(own, model_now_s);
        }
        model.tick(model_now_s);
        snap = model.snapshot(model_now_s);
        seen = model.has_data();
        ended = model.ended();
      }
      if (seen && !first_seen) first_seen = now_s();
      if (ended && !ended_at) ended_at = now_s();
      if (ui) {
        if (!ui->draw(snap)) break;  // q
        if (ended_at && exit_after_end_s >= 0 && now_s() - *ended_at >= exit_after_end_s) break;
      } else if (once) {
        // Let a first round of states come in after the first sample.
        if (first_seen && now_s() - *first_seen >= std::min(1.0, interval_s)) {
          print_json(snap);
          if (csv) csv << erc::monitor::to_csv_rows(snap);
          break;
        }
      } else if (seen) {
        print_json(snap);
        if (csv) csv << erc::monitor::to_csv_rows(snap);
        if (ended) break;
      }
      if (ui && seen && csv) csv << erc::monitor::to_csv_rows(snap);
      if (!ui && !seen && now_s() > timeout_s) {
        spdlog::error("no swarm seen on domain {} within {} s", domain, timeout_s);
        rc = 1;
        break;
      }
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ui ? std::min(interval_s, 0.1) : interval_s));
      if (ui) {
        ui->wait_key_until(next);
      } else {
        std::this_thread::sleep_until(next);
      }
    }
    ui.reset();
    erc::log::release();
  } catch (const std::exception& e) {
    ui.reset();
    erc::log::release();
    spdlog::error("{}", e.what());
    return 2;
  }
  return rc;
}

// Past the participants' end, without Fast DDS's 100 ms at static teardown (dds_node.h).
int main(int argc, char** argv) { erc::dds::exit_process(run(argc, argv)); }
