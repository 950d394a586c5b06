#include "agent/agent_node.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <spdlog/spdlog.h>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "agent/controller.h"
#include "agent/peer_table.h"
#include "common/dds/dds_node.h"
#include "common/dynamics.h"
#include "common/dds/wire.h"
#include "common/lockstep.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::agent {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<int> swarm_ids(const Scenario& s) {
  std::vector<int> ids;
  for (const RobotSpec& r : s.robots) ids.push_back(r.id);
  return ids;
}

class AgentNode {
 public:
  AgentNode(const Scenario& scenario, const AgentNodeOptions& options)
      : scenario_(scenario),
        id_(options.robot_id),
        lockstep_(scenario.run.clock == ClockMode::kLockstep),
        schedule_(scenario),
        controller_(make_controller(make_context(scenario, options.robot_id))),
        peers_(options.robot_id, swarm_ids(scenario)),
        incarnation_(dds::new_incarnation()),
        state_stamper_(incarnation_),
        command_stamper_(incarnation_),
        epoch_(Clock::now()),
        // Participant ids by role (world 0, robot at index k: k + 1) while they fit the
        // initial peers' range; beyond it Fast DDS picks.
        participant_(options.domain_id, options.profiles_file,
                     "erc-agent-" + std::to_string(options.robot_id),
                     scenario.index_of(options.robot_id) + 1 < 64 ? scenario.index_of(options.robot_id) + 1 : -1),
        state_writer_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_writer" : "realtime_writer"),
        command_writer_(participant_, dds::kCommandTopic, lockstep_ ? "lockstep_writer" : "realtime_writer"),
        state_reader_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_reader" : "realtime_reader",
                      [this](const msg::RobotState& m, const dds::fdds::SampleInfo&) { on_state(m); }),
        odometry_reader_(participant_, dds::robot_topic(dds::kOdometryTopic, options.robot_id), lockstep_ ? "lockstep_reader" : "realtime_reader",
                         [this](const msg::Odometry& m, const dds::fdds::SampleInfo&) { on_odometry(m); }),
        scan_reader_(participant_, dds::robot_topic(dds::kScanTopic, options.robot_id), lockstep_ ? "lockstep_reader" : "realtime_reader",
                     [this](const msg::RangeScan& m, const dds::fdds::SampleInfo&) { on_scan(m); }),
        status_reader_(participant_, dds::kWorldStatusTopic, "lockstep_reader",
                       [this](const msg::WorldStatus& m, const dds::fdds::SampleInfo&) { on_status(m); }) {
  }

  int run(const std::atomic<bool>& stop) { return lockstep_ ? run_lockstep(stop) : run_realtime(stop); }

 private:
  double now_s() const { return std::chrono::duration<double>(Clock::now() - epoch_).count(); }

  void on_state(const msg::RobotState& m) {
    const dds::StateMessage s = dds::from_wire(m);
    if (s.robot_id == id_) return;  // our own samples come back to us
    const PeerSample sample{s.robot_id,         s.header.incarnation, s.header.seq,
                            s.header.step,      s.header.stamp_ns,    s.body.position,
                            s.body.velocity,    s.mode,               s.kappa,
                            s.leader};
    std::lock_guard<std::mutex> lock(mutex_);
    if (accepted(peers_.update(sample, now_s()))) changed_.notify_all();
  }
  void on_odometry(const msg::Odometry& m) {
    const dds::OdometryMessage o = dds::from_wire(m);
    if (o.robot_id != id_ || !dds::finite(o.body)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (odometry_ && o.header.step < odometry_->step) return;
    odometry_ = Odometry{o.header.step, o.body};
    ++odometry_count_;
    changed_.notify_all();
  }
  void on_scan(const msg::RangeScan& m) {
    dds::ScanMessage s = dds::from_wire(m);
    if (s.robot_id != id_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (scan_ && s.header.step < scan_->step) return;
    scan_ = Scan{s.header.step, std::move(s.points)};
    changed_.notify_all();
  }
  void on_status(const msg::WorldStatus& m) {
    const dds::StatusMessage s = dds::from_wire(m);
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.phase == dds::WorldPhase::kEnded) ended_ = true;
    world_lost_ = s.lost_robots;
    changed_.notify_all();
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
  // for every peer's state of the step it must see, compute, command.
  int run_lockstep(const std::atomic<bool>& stop) {
    const BodyLimits limits{scenario_.v_max_mps, scenario_.u_max_mps2};
    std::int64_t step = 0;
    bool published_initial = false;
    while (true) {
      // The start may take the whole start-up timeout; later a step waits twice the agent
      // timeout, so that the world, not this robot, is the one that declares a loss.
      const double timeout_s = step == 0 ? scenario_.run.startup_timeout_s : scenario_.run.agent_timeout_s * 2;
      BodyState body;
      std::vector<Vec3> points;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const bool ok = changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
          return ended_ || stop || (odometry_ && odometry_->step >= step && scan_ && scan_->step >= step);
        });
        if (ended_ || stop) return 0;
        if (!ok) {
          spdlog::error("no odometry for step {} within {:.1f} s: world lost", step, timeout_s);
          return 1;
        }
        step = odometry_->step;
        body = odometry_->body;
        points = scan_->points;
      }
      if (!schedule_.predicts_next_state() || !published_initial) publish_state(step, body);
      published_initial = true;

      std::vector<PeerState> seen;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        auto needed_step = [&](int peer) { return schedule_.peer_step_seen(id_, peer, step); };
        // A silent peer is given up on at half the agent timeout, so that this robot's command
        // still reaches the world in time and only the silent one is declared lost; one the
        // world reports lost is not waited for at all.
        const double peer_timeout_s = step == 0 ? timeout_s : 0.5 * scenario_.run.agent_timeout_s;
        changed_.wait_for(lock, std::chrono::duration<double>(peer_timeout_s), [&] {
          if (ended_ || stop) return true;
          for (int peer : peers_.peer_ids()) {
            if (std::find(world_lost_.begin(), world_lost_.end(), peer) != world_lost_.end()) continue;
            const PeerSample* s = peers_.latest(peer);
            if (s == nullptr || s->step < needed_step(peer)) return false;
          }
          return true;
        });
        if (ended_ || stop) return 0;
        // Whoever did not report in time is left out; the world ends the run if it is lost.
        for (int peer : peers_.peer_ids()) {
          const PeerSample* s = peers_.latest(peer);
          if (s != nullptr && s->step == needed_step(peer)) {
            seen.push_back(PeerState{peer, s->position, s->velocity, 0.0});
          }
        }
      }
      const Decision d = controller_->compute(make_observation(step, body, std::move(points), std::move(seen)));
      last_ = d;
      publish_command(step, d);
      if (schedule_.predicts_next_state()) {
        // Robots after us wait for our step k+1 state: the world will integrate exactly this.
        integrate(body, d.acceleration, scenario_.step_s, limits);
        publish_state(step + 1, body);
      }
      ++step;
    }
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
    std::uint64_t odometry_seen = 0;
    BodyState body;
    bool have_state = false;
    bool reported_startup = false;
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
    return state == RealtimeState::kWorldLost ? 1 : 0;
  }

  // Every transition of the realtime loop.
  RealtimeState transition(RealtimeState state, RealtimeEvent event, RealtimeLoop& loop) {
    switch (event) {
      case RealtimeEvent::kEnded:
        return RealtimeState::kEnded;
      case RealtimeEvent::kNewStep:
        loop.last_odometry = Clock::now();
        publish_state(loop.body_step, loop.body);
        if (!may_command()) return state;
        command(loop);
        return RealtimeState::kRunning;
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
    return world_silent(loop) ? RealtimeState::kWorldLost : state;
  }

  // Waits at most a period for odometry (with a scan in hand).
  RealtimeEvent next_event(RealtimeLoop& loop, const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(period_s()), [&] {
      return ended_ || stop || (scan_ && odometry_count_ > loop.odometry_seen);
    });
    if (ended_ || stop) return RealtimeEvent::kEnded;
    const bool fresh = scan_ && odometry_count_ > loop.odometry_seen;
    loop.odometry_seen = odometry_count_;
    if (!fresh) return RealtimeEvent::kQuiet;
    if (odometry_->step == loop.last_step) return RealtimeEvent::kRepeatedStep;
    loop.body = odometry_->body;
    loop.body_step = odometry_->step;
    loop.have_state = true;
    return RealtimeEvent::kNewStep;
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
      changed_.wait_for(lock, std::chrono::duration<double>(0.5 * period_s()), [&] {
        for (int peer : peers_.peer_ids()) {
          const PeerSample* s = peers_.latest(peer);
          if (s == nullptr || s->step < step) return ended_;
        }
        return true;
      });
      // A late peer's state is older than our own by whole steps: the controller's age.
      std::vector<PeerState> peers = peers_.fresh_peers(now_s(), std::max(10 * period_s(), 0.2));
      for (PeerState& p : peers) {
        p.age_s = static_cast<double>(std::max<std::int64_t>(0, step - peers_.latest(p.id)->step)) * scenario_.step_s;
      }
      obs = make_observation(step, loop.body, scan_->points, std::move(peers));
    }
    last_ = controller_->compute(obs);
    publish_command(step, last_);
  }

  bool world_silent(const RealtimeLoop& loop) const {
    const double silent_s = std::chrono::duration<double>(Clock::now() - loop.last_odometry).count();
    const double limit_s = loop.last_step < 0 ? scenario_.run.startup_timeout_s : scenario_.run.agent_timeout_s * 2;
    if (silent_s <= limit_s) return false;
    spdlog::error("no odometry for {:.1f} s: world lost", silent_s);
    return true;
  }

  double period_s() const { return scenario_.step_s / scenario_.run.time_scale; }

  // A start that takes long is nearly always discovery: say what this agent has heard and
  // which endpoints have matched, so that the log shows which link is missing.
  void report_startup() {
    std::string missing;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (int peer : peers_.peer_ids()) {
        if (peers_.latest(peer) == nullptr) missing += " " + std::to_string(peer);
      }
      spdlog::warn("still starting after {:.1f} s: odometry {}, scan {}, peers not heard:{}; "
                   "matched: state readers {}, state writers {}, command readers {}, odometry {}, scan {}",
                   now_s(), odometry_ ? "yes" : "no", scan_ ? "yes" : "no", missing.empty() ? " none" : missing,
                   state_writer_.matched(), state_reader_.matched(), command_writer_.matched(),
                   odometry_reader_.matched(), scan_reader_.matched());
    }
  }

  struct Odometry {
    std::int64_t step;
    BodyState body;
  };
  struct Scan {
    std::int64_t step;
    std::vector<Vec3> points;
  };

  const Scenario& scenario_;
  int id_;
  bool lockstep_;
  LockstepSchedule schedule_;
  std::unique_ptr<Controller> controller_;
  std::mutex mutex_;
  std::condition_variable changed_;
  PeerTable peers_;
  std::optional<Odometry> odometry_;
  std::uint64_t odometry_count_ = 0;  // samples received, repeats of a step included
  std::optional<Scan> scan_;
  bool ended_ = false;
  std::vector<int> world_lost_;  // the robots the world's status reports lost now
  Decision last_;
  std::uint64_t incarnation_;
  dds::HeaderStamper state_stamper_, command_stamper_;  // seq is per writer
  Clock::time_point epoch_;
  dds::Participant participant_;
  dds::Writer<msg::RobotState, msg::RobotStatePubSubType> state_writer_;
  dds::Writer<msg::Command, msg::CommandPubSubType> command_writer_;
  // Readers last: their callbacks use everything above.
  dds::Reader<msg::RobotState, msg::RobotStatePubSubType> state_reader_;
  dds::Reader<msg::Odometry, msg::OdometryPubSubType> odometry_reader_;
  dds::Reader<msg::RangeScan, msg::RangeScanPubSubType> scan_reader_;
  dds::Reader<msg::WorldStatus, msg::WorldStatusPubSubType> status_reader_;
};

}  // namespace

void check_robot_id(const Scenario& scenario, int robot_id) {
  if (scenario.index_of(robot_id) >= 0) return;
  std::string ids;
  for (int id : swarm_ids(scenario)) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  throw std::invalid_argument("--id: expected one of the robot ids of scenario " + scenario.name + " (" + ids +
                              "), found " + std::to_string(robot_id));
}

int run_agent_node(const Scenario& scenario, const AgentNodeOptions& options,
                   const std::atomic<bool>& stop) {
  check_robot_id(scenario, options.robot_id);  // before any participant: an unknown id would take the world's
  AgentNode node(scenario, options);
  return node.run(stop);
}

}  // namespace erc::agent
