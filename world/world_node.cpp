#include "world/world_node.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/live_faults.h"
#include "common/dds/rejected_reports.h"
#include "common/hosts.h"
#include "common/process_faults.h"
#include "common/os/process_signals.h"
#include "common/dds/wire.h"
#include "common/fault_timeline.h"
#include "common/lockstep.h"
#include "common/wake_condition.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "world/command_inbox.h"
#include "world/realtime_cadence.h"
#include "world/run_reports.h"
#include "world/status_news.h"
#include "world/world.h"

namespace erc::world {
namespace {

using Clock = std::chrono::steady_clock;
using msg::Command;
using msg::CommandPubSubType;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class WorldNode {
 public:
  WorldNode(const Scenario& scenario, const WorldNodeOptions& options)
      : scenario_(scenario),
        options_(options),
        world_(scenario),
        incarnation_(dds::new_incarnation()),
        sensors_stamper_(incarnation_),
        status_stamper_(incarnation_),
        // Realtime: also without planned faults, so that erc-fault can set them on the running swarm.
        link_faults_(dds::wants_fault_transport(scenario)
                         ? std::make_shared<dds::LinkFaults>(
                               scenario.faults.network, faults::kWorld, dds::endpoint_by_identity(scenario),
                               [this] { return sim_time_s_.load(); }, scenario.run.time_scale)
                         : nullptr),
        secure_(security::join_swarm(scenario, security::kWorldMember)),
        participant_(options.domain_id, options.profiles_file, "erc-world", with_discovery(swarm_place(scenario, options.hosts_file, std::nullopt), options.discovery,
                                                  options.hosts_file, options.domain_id), "erc_loopback",
                     link_faults_, security::secure_or_null(secure_)),
        status_(participant_, dds::kWorldStatusTopic, "control_writer"),
        events_(participant_, dds::kWorldEventsTopic, "control_writer") {
    for (int i = 0; i < world_.robot_count(); ++i) {
      const int id = scenario.robots[i].id;
      sensors_.push_back(std::make_unique<SensorsWriter>(
          participant_, dds::robot_topic(dds::kSensorsTopic, id), writer_profile()));
    }
  }

  RunSummary run(const std::atomic<bool>& stop) {
    const auto wall_start = options_.launched;
    std::optional<RunRecorder> recorder;
    if (!options_.record_dir.empty()) {
      recorder.emplace(options_.record_dir, to_yaml(scenario_));
      recorder->add(world_.rows(), world_.step_metrics());
    }
    try {
      if (scenario_.run.clock == ClockMode::kLockstep) {
        run_lockstep(stop, recorder);
      } else {
        run_realtime(stop, recorder);
      }
    } catch (const RecordError&) {
      // The recording cannot go on (a full disk): the run ends for everyone, then the error.
      announce_end();
      throw;
    }
    RunSummary summary = world_.summary();
    summary.wall_time_s = seconds_since(wall_start);
    summary.startup_wall_s = std::chrono::duration<double>(started_ - wall_start).count();
    publish_status(dds::WorldPhase::kEnded);
    const bool live = live_faults_ && live_faults_->changed();
    if (!scenario_.faults.network.empty() || live) summary.links = collect_links();
    FaultTimelineParts timeline;
    timeline.processes = scenario_.run.clock == ClockMode::kRealtime;  // where agents carry out process faults
    timeline.ended_s = world_.time_s();
    if (timeline.processes) {
      std::lock_guard<std::mutex> lock(mutex_);
      timeline.observed = node_events_;
    }
    summary.faults = fault_timeline(scenario_.faults, timeline);
    summary.rejected = collect_rejected();
    rejected_.final_report(world_.step());
    if (recorder) recorder->finish(summary);
    if (!options_.summary_path.empty()) write_file_atomically(options_.summary_path, to_json(summary));
    announce_end();
    return summary;
  }

 private:
  // The run has ended: said until every reliable reader (the agents, tools) has it, and twice
  // more for best-effort monitors, before the participant goes away. (A fixed 3 x 70 ms was a
  // seventh of a lockstep paper run's launch to exit.) The repeats only when the status has
  // readers at all (the agents read the events): without a monitor they were 40 ms of a 0.7 s
  // lockstep run.
  void announce_end() {
    publish_status(dds::WorldPhase::kEnded);
    events_.wait_for_acknowledgments(1.0);
    status_.wait_for_acknowledgments(1.0);
    if (status_.matched() == 0) return;
    for (int i = 0; i < 2; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      publish_status(dds::WorldPhase::kEnded);
    }
  }

  const std::string& writer_profile() const {
    static const std::string lockstep = "lockstep_writer", realtime = "realtime_writer";
    return scenario_.run.clock == ClockMode::kLockstep ? lockstep : realtime;
  }
  const std::string& reader_profile() const {
    static const std::string lockstep = "lockstep_reader", realtime = "realtime_reader";
    return scenario_.run.clock == ClockMode::kLockstep ? lockstep : realtime;
  }

  // erc-fault's changes are fault events at the world's time when erc-fault acted (the step of
  // the last world status it had, stamped on the change), not when the change arrived: a heal is
  // announced after its nftables rules are gone, and the healed robots may be heard first. A
  // kill meant for the world is carried out (the agents then find the world lost).
  void on_live_faults(const dds::LiveFaultChange& c) {
    const double now = sim_time_s_.load();
    const double stamped = static_cast<double>(c.message.header.step) * scenario_.step_s;
    const double t = c.message.header.step >= 0 && stamped < now ? stamped : now;
    spdlog::info("live faults, revision {} at t = {:.2f} s: {}", c.revision, t, c.change);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      node_events_.push_back({t, "live: " + c.change});
    }
    // erc-fault leaves once its change is delivered: the world keeps the live faults published
    // for later erc-fault calls and for agents that start after the change (a restart).
    if (live_echo_) {
      dds::FaultControlMessage echo = c.message;
      echo.header = echo_stamper_.next(std::llround(t / scenario_.step_s));
      msg::FaultControl m = dds::to_wire(echo);
      live_echo_->write(m);
    }
    for (const dds::LiveProcessCommand& command : c.mine) kill_self("erc-fault", command.action);
  }
  void kill_self(const char* source, ProcessAction action) {
    if (action != ProcessAction::kKill) return;  // only a kill is meant for the world
    spdlog::warn("{}: kill of the world at t = {:.2f} s", source, sim_time_s_.load());
    spdlog::default_logger()->flush();
    carry_out_on_self(ProcessAction::kKill, 0.0, {});
  }

  // An agent's report (erc/links, erc/rejected) comes from the robot it is about; what fails is
  // counted, and false is returned.
  bool report_passes(int receiver, std::int64_t step, const checks::Sender& sender, const char* what) {
    std::optional<checks::Reason> refused =
        envelope_.has_robot(receiver) ? checks::check_status(envelope_, step) : checks::Reason::kUnknownRobot;
    if (!refused && !sender.is_robot(receiver)) refused = checks::Reason::kWrongSender;
    if (refused) rejected_.refuse(sender, *refused, what);
    return !refused;
  }

  void on_links(const msg::LinkReport& wire, const checks::Sender& sender) {
    const dds::LinkReportMessage r = dds::from_wire(wire);
    if (!report_passes(r.receiver, r.header.step, sender, "link report")) return;
    LinkReport report{r.receiver, r.header.incarnation, r.header.step, r.final, {}};
    for (const dds::LinkEntry& e : r.links) report.links.emplace_back(e.from, e.counts);
    std::lock_guard<std::mutex> lock(mutex_);
    reports_.add(std::move(report));
    changed_.notify();
  }

  void on_rejected(const msg::RejectedReport& wire, const checks::Sender& sender) {
    const dds::RejectedReportMessage r = dds::from_wire(wire);
    if (r.receiver == faults::kWorld && sender.is_world()) return;  // its own, on the same topic
    if (!report_passes(r.receiver, r.header.step, sender, "report of refused samples")) return;
    RejectedReport report{r.receiver, r.header.incarnation, r.final, {}};
    for (const dds::RejectedCountEntry& e : r.counts) report.counts.push_back({e.sender, e.reason, e.count});
    std::lock_guard<std::mutex> lock(mutex_);
    reports_.add(std::move(report));
    changed_.notify();
  }

  // What every participant refused: the world's own counts and each agent incarnation's last
  // report. An agent that has refused anything sends a final report when it sees the run end;
  // the world waits a second for those.
  std::vector<RejectedSummary> collect_rejected() {
    const std::vector<checks::Rejections::Row> own = rejected_.counts().rows();
    const std::vector<int> lost = world_.lost_robots();
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::seconds(1), [&] { return reports_.rejections_final(lost); })) {
      spdlog::warn("not every agent's final report of refused samples came within 1 s: the summary's counts are short");
    }
    return reports_.rejected(own);
  }

  // Every link's counts: the agents' reports and the world's own incoming links. Waits a little
  // for the agents' final reports, which they send when they see the run end.
  std::vector<LinkSummary> collect_links() {
    const std::vector<int> lost = world_.lost_robots();
    RunReports reports = [&] {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!changed_.wait_for(lock, std::chrono::seconds(2), [&] { return reports_.links_final(lost); })) {
        spdlog::warn("not every agent's final link report came within 2 s: the summary's link counts are short");
      }
      return reports_;
    }();
    return reports.links(link_faults_ ? link_faults_->counts() : std::map<std::pair<int, int>, faults::LinkCounts>{});
  }

  // A command is checked before the world keeps it (common/sample_check.h): its content, its
  // sender (robot k's command from robot k's participant), a step whose sensors are out, then
  // against the robot's newest command. What fails is dropped and counted.
  void on_command(const Command& wire, const checks::Sender& sender) {
    const dds::CommandMessage c = dds::from_wire(wire);
    std::optional<checks::Reason> refused =
        checks::check_command(envelope_, c.robot_id, c.header.step, c.acceleration, c.kappa, c.leader);
    if (!refused && !sender.is_robot(c.robot_id)) refused = checks::Reason::kWrongSender;
    if (!refused && c.header.step > sensors_step_.load()) refused = checks::Reason::kFutureStep;
    if (!refused) {
      std::lock_guard<std::mutex> lock(mutex_);
      const CommandInbox::Taken taken = inbox_.take(
          {c.robot_id, c.header.step, c.header.incarnation, c.header.seq, ControlInput{c.acceleration, c.mode, c.kappa, c.leader}},
          Clock::now());
      refused = taken.refused;
      if (taken.new_agent) {
        const double t = sim_time_s_.load();
        spdlog::info("robot {} has a new agent at t = {:.2f} s (incarnation {:016x})", c.robot_id, t, c.header.incarnation);
        node_events_.push_back({t, "robot " + std::to_string(c.robot_id) + " has a new agent (a new incarnation)"});
      }
      if (!refused) changed_.notify();
    }
    if (refused) {
      rejected_.refuse(sender, *refused, "command");
      return;
    }
    if (scenario_.run.clock == ClockMode::kLockstep) step_from_listener();
  }

  void publish_sensors() {
    const std::int64_t step = world_.step();
    sensors_step_.store(step);  // before the sensors go out: an agent may answer at once
    {
      std::lock_guard<std::mutex> lock(mutex_);
      listener_steps_.sensors_out = Clock::now();  // a step's commands are awaited from here
    }
    for (int i = 0; i < world_.robot_count(); ++i) {
      const int id = scenario_.robots[i].id;
      SensorScan sensed = world_.scan(i);
      dds::SensorsMessage m{id, sensors_stamper_.next(step), world_.body(i), {}, {}, world_.scan_range_m(),
                            std::move(sensed.obstacle_points), std::move(sensed.robot_points)};
      // With a communication range the robot learns whose states reach it (the radio) and who is
      // about to come into range (for its subscriptions), else nothing.
      if (scenario_.comm_range_m > 0.0) {
        m.in_range = world_.heard_by(i);
        for (int near : world_.robots_within(i, scenario_.comm_range_m + scenario_.comm_margin_m)) {
          if (!std::binary_search(m.in_range.begin(), m.in_range.end(), near)) m.nearby.push_back(near);
        }
      }
      msg::Sensors wire = dds::to_wire(m);
      sensors_[i]->write(wire);
    }
  }

  void publish_status(dds::WorldPhase phase) {
    dds::StatusMessage s;
    s.header = status_stamper_.next(world_.step());
    s.scenario = scenario_.name;
    s.realtime = scenario_.run.clock != ClockMode::kLockstep;
    s.sim_time_s = world_.time_s();
    s.step_s = scenario_.step_s;
    s.phase = phase;
    s.outcome = world_.outcome();
    s.robots_expected = world_.robot_count();
    s.lost_robots = world_.lost_robots();
    s.robots_alive = world_.robot_count() - static_cast<int>(s.lost_robots.size());
    s.min_robot_distance_m = world_.min_robot_distance_m();
    s.min_obstacle_clearance_m = world_.min_obstacle_clearance_m();
    s.run_min_robot_distance_m = world_.run_min_robot_distance_m();
    s.run_min_obstacle_clearance_m = world_.run_min_obstacle_clearance_m();
    s.order_polarization = world_.step_metrics().order_polarization;
    s.order_pairwise = world_.step_metrics().order_pairwise;
    s.run_order_polarization = world_.run_order_polarization();
    s.run_order_pairwise = world_.run_order_pairwise();
    s.collisions = world_.collisions();
    msg::WorldStatus m = dds::to_wire(s);
    status_.write(m);
    if (news_.is_news(s.phase, s.outcome, s.lost_robots)) {
      events_.write(m);
      news_.told(s.phase, s.outcome, s.lost_robots);
    }
  }
  void maybe_publish_status() {
    if (news_.running_status_due(Clock::now(), world_.collisions().size(), dds::WorldPhase::kRunning, world_.outcome(),
                                 world_.lost_robots())) {
      publish_status(dds::WorldPhase::kRunning);
    }
  }

  // On a terminal one line redrawn twice a second; in a log a line every 5 s.

  void progress(bool final = false) {
    rejected_.maybe_report(world_.step());
    if (options_.quiet) return;
    static const bool tty = isatty(STDERR_FILENO) != 0;
    const auto now = Clock::now();
    if (!final && now - last_progress_ < (tty ? std::chrono::milliseconds(500) : std::chrono::seconds(5))) return;
    last_progress_ = now;
    std::fprintf(stderr, "%serc-world: step %ld/%d  t=%.2f s  min robot distance %.3f m  clearance %.3f m%s",
                 tty ? "\r" : "", static_cast<long>(world_.step()), scenario_.steps_limit(),
                 world_.time_s(), world_.min_robot_distance_m(), world_.min_obstacle_clearance_m(),
                 tty && !final ? "  " : "\n");
  }

  // For a failed start: which agents' endpoints this world has matched (discovery) at all.
  void report_matches() {
    std::string per_robot;
    for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
      per_robot += " " + std::to_string(scenario_.robots[i].id) + ":" + std::to_string(sensors_[i]->matched());
    }
    spdlog::error("start-up failed; matched command writers {}, sensor readers per robot:{}",
                  commands_.matched(), per_robot);
  }

  // Agents that never sent their first command: the start failed.
  // The reason names every missing robot (a fixed buffer once cut "(start-up)" off a long list,
  // and scripts look for it); start-up time is then the time waited.
  void end_startup(const std::vector<int>& missing) {
    started_ = Clock::now();
    char tail[96];
    std::snprintf(tail, sizeof tail, " sent no command for step %ld within %.1f s (start-up)",
                  static_cast<long>(world_.step()), scenario_.run.startup_timeout_s);
    world_.finish(Outcome::kAgentLost, (missing.size() > 1 ? "robots " : "robot ") + yaml::join(missing) + tail, missing);
  }

  // Loss and return as this node sees them: lost when nothing came for run.agent_timeout_s of
  // wall time, back with the first command received after that (a restarted agent's: its step
  // is the world's current one, never below the old agent's last, so on_command takes it). The
  // agents learn of either from the status at once, before the next step's sensors.
  void set_lost(int index, bool lost) {
    const int id = scenario_.robots[index].id;
    world_.set_lost(index, lost);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.set_lost(index, lost, Clock::now());
    }
    if (lost) {
      spdlog::info("robot {} lost at t={:.2f} s: no command for {:.1f} s; it stays braked in place", id,
                   world_.time_s(), scenario_.run.agent_timeout_s);
    } else {
      spdlog::info("robot {} rejoined at t={:.2f} s", id, world_.time_s());
    }
    publish_status(dds::WorldPhase::kRunning);
  }

  // Lockstep: the sensors of step k out, every robot's command for k in, integrate, and on. From
  // the second step on, unpaced and with no robot lost, the command listener that brings a
  // step's last command integrates and sends the next sensors itself (step_from_listener), so a
  // step does not wait for this thread to wake; this thread keeps the time (a robot whose
  // command does not come is lost) and does everything else: the start, losses and returns,
  // pacing, the end.
  void run_lockstep(const std::atomic<bool>& stop, std::optional<RunRecorder>& recorder) {
    std::vector<ControlInput> commands(world_.robot_count());
    // Before the start goes out, so that observers find every participant meanwhile.
    const auto delay_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(scenario_.run.start_delay_s));
    while (Clock::now() < delay_end && !stop) {
      publish_status(dds::WorldPhase::kWaiting);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      listener_steps_.stop = &stop;
      listener_steps_.recorder = &recorder;
    }
    publish_sensors();
    maybe_publish_status();
    while (world_.outcome() == Outcome::kRunning) {
      std::vector<int> missing;       // indices of robots not lost without this step's command
      std::vector<int> back;          // indices of lost robots heard again
      std::int64_t step = 0;
      bool startup = false;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        auto all_in = [&] {
          missing = inbox_.missing(step);
          return missing.empty();
        };
        // Woken when the last command is in and no listener takes the step, or when a listener's
        // step ended the run; every 100 ms it looks at the stop flag and at the listeners' steps
        // (being told of each would cost the wake-up a listener's step saves).
        const auto listener_ended = [&] { return listener_steps_.error || listener_steps_.ended; };
        const auto done = [&] { return stop || listener_ended() || (all_in() && !listener_may_step()); };
        while (true) {
          wait_for_no_listener_step(lock);
          const std::uint64_t driven = listener_steps_.driven;
          step = world_.step();
          startup = step == 0;
          const double timeout_s = startup ? scenario_.run.startup_timeout_s : scenario_.run.agent_timeout_s;
          const Clock::time_point deadline = listener_steps_.sensors_out +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
          while (!done() && listener_steps_.driven == driven && !(Clock::now() >= deadline && !listener_steps_.driving)) {
            const Clock::time_point slice_end = std::min<Clock::time_point>(deadline, Clock::now() + std::chrono::milliseconds(100));
            changed_.wait_until(lock, slice_end, done);
          }
          if (listener_steps_.driving || listener_steps_.driven != driven) continue;  // a listener took the step
          listener_steps_.open = false;  // this thread takes it (no listener is in a step now)
          break;
        }
        if (listener_steps_.error) std::rethrow_exception(listener_steps_.error);
        if (listener_steps_.ended) break;  // a listener's step ended the run
        all_in();  // `missing`, at last
        commands = inbox_.lockstep_commands(step);
        back = inbox_.back();
      }
      if (stop) {
        world_.finish(Outcome::kInterrupted, "stopped by a signal");
        break;
      }
      if (startup && !missing.empty()) {
        report_matches();
        std::vector<int> ids;
        for (int i : missing) ids.push_back(scenario_.robots[i].id);
        end_startup(ids);
        break;
      }
      // From the next step on the world waits for a robot that is back again.
      for (int i : back) set_lost(i, false);
      for (int i : missing) set_lost(i, true);
      if (world_.outcome() != Outcome::kRunning) break;  // every robot lost
      if (startup) {
        started_ = Clock::now();
      } else if (scenario_.run.lockstep_pace > 0) {
        // Paced for watching: the trajectory is the same, only slower.
        std::this_thread::sleep_until(started_ + std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(world_.time_s() / scenario_.run.lockstep_pace)));
      }
      if (!integrate_and_publish(commands, recorder)) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        listener_steps_.open = scenario_.run.lockstep_pace <= 0.0;  // paced steps wait in this thread
      }
      // Commands that came while the listeners could not step: their step, now.
      step_from_listener();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    listener_steps_.open = false;
    wait_for_no_listener_step(lock);
    lock.unlock();
    progress(true);
  }
  // One lockstep step with these commands, recorded, and the next step's sensors out while the run
  // goes on (which it returns).
  bool integrate_and_publish(const std::vector<ControlInput>& commands, std::optional<RunRecorder>& recorder) {
    world_.advance(commands);
    if (recorder) recorder->add(world_.rows(), world_.step_metrics());
    progress();
    if (world_.outcome() != Outcome::kRunning) return false;
    publish_sensors();
    maybe_publish_status();
    return true;
  }
  // Returns once no command listener is in a step (`lock` holds mutex_).
  void wait_for_no_listener_step(std::unique_lock<std::mutex>& lock) {
    while (listener_steps_.driving) changed_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !listener_steps_.driving; });
  }
  // Whether the command listener takes a step whose commands are all in: when this thread
  // allows it (after the start, unpaced) and no robot is lost (losses and returns are this
  // thread's). Under mutex_.
  bool listener_may_step() const {
    return listener_steps_.open && !(listener_steps_.stop && *listener_steps_.stop) && !inbox_.any_lost();
  }
  // After a command was kept: with every robot's command of the step in, the listener integrates
  // and sends the next step's sensors, as run_lockstep would. One listener at a time (the flag);
  // the world is this thread's alone meanwhile, since run_lockstep touches it only while no
  // listener steps.
  void step_from_listener() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (listener_steps_.driving) return;
    // Step after step while the commands are in: those that came meanwhile found it driving.
    while (listener_may_step()) {
      const std::int64_t step = world_.step();
      if (!inbox_.missing(step).empty()) return;
      const std::vector<ControlInput> commands = inbox_.lockstep_commands(step);  // each the step's own: 0 s old
      listener_steps_.driving = true;
      lock.unlock();
      std::exception_ptr error;
      try {
        integrate_and_publish(commands, *listener_steps_.recorder);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      listener_steps_.driving = false;
      ++listener_steps_.driven;
      listener_steps_.error = error;
      listener_steps_.ended = world_.outcome() != Outcome::kRunning;
      changed_.notify();
      if (error || listener_steps_.ended) return;
    }
  }

  void run_realtime(const std::atomic<bool>& stop, std::optional<RunRecorder>& recorder) {
    const auto period = std::chrono::duration<double>(scenario_.step_s / scenario_.run.time_scale);
    const auto start = Clock::now();
    // Start-up: publish the start until every agent has sent a command, or give up.
    std::vector<int> missing;
    while (!stop) {
      publish_sensors();
      publish_status(dds::WorldPhase::kWaiting);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        missing = inbox_.never_heard();
      }
      if (missing.empty() || seconds_since(start) > scenario_.run.startup_timeout_s) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!missing.empty() && !stop) {
      report_matches();
      end_startup(missing);
      return;
    }
    started_ = Clock::now();
    RealtimeCadence cadence(started_, std::chrono::duration_cast<Clock::duration>(period));
    while (world_.outcome() == Outcome::kRunning) {
      if (stop) {
        world_.finish(Outcome::kInterrupted, "stopped by a signal");
        break;
      }
      CommandInbox::Tick tick;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        tick = inbox_.realtime_tick(Clock::now());
      }
      commands_applied_ += tick.applied;
      commands_late_ += tick.late;
      for (int i : tick.back) set_lost(i, false);
      for (int i : tick.silent) set_lost(i, true);
      if (world_.outcome() != Outcome::kRunning) break;  // every robot lost
      world_.advance(tick.commands);
      for (const ProcessFault& f : faults_due(scenario_.faults.processes, faults::kWorld, sim_time_s_.load(), world_.time_s())) {
        kill_self("faults.processes", f.action);
      }
      sim_time_s_.store(world_.time_s());
      for (const StepRow& row : world_.rows()) robots_braked_ += row.braking ? 1 : 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        inbox_.set_world_step(world_.step());
      }
      if (recorder) recorder->add(world_.rows(), world_.step_metrics());
      publish_sensors();
      maybe_publish_status();
      progress();
      std::this_thread::sleep_until(cadence.next_due(Clock::now()));
    }
    progress(true);
    if (!options_.quiet || commands_late_ > 0 || robots_braked_ > 0 || cadence.stalls() > 0) {
      spdlog::info("realtime: {} of {} commands were not for the current step; {} robot steps braked; "
                   "the world stalled {} times (simulated time {:.3f} s of wall time behind)",
                   commands_late_, commands_applied_, robots_braked_, cadence.stalls(),
                   std::chrono::duration<double>(cadence.behind()).count());
    }
  }

  const Scenario& scenario_;
  WorldNodeOptions options_;
  World world_;
  std::uint64_t incarnation_;
  dds::HeaderStamper sensors_stamper_, status_stamper_;  // seq is per writer
  // Realtime with network faults: the model of the world's incoming links (commands), on the
  // run's simulated time.
  std::atomic<double> sim_time_s_{0.0};
  std::shared_ptr<dds::LinkFaults> link_faults_;
  std::optional<security::Files> secure_;  // a secure swarm's: the world's certificate
  dds::Participant participant_;
  using SensorsWriter = dds::Writer<msg::Sensors, msg::SensorsPubSubType>;
  std::vector<std::unique_ptr<SensorsWriter>> sensors_;  // by robot index
  dds::Writer<msg::WorldStatus, msg::WorldStatusPubSubType> status_;
  dds::Writer<msg::WorldStatus, msg::WorldStatusPubSubType> events_;  // for the agents
  StatusNews<dds::WorldPhase> news_;
  // Commands and reports as they arrive, on Fast DDS's threads; the run loop waits on changed_.
  std::mutex mutex_;
  WakeCondition changed_;
  CommandInbox inbox_{scenario_};                  // under mutex_
  RunReports reports_{scenario_.robot_ids()};      // under mutex_
  checks::Envelope envelope_ = checks::Envelope::of(scenario_);
  std::atomic<std::int64_t> sensors_step_{0};  // the newest step whose sensors went out
  dds::RejectedReporter rejected_{participant_, faults::kWorld, incarnation_};
  std::unique_ptr<dds::Reader<msg::LinkReport, msg::LinkReportPubSubType>> links_ =
      scenario_.faults.network.empty() && scenario_.run.clock == ClockMode::kLockstep
          ? nullptr
          : std::make_unique<dds::Reader<msg::LinkReport, msg::LinkReportPubSubType>>(
                participant_, dds::kLinksTopic, "lockstep_reader",
                [this](const msg::LinkReport& m, const dds::fdds::SampleInfo& i) { on_links(m, dds::sender_of(i)); });
  // Realtime: erc-fault's changes and agents that came back as new incarnations, at the world's
  // time (under mutex_).
  std::vector<faults::FaultEvent> node_events_;
  std::unique_ptr<dds::Writer<msg::FaultControl, msg::FaultControlPubSubType>> live_echo_ =
      scenario_.run.clock == ClockMode::kLockstep
          ? nullptr
          : std::make_unique<dds::Writer<msg::FaultControl, msg::FaultControlPubSubType>>(
                participant_, dds::kFaultControlTopic, "control_writer");
  dds::HeaderStamper echo_stamper_{incarnation_};
  std::unique_ptr<dds::LiveFaultReceiver> live_faults_ =
      scenario_.run.clock == ClockMode::kLockstep
          ? nullptr
          : std::make_unique<dds::LiveFaultReceiver>(participant_, scenario_, faults::kWorld, incarnation_, link_faults_, rejected_,
                                                     [this](const dds::LiveFaultChange& c) { on_live_faults(c); });
  // Lockstep steps taken by the command listener (run_lockstep, step_from_listener); under
  // mutex_.
  struct ListenerSteps {
    bool open = false;     // run_lockstep allows them now
    bool driving = false;  // a listener is in a step
    std::uint64_t driven = 0;
    bool ended = false;    // a listener's step ended the run
    std::exception_ptr error;  // what a listener's step threw (a recording that cannot go on)
    Clock::time_point sensors_out{};  // when the current step's sensors went out
    const std::atomic<bool>* stop = nullptr;
    std::optional<RunRecorder>* recorder = nullptr;
  } listener_steps_;
  Clock::time_point last_progress_{};
  Clock::time_point started_{};
  long commands_applied_ = 0, commands_late_ = 0, robots_braked_ = 0;  // realtime statistics
  // Readers last: their callbacks use everything above.
  dds::Reader<Command, CommandPubSubType> commands_{
      participant_, dds::kCommandTopic, reader_profile(),
      [this](const Command& c, const dds::fdds::SampleInfo& i) { on_command(c, dds::sender_of(i)); }};
  dds::Reader<msg::RejectedReport, msg::RejectedReportPubSubType> rejected_reader_{
      participant_, dds::kRejectedTopic, "lockstep_reader",
      [this](const msg::RejectedReport& m, const dds::fdds::SampleInfo& i) { on_rejected(m, dds::sender_of(i)); }};
};

}  // namespace

RunSummary run_world_node(const Scenario& scenario, const WorldNodeOptions& options,
                          const std::atomic<bool>& stop) {
  WorldNode node(scenario, options);
  return node.run(stop);
}

}  // namespace erc::world
