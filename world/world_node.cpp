#include "world/world_node.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/live_faults.h"
#include "common/dds/rejected_reports.h"
#include "common/wire/wire.h"
#include "common/fault_timeline.h"
#include "common/hosts.h"
#include "common/process_faults.h"
#include "common/recording/run_recording.h"
#include "common/wake_condition.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "world/command_inbox.h"
#include "world/command_links.h"
#include "world/lockstep_turns.h"
#include "world/progress_line.h"
#include "world/realtime_cadence.h"
#include "world/report_readers.h"
#include "world/world.h"
#include "world/world_live_faults.h"
#include "world/world_writers.h"

namespace erc::world {
namespace {

using Clock = std::chrono::steady_clock;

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
        writers_(participant_, scenario, incarnation_) {}

  RunSummary run(const std::atomic<bool>& stop) {
    const auto wall_start = options_.launched;
    std::optional<recording::RunRecording> recorder;
    // The report readers stop recording before the recording goes, also when the run throws.
    struct StopReportRecording {
      ReportReaders& readers;
      ~StopReportRecording() { readers.record_into(nullptr); }
    } stop_report_recording{reports_};
    if (!options_.record_dir.empty()) {
      recorder.emplace(options_.record_dir, scenario_);
      recorder->step(world_.rows(), world_.step_metrics());
    }
    try {
      if (lockstep()) {
        run_lockstep(stop, recorder);
      } else {
        run_realtime(stop, recorder);
      }
    } catch (const RecordError&) {
      // The recording cannot go on (a full disk): the run ends for everyone, then the error.
      writers_.announce_end(world_);
      throw;
    }
    RunSummary summary = world_.summary();
    summary.wall_time_s = seconds_since(wall_start);
    summary.startup_wall_s = std::chrono::duration<double>(started_ - wall_start).count();
    writers_.status(world_, wire::WorldPhase::kEnded, messages(recorder));
    const bool live = live_faults_ && live_faults_->changed();
    if (!scenario_.faults.network.empty() || live) {
      // The world's own incoming links: on real datagrams (realtime) or in simulated time. (The
      // transport's model has a lock of its own, taken here before any of the readers'.)
      summary.links = reports_.links(world_.lost_robots(), link_faults_ ? link_faults_->counts() : command_links_.model().counts());
    }
    FaultTimelineParts timeline;
    timeline.processes = !lockstep();  // where agents carry out process faults
    timeline.ended_s = world_.time_s();
    if (timeline.processes) timeline.observed = under_lock([&] { return node_events_; });
    summary.faults = fault_timeline(scenario_.faults, timeline);
    summary.rejected = reports_.rejected(world_.lost_robots());
    rejected_.final_report(world_.step());
    reports_.record_into(nullptr);  // the agents' final reports are in
    if (recorder) recorder->finish(summary);
    if (!options_.summary_path.empty()) write_file_atomically(options_.summary_path, to_json(summary));
    writers_.announce_end(world_);
    return summary;
  }

 private:
  bool lockstep() const { return scenario_.run.clock == ClockMode::kLockstep; }
  // What `f` returns, called with mutex_ held.
  template <class F>
  auto under_lock(F f) -> decltype(f()) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f();
  }

  // erc-fault's changes are fault events at the world's time when erc-fault acted
  // (live_change_time_s); one that kills the world is carried out after this.
  void on_live_faults(double t, const dds::LiveFaultChange& c) {
    under_lock([&] { node_events_.push_back({t, "live: " + c.change}); });
  }

  // A command is checked before the world keeps it (CommandInbox::take): its content, its sender
  // (robot k's command from robot k's participant), a step whose sensors are out, then against
  // the robot's newest command. What fails is dropped and counted.
  void on_command(const msg::Command& wire, const checks::Sender& sender) {
    const wire::CommandMessage c = wire::from_wire(wire);
    const CommandInbox::Command command{c.robot_id, c.header.step, c.header.incarnation, c.header.seq,
                                        ControlInput{c.acceleration, c.mode, c.kappa, c.leader}};
    const std::int64_t sensors_step = sensors_step_.load();
    CommandInbox::Taken taken;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      taken = inbox_.take(command, sender.is_robot(c.robot_id), sensors_step, Clock::now());
      if (taken.new_agent) {
        const double t = sim_time_s_.load();
        spdlog::info("robot {} has a new agent at t = {:.2f} s (incarnation {:016x})", c.robot_id, t, c.header.incarnation);
        node_events_.push_back({t, "robot " + std::to_string(c.robot_id) + " has a new agent (a new incarnation)"});
      }
      if (!taken.refused) {
        changed_.notify();
        // A realtime recording has each command the world kept, as it came, when it came. A
        // recording that failed is the run loop's to report (its next write throws too).
        try {
          if (recorded_commands_) recorded_commands_->command(c, sim_time_s_.load());
        } catch (const RecordError&) {
        }
      }
    }
    if (taken.refused) {
      rejected_.refuse(sender, *taken.refused, "command");
      return;
    }
    if (lockstep()) step_from_listener();
  }

  // What a step sent and applied, for its recording: written once the sensors are out, while the
  // agents decide (written before them, it sat on every step's critical path: docs/benchmarks.md).
  struct SentStep {
    std::vector<wire::SensorsMessage> sensors;
    std::optional<wire::StatusMessage> status;
  };
  void publish_sensors(SentStep* sent = nullptr) {
    sensors_step_.store(world_.step());  // before the sensors go out: an agent may answer at once
    under_lock([&] { turns_.sensors_out(Clock::now()); });  // a step's commands are awaited from here
    writers_.sensors(world_, sent ? &sent->sensors : nullptr);
  }
  // A running step's sensors and status out; what they were when `keep` (for the recording).
  SentStep publish_step(bool keep) {
    SentStep sent;
    publish_sensors(keep ? &sent : nullptr);
    writers_.running_status(world_, keep ? &sent.status : nullptr);
    return sent;
  }
  static void record(recording::RunRecording& recording, SentStep& sent) {
    for (wire::SensorsMessage& m : sent.sensors) recording.sensors(std::move(m));
    if (sent.status) recording.status(*sent.status);
  }
  static recording::RunRecording* messages(std::optional<recording::RunRecording>& recorder) {
    return recorder ? &*recorder : nullptr;
  }

  void progress(bool final = false) {
    rejected_.maybe_report(world_.step());
    if (options_.quiet) return;
    const std::string line = progress_.at(Clock::now(), world_, final);
    if (!line.empty()) std::fputs(line.c_str(), stderr);
  }

  // Agents that never sent their first command (ids): the start failed. The log says which
  // agents' endpoints this world has matched (discovery) at all; start-up time is then the time
  // waited.
  void end_startup(const std::vector<int>& missing) {
    spdlog::error("start-up failed; matched command writers {}, sensor readers per robot:{}",
                  commands_.matched(), writers_.sensor_matches());
    started_ = Clock::now();
    world_.fail_start(missing);
  }

  // Loss and return as this node sees them: lost when nothing came for run.agent_timeout_s of
  // wall time, back with the first command received after that (a restarted agent's: its step
  // is the world's current one, never below the old agent's last, so on_command takes it). The
  // agents learn of either from the status at once, before the next step's sensors.
  void set_lost(int index, bool lost) {
    const int id = scenario_.robots[index].id;
    world_.set_lost(index, lost);
    under_lock([&] { inbox_.set_lost(index, lost, Clock::now()); });
    if (lost) {
      spdlog::info("robot {} lost at t={:.2f} s: no command for {:.1f} s; it stays braked in place", id,
                   world_.time_s(), scenario_.run.agent_timeout_s);
    } else {
      spdlog::info("robot {} rejoined at t={:.2f} s", id, world_.time_s());
    }
    writers_.status(world_, wire::WorldPhase::kRunning);
  }

  // Lockstep: the sensors of step k out, every robot's command for k in, integrate, and on. From
  // the second step on, unpaced and with no robot lost, the command listener that brings a
  // step's last command integrates and sends the next sensors itself (step_from_listener), so a
  // step does not wait for this thread to wake; this thread keeps the time (a robot whose
  // command does not come is lost) and does everything else: the start, losses and returns,
  // pacing, the end. Who takes a step is decided in LockstepTurns.
  void run_lockstep(const std::atomic<bool>& stop, std::optional<recording::RunRecording>& recorder) {
    writers_.waiting(world_, scenario_.run.start_delay_s, stop);
    under_lock([&] {
      stop_ = &stop;
      recorder_ = &recorder;
    });
    SentStep start = publish_step(recorder.has_value());
    if (recorder) record(*recorder, start);
    while (world_.outcome() == Outcome::kRunning) {
      std::vector<int> missing;  // indices of robots not lost without this step's command
      std::vector<int> back;     // indices of lost robots heard again
      std::vector<ControlInput> commands;
      std::int64_t step = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const auto all_in = [&] {
          missing = inbox_.missing(step);
          return missing.empty();
        };
        // Woken when the last command is in and no listener takes the step, or when a listener's
        // step ended the run; every 100 ms it looks at the stop flag and at the listeners' steps
        // (being told of each would cost the wake-up a listener's step saves).
        const auto done = [&] { return stop || turns_.error() || turns_.ended() || (all_in() && !listener_may_step()); };
        while (true) {
          wait_for_no_listener_step(lock);
          const std::uint64_t taken = turns_.listener_steps();
          step = world_.step();
          const Clock::time_point deadline = turns_.deadline(step);
          while (!done() && turns_.listener_steps() == taken && !turns_.timed_out(Clock::now(), deadline)) {
            const Clock::time_point slice_end = std::min<Clock::time_point>(deadline, Clock::now() + std::chrono::milliseconds(100));
            changed_.wait_until(lock, slice_end, done);
          }
          if (turns_.listener_took(taken)) continue;
          turns_.close();  // this thread takes it (no listener is in a step now)
          break;
        }
        if (turns_.error()) std::rethrow_exception(turns_.error());
        if (turns_.ended()) break;  // a listener's step ended the run
        all_in();  // `missing`, at last
        commands = inbox_.lockstep_commands(step);
        back = inbox_.back();
      }
      if (stop) {
        world_.finish(Outcome::kInterrupted, "stopped by a signal");
        break;
      }
      if (step == 0 && !missing.empty()) {
        std::vector<int> ids;
        for (int i : missing) ids.push_back(scenario_.robots[i].id);
        end_startup(ids);
        break;
      }
      // From the next step on the world waits for a robot that is back again.
      for (int i : back) set_lost(i, false);
      for (int i : missing) set_lost(i, true);
      if (world_.outcome() != Outcome::kRunning) break;  // every robot lost
      if (step == 0) {
        started_ = Clock::now();
      } else if (scenario_.run.lockstep_pace > 0) {
        // Paced for watching: the trajectory is the same, only slower.
        std::this_thread::sleep_until(started_ + std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(world_.time_s() / scenario_.run.lockstep_pace)));
      }
      if (!integrate_and_publish(commands, recorder)) break;
      under_lock([&] { turns_.open(); });
      // Commands that came while the listeners could not step: their step, now.
      step_from_listener();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    turns_.close();
    wait_for_no_listener_step(lock);
    lock.unlock();
    progress(true);
  }
  // One lockstep step with these commands, recorded, and the next step's sensors out while the run
  // goes on (which it returns).
  bool integrate_and_publish(const std::vector<ControlInput>& commands, std::optional<recording::RunRecording>& recorder) {
    // Network faults on the robots' links to the world, in simulated time (lockstep only calls this).
    const std::vector<ControlInput> applied = command_links_.pass(world_.step(), commands);
    std::vector<wire::CommandMessage> arrived;  // what reached the world, for the recording
    if (recorder) {
      for (int i : command_links_.arrived()) arrived.push_back(command_message(scenario_, i, applied[i]));
    }
    const double arrived_at_s = world_.time_s();
    world_.advance(applied);
    progress();
    const bool running = world_.outcome() == Outcome::kRunning;
    SentStep sent = running ? publish_step(recorder.has_value()) : SentStep{};
    // The step into the recording once the next sensors are out (as the in-process runner orders
    // it: the commands, the step's rows, the next sensors and status).
    if (recorder) {
      for (const wire::CommandMessage& c : arrived) recorder->command(c, arrived_at_s);
      recorder->step(world_.rows(), world_.step_metrics());
      record(*recorder, sent);
    }
    return running;
  }
  // Returns once no command listener is in a step (`lock` holds mutex_).
  void wait_for_no_listener_step(std::unique_lock<std::mutex>& lock) {
    while (turns_.driving()) changed_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !turns_.driving(); });
  }
  // Under mutex_.
  bool listener_may_step() const { return turns_.listener_may_step(stop_ && *stop_, inbox_.any_lost()); }
  // After a command was kept: with every robot's command of the step in, the listener integrates
  // and sends the next step's sensors, as run_lockstep would. One listener at a time (the flag);
  // the world is this thread's alone meanwhile, since run_lockstep touches it only while no
  // listener steps.
  void step_from_listener() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (turns_.driving()) return;
    // Step after step while the commands are in: those that came meanwhile found it driving.
    while (listener_may_step()) {
      const std::int64_t step = world_.step();
      if (!inbox_.missing(step).empty()) return;
      const std::vector<ControlInput> commands = inbox_.lockstep_commands(step);  // each the step's own: 0 s old
      turns_.listener_starts();
      lock.unlock();
      std::exception_ptr error;
      try {
        integrate_and_publish(commands, *recorder_);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      turns_.listener_ends(error, world_.outcome() != Outcome::kRunning);
      changed_.notify();
      if (turns_.error() || turns_.ended()) return;
    }
  }

  void run_realtime(const std::atomic<bool>& stop, std::optional<recording::RunRecording>& recorder) {
    const auto start = Clock::now();
    // The commands the world keeps are recorded from the start-up on until the run ends, before
    // the recording is finished.
    under_lock([&] { recorded_commands_ = messages(recorder); });
    // And the agents' reports that reach it, up to their final ones after the end.
    reports_.record_into(messages(recorder), [this] { return sim_time_s_.load(); });
    struct StopRecording {
      WorldNode& node;
      ~StopRecording() { node.under_lock([&] { node.recorded_commands_ = nullptr; }); }
    } stop_recording{*this};
    // Start-up: publish the start until every agent has sent a command, or give up.
    std::vector<int> missing;
    bool first = true;
    while (!stop) {
      // The recording has the start's first sensors and status (step 0).
      SentStep sent;
      publish_sensors(first && recorder ? &sent : nullptr);
      if (recorder) record(*recorder, sent);
      writers_.status(world_, wire::WorldPhase::kWaiting, first ? messages(recorder) : nullptr);
      first = false;
      missing = under_lock([&] { return inbox_.never_heard(); });
      if (missing.empty() || seconds_since(start) > scenario_.run.startup_timeout_s) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!missing.empty() && !stop) {
      end_startup(missing);
      return;
    }
    started_ = Clock::now();
    RealtimeCadence cadence(started_, std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(scenario_.step_s / scenario_.run.time_scale)));
    long applied = 0, late = 0, braked = 0;  // commands of robots not lost, those not for the step; robot steps braked
    while (world_.outcome() == Outcome::kRunning) {
      if (stop) {
        world_.finish(Outcome::kInterrupted, "stopped by a signal");
        break;
      }
      const CommandInbox::Tick tick = under_lock([&] { return inbox_.realtime_tick(Clock::now()); });
      applied += tick.applied;
      late += tick.late;
      for (int i : tick.back) set_lost(i, false);
      for (int i : tick.silent) set_lost(i, true);
      if (world_.outcome() != Outcome::kRunning) break;  // every robot lost
      world_.advance(tick.commands);
      for (const ProcessFault& f : faults_due(scenario_.faults.processes, faults::kWorld, sim_time_s_.load(), world_.time_s())) {
        carry_out_world_fault("faults.processes", f.action, sim_time_s_.load());
      }
      sim_time_s_.store(world_.time_s());
      for (const StepRow& row : world_.rows()) braked += row.braking ? 1 : 0;
      under_lock([&] { inbox_.set_world_step(world_.step()); });
      // The step into the recording after its sensors are out, as in lockstep; none after the end.
      const bool running = world_.outcome() == Outcome::kRunning;
      SentStep sent = running ? publish_step(recorder.has_value()) : SentStep{};
      if (recorder) {
        recorder->step(world_.rows(), world_.step_metrics());
        record(*recorder, sent);
      }
      if (!running) break;
      progress();
      std::this_thread::sleep_until(cadence.next_due(Clock::now()));
    }
    progress(true);
    if (!options_.quiet || late > 0 || braked > 0 || cadence.stalls() > 0) {
      spdlog::info("realtime: {} of {} commands were not for the current step; {} robot steps braked; "
                   "the world stalled {} times (simulated time {:.3f} s of wall time behind)",
                   late, applied, braked, cadence.stalls(), std::chrono::duration<double>(cadence.behind()).count());
    }
  }

  const Scenario& scenario_;
  WorldNodeOptions options_;
  World world_;
  std::uint64_t incarnation_;
  // Realtime with network faults: the model of the world's incoming links (commands), on the
  // run's simulated time.
  std::atomic<double> sim_time_s_{0.0};
  std::shared_ptr<dds::LinkFaults> link_faults_;
  std::optional<security::Files> secure_;  // a secure swarm's: the world's certificate
  dds::Participant participant_;
  WorldWriters writers_;
  // Commands as they arrive, on Fast DDS's threads; the run loop waits on changed_.
  std::mutex mutex_;
  WakeCondition changed_;
  CommandInbox inbox_{scenario_};               // under mutex_
  LockstepTurns turns_{scenario_.run};          // under mutex_
  // Lockstep: the robots' links to the world in simulated time; only the thread that takes a
  // step touches it (turns_).
  CommandLinks command_links_{scenario_};
  const std::atomic<bool>* stop_ = nullptr;     // run_lockstep's, for the listeners' steps; under mutex_
  std::optional<recording::RunRecording>* recorder_ = nullptr;  // likewise
  recording::RunRecording* recorded_commands_ = nullptr;         // realtime: where on_command records; under mutex_
  // Realtime: erc-fault's changes and agents that came back as new incarnations, at the world's
  // time (under mutex_).
  std::vector<faults::FaultEvent> node_events_;
  std::atomic<std::int64_t> sensors_step_{0};  // the newest step whose sensors went out
  dds::RejectedReporter rejected_{participant_, faults::kWorld, incarnation_};
  ReportReaders reports_{participant_, scenario_, rejected_, !(scenario_.faults.network.empty() && lockstep())};
  std::unique_ptr<WorldLiveFaults> live_faults_ =
      lockstep() ? nullptr
                 : std::make_unique<WorldLiveFaults>(
                       participant_, scenario_, incarnation_, link_faults_, rejected_, [this] { return sim_time_s_.load(); },
                       [this](double t, const dds::LiveFaultChange& c) { on_live_faults(t, c); });
  ProgressLine progress_{isatty(STDERR_FILENO) != 0};
  Clock::time_point started_{};
  // Readers last: their callbacks use everything above.
  dds::Reader<msg::Command, msg::CommandPubSubType> commands_{
      participant_, dds::kCommandTopic, lockstep() ? "lockstep_reader" : "realtime_reader",
      [this](const msg::Command& c, const dds::fdds::SampleInfo& i) { on_command(c, dds::sender_of(i)); }};
};

}  // namespace

RunSummary run_world_node(const Scenario& scenario, const WorldNodeOptions& options,
                          const std::atomic<bool>& stop) {
  WorldNode node(scenario, options);
  return node.run(stop);
}

}  // namespace erc::world
