#include "agent/agent_node.h"

#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "agent/agent_inputs.h"
#include "agent/agent_reports.h"
#include "agent/controller.h"
#include "agent/lockstep_runner.h"
#include "agent/radio_subscriptions.h"
#include "agent/realtime_loop.h"
#include "agent/state_repeat.h"
#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/live_faults.h"
#include "common/dds/rejected_reports.h"
#include "common/wire/wire.h"
#include "common/hosts.h"
#include "common/os/process_signals.h"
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

// The state reader's partitions for the subscribed peers: one each, or with none one that no
// writer is in.
std::vector<std::string> partitions_of(const std::vector<int>& peers) {
  std::vector<std::string> names;
  for (int peer : peers) names.push_back(dds::state_partition(peer));
  if (names.empty()) names.push_back(dds::kNoPartition);
  return names;
}

// One robot's DDS edge: its participant, readers and writers, wired under one mutex to what
// decides (agent/agent_inputs.h, lockstep_runner.h, realtime_loop.h, radio_subscriptions.h).
class AgentNode : private LockstepRunner::Steps, private RealtimeActions {
 public:
  AgentNode(const Scenario& scenario, const AgentNodeOptions& options)
      : scenario_(scenario),
        id_(options.robot_id),
        restart_argv_(options.restart_argv),
        lockstep_(scenario.run.clock == ClockMode::kLockstep),
        controller_(make_controller(make_context(scenario, options.robot_id))),
        inputs_(scenario, options.robot_id),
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
        radio_(scenario, options.robot_id),
        state_writer_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_state_writer" : "realtime_writer", state_publisher_),
        command_writer_(participant_, dds::kCommandTopic, lockstep_ ? "lockstep_writer" : "realtime_writer"),
        state_reader_(participant_, dds::kStateTopic, lockstep_ ? "lockstep_state_reader" : "realtime_reader",
                      [this](const msg::RobotState& m, const dds::fdds::SampleInfo& i) {
                        if (!participant_.wrote(i)) on_state(m, dds::sender_of(i));  // not our own
                        sample_taken();
                      },
                      state_subscriber_),
        sensors_reader_(participant_, dds::robot_topic(dds::kSensorsTopic, options.robot_id),
                        lockstep_ ? "lockstep_reader" : "realtime_reader", taking(&AgentNode::on_sensors)),
        status_reader_(participant_, dds::kWorldEventsTopic, "lockstep_reader", taking(&AgentNode::on_status)) {}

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

  // Every sample is checked before anything uses it (agent/agent_inputs.h); what fails is
  // dropped and counted.
  void on_state(const msg::RobotState& m, const checks::Sender& sender) {
    const wire::StateMessage s = wire::from_wire(m);
    const PeerSample sample{s.robot_id,      s.header.incarnation, s.header.seq,  s.header.step,
                            s.header.stamp_ns, s.body.position,    s.body.velocity, s.mode,
                            s.kappa,         s.leader,             s.odometry_step};
    std::lock_guard<std::mutex> lock(mutex_);
    const AgentInputs::StateVerdict v = inputs_.take_state(sample, sender, now_s());
    if (v.restarted) spdlog::info("peer {} restarted: a new incarnation from step {}", s.robot_id, s.header.step);
    if (v.taken) changed_.notify();
    if (v.refused) rejected_.refuse(sender, *v.refused, "state");
  }
  void on_sensors(const msg::Sensors& m, const checks::Sender& sender) {
    wire::SensorsMessage o = wire::from_wire(m);
    std::lock_guard<std::mutex> lock(mutex_);
    if (const std::optional<checks::Reason> refused = inputs_.take_sensors(
            Sensors{o.header.step, o.body, std::move(o.in_range), std::move(o.nearby), std::move(o.points),
                    std::move(o.robot_points), o.command_step},
            o.robot_id, o.range_m, sender)) {
      return rejected_.refuse(sender, *refused, "sensors");
    }
    sim_time_s_->store(static_cast<double>(o.header.step) * scenario_.step_s);
    changed_.notify();
  }
  void on_status(const msg::WorldStatus& m, const checks::Sender& sender) {
    wire::StatusMessage s = wire::from_wire(m);
    std::lock_guard<std::mutex> lock(mutex_);
    if (const std::optional<checks::Reason> refused = inputs_.take_status(
            s.header.step, s.phase == wire::WorldPhase::kEnded, std::move(s.lost_robots), sender)) {
      return rejected_.refuse(sender, *refused, "world status");
    }
    changed_.notify();
  }
  // A reader's callback: `take` the sample, then drive what it brings (a status too: a peer the
  // world reports lost is not waited for).
  template <class Message>
  std::function<void(const Message&, const dds::fdds::SampleInfo&)> taking(
      void (AgentNode::*take)(const Message&, const checks::Sender&)) {
    return [this, take](const Message& m, const dds::fdds::SampleInfo& i) {
      (this->*take)(m, dds::sender_of(i));
      sample_taken();
    };
  }

  void publish_state(std::int64_t step, const BodyState& body) override { write_state(step, body, step); }
  // The state of `body` (the odometry of `odometry_step`), at `step`.
  void write_state(std::int64_t step, const BodyState& body, std::int64_t odometry_step) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    newest_state_ = wire::StateMessage{id_, state_stamper_.next(step), body, last_.mode, last_.kappa,
                                      last_.leader, scenario_.controller.name.text(), odometry_step};
    msg::RobotState m = wire::to_wire(*newest_state_);
    state_writer_.write(m);
    state_repeat_.wrote(step, Clock::now());
  }
  void publish_command(std::int64_t step, const Decision& d) {
    msg::Command m = wire::to_wire(
        wire::CommandMessage{id_, command_stamper_.next(step), d.acceleration, d.mode, d.kappa, d.leader});
    command_writer_.write(m);
  }

  // Lockstep (agent/lockstep_runner.h): the runner's threads drive the steps, and call these.
  // A listener may drive a step when what a step publishes cannot come back to this agent's own
  // readers: Fast DDS would deliver it there in the writing thread, which in a listener holds a
  // reader's lock. In per-robot partitions (a plain swarm) the state writer matches only the
  // peers' readers. (With a communication range a step may change the state reader's partitions:
  // begin leaves that to run's thread, subscribe.)
  bool listener_may_drive() const { return partitioned_; }
  int run_lockstep(const std::atomic<bool>& stop) {
    const LockstepRunner::End end = runner_.run(stop, listener_may_drive());
    if (end.world_lost) spdlog::error("no odometry for step {} within {:.1f} s: world lost", end.step, end.waited_s);
    return end.world_lost ? 1 : 0;
  }
  // After a DDS listener has taken a sample.
  void sample_taken() { runner_.sample_taken(); }
  // A lockstep step's sensors are in. Only the thread that drives uses the radio subscriptions.
  void begin(const LockstepDrive::StepStart& start) override {
    if (partitioned_ && radio_.follow(start.step, start.in_range, start.nearby)) runner_.subscribe_later(radio_.peers());
    if (start.publish_state) write_state(start.step, start.body, start.odometry_step);
  }
  // A lockstep step's decision and what it publishes (next_state reads only the schedule: no lock).
  void decide(LockstepDrive::StepInputs in) override {
    const Decision d = controller_->compute(make_observation(in.step, {in.odometry_step, in.body, in.command_step}, std::move(in.points),
                                                             std::move(in.robot_points), std::move(in.peers),
                                                             scenario_.comm_range_m));
    last_ = d;
    const std::optional<LockstepDrive::NextState> next = runner_.drive().next_state(in.body, d.acceleration);
    if (next && next->before_command) publish_state(in.step + 1, next->body);
    publish_command(in.step, d);
    if (next && !next->before_command) publish_state(in.step + 1, next->body);
    report(in.step);
  }
  void subscribe(const std::vector<int>& peers) override {  // see follow_radio
    dds::set_partitions(state_subscriber_, partitions_of(peers));
  }
  // Lockstep states are best-effort and repeated instead (agent/state_repeat.h): under mutex_.
  std::optional<Clock::time_point> repeat_due() override {
    const std::int64_t sensors_step = inputs_.sensors() ? inputs_.sensors()->step : -1;
    std::lock_guard<std::mutex> lock(state_mutex_);
    return state_repeat_.due(sensors_step);
  }
  // The newest state once more, with a seq of its own (a reader takes only what is newer); not
  // when a new state went out since run's thread found the repeat due.
  void repeat_state() override {
    std::lock_guard<std::mutex> lock(state_mutex_);
    const std::optional<Clock::time_point> due = state_repeat_.due(state_repeat_.step());
    if (!newest_state_ || !due || Clock::now() < *due) return;
    newest_state_->header = state_stamper_.next(newest_state_->header.step);
    msg::RobotState m = wire::to_wire(*newest_state_);
    state_writer_.write(m);
    state_repeat_.repeated(Clock::now());
  }

  // Realtime (agent/realtime_loop.h): this thread runs the loop; it waits at most a period for
  // sensors, and at most half a period for peers' states of the same step.
  int run_realtime(const std::atomic<bool>& stop) {
    RealtimeLoop loop(scenario_, id_, [this] { return now_s(); });
    while (!loop.over()) {
      if (loop.startup_report_due()) report_startup();
      loop.handle(next_event(loop, stop), *this);
    }
    if (loop.state() == RealtimeState::kWorldLost) spdlog::error("no odometry for {:.1f} s: world lost", loop.silent_s());
    if (loop.states_due() > 0) {
      spdlog::info("peer states within one period: {} of {} ({:.2f} %)", loop.states_on_time(), loop.states_due(),
                   100.0 * static_cast<double>(loop.states_on_time()) / static_cast<double>(loop.states_due()));
    }
    return loop.state() == RealtimeState::kWorldLost ? 1 : 0;
  }
  RealtimeEvent next_event(RealtimeLoop& loop, const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(period_s()),
                      [&] { return inputs_.ended() || stop || inputs_.sensors_count() > loop.sensors_seen(); });
    const RealtimeEvent event = loop.look(inputs_.ended() || stop, inputs_.sensors_count(), inputs_.sensors());
    if (event == RealtimeEvent::kNewStep) inputs_.hear_in_range();
    return event;
  }
  double period_s() const { return scenario_.step_s / scenario_.run.time_scale; }

  // What the realtime loop does (RealtimeActions).
  void carry_out(const ProcessFault& f) override { carry_out(f.action, f.for_s, "faults.processes"); }
  // Keeps the state reader's partitions on the robots in range or near. Not under mutex_ and not
  // in a DDS listener: Fast DDS calls on_state with its reader's lock held, a reader's new
  // partitions need that lock, and Fast DDS's discovery takes the same locks in the other order
  // (in lockstep run's thread sets what a step found, subscribe).
  void follow_radio(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby) override {
    if (partitioned_ && radio_.follow(step, in_range, nearby)) {
      dds::set_partitions(state_subscriber_, partitions_of(radio_.peers()));
    }
  }
  PeerTable::Delivery delivery_of(std::int64_t step, const std::vector<int>& came_in_range) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return inputs_.delivery_of(step, came_in_range);
  }
  bool heard_from_all() override {
    std::lock_guard<std::mutex> lock(mutex_);
    return inputs_.peers().heard_from_all();
  }
  void command(std::int64_t step, const BodyState& body, const std::vector<int>& came_in_range) override {
    Observation obs;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // Not for a stale peer: a stopped robot would delay every other robot's command by half a
      // period at every step, and under load some of them past the world's tick.
      changed_.wait_for(lock, std::chrono::duration<double>(0.5 * period_s()),
                        [&] { return inputs_.ended() || !inputs_.peers().awaits_state_of(step, kStalePeerSteps); });
      const double t = static_cast<double>(step) * scenario_.step_s;
      for (const StalePeers::Change& c : stale_peers_.update(inputs_.peers(), step, came_in_range)) {
        if (c.stale) {
          spdlog::info("peer {} stale at t = {:.2f} s: its newest state is {:.2f} s old", c.peer, t,
                       static_cast<double>(c.behind_steps) * scenario_.step_s);
        } else {
          spdlog::info("peer {} heard again at t = {:.2f} s", c.peer, t);
        }
      }
      // A late peer's state is older than our own by whole steps: the controller's age.
      obs = make_observation(step, {step, body, inputs_.sensors()->command_step}, inputs_.sensors()->points, inputs_.sensors()->robot_points,
                             inputs_.known_peers(step), scenario_.comm_range_m);
    }
    last_ = controller_->compute(obs);
    publish_command(step, last_);
  }
  void repeat_command(std::int64_t step) override { publish_command(step, last_); }
  void report(std::int64_t step) override {
    report_step_ = step;
    maybe_report();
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
    for (const wire::LiveProcessCommand& command : c.mine) carry_out(command.action, command.for_s, "erc-fault");
  }

  bool reporting_links() const {
    return links_writer_ && (!scenario_.faults.network.empty() || (live_faults_ && live_faults_->changed()));
  }
  // Under network faults: what this robot's incoming links delivered and how old its newest
  // state of each peer is, twice a second (erc/links). And the samples it refused, when that
  // changed (erc/rejected).
  void maybe_report() {
    rejected_.maybe_report(report_step_);
    if (!reporting_links() || Clock::now() - last_report_ < std::chrono::milliseconds(500)) return;
    report_links(false);
  }
  void report_links(bool final) {
    last_report_ = Clock::now();
    wire::LinkReportMessage r;
    r.receiver = id_;
    r.final = final;
    std::map<std::pair<int, int>, faults::LinkCounts> counts =
        lockstep_ ? runner_.drive().link_counts() : link_faults_->counts();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const PeerTable& known = lockstep_ ? runner_.drive().heard() : inputs_.peers();
      for (const IncomingLink& l : incoming_links(id_, std::move(counts), known, report_step_, scenario_.step_s)) {
        r.entries.push_back(wire::LinkEntry{l.from, l.counts, l.age_s});
      }
    }
    r.header = links_stamper_.next(report_step_);
    msg::LinkReport m = wire::to_wire(r);
    links_writer_->write(m);
  }

  // A start that takes long is nearly always discovery: say what this agent has heard and
  // which endpoints have matched, so that the log shows which link is missing.
  void report_startup() {
    std::lock_guard<std::mutex> lock(mutex_);
    spdlog::warn("still starting after {:.1f} s: sensors {}, peers not heard: {}; "
                 "matched: state readers {}, state writers {}, command readers {}, sensors {}",
                 now_s(), inputs_.sensors() ? "yes" : "no", unheard_peers(inputs_.peers()), state_writer_.matched(),
                 state_reader_.matched(), command_writer_.matched(), sensors_reader_.matched());
  }

  const Scenario& scenario_;
  int id_;
  std::vector<std::string> restart_argv_;
  bool lockstep_;
  std::unique_ptr<Controller> controller_;
  std::mutex mutex_;
  WakeCondition changed_;  // under mutex_
  AgentInputs inputs_;     // under mutex_
  LockstepRunner runner_{scenario_, id_, mutex_, changed_, inputs_, *this};
  StalePeers stale_peers_;  // realtime; under mutex_
  // Realtime with network faults: the fault transport's model of this robot's incoming links,
  // on the run's simulated time (the newest odometry's).
  std::shared_ptr<std::atomic<double>> sim_time_s_ = std::make_shared<std::atomic<double>>(0.0);
  std::shared_ptr<dds::LinkFaults> link_faults_;
  Decision last_;
  std::uint64_t incarnation_;
  dds::HeaderStamper state_stamper_, command_stamper_;  // seq is per writer
  // The newest state written, and when it goes again (lockstep); state_stamper_ too is under
  // state_mutex_, which is taken after mutex_ where both are. The first repeat after twice the
  // last step, at least 50 ms (a lost state of a small swarm's sub-millisecond step costs 50 ms,
  // not the 250 ms the reliable states' heartbeats took), at most 1 s.
  std::mutex state_mutex_;
  std::optional<wire::StateMessage> newest_state_;
  StateRepeat state_repeat_{std::chrono::milliseconds(50), std::chrono::seconds(1)};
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
  RadioSubscriptions radio_;  // whose partitions the reader lists; only the thread that drives the steps uses it
  dds::fdds::Publisher* state_publisher_ =
      partitioned_ ? participant_.publisher_in({dds::state_partition(id_)}) : nullptr;
  dds::fdds::Subscriber* state_subscriber_ =
      partitioned_ ? participant_.subscriber_in(partitions_of(radio_.peers())) : nullptr;
  dds::Writer<msg::RobotState, msg::RobotStatePubSubType> state_writer_;
  dds::Writer<msg::Command, msg::CommandPubSubType> command_writer_;
  // Under network faults, planned or (realtime) live: erc/links.
  std::unique_ptr<dds::Writer<msg::LinkReport, msg::LinkReportPubSubType>> links_writer_ =
      scenario_.faults.network.empty() && lockstep_
          ? nullptr
          : std::make_unique<dds::Writer<msg::LinkReport, msg::LinkReportPubSubType>>(participant_, wire::kLinksTopic,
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
