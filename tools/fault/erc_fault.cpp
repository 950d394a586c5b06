// erc-fault: changes the faults of a running realtime swarm from another terminal. It reads the
// live faults the world keeps published, makes one change, publishes the next revision, waits
// until the swarm has it, and leaves. Its own participant is no endpoint of the fault model, so
// its messages are never faulted.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "agent/controller_params.h"
#include "common/dds/dds_node.h"
#include "common/os/paths.h"
#include "common/dds/wire.h"
#include "common/hosts.h"
#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/os/host_commands.h"
#include "common/os/process_signals.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tools/fault/live_edit.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace ft = erc::fault_tool;

erc::fault_tool::LiveFaults to_live(const erc::dds::FaultControlMessage& m, const erc::Scenario& robots) {
  ft::LiveFaults live;
  live.revision = m.revision;
  live.network = erc::read_faults_yaml(robots, m.network_yaml, "the swarm's live faults").network;
  live.commands = m.processes;
  return live;
}

erc::dds::FaultControlMessage to_message(const ft::LiveFaults& live, const std::string& change, const erc::Scenario& robots,
                                         double now_s) {
  erc::dds::FaultControlMessage m;
  m.revision = live.revision;
  m.change = change;
  erc::Scenario s = robots;
  s.faults.network = live.network;
  m.network_yaml = erc::faults_yaml(s);
  erc::read_faults_yaml(robots, m.network_yaml, "the change");  // what the swarm will check
  for (const ft::ActiveLine& l : ft::active_lines(live, now_s)) m.active.push_back({l.what, l.at_s, l.until_s});
  m.processes = live.commands;
  return m;
}

std::string window_text(double at_s, double until_s) {
  return fmt::format("from {:.2f} s {}", at_s, until_s < 0 ? std::string("until cleared") : fmt::format("to {:.2f} s", until_s));
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"erc-fault: changes the faults of a running realtime swarm (erc-launch --clock realtime)\n"
               "from another terminal: partitions, lossy or late links, a robot's agent killed,\n"
               "paused or restarted. Times are the run's simulated time; --for S ends a fault S\n"
               "simulated seconds after it starts (default: until cleared).\n"
               "Exit code: 0 done, 1 no swarm or the swarm did not confirm, 2 bad input."};
  app.require_subcommand(1);
  std::string profiles = erc::default_dds_profiles(), scenario_path;
  std::vector<std::string> overrides;
  int domain = 0;
  double timeout_s = 5.0;
  app.add_option("--domain", domain, "DDS domain id of the swarm")->check(CLI::Range(0, 231));
  app.add_option("--dds-profiles", profiles, "Fast DDS XML profiles file")->check(CLI::ExistingFile);
  std::string hosts_file, host_name;
  app.add_option("--hosts", hosts_file, "hosts file of a swarm on several hosts (with --host)")->check(CLI::ExistingFile);
  app.add_option("--host", host_name, "the host of the hosts file this program runs on");
  std::string discovery = "simple";
  app.add_option("--discovery", discovery, erc::ids::kDiscoveryHelp)->check(CLI::IsMember(erc::ids::kDiscoveryNames));
  app.add_option("--scenario", scenario_path, "the swarm's scenario (robot ids); default: the robots heard");
  app.add_option("--set", overrides, "an override the swarm was started with (with --scenario)");
  std::string secure_dir;
  app.add_option("--secure", secure_dir, "join a secure swarm with the certificates in this directory (deploy/security/make-certs.sh); the same as --set run.security=DIR; needs --scenario");
  app.add_option("--timeout", timeout_s, "give up (exit 1) if the swarm is not seen this long")->check(CLI::PositiveNumber);
  std::optional<double> at_s;
  app.add_option("--at-s", at_s, "act when the run's simulated time reaches this (waits for it; default: now)")
      ->check(CLI::NonNegativeNumber);

  CLI::App* list = app.add_subcommand("list", "print the live faults");
  std::vector<std::string> groups;
  double for_s = 0.0;
  CLI::App* partition = app.add_subcommand("partition", "cut the swarm into groups, e.g. partition 0,1 2,3,4");
  partition->add_option("groups", groups, "robot ids per group, comma-separated (world: w)")->required()->expected(2, 64);
  partition->add_option("--for", for_s, "simulated seconds; default: until healed")->check(CLI::PositiveNumber);
  CLI::App* heal = app.add_subcommand("heal", "end every live partition");
  erc::faults::LinkRule rule;
  std::string from = "*", to = "*";
  CLI::App* link = app.add_subcommand("link", "loss, delay, duplication or a bandwidth limit on links from -> to");
  link->add_option("--from", from, "senders: *, or ids comma-separated (world: w)");
  link->add_option("--to", to, "receivers: *, or ids comma-separated (world: w)");
  for (const erc::faults::LinkField& f : erc::faults::link_fields()) {  // --loss, --burst-len, ...
    std::string name = "--" + std::string(f.key);
    std::replace(name.begin(), name.end(), '_', '-');
    link->add_option(name, rule.*f.member, std::string(f.doc))->check(CLI::Range(f.low, f.high));
  }
  link->add_option("--for", for_s, "simulated seconds; default: until cleared")->check(CLI::PositiveNumber);
  CLI::App* clear = app.add_subcommand("clear", "end every live network fault (not the scenario's own)");
  std::string target_text;
  CLI::App* kill = app.add_subcommand("kill", "SIGKILL a robot's agent (or the world: w)");
  kill->add_option("target", target_text, "robot id, or w for the world")->required();
  CLI::App* pause = app.add_subcommand("pause", "SIGSTOP a robot's agent for --for simulated seconds");
  pause->add_option("robot", target_text, "robot id")->required();
  pause->add_option("--for", for_s, "simulated seconds")->required()->check(CLI::PositiveNumber);
  CLI::App* restart = app.add_subcommand("restart", "SIGKILL a robot's agent and start a new one --for s later");
  restart->add_option("robot", target_text, "robot id")->required();
  restart->add_option("--for", for_s, "simulated seconds")->required()->check(CLI::PositiveNumber);
  std::string cut_name;
  CLI::App* cut_host = app.add_subcommand("cut-host", "cut a host of --hosts off the others (nftables in its network namespace)");
  cut_host->add_option("host", cut_name, "the host's name in the hosts file")->required();
  double cut_loss = 1.0;
  cut_host->add_option("--loss", cut_loss, "drop this share of the host's packets to and from the others, each on its own "
                                           "(default 1: all of them)")
      ->check(CLI::Range(0.001, 1.0));
  CLI::App* heal_host = app.add_subcommand("heal-host", "end a host's cut-off");
  heal_host->add_option("host", cut_name, "the host's name in the hosts file")->required();
  erc::log::Level log_level = erc::log::Level::warn;
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-fault", log_level);

  // Everything that can be checked without the swarm is checked first.
  std::optional<erc::HostsFile> hosts;
  std::vector<std::vector<int>> group_ids;
  std::optional<int> target;
  std::optional<erc::Scenario> scenario;
  try {
    for (const std::string& g : groups) group_ids.push_back(ft::parse_ids(g));
    if (link->parsed()) {
      rule.from = ft::parse_endpoints(from);
      rule.to = ft::parse_endpoints(to);
    }
    if (!target_text.empty()) {
      const std::vector<int> ids = ft::parse_ids(target_text);
      if (ids.size() != 1) throw std::invalid_argument("expected one robot id or w, found \"" + target_text + "\"");
      target = ids[0];
      if (*target == erc::faults::kWorld && !kill->parsed()) {
        throw std::invalid_argument("the world can only be killed, not paused or restarted");
      }
    }
    if (!secure_dir.empty() && scenario_path.empty()) throw std::invalid_argument("--secure needs --scenario (the swarm's robots)");
    if (!secure_dir.empty()) overrides.push_back("run.security=" + secure_dir);
    if (!scenario_path.empty()) scenario = erc::load_scenario(scenario_path, overrides,
                                                              erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    erc::tool_place_on(hosts_file, host_name, erc::ids::tool_slots().front());  // the file and host, checked now
    if (cut_host->parsed() || heal_host->parsed()) {
      if (hosts_file.empty()) throw std::invalid_argument("cut-host and heal-host need --hosts FILE and --host NAME");
      hosts = erc::load_hosts(hosts_file);
      const erc::Host& h = hosts->hosts[static_cast<std::size_t>(erc::host_index(*hosts, cut_name))];
      erc::cut_off_command(h, cut_loss);  // a host that cannot be cut off is refused here
      if (cut_host->parsed() && cut_name == host_name) {
        throw std::invalid_argument("host " + cut_name + " is the one erc-fault runs on: cut it off from another host");
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  try {
    const std::optional<erc::security::Files> secure =
        scenario ? erc::security::join_swarm(*scenario, erc::security::kToolMember) : std::nullopt;
    erc::dds::Participant participant(domain, profiles, "erc-fault",
                                      erc::with_discovery(erc::tool_place_on(hosts_file, host_name, erc::dds::free_tool_slot(domain)),
                                                          erc::ids::parse_discovery(discovery), hosts_file, domain),
                                      "erc_loopback", nullptr, erc::security::secure_or_null(secure));
    std::mutex mutex;
    std::optional<erc::dds::StatusMessage> status;
    Clock::time_point status_received;
    std::map<int, std::uint64_t> incarnations;  // by robot id, from their states
    std::optional<erc::dds::FaultControlMessage> current;
    erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status_reader(
        participant, erc::dds::kWorldStatusTopic, "lockstep_reader",
        [&](const erc::msg::WorldStatus& m, const erc::dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex);
          status = erc::dds::from_wire(m);
          status_received = Clock::now();
        });
    erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType> states(
        participant, erc::dds::kStateTopic, "monitor_reader",
        [&](const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex);
          incarnations[static_cast<int>(m.robot_id())] = m.header().incarnation();
        },
        participant.any_partition_subscriber());
    erc::dds::Reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType> control(
        participant, erc::dds::kFaultControlTopic, "lockstep_reader",
        [&](const erc::msg::FaultControl& m, const erc::dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!current || m.revision() > current->revision) current = erc::dds::from_wire(m);
        });
    erc::dds::Writer<erc::msg::FaultControl, erc::msg::FaultControlPubSubType> writer(
        participant, erc::dds::kFaultControlTopic, "control_writer");

    // The swarm is there when its world's status is, every robot has been heard, and the world's
    // copy of the live faults has matched (its history then follows).
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    auto ready = [&] {
      std::lock_guard<std::mutex> lock(mutex);
      return status && static_cast<int>(incarnations.size()) >= status->robots_alive && control.matched() > 0 &&
             writer.matched() >= status->robots_alive + 1;
    };
    while (!ready() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    // --at-s: the world's status (50 a second) says when; a world silent for the timeout is gone.
    while (at_s) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!status || status->phase == erc::dds::WorldPhase::kEnded || status->sim_time_s >= *at_s) break;
        if (Clock::now() - status_received > std::chrono::duration<double>(timeout_s)) {
          spdlog::error("the world on domain {} fell silent at t = {:.2f} s, before t = {:.2f} s", domain, status->sim_time_s,
                        *at_s);
          return 1;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    // Copies: the callbacks must not wait for this thread while it waits for acknowledgments.
    std::unique_lock<std::mutex> lock(mutex);
    const std::optional<erc::dds::StatusMessage> status_seen = status;
    const std::map<int, std::uint64_t> heard = incarnations;
    const std::optional<erc::dds::FaultControlMessage> current_seen = current;
    lock.unlock();
    if (!status_seen) {
      spdlog::error("no swarm on domain {}: no world status within {} s", domain, timeout_s);
      return 1;
    }
    if (!status_seen->realtime) {
      spdlog::error("the swarm on domain {} runs in lockstep: live faults need a realtime run "
                    "(a lockstep run is deterministic; put its faults in the scenario's faults section)", domain);
      return 2;
    }
    if (status_seen->phase == erc::dds::WorldPhase::kEnded) {
      spdlog::error("the run on domain {} has ended", domain);
      return 1;
    }
    if (!scenario) {  // the robots heard stand for the scenario's
      scenario.emplace();
      for (const auto& [id, incarnation] : heard) scenario->robots.push_back(erc::RobotSpec{id});
    }
    const double now_s = status_seen->sim_time_s;
    ft::LiveFaults live = current_seen ? to_live(*current_seen, *scenario) : ft::LiveFaults{};

    if (list->parsed()) {
      const std::vector<ft::ActiveLine> lines = ft::active_lines(live, now_s);
      std::cout << fmt::format("live faults at t = {:.2f} s (revision {}): {}\n", now_s, live.revision,
                               lines.empty() ? "none" : std::to_string(lines.size()));
      for (const ft::ActiveLine& l : lines) std::cout << "  " << l.what << ", " << window_text(l.at_s, l.until_s) << "\n";
      return 0;
    }

    std::string change;
    // A host's cut-off is carried out here (nftables in its namespace) and announced to the swarm
    // as a change of the live faults (its network faults stay as they are), so that the world
    // records when it happened and to which robots: announced before the cut, after the heal.
    std::vector<std::string> after_ack;
    // nft in the host's namespace; false (said why) when it fails.
    auto run_nft = [&](const std::vector<std::string>& command, const char* what) {
      const int rc = erc::run_to_end(command, 10.0);
      if (rc != 0) spdlog::error("host {}: {} (nft {})", cut_name, what, rc < 0 ? "did not answer in 10 s" : "failed");
      return rc == 0;
    };
    if (cut_host->parsed() || heal_host->parsed()) {
      const int h = erc::host_index(*hosts, cut_name);
      const erc::Placement placement = erc::place_swarm(*hosts, *scenario);
      const std::vector<int> robots = erc::robots_on(placement, *scenario, h);
      std::string what = h == placement.world_host ? "the world" : "";
      if (!robots.empty()) what += (what.empty() ? "robots " : ", robots ") + erc::yaml::join(robots);
      if (what.empty()) what = "nothing of the swarm";
      const erc::Host& host = hosts->hosts[static_cast<std::size_t>(h)];
      if (cut_host->parsed()) {
        change = cut_loss >= 1.0 ? "cut off host " + cut_name + " (" + what + ")"
                                 : "loss " + erc::yaml::format_double(cut_loss) + " on host " + cut_name + "'s links (" + what + ")";
        after_ack = erc::cut_off_command(host, cut_loss);
      } else {
        if (!run_nft(erc::heal_command(host), "the cut-off could not be removed: was it cut off?")) return 1;
        change = "healed host " + cut_name + " (" + what + ")";
      }
    } else if (partition->parsed()) {
      change = ft::add_partition(live, group_ids, now_s, for_s);
    } else if (heal->parsed()) {
      change = ft::heal(live, now_s);
    } else if (link->parsed()) {
      change = ft::add_link_rule(live, rule, now_s, for_s);
    } else if (clear->parsed()) {
      change = ft::clear(live, now_s);
    } else {
      const erc::ProcessAction action = kill->parsed()    ? erc::ProcessAction::kKill
                                        : pause->parsed() ? erc::ProcessAction::kPause
                                                          : erc::ProcessAction::kRestart;
      std::uint64_t incarnation = 0;
      if (*target == erc::faults::kWorld) {
        incarnation = status_seen->header.incarnation;
      } else if (auto it = heard.find(*target); it != heard.end()) {
        incarnation = it->second;
      } else {
        spdlog::error("robot {}: no agent of it heard on domain {}", *target, domain);
        return 2;
      }
      change = ft::add_process_command(live, *target, incarnation, action, for_s);
    }
    ++live.revision;
    erc::dds::FaultControlMessage m = to_message(live, change, *scenario, now_s);
    m.header = erc::dds::HeaderStamper(erc::dds::new_incarnation()).next(status_seen->header.step);
    erc::msg::FaultControl wire = erc::dds::to_wire(m);
    writer.write(wire);
    // Every participant of the swarm reads the topic: the world, and one agent per live robot.
    const bool delivered = writer.wait_for_acknowledgments(timeout_s);
    if (!delivered) {
      spdlog::error("revision {} was not acknowledged by every reader within {} s", live.revision, timeout_s);
      return 1;
    }
    if (!after_ack.empty() && !run_nft(after_ack, "could not be cut off: is nftables installed?")) return 1;
    std::cout << fmt::format("revision {} at t = {:.2f} s: {} ({} readers)\n", live.revision, now_s, change, writer.matched());
    return 0;
  } catch (const erc::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

// Past the participants' end, without Fast DDS's 100 ms at static teardown (dds_node.h).
int main(int argc, char** argv) { erc::dds::exit_process(run(argc, argv)); }
