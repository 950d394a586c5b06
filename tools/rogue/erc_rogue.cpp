// erc-rogue: a participant that is not one of the swarm's, sending forged and broken samples
// into a running plain swarm, to test that every receiver refuses them (common/sample_check.h).
// It waits until the swarm runs, sends N samples (tools/rogue/attacks.h), each acknowledged by
// every reader, and prints what it sent as one JSON object. A test tool: never point it at a
// swarm that drives real robots.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <type_traits>

#include <spdlog/spdlog.h>

#include "common/dds/dds_node.h"
#include "common/dds/rejected_reports.h"
#include "common/dds/wire.h"
#include "common/log.h"
#include "common/scenario.h"
#include "common/yaml_reader.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tools/rogue/attacks.h"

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "erc-rogue: sends forged and broken samples (NaN, infinities, huge values, unknown ids, far and future steps,\n"
      "replays, other incarnations, future stamps, commands, an ended status, odometry, scans) into a running plain\n"
      "swarm, to test the receivers' checks. Prints what it sent as JSON. A test tool."};
  std::string scenario_path, profiles = erc::dds::default_profiles_path();
  erc::Overrides overrides;
  int domain = 0, as_robot = -1;
  std::uint64_t samples = 10000;
  double timeout_s = 30.0;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("--domain", domain, "DDS domain id of the swarm")->check(CLI::Range(0, erc::ids::kMaxDomainId));
  app.add_option("--scenario", scenario_path, "the swarm's scenario (its robots)")->required()->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a scenario key as the swarm was started with; repeatable");
  app.add_option("--samples", samples, "how many samples to send (default 10000)")->check(CLI::Range(1, 10000000));
  app.add_option("--as-robot", as_robot,
                 "take this robot's identity (as a robot with a bug would have) and send only broken samples; "
                 "default: an identity of its own, and every kind")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", timeout_s, "give up (exit 1) when the swarm does not run within this many seconds")
      ->check(CLI::PositiveNumber);
  app.add_option("--dds-profiles", profiles, "Fast DDS XML profiles file");
  erc::log::add_level_option(app, log_level);
  if (const auto rc = erc::log::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-rogue", log_level);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const erc::Scenario scenario = erc::load_scenario(scenario_path, overrides);
    const std::optional<int> impersonate = as_robot >= 0 ? std::optional<int>(as_robot) : std::nullopt;
    if (impersonate && scenario.index_of(*impersonate) < 0) {
      throw std::invalid_argument("--as-robot: expected one of the robot ids " + erc::yaml::join(scenario.robot_ids()) +
                                  ", found " + std::to_string(*impersonate));
    }
    erc::ids::Place place = erc::ids::tool_place(erc::dds::free_tool_slot(domain));
    place.identity = impersonate ? erc::ids::encode({erc::ids::Role::kRobot, *impersonate}) : kForeignIdentity;
    erc::dds::Participant participant(domain, profiles, "erc-rogue", place);
    const std::string label = erc::checks::Sender::of(participant.get()->guid().guidPrefix.value).label;

    const erc::checks::Envelope envelope = erc::checks::Envelope::of(scenario);
    std::mutex mutex;
    erc::rogue::Sight sight;
    bool running = false;
    erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType> states(
        participant, erc::dds::kStateTopic, "monitor_reader", [&](const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo& i) {
          const erc::checks::Sender from = erc::dds::sender_of(i);
          const erc::dds::StateMessage s = erc::dds::from_wire(m);
          // Only the real robots' states (another rogue may speak for one of them too).
          if (!from.is_robot(s.robot_id) || participant.wrote(i) ||
              erc::checks::check_state(envelope, s.robot_id, s.header.step, s.body.position, s.body.velocity, s.kappa,
                                       s.leader)) {
            return;
          }
          std::lock_guard<std::mutex> lock(mutex);
          sight.states[s.robot_id] = {s.header.incarnation, s.header.seq, s.header.step, s.header.stamp_ns,
                                      s.body.position, s.body.velocity};
        });
    erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status(
        participant, erc::dds::kWorldStatusTopic, "monitor_reader", [&](const erc::msg::WorldStatus& m, const erc::dds::fdds::SampleInfo& i) {
          if (!erc::dds::sender_of(i).is_world()) return;
          const erc::dds::StatusMessage s = erc::dds::from_wire(m);
          std::lock_guard<std::mutex> lock(mutex);
          sight.step = std::max(sight.step, s.header.step);
          running = s.phase == erc::dds::WorldPhase::kRunning;
        });
    // Reliable writers that keep every sample until every reader has acknowledged it (profile
    // rogue_writer): each reaches every receiver, so that the receivers' counts can be compared
    // with what was sent.
    erc::dds::Writer<erc::msg::RobotState, erc::msg::RobotStatePubSubType> state_writer(participant, erc::dds::kStateTopic, "rogue_writer");
    erc::dds::Writer<erc::msg::Command, erc::msg::CommandPubSubType> command_writer(participant, erc::dds::kCommandTopic, "rogue_writer");
    erc::dds::Writer<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status_writer(participant, erc::dds::kWorldStatusTopic,
                                                                            "rogue_writer");
    std::map<int, std::unique_ptr<erc::dds::Writer<erc::msg::Odometry, erc::msg::OdometryPubSubType>>> odometry_writers;
    std::map<int, std::unique_ptr<erc::dds::Writer<erc::msg::RangeScan, erc::msg::RangeScanPubSubType>>> scan_writers;
    if (!impersonate) {
      for (int id : scenario.robot_ids()) {
        odometry_writers[id] = std::make_unique<erc::dds::Writer<erc::msg::Odometry, erc::msg::OdometryPubSubType>>(
            participant, erc::dds::robot_topic(erc::dds::kOdometryTopic, id), "rogue_writer");
        scan_writers[id] = std::make_unique<erc::dds::Writer<erc::msg::RangeScan, erc::msg::RangeScanPubSubType>>(
            participant, erc::dds::robot_topic(erc::dds::kScanTopic, id), "rogue_writer");
      }
    }

    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    const int n = scenario.robot_count();
    bool matched = wait_matched(state_writer, n, deadline) && wait_matched(command_writer, 1, deadline) &&
                   wait_matched(status_writer, n, deadline);
    for (const auto& [id, w] : odometry_writers) matched = matched && wait_matched(*w, 1, deadline);
    for (const auto& [id, w] : scan_writers) matched = matched && wait_matched(*w, 1, deadline);
    while (matched && !g_stop && Clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (running && static_cast<int>(sight.states.size()) == n) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!matched || !running || static_cast<int>(sight.states.size()) < n) {
        spdlog::error("the swarm on domain {} did not run within {} s (matched every reader: {}, running: {}, robots seen: {} of {})",
                      domain, timeout_s, matched ? "yes" : "no", running ? "yes" : "no", sight.states.size(), n);
        return 1;
      }
    }
    spdlog::info("sending {} samples as {}", samples, label);

    const std::uint64_t incarnation = erc::dds::new_incarnation();
    std::map<erc::rogue::Topic, std::uint64_t> seq;
    std::map<std::string, std::uint64_t> by_kind, by_topic;
    std::map<int, std::uint64_t> odometry_sent, scan_sent;
    std::uint64_t sent = 0;
    constexpr int kBatch = 512;  // then wait for the acknowledgments (the writers keep 4096 at most)
    const auto wait_acks = [&] {
      bool ok = state_writer.wait_for_acknowledgments(5.0) && command_writer.wait_for_acknowledgments(5.0) &&
                status_writer.wait_for_acknowledgments(5.0);
      for (auto& [id, w] : odometry_writers) ok = w->wait_for_acknowledgments(5.0) && ok;
      for (auto& [id, w] : scan_writers) ok = w->wait_for_acknowledgments(5.0) && ok;
      return ok;
    };
    for (std::uint64_t i = 0; i < samples && !g_stop; ++i) {
      erc::rogue::Attack a;
      {
        std::lock_guard<std::mutex> lock(mutex);
        a = erc::rogue::make_attack(scenario, sight, i, impersonate, incarnation, seq);
      }
      const erc::dds::Header header{a.incarnation, a.seq, a.step, a.stamp_ns};
      bool written = false;
      switch (a.topic) {
        case erc::rogue::Topic::kState: {
          erc::msg::RobotState m = erc::dds::to_wire(erc::dds::StateMessage{a.robot_id, header, {a.position, a.velocity},
                                                             erc::Mode::kFormation, a.kappa, a.leader, "erc"});
          written = state_writer.write(m);
          break;
        }
        case erc::rogue::Topic::kCommand: {
          erc::msg::Command m = erc::dds::to_wire(
              erc::dds::CommandMessage{a.robot_id, header, a.acceleration, erc::Mode::kFormation, a.kappa, a.leader});
          written = command_writer.write(m);
          break;
        }
        case erc::rogue::Topic::kStatus: {
          erc::dds::StatusMessage s;
          s.header = header;
          s.scenario = scenario.name;
          s.step_s = scenario.step_s;
          s.sim_time_s = static_cast<double>(a.step) * scenario.step_s;
          s.phase = erc::dds::WorldPhase::kEnded;
          s.outcome = erc::Outcome::kSuccess;
          s.robots_expected = s.robots_alive = n;
          erc::msg::WorldStatus m = erc::dds::to_wire(s);
          written = status_writer.write(m);
          break;
        }
        case erc::rogue::Topic::kOdometry: {
          erc::msg::Odometry m = erc::dds::to_wire(erc::dds::OdometryMessage{a.robot_id, header, {a.position, a.velocity}});
          written = odometry_writers.at(a.robot_id)->write(m);
          ++odometry_sent[a.robot_id];
          break;
        }
        case erc::rogue::Topic::kScan: {
          erc::msg::RangeScan m = erc::dds::to_wire(erc::dds::ScanMessage{a.robot_id, header, scenario.sensing_range_m, {}, {}});
          written = scan_writers.at(a.robot_id)->write(m);
          ++scan_sent[a.robot_id];
          break;
        }
      }
      if (!written) {
        spdlog::error("a {} sample could not be written within 5 s (after {} samples)", erc::rogue::topic_name(a.topic), sent);
        return 1;
      }
      ++sent;
      ++by_kind[erc::rogue::kind_name(a.kind)];
      ++by_topic[erc::rogue::topic_name(a.topic)];
      if (sent % kBatch == 0 && !wait_acks()) {
        spdlog::error("a reader did not acknowledge the rogue's samples within 5 s (after {} samples)", sent);
        return 1;
      }
    }
    if (!wait_acks()) spdlog::warn("a reader did not acknowledge the last samples within 5 s");
    const auto json_counts = [](const auto& counts) {
      std::string out = "{";
      for (const auto& [key, count] : counts) {
        std::string name;
        if constexpr (std::is_same_v<std::decay_t<decltype(key)>, int>) name = std::to_string(key);
        else name = key;
        out += (out.size() > 1 ? ", \"" : "\"") + name + "\": " + std::to_string(count);
      }
      return out + "}";
    };
    std::cout << "{\"sender\": \"" << label << "\", \"sent\": " << sent << ", \"by_topic\": " << json_counts(by_topic)
              << ", \"by_kind\": " << json_counts(by_kind) << ", \"odometry\": " << json_counts(odometry_sent)
              << ", \"scan\": " << json_counts(scan_sent) << "}" << std::endl;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
