// erc-rogue: a participant that is not one of the swarm's, sending forged and broken samples
// into a running swarm, to test that every receiver refuses them (common/sample_check.h).
// It waits until the swarm runs, sends N samples (tests/programs/rogue/attacks.h), each acknowledged by
// every reader, and prints what it sent as one JSON object. With --listen it only looks: what a
// participant without the swarm's certificates discovers, reads and gets in. A test tool: never
// point it at a swarm that drives real robots.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>
#include <type_traits>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <spdlog/spdlog.h>

#include "agent/controller_params.h"
#include "common/dds/dds_node.h"
#include "common/dds/rejected_reports.h"
#include "common/wire/wire.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "common/os/paths.h"
#include "common/scenario.h"
#include "common/yaml_reader.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tests/programs/rogue/attacks.h"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

// An identity no swarm process has: receivers name the rogue by its GUID prefix.
constexpr std::uint32_t kForeignIdentity = 0x52474f55u;

template <class W>
bool wait_matched(const W& writer, int n, Clock::time_point deadline) {
  while (writer.matched() < n && Clock::now() < deadline && !g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return writer.matched() >= n;
}

// --listen: what a participant sees and gets in on the swarm's domain, counted (its own
// endpoints, which Fast DDS reports too, left out).
class Discoveries : public erc::dds::fdds::DomainParticipantListener {
 public:
  explicit Discoveries(const eprosima::fastrtps::rtps::GuidPrefix_t& own) : own_(own) {}
  void on_participant_discovery(erc::dds::fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
  void on_publisher_discovery(erc::dds::fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER || info.info.guid().guidPrefix == own_) return;
    ++publications;
    std::lock_guard<std::mutex> lock(mutex);
    topics.insert(info.info.topicName().to_string());
  }
  void on_subscriber_discovery(erc::dds::fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER || info.info.guid().guidPrefix == own_) return;
    ++subscriptions;
    std::lock_guard<std::mutex> lock(mutex);
    topics.insert(info.info.topicName().to_string());
  }
  std::atomic<int> participants{0}, publications{0}, subscriptions{0};
  std::mutex mutex;
  std::set<std::string> topics;

 private:
  eprosima::fastrtps::rtps::GuidPrefix_t own_;
};

int listen(int domain, const std::string& profiles, const erc::ids::Place& place, const erc::Scenario& scenario,
           double seconds, const erc::security::Files* secure) {
  std::atomic<std::uint64_t> read{0};
  erc::dds::Participant participant(domain, profiles, "erc-rogue", place, "erc_loopback", nullptr, secure);
  Discoveries seen(participant.get()->guid().guidPrefix);
  // No status in the mask: the readers keep their own data callbacks (a participant listener
  // with data_on_readers would take them over); discovery is reported whatever the mask.
  participant.get()->set_listener(&seen, erc::dds::fdds::StatusMask::none());
  // Samples of others (its own writers' come back to its own readers).
  const auto count = [&](const auto&, const erc::dds::fdds::SampleInfo& info) {
    if (!participant.wrote(info)) ++read;
  };
  // Every endpoint its permissions allow (with a certificate, access control may deny some).
  std::vector<std::string> denied;
  const auto endpoint = [&](auto make) -> decltype(make()) {
    try {
      return make();
    } catch (const erc::dds::DdsError& e) {
      denied.push_back(e.what());
      return nullptr;
    }
  };
  using StateReader = erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType>;
  using CommandReader = erc::dds::Reader<erc::msg::Command, erc::msg::CommandPubSubType>;
  using StatusReader = erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>;
  using SensorsReader = erc::dds::Reader<erc::msg::Sensors, erc::msg::SensorsPubSubType>;
  using StateWriter = erc::dds::Writer<erc::msg::RobotState, erc::msg::RobotStatePubSubType>;
  using CommandWriter = erc::dds::Writer<erc::msg::Command, erc::msg::CommandPubSubType>;
  auto states = endpoint([&] { return std::make_unique<StateReader>(participant, erc::dds::kStateTopic, "monitor_reader", count,
                                                              participant.any_partition_subscriber()); });
  auto commands = endpoint([&] { return std::make_unique<CommandReader>(participant, erc::dds::kCommandTopic, "monitor_reader", count); });
  auto status = endpoint([&] { return std::make_unique<StatusReader>(participant, erc::dds::kWorldStatusTopic, "monitor_reader", count); });
  std::vector<std::unique_ptr<SensorsReader>> sensors;
  for (int id : scenario.robot_ids()) {
    sensors.push_back(endpoint([&] {
      return std::make_unique<SensorsReader>(participant, erc::dds::robot_topic(erc::dds::kSensorsTopic, id), "monitor_reader", count);
    }));
  }
  auto state_writer = endpoint([&] {
    return std::make_unique<StateWriter>(participant, erc::dds::kStateTopic, "realtime_writer", participant.any_partition_publisher());
  });
  auto command_writer = endpoint([&] { return std::make_unique<CommandWriter>(participant, erc::dds::kCommandTopic, "realtime_writer"); });
  for (const std::string& d : denied) spdlog::info("{} (denied by the permissions)", d);
  // Plausible states and commands (robots at their starts, a small push), ten a second per robot.
  std::uint64_t written = 0, seq = 0;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end && !g_stop) {
    ++seq;
    for (const erc::RobotSpec& robot : scenario.robots) {
      const erc::wire::Header header{kForeignIdentity, seq, 1, erc::dds::wall_clock_ns()};
      erc::msg::RobotState state = erc::wire::to_wire(erc::wire::StateMessage{
          robot.id, header, {robot.start, erc::Vec3::Zero()}, erc::Mode::kFormation, 1.0, -1, "erc"});
      erc::msg::Command command = erc::wire::to_wire(
          erc::wire::CommandMessage{robot.id, header, erc::Vec3(0.0, 1.0, 0.0), erc::Mode::kFormation, 1.0, -1});
      written += state_writer && state_writer->write(state) ? 1 : 0;
      written += command_writer && command_writer->write(command) ? 1 : 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  participant.get()->set_listener(nullptr);
  std::string topics;
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const std::string& t : seen.topics) topics += (topics.empty() ? "\"" : ", \"") + t + "\"";
  }
  std::cout << "{\"participants\": " << seen.participants << ", \"publications\": " << seen.publications
            << ", \"subscriptions\": " << seen.subscriptions << ", \"topics\": [" << topics << "], \"read\": " << read
            << ", \"written\": " << written << ", \"denied_endpoints\": " << denied.size()
            << "}" << std::endl;
  return 0;
}

// erc-rogue's command line.
struct RogueOptions {
  erc::cli::SwarmFlags swarm;
  int as_robot = -1, about = -1;
  std::uint64_t samples = 10000;
  double timeout_s = 30.0, listen_s = 0.0, pace_ms = 0.0;
  std::string member;
  erc::log::Level log_level = erc::log::Level::info;
};

void declare(CLI::App& app, RogueOptions& o) {
  const erc::cli::SwarmOptions joined =
      erc::cli::add_swarm_options(app, o.swarm, erc::cli::kScenario | erc::cli::kSet | erc::cli::kSecure);
  joined.scenario->required();
  app.add_option("--samples", o.samples, "how many samples to send (default 10000)")->check(CLI::Range(1, 10000000));
  app.add_option("--pace-ms", o.pace_ms,
                 "wait this long after each sample (default 0): a reader that keeps only the newest sample of a robot "
                 "(the lockstep state reader) loses the earlier ones of a burst before its listener takes them")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--as-robot", o.as_robot,
                 "take this robot's identity (as a robot with a bug would have) and send only broken samples; "
                 "default: an identity of its own, and every kind")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", o.timeout_s, "give up (exit 1) when the swarm does not run within this many seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--about", o.about, "every sample is about this robot (default: the robots in turn)")->check(CLI::NonNegativeNumber);
  app.add_option("--member", o.member,
                 "the member whose certificate to take (robot_2, tool, ...); it may write only what that member "
                 "may: as a robot, states and commands of every kind")
      ->needs(joined.secure);
  joined.secure->needs("--member");
  app.add_option("--listen", o.listen_s,
                 "for this many seconds only count what it discovers and reads, and write states and commands to no "
                 "one in particular; print the counts as JSON")
      ->check(CLI::PositiveNumber);
  erc::cli::add_log_level_option(app, o.log_level);
}

// The rogue's participant in the swarm: what it sees of the swarm, and a reliable writer per topic
// it forges samples on.
class RogueLink {
 public:
  // `impersonating`: with a robot's identity (no sensors then); `secure`: a member's certificate
  // (only the topics a robot may write).
  RogueLink(const RogueOptions& o, const erc::Scenario& scenario, const erc::ids::Place& place,
            const erc::security::Files* secure, bool impersonating)
      : domain_(o.swarm.domain),
        scenario_(scenario),
        envelope_(erc::checks::Envelope::of(scenario)),
        participant_(o.swarm.domain, o.swarm.dds_profiles, "erc-rogue", place, "erc_loopback", nullptr, secure),
        states_(participant_, erc::dds::kStateTopic, "monitor_reader",
                [this](const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo& i) { on_state(m, i); },
                participant_.any_partition_subscriber()),
        status_(participant_, erc::dds::kWorldStatusTopic, "monitor_reader",
                [this](const erc::msg::WorldStatus& m, const erc::dds::fdds::SampleInfo& i) {
                  if (!erc::dds::sender_of(i).is_world()) return;
                  const erc::wire::StatusMessage s = erc::wire::from_wire(m);
                  std::lock_guard<std::mutex> lock(mutex_);
                  sight_.step = std::max(sight_.step, s.header.step);
                  running_ = s.phase == erc::wire::WorldPhase::kRunning;
                }),
        // Reliable writers that keep every sample until every reader has acknowledged it (profile
        // rogue_writer): each reaches every receiver, so that the receivers' counts can be compared
        // with what was sent. The states go in every partition, where the agents' readers listen.
        state_writer_(participant_, erc::dds::kStateTopic, "rogue_writer", participant_.any_partition_publisher()),
        command_writer_(participant_, erc::dds::kCommandTopic, "rogue_writer") {
    // The forged statuses go where the agents read the world's: its events.
    if (secure == nullptr) status_writer_ = std::make_unique<StatusWriter>(participant_, erc::dds::kWorldEventsTopic, "rogue_writer");
    if (!impersonating && secure == nullptr) {
      for (int id : scenario.robot_ids()) {
        sensors_writers_[id] = std::make_unique<SensorsWriter>(participant_, erc::dds::robot_topic(erc::dds::kSensorsTopic, id),
                                                               "rogue_writer");
      }
    }
  }

  std::string label() const { return erc::checks::Sender::of(participant_.get()->guid().guidPrefix.value).label(); }

  // Until every reader matched, the world runs and every robot has been heard; false (said why)
  // when that did not come within the timeout.
  bool wait_until_running(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    const int n = scenario_.robot_count();
    bool matched = wait_matched(state_writer_, n, deadline) && wait_matched(command_writer_, 1, deadline) &&
                   (!status_writer_ || wait_matched(*status_writer_, n, deadline));
    for (const auto& [id, w] : sensors_writers_) matched = matched && wait_matched(*w, 1, deadline);
    while (matched && !g_stop && Clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (running_ && static_cast<int>(sight_.states.size()) == n) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (matched && running_ && static_cast<int>(sight_.states.size()) >= n) return true;
    spdlog::error("the swarm on domain {} did not run within {} s (matched every reader: {}, running: {}, robots seen: {} of {})",
                  domain_, timeout_s, matched ? "yes" : "no", running_ ? "yes" : "no",
                  sight_.states.size(), n);
    return false;
  }

  erc::rogue::Attack make_attack(std::uint64_t i, const std::vector<erc::rogue::Kind>& rotation, std::optional<int> subject,
                                 std::uint64_t incarnation, std::map<erc::rogue::Topic, std::uint64_t>& seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    return erc::rogue::make_attack(scenario_, sight_, i, rotation, subject, incarnation, seq);
  }

  // False when the sample could not be written within 5 s.
  bool send(const erc::rogue::Attack& a) {
    const erc::wire::Header header{a.incarnation, a.seq, a.step, a.stamp_ns};
    switch (a.topic) {
      case erc::rogue::Topic::kState: {
        erc::msg::RobotState m = erc::wire::to_wire(
            erc::wire::StateMessage{a.robot_id, header, {a.position, a.velocity}, erc::Mode::kFormation, a.kappa, a.leader, "erc"});
        return state_writer_.write(m);
      }
      case erc::rogue::Topic::kCommand: {
        erc::msg::Command m = erc::wire::to_wire(
            erc::wire::CommandMessage{a.robot_id, header, a.acceleration, erc::Mode::kFormation, a.kappa, a.leader});
        return command_writer_.write(m);
      }
      case erc::rogue::Topic::kStatus: {
        erc::wire::StatusMessage s;
        s.header = header;
        s.scenario = scenario_.name;
        s.step_s = scenario_.step_s;
        s.sim_time_s = static_cast<double>(a.step) * scenario_.step_s;
        s.phase = erc::wire::WorldPhase::kEnded;
        s.outcome = erc::Outcome::kSuccess;
        s.robots_expected = s.robots_alive = scenario_.robot_count();
        erc::msg::WorldStatus m = erc::wire::to_wire(s);
        return status_writer_->write(m);
      }
      case erc::rogue::Topic::kSensors: {  // no obstacle in sight, the body where the attack puts it
        erc::msg::Sensors m = erc::wire::to_wire(erc::wire::SensorsMessage{
            a.robot_id, header, {a.position, a.velocity}, {}, {}, scenario_.sensing_range_m, {}, {}});
        return sensors_writers_.at(a.robot_id)->write(m);
      }
    }
    return false;
  }

  bool wait_acks() {
    bool ok = state_writer_.wait_for_acknowledgments(5.0) && command_writer_.wait_for_acknowledgments(5.0) &&
              (!status_writer_ || status_writer_->wait_for_acknowledgments(5.0));
    for (auto& [id, w] : sensors_writers_) ok = w->wait_for_acknowledgments(5.0) && ok;
    return ok;
  }

 private:
  using StatusWriter = erc::dds::Writer<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType>;
  using SensorsWriter = erc::dds::Writer<erc::msg::Sensors, erc::msg::SensorsPubSubType>;

  void on_state(const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo& i) {
    const erc::checks::Sender from = erc::dds::sender_of(i);
    const erc::wire::StateMessage s = erc::wire::from_wire(m);
    // Only the real robots' states (another rogue may speak for one of them too).
    if (!from.is_robot(s.robot_id) || participant_.wrote(i) ||
        erc::checks::check_state(envelope_, s.robot_id, s.header.step, s.odometry_step, s.body.position, s.body.velocity, s.kappa, s.leader)) {
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    sight_.states[s.robot_id] = {s.header.incarnation, s.header.seq, s.header.step, s.header.stamp_ns, s.body.position,
                                 s.body.velocity};
  }

  const int domain_;
  const erc::Scenario& scenario_;
  const erc::checks::Envelope envelope_;
  std::mutex mutex_;
  erc::rogue::Sight sight_;
  bool running_ = false;
  erc::dds::Participant participant_;
  erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType> states_;
  erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status_;
  erc::dds::Writer<erc::msg::RobotState, erc::msg::RobotStatePubSubType> state_writer_;
  erc::dds::Writer<erc::msg::Command, erc::msg::CommandPubSubType> command_writer_;
  std::unique_ptr<StatusWriter> status_writer_;
  std::map<int, std::unique_ptr<SensorsWriter>> sensors_writers_;
};

// Waits until the swarm runs, sends the samples (each batch acknowledged), prints the tally.
int attack(const RogueOptions& o, const erc::Scenario& scenario, const erc::ids::Place& place, const erc::security::Files* secure,
           std::optional<int> impersonate) {
  RogueLink link(o, scenario, place, secure, impersonate.has_value());
  const std::string label = link.label();
  // Plain: every kind, or a buggy robot's broken ones. A secure member: the topics a robot may write.
  const std::vector<erc::rogue::Kind> rotation =
      secure != nullptr ? erc::rogue::kinds_on({erc::rogue::Topic::kState, erc::rogue::Topic::kCommand})
                        : erc::rogue::kinds(impersonate.has_value());
  const std::optional<int> subject = impersonate ? impersonate : o.about >= 0 ? std::optional<int>(o.about) : std::nullopt;
  if (!link.wait_until_running(o.timeout_s)) return 1;
  spdlog::info("sending {} samples as {}", o.samples, label);

  const std::uint64_t incarnation = erc::dds::new_incarnation();
  std::map<erc::rogue::Topic, std::uint64_t> seq;
  erc::rogue::Tally tally;
  constexpr int kBatch = 512;  // then wait for the acknowledgments (the writers keep 4096 at most)
  for (std::uint64_t i = 0; i < o.samples && !g_stop; ++i) {
    const erc::rogue::Attack a = link.make_attack(i, rotation, subject, incarnation, seq);
    if (!link.send(a)) {
      spdlog::error("a {} sample could not be written within 5 s (after {} samples)", erc::rogue::topic_name(a.topic), tally.sent);
      return 1;
    }
    tally.count(a);
    if (o.pace_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(o.pace_ms));
    if (tally.sent % kBatch == 0 && !link.wait_acks()) {
      spdlog::error("a reader did not acknowledge the rogue's samples within 5 s (after {} samples)", tally.sent);
      return 1;
    }
  }
  if (!link.wait_acks()) spdlog::warn("a reader did not acknowledge the last samples within 5 s");
  std::cout << tally.json(label) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "erc-rogue: sends forged and broken samples (NaN, infinities, huge values, unknown ids, far and future steps,\n"
      "replays, other incarnations, future stamps, commands, an ended status, sensors 1 m off or without obstacles)\n"
      "into a running plain swarm, to test the receivers' checks. Prints what it sent as JSON. A test tool.\n"
      "With --secure DIR --member NAME it joins a secure swarm with that member's certificate (an insider);\n"
      "with --listen S it only counts, for S seconds, the topics it discovers and the samples it reads, and\n"
      "writes states and commands whether or not anyone matched (what an outsider gets in)."};
  RogueOptions o;
  declare(app, o);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-rogue", o.log_level)) return *rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const erc::Scenario scenario = erc::load_scenario(o.swarm.scenario, o.swarm.scenario_overrides(),
                                                      erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    const std::optional<int> impersonate = o.as_robot >= 0 ? std::optional<int>(o.as_robot) : std::nullopt;
    erc::rogue::check_robot_flags(scenario, o.as_robot, o.about);
    if (impersonate && !o.swarm.secure_dir.empty()) throw std::invalid_argument("--as-robot is for a plain swarm; --member takes a certificate");
    const std::optional<erc::security::Files> secure = erc::security::join_swarm(scenario, o.member);
    erc::ids::Place place = erc::ids::tool_place(erc::dds::free_tool_slot(o.swarm.domain));
    place.identity = impersonate ? erc::ids::encode({erc::ids::Role::kRobot, *impersonate}) : kForeignIdentity;
    if (o.listen_s > 0) {
      return listen(o.swarm.domain, o.swarm.dds_profiles, place, scenario, o.listen_s, erc::security::secure_or_null(secure));
    }
    return attack(o, scenario, place, erc::security::secure_or_null(secure), impersonate);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
