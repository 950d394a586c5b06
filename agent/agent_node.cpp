#include "agent/agent_node.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

#include "agent/controller.h"
#include "agent/peer_inbox.h"
#include "agent/peer_table.h"
#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/live_faults.h"
#include "common/dds/rejected_reports.h"
#include "common/dynamics.h"
#include "common/hosts.h"
#include "common/dds/wire.h"
#include "common/lockstep.h"
#include "common/os/process_signals.h"
#include "common/process_faults.h"
#include "common/wake_condition.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::agent {
namespace {

using Clock = std::chrono::steady_clock;

// Realtime runs apply network faults to real datagrams, planned or set live by erc-fault, so
// every realtime participant has the fault transport; lockstep ones apply the scenario's in
// simulated time (PeerInbox), so their participants stay plain.
std::shared_ptr<dds::LinkFaults> realtime_link_faults(const Scenario& s, int robot_id,
                                                      std::shared_ptr<std::atomic<double>> sim_time_s) {
  if (!dds::wants_fault_transport(s)) return nullptr;
  return std::make_shared<dds::LinkFaults>(
      s.faults.network, robot_id, dds::endpoint_by_identity(s),
      [sim_time_s] { return sim_time_s->load(); }, s.run.time_scale);
}

checks::Reason refusal_reason(PeerVerdict verdict) {
  switch (verdict) {
    case PeerVerdict::kUnknownId:
      return checks::Reason::kUnknownRobot;
    case PeerVerdict::kNonFinite:
      return checks::Reason::kNonFinite;
    case PeerVerdict::kStaleSeq:
      return checks::Reason::kOldSequence;
    case PeerVerdict::kStaleIncarnation:
      return checks::Reason::kStaleIncarnation;
    default:
      return checks::Reason::kWrongSender;  // kSelf: another participant speaking for this robot
  }
}

class AgentNode {
 public:
  AgentNode(const Scenario& scenario, const AgentNodeOptions& options)
      : scenario_(scenario),
        id_(options.robot_id),
        restart_argv_(options.restart_argv),
        lockstep_(scenario.run.clock == ClockMode::kLockstep),
        ranged_(scenario.comm_range_m > 0.0),
        schedule_(scenario),
        controller_(make_controller(make_context(scenario, options.robot_id))),
        peers_(options.robot_id, scenario.robot_ids()),
        inbox_(options.robot_id, scenario.faults.network),
        heard_(options.robot_id, scenario.robot_ids()),
        forget_after_s_(forget_peer_after_s(builtin_params(scenario), scenario.step_s)),
        link_faults_(realtime_link_faults(scenario, options.robot_id, sim_time_s_)),
        incarnation_(dds::new_incarnation()),
        state_stamper_(incarnation_),
        command_stamper_(incarnation_),
        epoch_(Clock::now()),
        secure_(security::join_swarm(scenario, security::robot_member(options.robot_id))),
        participant_(options.domain_id, options.profiles_file, "erc-agent-" + std::to_string(options.robot_id),
                     with_discovery(swarm_place(scenario, options.hosts_file, options.robot_id), options.discovery,
                                    options.hosts_file, options.domain_id), "erc_loopback", link_faults_,
                     security::secure_or_null(secure_)),
        state_writer_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_writer" : "realtime_writer", state_publisher_),
        command_writer_(participant_, dds::kCommandTopic, lockstep_ ? "lockstep_writer" : "realtime_writer"),
        state_reader_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_reader" : "realtime_reader",
                      [this](const msg::RobotState& m, const dds::fdds::SampleInfo& i) {
                        if (!participant_.wrote(i)) on_state(m, dds::sender_of(i));  // not our own
                        sample_taken();
                      },
                      state_subscriber_),
        sensors_reader_(participant_, dds::robot_topic(dds::kSensorsTopic, options.robot_id), lockstep_ ? "lockstep_reader" : "realtime_reader",
                        [this](const msg::Sensors& m, const dds::fdds::SampleInfo& i) {
                          on_sensors(m, dds::sender_of(i));
                          sample_taken();
                        }),
        status_reader_(participant_, dds::kWorldEventsTopic, "lockstep_reader",
                       [this](const msg::WorldStatus& m, const dds::fdds::SampleInfo& i) {
                         on_status(m, dds::sender_of(i));
                         sample_taken();  // a peer the world reports lost is not waited for
                       }) {
    if (ranged_) {
      std::lock_guard<std::mutex> lock(mutex_);
      peers_.set_audible({});  // in range of nobody until the world's first sensors say
    }
  }

  int run(const std::atomic<bool>& stop) {
    const int rc = lockstep_ ? run_lockstep(stop) : run_realtime(stop);
    if (reporting_links()) {
      report_links(true);  // the world waits for it before its summary
      if (!links_writer_->wait_for_acknowledgments(1.0)) spdlog::warn("the world did not acknowledge the final link report");
    }
    rejected_.final_report(report_step_);
    return rc;
  }

 private:
  double now_s() const { return std::chrono::duration<double>(Clock::now() - epoch_).count(); }

  // Every sample is checked before anything uses it (common/sample_check.h): its content, then
  // its sender (a robot's state from that robot's participant, sensors and status from the
  // world's), then against what this robot knows and holds. What fails is dropped and counted.
  void on_state(const msg::RobotState& m, const checks::Sender& sender) {
    const dds::StateMessage s = dds::from_wire(m);
    std::lock_guard<std::mutex> lock(mutex_);
    // Realtime, with a communication range: only what the world's radio lets through now reaches
    // the robot. (Lockstep filters per step instead, in run_lockstep: a peer's state of a step may
    // come before this robot's sensors say who is in range at that step.)
    if (ranged_ && !lockstep_ && !peers_.audible(s.robot_id)) return;
    std::optional<checks::Reason> refused =
        checks::check_state(envelope_, s.robot_id, s.header.step, s.body.position, s.body.velocity, s.kappa, s.leader);
    if (!refused && !sender.is_robot(s.robot_id)) refused = checks::Reason::kWrongSender;
    if (!refused) {
      refused = checks::check_step(
          checks::peer_state_window(world_step_, lockstep_, scenario_.step_s, forget_after_s_), s.header.step);
    }
    if (refused) {
      rejected_.refuse(sender, *refused, "state");
      return;
    }
    const PeerSample sample{s.robot_id,         s.header.incarnation, s.header.seq,
                            s.header.step,      s.header.stamp_ns,    s.body.position,
                            s.body.velocity,    s.mode,               s.kappa,
                            s.leader};
    const bool known = peers_.latest(s.robot_id) != nullptr;
    const PeerVerdict verdict = peers_.update(sample, now_s());
    if (verdict == PeerVerdict::kNewIncarnation && known) {
      spdlog::info("peer {} restarted: a new incarnation from step {}", s.robot_id, s.header.step);
    }
    if (accepted(verdict)) {
      changed_.notify();
    } else {
      rejected_.refuse(sender, refusal_reason(verdict), "state");
    }
  }
  void on_sensors(const msg::Sensors& m, const checks::Sender& sender) {
    dds::SensorsMessage o = dds::from_wire(m);
    std::optional<checks::Reason> refused =
        checks::check_sensors(envelope_, o.robot_id, o.header.step, o.body.position, o.body.velocity, o.range_m);
    if (!refused && o.robot_id != id_) refused = checks::Reason::kUnknownRobot;  // not for this robot
    if (!refused && !sender.is_world()) refused = checks::Reason::kWrongSender;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!refused && sensors_ && o.header.step < sensors_->step) refused = checks::Reason::kPastStep;
    if (refused) {
      rejected_.refuse(sender, *refused, "sensors");
      return;
    }
    sensors_ = Sensors{o.header.step, o.body, std::move(o.in_range), std::move(o.nearby), std::move(o.points),
                       std::move(o.robot_points)};
    world_step_ = std::max(world_step_, o.header.step);
    sim_time_s_->store(static_cast<double>(o.header.step) * scenario_.step_s);
    ++sensors_count_;
    changed_.notify();
  }
  void on_status(const msg::WorldStatus& m, const checks::Sender& sender) {
    const dds::StatusMessage s = dds::from_wire(m);
    std::optional<checks::Reason> refused = checks::check_status(envelope_, s.header.step);
    if (!refused && !sender.is_world()) refused = checks::Reason::kWrongSender;
    if (refused) {
      rejected_.refuse(sender, *refused, "world status");
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.phase == dds::WorldPhase::kEnded) ended_ = true;
    world_lost_ = s.lost_robots;
    world_step_ = std::max(world_step_, s.header.step);
    changed_.notify();
  }

  void publish_state(std::int64_t step, const BodyState& body) {
    msg::RobotState m = dds::to_wire(dds::StateMessage{id_, state_stamper_.next(step), body, last_.mode,
                                                       last_.kappa, last_.leader, scenario_.controller.name.text()});
    state_writer_.write(m);
  }
  void publish_command(std::int64_t step, const Decision& d) {
    msg::Command m = dds::to_wire(
        dds::CommandMessage{id_, command_stamper_.next(step), d.acceleration, d.mode, d.kappa, d.leader});
    command_writer_.write(m);
  }

  // Lockstep: odometry and scan of step k in hand, publish the state for k (simultaneous), wait
  // for every peer's state of the step it must see, compute, command. drive() does the work of
  // a step as far as what has arrived allows; this thread keeps the time: a step's inputs that
  // do not come in time end the run (no sensors: the world is lost) or are given up on (a
  // silent peer). When the agent is listener-driven, the DDS listener that brings a step's last
  // missing sample drives, and this thread only wakes for the end and its deadlines.
  int run_lockstep(const std::atomic<bool>& stop) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cursor_ = LockstepCursor{};
      cursor_.since = Clock::now();
    }
    listener_driven_ = listener_may_drive();
    drive(false);  // what arrived before
    while (true) {
      bool give_up_on_peers = false;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        // The start may take the whole start-up timeout, and so may step 1's sensors: the world
        // waits that long for the last robot's first command. Later a step waits twice the agent
        // timeout for its sensors, so that the world, not this robot, is the one that declares
        // a loss. A silent peer is given up on at half the agent timeout, so that this robot's
        // command still reaches the world in time and only the silent one is declared lost.
        const std::int64_t step = cursor_.step;
        const bool have_sensors = cursor_.have_sensors;
        const double sensors_timeout_s = step <= 1 ? scenario_.run.startup_timeout_s : scenario_.run.agent_timeout_s * 2;
        const double timeout_s = !have_sensors || step == 0 ? sensors_timeout_s : 0.5 * scenario_.run.agent_timeout_s;
        const auto deadline = cursor_.since + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
        // Listener-driven, this thread is not told of progress (that would cost the wake-up a
        // listener saves): it looks again every kDriveCheck for a step that is late.
        const auto wake_at = listener_driven_ ? std::min(deadline, Clock::now() + kDriveCheck) : deadline;
        const bool ready = changed_.wait_until(lock, wake_at, [&] {
          return ended_ || stop || drive_error_ || partitions_due_ || (!listener_driven_ && inputs_ready());
        });
        if (drive_error_) {
          close_drive(lock, 1);
          std::rethrow_exception(drive_error_);
        }
        if (ended_ || stop) return close_drive(lock, 0);
        if (partitions_due_) {
          const std::vector<std::string> partitions = std::move(*partitions_due_);
          partitions_due_.reset();
          lock.unlock();
          hand_errors_on([&] { dds::set_partitions(state_subscriber_, partitions); });
          continue;
        }
        const bool late = !ready && Clock::now() >= deadline && cursor_.step == step && cursor_.have_sensors == have_sensors;
        if (late && !have_sensors) {
          spdlog::error("no odometry for step {} within {:.1f} s: world lost", step, timeout_s);
          return close_drive(lock, 1);
        }
        if (!late && (listener_driven_ || !ready)) continue;
        give_up_on_peers = late;
      }
      drive(give_up_on_peers);
    }
  }
  static constexpr auto kDriveCheck = std::chrono::milliseconds(50);
  // A step's progress: `step`, and whether its sensors are in hand (then its peers' states are
  // awaited), since when.
  struct LockstepCursor {
    std::int64_t step = 0;
    bool have_sensors = false;
    bool published_initial = false;  // sequential: the first state, from odometry
    Clock::time_point since{};
    BodyState body;
    std::vector<Vec3> points, robot_points;
  };
  // Whether the inputs the cursor's step waits for now are in. Under mutex_.
  bool inputs_ready() const {
    const std::int64_t step = cursor_.step;
    if (!cursor_.have_sensors) return sensors_ && sensors_->step >= step;
    for (int peer : peers_.audible_ids()) {
      // One the world reports lost is not waited for at all.
      if (std::find(world_lost_.begin(), world_lost_.end(), peer) != world_lost_.end()) continue;
      const PeerSample* s = peers_.latest(peer);
      if (s == nullptr || s->step < schedule_.peer_step_seen(id_, peer, step)) return false;
    }
    return true;
  }
  // A listener may drive a step when what a step publishes cannot come back to this agent's own
  // readers: Fast DDS would deliver it there in the writing thread, which in a listener holds a
  // reader's lock. In per-robot partitions (a plain swarm) the state writer matches only the
  // peers' readers. (With a communication range a step may change the state reader's partitions:
  // drive leaves that to this thread, partitions_due_.)
  bool listener_may_drive() const { return partitioned_; }
  // After a DDS listener has taken a sample.
  void sample_taken() {
    if (listener_driven_) drive(false);
  }
  // Does what the cursor's step can do with what has arrived: with its sensors in, publishes the
  // state (simultaneous update, or the first one), then, with its peers' states in (or given up
  // on), decides, publishes and moves on to the next step, and so on while the inputs are there.
  // One thread drives at a time: one that finds another driving leaves it to that one, which
  // looks at the inputs again, under the mutex, before it stops.
  void drive(bool give_up_on_peers) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (driving_ || drive_closed_) return;
    driving_ = true;
    const BodyLimits limits{scenario_.v_max_mps, scenario_.u_max_mps2};
    while (!ended_ && !drive_closed_) {
      LockstepCursor& c = cursor_;
      if (!c.have_sensors) {
        if (!inputs_ready()) break;
        c.step = sensors_->step;
        c.body = sensors_->body;
        if (ranged_) peers_.set_audible(sensors_->in_range);
        const std::vector<int> in_range = sensors_->in_range, nearby = sensors_->nearby;  // the radio's lists
        c.points = sensors_->points;
        c.robot_points = sensors_->robot_points;
        c.have_sensors = true;
        c.since = Clock::now();
        const bool publish = !schedule_.predicts_next_state() || !c.published_initial;
        c.published_initial = true;
        const std::int64_t step = c.step;
        const BodyState body = c.body;
        lock.unlock();
        const bool ok = hand_errors_on([&] {
          if (std::optional<std::vector<std::string>> partitions = radio_partitions(step, in_range, nearby)) {
            std::lock_guard<std::mutex> guard(mutex_);
            partitions_due_ = std::move(partitions);
            changed_.notify();
          }
          if (publish) publish_state(step, body);
        });
        lock.lock();
        if (!ok) break;
        continue;
      }
      if (!give_up_on_peers && !inputs_ready()) break;
      give_up_on_peers = false;
      // Every state a peer in range published for the step passes the fault model of its link,
      // once; what has arrived by now is what the robot knows (a perfect network: all of it).
      // Whoever did not report in time is known by an older state, or not at all.
      const std::int64_t step = c.step;
      const double now = static_cast<double>(step) * scenario_.step_s;
      for (int peer : peers_.audible_ids()) {
        const PeerSample* s = peers_.latest(peer);
        std::int64_t& fed = fed_step_.try_emplace(peer, -1).first->second;
        if (s != nullptr && s->step == schedule_.peer_step_seen(id_, peer, step) && s->step > fed) {
          inbox_.send(*s, now, kStateSampleBytes);
          fed = s->step;
        }
      }
      for (const PeerSample& s : inbox_.take_arrived(now)) heard_.update(s, now);
      std::vector<PeerState> seen = heard_.known_peers(step, scenario_.step_s, forget_after_s_);
      BodyState body = c.body;
      std::vector<Vec3> points = std::move(c.points), robot_points = std::move(c.robot_points);
      c.step = step + 1;
      c.have_sensors = false;
      c.since = Clock::now();
      lock.unlock();
      const bool ok = hand_errors_on([&] {
        const Decision d = controller_->compute(make_observation(step, body, std::move(points), std::move(robot_points),
                                                                 std::move(seen), scenario_.comm_range_m));
        last_ = d;
        const bool predicts = schedule_.predicts_next_state();
        // Robots after us wait for our step k+1 state: the world will integrate exactly this.
        if (predicts) integrate(body, d.acceleration, scenario_.step_s, limits);
        if (schedule_.state_before_command(id_)) publish_state(step + 1, body);
        publish_command(step, d);
        if (predicts && !schedule_.state_before_command(id_)) publish_state(step + 1, body);
        report_step_ = step;
        maybe_report();
      });
      lock.lock();
      if (!ok) break;
    }
    driving_ = false;
    changed_.notify();  // close_drive may wait for this
  }
  // Runs `work` (without mutex_); what it throws is kept for run_lockstep, which throws it again
  // in its own thread (a DDS listener's thread must not end in an exception), and no step is
  // driven any more.
  template <class Work>
  bool hand_errors_on(Work work) {
    try {
      work();
      return true;
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      drive_error_ = std::current_exception();
      drive_closed_ = true;
      return false;
    }
  }
  // No step is driven any more, by any thread, once this returns `rc`.
  int close_drive(std::unique_lock<std::mutex>& lock, int rc) {
    drive_closed_ = true;
    while (driving_) changed_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !driving_; });
    return rc;
  }

  // Realtime: the control loop runs when the robot's odometry arrives (as on a robot whose state
  // estimator ticks at the control rate), with whatever peer data is newest. It waits at most half
  // a period for peers' states of the same step, and computes without the late ones.
  // Without odometry it keeps re-publishing its state once a period, and gives up on the world
  // after the timeout.
  enum class RealtimeState { kStarting, kRunning, kEnded, kWorldLost };
  enum class RealtimeEvent {
    kEnded,         // the world ended the run, or a signal came
    kNewStep,       // odometry of a step after the last command's
    kRepeatedStep,  // odometry of the last command's step again (the world waits for it)
    kQuiet,         // a period without odometry
  };
  struct RealtimeLoop {
    Clock::time_point last_odometry = Clock::now();
    std::int64_t last_step = -1;  // of the last command
    std::int64_t body_step = 0;   // of `body`
    std::uint64_t sensors_seen = 0;
    BodyState body;
    std::vector<int> in_range, nearby;  // the radio's lists of body_step
    // Of in_range, the peers that came into range at most a step ago: their first state this
    // robot takes is of the step after (one of the step they came in may have arrived before this
    // robot's odometry said so, and been dropped), so they are neither counted nor called stale yet.
    std::vector<int> came_in_range;
    std::map<int, std::int64_t> in_range_from;  // peer in range: the first step of its time in range
    bool have_state = false;
    bool reported_startup = false;
    std::optional<double> time_seen;  // simulated time of the newest odometry this process saw
    // Peer states of the step before each new one, counted at its odometry: how many were due
    // (peers the world does not report lost) and how many had come, i.e. within a period.
    std::uint64_t states_due = 0, states_on_time = 0;
  };

  int run_realtime(const std::atomic<bool>& stop) {
    RealtimeLoop loop;
    RealtimeState state = RealtimeState::kStarting;
    while (state != RealtimeState::kEnded && state != RealtimeState::kWorldLost) {
      if (state == RealtimeState::kStarting && !loop.reported_startup &&
          now_s() > 0.5 * scenario_.run.startup_timeout_s) {
        report_startup();
        loop.reported_startup = true;
      }
      state = transition(state, next_event(loop, stop), loop);
    }
    if (loop.states_due > 0) {
      spdlog::info("peer states within one period: {} of {} ({:.2f} %)", loop.states_on_time, loop.states_due,
                   100.0 * static_cast<double>(loop.states_on_time) / static_cast<double>(loop.states_due));
    }
    return state == RealtimeState::kWorldLost ? 1 : 0;
  }

  // Every transition of the realtime loop.
  RealtimeState transition(RealtimeState state, RealtimeEvent event, RealtimeLoop& loop) {
    switch (event) {
      case RealtimeEvent::kEnded:
        return RealtimeState::kEnded;
      case RealtimeEvent::kNewStep: {
        // Scheduled process faults land at their simulated time; a restarted agent starts after
        // its own restart's time and so does not carry it out again.
        const double t = static_cast<double>(loop.body_step) * scenario_.step_s;
        if (loop.time_seen) {
          for (const ProcessFault& f : faults_due(scenario_.faults.processes, id_, *loop.time_seen, t)) {
            carry_out(f.action, f.for_s, "faults.processes");
          }
        }
        loop.time_seen = t;
        loop.last_odometry = Clock::now();
        follow_radio(loop.body_step, loop.in_range, loop.nearby);
        if (state == RealtimeState::kRunning) count_delivery(loop);
        publish_state(loop.body_step, loop.body);
        if (!may_command()) return state;
        command(loop);
        report_step_ = loop.body_step;
        maybe_report();
        return RealtimeState::kRunning;
      }
      case RealtimeEvent::kRepeatedStep:
        // The world repeats a step while it waits for commands (the start). Best effort sends a
        // command once: if it left before this writer had matched the world's reader, it is
        // gone, and the world would wait for it forever. A repeated step is answered again.
        loop.last_odometry = Clock::now();
        publish_command(loop.last_step, last_);
        break;
      case RealtimeEvent::kQuiet:
        break;
    }
    if (loop.have_state) publish_state(loop.body_step, loop.body);  // keep peers and monitors informed
    report_step_ = loop.body_step;
    maybe_report();
    return world_silent(loop) ? RealtimeState::kWorldLost : state;
  }

  // Waits at most a period for sensors.
  RealtimeEvent next_event(RealtimeLoop& loop, const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(period_s()), [&] {
      return ended_ || stop || sensors_count_ > loop.sensors_seen;
    });
    if (ended_ || stop) return RealtimeEvent::kEnded;
    const bool fresh = sensors_count_ > loop.sensors_seen;
    loop.sensors_seen = sensors_count_;
    if (!fresh) return RealtimeEvent::kQuiet;
    if (sensors_->step == loop.last_step) return RealtimeEvent::kRepeatedStep;
    loop.body = sensors_->body;
    loop.body_step = sensors_->step;
    if (ranged_) peers_.set_audible(sensors_->in_range);
    std::map<int, std::int64_t> from;
    loop.came_in_range.clear();
    for (int peer : sensors_->in_range) {
      const auto it = loop.in_range_from.find(peer);
      const std::int64_t first = it != loop.in_range_from.end() ? it->second : sensors_->step;
      from[peer] = first;
      if (sensors_->step - first < 2) loop.came_in_range.push_back(peer);
    }
    loop.in_range_from = std::move(from);
    loop.in_range = sensors_->in_range;
    loop.nearby = sensors_->nearby;
    loop.have_state = true;
    return RealtimeEvent::kNewStep;
  }

  // At the odometry of a new step: which peers' states of the step before have come.
  void count_delivery(RealtimeLoop& loop) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<int> skip = world_lost_;
    skip.insert(skip.end(), loop.came_in_range.begin(), loop.came_in_range.end());
    const PeerTable::Delivery d = peers_.delivery_of(loop.body_step - 1, skip);
    loop.states_due += static_cast<std::uint64_t>(d.peers);
    loop.states_on_time += static_cast<std::uint64_t>(d.delivered);
  }

  // The swarm starts together: no command until every peer has been heard (the world keeps
  // publishing the start meanwhile), unless the start-up timeout runs out.
  bool may_command() {
    std::lock_guard<std::mutex> lock(mutex_);
    return peers_.heard_from_all() ||
           std::chrono::duration<double>(Clock::now() - epoch_).count() >= scenario_.run.startup_timeout_s;
  }

  // Computes and publishes the command for the step of `loop.body`.
  void command(RealtimeLoop& loop) {
    const std::int64_t step = loop.last_step = loop.body_step;
    Observation obs;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // Not for a stale peer: a stopped robot would delay every other robot's command by half a
      // period at every step, and under load some of them past the world's tick.
      changed_.wait_for(lock, std::chrono::duration<double>(0.5 * period_s()),
                        [&] { return ended_ || !peers_.awaits_state_of(step, kStalePeerSteps); });
      note_stale_peers(step, loop.came_in_range);
      // A late peer's state is older than our own by whole steps: the controller's age.
      obs = make_observation(step, loop.body, sensors_->points, sensors_->robot_points,
                             peers_.known_peers(step, scenario_.step_s, forget_after_s_), scenario_.comm_range_m);
    }
    last_ = controller_->compute(obs);
    publish_command(step, last_);
  }

  // Says when a peer's newest state falls behind this robot's step by more than half the lost
  // age (the controller then extrapolates it; at the lost age it counts as lost), and when it is
  // heard again: the robot's own view of a peer that hangs or is cut off. Under mutex_.
  void note_stale_peers(std::int64_t step, const std::vector<int>& came_in_range) {
    for (int peer : peers_.audible_ids()) {
      if (std::find(came_in_range.begin(), came_in_range.end(), peer) != came_in_range.end()) continue;
      const PeerSample* s = peers_.latest(peer);
      if (s == nullptr) continue;
      const std::int64_t behind = step - s->step;
      const bool stale = behind > kStalePeerSteps;
      if (stale == (stale_peers_.count(peer) > 0)) continue;
      if (stale) {
        stale_peers_.insert(peer);
        spdlog::info("peer {} stale at t = {:.2f} s: its newest state is {:.2f} s old", peer,
                     static_cast<double>(step) * scenario_.step_s, static_cast<double>(behind) * scenario_.step_s);
      } else {
        stale_peers_.erase(peer);
        spdlog::info("peer {} heard again at t = {:.2f} s", peer, static_cast<double>(step) * scenario_.step_s);
      }
    }
  }

  bool world_silent(const RealtimeLoop& loop) const {
    const double silent_s = std::chrono::duration<double>(Clock::now() - loop.last_odometry).count();
    const double limit_s = loop.last_step < 0 ? scenario_.run.startup_timeout_s : scenario_.run.agent_timeout_s * 2;
    if (silent_s <= limit_s) return false;
    spdlog::error("no odometry for {:.1f} s: world lost", silent_s);
    return true;
  }

  double period_s() const { return scenario_.step_s / scenario_.run.time_scale; }

  // The robots whose states an agent subscribes to at first: every other robot, or with a
  // communication range those that start within it and its margin (the world's lists take over
  // at its first odometry).
  std::vector<std::string> start_partitions() {
    const double reach = scenario_.comm_range_m + scenario_.comm_margin_m;
    const Vec3 self = scenario_.robots.at(static_cast<std::size_t>(scenario_.index_of(id_))).start;
    for (const RobotSpec& r : scenario_.robots) {
      if (r.id != id_ && (!ranged_ || (r.start - self).norm() <= reach)) subscribed_[r.id] = 0;
    }
    return partitions_of_subscribed();
  }
  std::vector<std::string> partitions_of_subscribed() const {
    std::vector<std::string> names;
    for (const auto& [peer, step] : subscribed_) names.push_back(dds::state_partition(peer));
    if (names.empty()) names.push_back(dds::kNoPartition);
    return names;
  }
  // Keeps the state reader's partitions on the robots in range or near (the world's lists of
  // `step`). One that left is dropped kKeepSubscribedSteps later, so that a robot moving along the
  // margin's edge does not rematch at every step. Not under mutex_ and not in a DDS listener: Fast
  // DDS calls on_state with its reader's lock held, a reader's new partitions need that lock, and
  // Fast DDS's discovery takes the same locks in the other order (in lockstep the main thread sets
  // what drive found, partitions_due_).
  static constexpr std::int64_t kKeepSubscribedSteps = 20;
  void follow_radio(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby) {
    if (std::optional<std::vector<std::string>> partitions = radio_partitions(step, in_range, nearby)) {
      dds::set_partitions(state_subscriber_, *partitions);
    }
  }
  // The state reader's partitions after the radio's lists of `step`, when they change. Only the
  // thread that drives the steps calls it.
  std::optional<std::vector<std::string>> radio_partitions(std::int64_t step, const std::vector<int>& in_range,
                                                           const std::vector<int>& nearby) {
    if (!partitioned_ || !ranged_) return std::nullopt;
    bool changed = false;
    for (const std::vector<int>* list : {&in_range, &nearby}) {
      for (int peer : *list) {
        const auto [it, added] = subscribed_.try_emplace(peer, step);
        it->second = step;
        changed = changed || added;
      }
    }
    for (auto it = subscribed_.begin(); it != subscribed_.end();) {
      if (step - it->second > kKeepSubscribedSteps) {
        it = subscribed_.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
    if (!changed) return std::nullopt;
    return partitions_of_subscribed();
  }

  bool reporting_links() const {
    return links_writer_ && (!scenario_.faults.network.empty() || (live_faults_ && live_faults_->changed()));
  }

  // A process fault meant for this agent, from the scenario or from erc-fault.
  void carry_out(ProcessAction action, double for_s, const char* source) {
    spdlog::warn("{}: {} of this agent at t = {:.2f} s{}", source, to_string(action), sim_time_s_->load(),
                 action == ProcessAction::kKill ? "" : fmt::format(" for {:.2f} s", for_s));
    spdlog::default_logger()->flush();
    try {
      carry_out_on_self(action, for_s / scenario_.run.time_scale, restart_argv_);
    } catch (const std::exception& e) {  // (on a DDS thread: nothing may escape)
      spdlog::error("{}: {} not carried out: {}", source, to_string(action), e.what());
    }
    if (action == ProcessAction::kPause) spdlog::info("resumed after a pause of {:.2f} s", for_s);
  }
  void on_live_faults(const dds::LiveFaultChange& c) {
    spdlog::info("live faults, revision {}: {}", c.revision, c.change);
    for (const dds::LiveProcessCommand& command : c.mine) carry_out(command.action, command.for_s, "erc-fault");
  }

  // Under network faults: what this robot's incoming links delivered and how old its newest
  // state of each peer is, twice a second (erc/links), for the world's summary and the monitor.
  // And the samples it refused, when that changed (erc/rejected).
  void maybe_report() {
    rejected_.maybe_report(report_step_);
    if (!reporting_links() || Clock::now() - last_report_ < std::chrono::milliseconds(500)) return;
    report_links(false);
  }
  void report_links(bool final) {
    last_report_ = Clock::now();
    dds::LinkReportMessage r;
    r.receiver = id_;
    r.final = final;
    std::map<std::pair<int, int>, faults::LinkCounts> counts =
        lockstep_ ? inbox_.model().counts() : link_faults_->counts();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const PeerTable& known = lockstep_ ? heard_ : peers_;
      for (int peer : known.peer_ids()) counts.try_emplace({peer, id_});
      for (const auto& [link, c] : counts) {
        if (link.second != id_) continue;
        dds::LinkEntry e{link.first, c, -1.0};
        if (link.first != faults::kWorld) {
          if (const PeerSample* s = known.latest(link.first)) {
            e.age_s = static_cast<double>(std::max<std::int64_t>(0, report_step_ - s->step)) * scenario_.step_s;
          }
        }
        r.links.push_back(e);
      }
    }
    r.header = links_stamper_.next(report_step_);
    msg::LinkReport m = dds::to_wire(r);
    links_writer_->write(m);
  }

  // A start that takes long is nearly always discovery: say what this agent has heard and
  // which endpoints have matched, so that the log shows which link is missing.
  void report_startup() {
    std::string missing;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int peer : peers_.audible_ids()) {
        if (peers_.latest(peer) == nullptr) missing += " " + std::to_string(peer);
      }
      spdlog::warn("still starting after {:.1f} s: sensors {}, peers not heard:{}; "
                   "matched: state readers {}, state writers {}, command readers {}, sensors {}",
                   now_s(), sensors_ ? "yes" : "no", missing.empty() ? " none" : missing,
                   state_writer_.matched(), state_reader_.matched(), command_writer_.matched(),
                   sensors_reader_.matched());
    }
  }

  struct Sensors {
    std::int64_t step;
    BodyState body;
    std::vector<int> in_range;  // with a communication range: whose states reach this robot
    std::vector<int> nearby;    // and who is just beyond it
    std::vector<Vec3> points, robot_points;
  };

  const Scenario& scenario_;
  int id_;
  std::vector<std::string> restart_argv_;
  bool lockstep_;
  bool ranged_;  // sensing.comm_range_m > 0: the world's odometry says whose states reach this robot
  LockstepSchedule schedule_;
  std::unique_ptr<Controller> controller_;
  std::mutex mutex_;
  WakeCondition changed_;  // under mutex_
  // Lockstep (run_lockstep, drive): the step in progress, under mutex_, and who drives it.
  LockstepCursor cursor_;
  bool driving_ = false;       // a thread is in drive(); under mutex_
  bool drive_closed_ = false;  // the run is over: nobody drives; under mutex_
  std::exception_ptr drive_error_;  // what a step threw; under mutex_
  // The state reader's partitions a step found, for the main thread to set; under mutex_.
  std::optional<std::vector<std::string>> partitions_due_;
  std::atomic<bool> listener_driven_{false};
  PeerTable peers_;  // what DDS delivers
  // Lockstep: the network fault model between DDS and the controller (simulated time), and what
  // has passed it.
  PeerInbox inbox_;
  PeerTable heard_;
  std::map<int, std::int64_t> fed_step_;  // by peer: the step of the last state put in the inbox
  std::set<int> stale_peers_;  // realtime: peers whose newest state is well behind
  double forget_after_s_;
  checks::Envelope envelope_ = checks::Envelope::of(scenario_);
  std::int64_t world_step_ = 0;  // the newest step the world has told this robot of (odometry, status)
  // Realtime with network faults: the fault transport's model of this robot's incoming links,
  // on the run's simulated time (the newest odometry's).
  std::shared_ptr<std::atomic<double>> sim_time_s_ = std::make_shared<std::atomic<double>>(0.0);
  std::shared_ptr<dds::LinkFaults> link_faults_;
  std::optional<Sensors> sensors_;
  std::uint64_t sensors_count_ = 0;  // samples received, repeats of a step included
  bool ended_ = false;
  std::vector<int> world_lost_;  // the robots the world's status reports lost now
  Decision last_;
  std::uint64_t incarnation_;
  dds::HeaderStamper state_stamper_, command_stamper_;  // seq is per writer
  Clock::time_point epoch_;
  std::optional<security::Files> secure_;  // a secure swarm's: this robot's certificate
  dds::Participant participant_;
  // The state writer is in this robot's partition, the reader in those of the other robots: in
  // the same partition the writer would match this agent's own reader, and Fast DDS delivers to
  // such a local reader first, in the writing thread, before any peer's datagram goes out (2.9.1
  // StatefulWriter::deliver_sample_nts), only for the agent to drop its own state. With a
  // communication range the reader lists only the robots near (follow_radio), so that DDS
  // delivers a state only near its robot. Not in a secure swarm: its permissions grant the topics
  // in the default partition only.
  bool partitioned_ = !secure_;
  std::map<int, std::int64_t> subscribed_;  // peers whose partitions the reader lists: the last step they were near
  dds::fdds::Publisher* state_publisher_ =
      partitioned_ ? participant_.publisher_in({dds::state_partition(id_)}) : nullptr;
  dds::fdds::Subscriber* state_subscriber_ = partitioned_ ? participant_.subscriber_in(start_partitions()) : nullptr;
  dds::Writer<msg::RobotState, msg::RobotStatePubSubType> state_writer_;
  dds::Writer<msg::Command, msg::CommandPubSubType> command_writer_;
  // Under network faults, planned or (realtime) live: erc/links.
  std::unique_ptr<dds::Writer<msg::LinkReport, msg::LinkReportPubSubType>> links_writer_ =
      scenario_.faults.network.empty() && lockstep_
          ? nullptr
          : std::make_unique<dds::Writer<msg::LinkReport, msg::LinkReportPubSubType>>(participant_, dds::kLinksTopic,
                                                                                      "control_writer");
  dds::HeaderStamper links_stamper_{incarnation_};
  Clock::time_point last_report_{};
  std::int64_t report_step_ = 0;
  dds::RejectedReporter rejected_{participant_, id_, incarnation_};
  // Readers last: their callbacks use everything above.
  dds::Reader<msg::RobotState, msg::RobotStatePubSubType> state_reader_;
  dds::Reader<msg::Sensors, msg::SensorsPubSubType> sensors_reader_;
  dds::Reader<msg::WorldStatus, msg::WorldStatusPubSubType> status_reader_;
  std::unique_ptr<dds::LiveFaultReceiver> live_faults_ =
      lockstep_ ? nullptr
                : std::make_unique<dds::LiveFaultReceiver>(
                      participant_, scenario_, id_, incarnation_, link_faults_, rejected_,
                      [this](const dds::LiveFaultChange& c) { on_live_faults(c); });
};

}  // namespace

void check_robot_id(const Scenario& scenario, int robot_id) {
  if (scenario.index_of(robot_id) >= 0) return;
  throw std::invalid_argument("--id: expected one of the robot ids of scenario " + scenario.name + " (" +
                              yaml::join(scenario.robot_ids()) + "), found " + std::to_string(robot_id));
}

int run_agent_node(const Scenario& scenario, const AgentNodeOptions& options,
                   const std::atomic<bool>& stop) {
  check_robot_id(scenario, options.robot_id);  // before any participant: an unknown id would take the world's
  AgentNode node(scenario, options);
  return node.run(stop);
}

}  // namespace erc::agent
