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
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/dds/dds_node.h"
#include "common/wire/wire.h"
#include "common/hosts.h"
#include "common/log.h"
#include "common/os/host_commands.h"
#include "common/os/paths.h"
#include "common/os/process_signals.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tools/fault/live_edit.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace ft = erc::fault_tool;

erc::fault_tool::LiveFaults to_live(const erc::wire::FaultControlMessage& m, const erc::Scenario& robots) {
  ft::LiveFaults live;
  live.revision = m.revision;
  live.network = erc::read_faults_yaml(robots, m.network_yaml, "the swarm's live faults").network;
  live.commands = m.processes;
  return live;
}

erc::wire::FaultControlMessage to_message(const ft::LiveFaults& live, const std::string& change, const erc::Scenario& robots,
                                         double now_s) {
  erc::wire::FaultControlMessage m;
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

// The command line: the options that join the swarm, and one command with its own options.
struct FaultCommand {
  erc::cli::SwarmFlags swarm;
  double timeout_s = 5.0;
  std::optional<double> at_s;
  erc::log::Level log_level = erc::log::Level::warn;
  CLI::App *list = nullptr, *partition = nullptr, *heal = nullptr, *link = nullptr, *clear = nullptr, *kill = nullptr,
           *pause = nullptr, *restart = nullptr, *cut_host = nullptr, *heal_host = nullptr;
  std::vector<std::string> groups;  // partition
  double for_s = 0.0;
  erc::faults::LinkRule rule;  // link
  std::string from = "*", to = "*";
  std::string target_text;  // kill, pause, restart
  std::string cut_name;     // cut-host, heal-host
  double cut_loss = 1.0;

  bool on_host() const { return cut_host->parsed() || heal_host->parsed(); }
};

// `link` and its fault rule's options, all in one place.
void declare_link(CLI::App& app, FaultCommand& c) {
  c.link = app.add_subcommand("link", "loss, delay, duplication or a bandwidth limit on links from -> to");
  c.link->add_option("--from", c.from, "senders: * (all), robots, or ids comma-separated (world: w)");
  c.link->add_option("--to", c.to, "receivers: * (all), robots, or ids comma-separated (world: w)");
  for (const erc::faults::LinkField& f : erc::faults::link_fields()) {  // --loss, --burst-len, ...
    std::string name = "--" + std::string(f.key);
    std::replace(name.begin(), name.end(), '_', '-');
    c.link->add_option(name, c.rule.*f.member, std::string(f.doc))->check(CLI::Range(f.low, f.high));
  }
  c.link->add_option("--for", c.for_s, "simulated seconds; default: until cleared")->check(CLI::PositiveNumber);
}

void declare(CLI::App& app, FaultCommand& c) {
  app.require_subcommand(1);
  erc::cli::add_swarm_options(
      app, c.swarm,
      erc::cli::kScenario | erc::cli::kSet | erc::cli::kSecure | erc::cli::kHosts | erc::cli::kHost | erc::cli::kDiscovery);
  app.add_option("--timeout", c.timeout_s, "give up (exit 1) if the swarm is not seen this long")->check(CLI::PositiveNumber);
  app.add_option("--at-s", c.at_s, "act when the run's simulated time reaches this (waits for it; default: now)")
      ->check(CLI::NonNegativeNumber);

  c.list = app.add_subcommand("list", "print the live faults");
  c.partition = app.add_subcommand("partition", "cut the swarm into groups, e.g. partition 0,1 2,3,4");
  c.partition->add_option("groups", c.groups, "robot ids per group, comma-separated (world: w)")->required()->expected(2, 64);
  c.partition->add_option("--for", c.for_s, "simulated seconds; default: until healed")->check(CLI::PositiveNumber);
  c.heal = app.add_subcommand("heal", "end every live partition");
  declare_link(app, c);
  c.clear = app.add_subcommand("clear", "end every live network fault (not the scenario's own)");
  c.kill = app.add_subcommand("kill", "SIGKILL a robot's agent (or the world: w)");
  c.kill->add_option("target", c.target_text, "robot id, or w for the world")->required();
  c.pause = app.add_subcommand("pause", "SIGSTOP a robot's agent for --for simulated seconds");
  c.pause->add_option("robot", c.target_text, "robot id")->required();
  c.pause->add_option("--for", c.for_s, "simulated seconds")->required()->check(CLI::PositiveNumber);
  c.restart = app.add_subcommand("restart", "SIGKILL a robot's agent and start a new one --for s later");
  c.restart->add_option("robot", c.target_text, "robot id")->required();
  c.restart->add_option("--for", c.for_s, "simulated seconds")->required()->check(CLI::PositiveNumber);
  c.cut_host = app.add_subcommand("cut-host", "cut a host of --hosts off the others (nftables in its network namespace)");
  c.cut_host->add_option("host", c.cut_name, "the host's name in the hosts file")->required();
  c.cut_host->add_option("--loss", c.cut_loss, "drop this share of the host's packets to and from the others, each on its own "
                                               "(default 1: all of them)")
      ->check(CLI::Range(0.001, 1.0));
  c.heal_host = app.add_subcommand("heal-host", "end a host's cut-off");
  c.heal_host->add_option("host", c.cut_name, "the host's name in the hosts file")->required();
  erc::cli::add_log_level_option(app, c.log_level);
}

// What can be checked without the swarm, checked first.
struct Checked {
  std::optional<erc::HostsFile> hosts;  // cut-host, heal-host
  std::vector<std::vector<int>> group_ids;
  std::optional<int> target;
  std::optional<erc::Scenario> scenario;
};

Checked check(FaultCommand& c) {
  Checked k;
  for (const std::string& g : c.groups) k.group_ids.push_back(ft::parse_ids(g));
  if (c.link->parsed()) {
    c.rule.from = ft::parse_endpoints(c.from);
    c.rule.to = ft::parse_endpoints(c.to);
  }
  if (!c.target_text.empty()) {
    const std::vector<int> ids = ft::parse_ids(c.target_text);
    if (ids.size() != 1) throw std::invalid_argument("expected one robot id or w, found \"" + c.target_text + "\"");
    k.target = ids[0];
    if (*k.target == erc::faults::kWorld && !c.kill->parsed()) {
      throw std::invalid_argument("the world can only be killed, not paused or restarted");
    }
  }
  if (!c.swarm.scenario.empty()) k.scenario = erc::load_scenario(c.swarm.scenario, c.swarm.scenario_overrides(),
                                                              erc::agent::scenario_sources(erc::data_path("presets.yaml")));
  // Against the scenario's robots when it is given; against the swarm's, the change is checked
  // as the swarm will check it (to_message).
  if (c.link->parsed()) {
    ft::check_link_ends(c.rule, k.scenario ? std::optional(k.scenario->robot_ids()) : std::nullopt);
  }
  erc::tool_place_on(c.swarm.hosts_file, c.swarm.host, erc::ids::tool_slots().front());  // the file and host, checked now
  if (c.on_host()) {
    if (c.swarm.hosts_file.empty()) throw std::invalid_argument("cut-host and heal-host need --hosts FILE and --host NAME");
    k.hosts = erc::load_hosts(c.swarm.hosts_file);
    const erc::Host& h = k.hosts->hosts[static_cast<std::size_t>(erc::host_index(*k.hosts, c.cut_name))];
    erc::cut_off_command(h, c.cut_loss);  // a host that cannot be cut off is refused here
    if (c.cut_host->parsed() && c.cut_name == c.swarm.host) {
      throw std::invalid_argument("host " + c.cut_name + " is the one erc-fault runs on: cut it off from another host");
    }
  }
  return k;
}

// What erc-fault has seen of the swarm when it acts.
struct Seen {
  std::optional<erc::wire::StatusMessage> status;
  std::map<int, std::uint64_t> incarnations;  // by robot id, from their states
  std::optional<erc::wire::FaultControlMessage> current;
};

// erc-fault's participant in the swarm: it reads the world's status, the robots' states and the
// live faults, and writes the next revision of them.
class SwarmLink {
 public:
  SwarmLink(const FaultCommand& c, const std::optional<erc::Scenario>& scenario)
      : secure_(scenario ? erc::security::join_swarm(*scenario, erc::security::kToolMember) : std::nullopt),
        participant_(c.swarm.domain, c.swarm.dds_profiles, "erc-fault",
                     erc::with_discovery(erc::tool_place_on(c.swarm.hosts_file, c.swarm.host, erc::dds::free_tool_slot(c.swarm.domain)),
                                         c.swarm.discovery_mode(), c.swarm.hosts_file, c.swarm.domain),
                     "erc_loopback", nullptr, erc::security::secure_or_null(secure_)),
        status_reader_(participant_, erc::dds::kWorldStatusTopic, "lockstep_reader",
                       [this](const erc::msg::WorldStatus& m, const erc::dds::fdds::SampleInfo&) {
                         std::lock_guard<std::mutex> lock(mutex_);
                         seen_.status = erc::wire::from_wire(m);
                         status_received_ = Clock::now();
                       }),
        states_(participant_, erc::dds::kStateTopic, "monitor_reader",
                [this](const erc::msg::RobotState& m, const erc::dds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  seen_.incarnations[static_cast<int>(m.robot_id())] = m.header().incarnation();
                },
                participant_.any_partition_subscriber()),
        control_(participant_, erc::wire::kFaultControlTopic, "lockstep_reader",
                 [this](const erc::msg::FaultControl& m, const erc::dds::fdds::SampleInfo&) {
                   std::lock_guard<std::mutex> lock(mutex_);
                   if (!seen_.current || m.revision() > seen_.current->revision) seen_.current = erc::wire::from_wire(m);
                 }),
        writer_(participant_, erc::wire::kFaultControlTopic, "control_writer") {}

  // The swarm is there when its world's status is, every robot has been heard, and the world's
  // copy of the live faults has matched (its history then follows); or the timeout has passed.
  void wait_for_swarm(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    auto ready = [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      return seen_.status && static_cast<int>(seen_.incarnations.size()) >= seen_.status->robots_alive && control_.matched() > 0 &&
             writer_.matched() >= seen_.status->robots_alive + 1;
    };
    while (!ready() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }

  // --at-s: the world's status (50 a second) says when; false (said why) when the world fell
  // silent for the timeout first.
  bool wait_for_time(double at_s, double timeout_s, int domain) {
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!seen_.status || seen_.status->phase == erc::wire::WorldPhase::kEnded || seen_.status->sim_time_s >= at_s) return true;
        if (Clock::now() - status_received_ > std::chrono::duration<double>(timeout_s)) {
          spdlog::error("the world on domain {} fell silent at t = {:.2f} s, before t = {:.2f} s", domain,
                        seen_.status->sim_time_s, at_s);
          return false;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  // A copy: the callbacks must not wait for this thread while it waits for acknowledgments.
  Seen seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

  // Every participant of the swarm reads the topic: the world, and one agent per live robot.
  bool publish(const erc::wire::FaultControlMessage& m, double timeout_s) {
    erc::msg::FaultControl wire = erc::wire::to_wire(m);
    writer_.write(wire);
    return writer_.wait_for_acknowledgments(timeout_s);
  }
  int readers() const { return writer_.matched(); }

 private:
  std::optional<erc::security::Files> secure_;
  erc::dds::Participant participant_;
  std::mutex mutex_;
  Seen seen_;
  Clock::time_point status_received_;
  erc::dds::Reader<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status_reader_;
  erc::dds::Reader<erc::msg::RobotState, erc::msg::RobotStatePubSubType> states_;
  erc::dds::Reader<erc::msg::FaultControl, erc::msg::FaultControlPubSubType> control_;
  erc::dds::Writer<erc::msg::FaultControl, erc::msg::FaultControlPubSubType> writer_;
};

// nft in the host's namespace; false (said why) when it fails.
bool run_nft(const std::string& host, const std::vector<std::string>& command, const char* what) {
  const int rc = erc::run_to_end(command, 10.0);
  if (rc != 0) spdlog::error("host {}: {} (nft {})", host, what, rc < 0 ? "did not answer in 10 s" : "failed");
  return rc == 0;
}

// The change of the live faults `c` makes, made to `live`: its text, or nullopt (said why) with
// `rc` the exit code. A host's cut-off is carried out here (nftables in its namespace) and
// announced to the swarm as a change of the live faults (its network faults stay as they are),
// so that the world records when it happened and to which robots: announced before the cut
// (`after_ack`, the command to run once the swarm has the change), after the heal.
std::optional<std::string> make_change(const FaultCommand& c, const Checked& k, const Seen& seen, ft::LiveFaults& live,
                                       std::vector<std::string>& after_ack, int& rc) {
  const double now_s = seen.status->sim_time_s;
  if (c.on_host()) {
    const int h = erc::host_index(*k.hosts, c.cut_name);
    const erc::Placement placement = erc::place_swarm(*k.hosts, *k.scenario);
    const std::string holds = ft::host_holds(h == placement.world_host, erc::robots_on(placement, *k.scenario, h));
    const erc::Host& host = k.hosts->hosts[static_cast<std::size_t>(h)];
    if (c.cut_host->parsed()) {
      after_ack = erc::cut_off_command(host, c.cut_loss);
      return ft::cut_host_change(c.cut_name, c.cut_loss, holds);
    }
    if (!run_nft(c.cut_name, erc::heal_command(host), "the cut-off could not be removed: was it cut off?")) {
      rc = 1;
      return std::nullopt;
    }
    return ft::heal_host_change(c.cut_name, holds);
  }
  if (c.partition->parsed()) return ft::add_partition(live, k.group_ids, now_s, c.for_s);
  if (c.heal->parsed()) return ft::heal(live, now_s);
  if (c.link->parsed()) return ft::add_link_rule(live, c.rule, now_s, c.for_s);
  if (c.clear->parsed()) return ft::clear(live, now_s);
  const erc::ProcessAction action = c.kill->parsed()    ? erc::ProcessAction::kKill
                                    : c.pause->parsed() ? erc::ProcessAction::kPause
                                                        : erc::ProcessAction::kRestart;
  std::uint64_t incarnation = 0;
  if (*k.target == erc::faults::kWorld) {
    incarnation = seen.status->header.incarnation;
  } else if (auto it = seen.incarnations.find(*k.target); it != seen.incarnations.end()) {
    incarnation = it->second;
  } else {
    spdlog::error("robot {}: no agent of it heard on domain {}", *k.target, c.swarm.domain);
    rc = 2;
    return std::nullopt;
  }
  return ft::add_process_command(live, *k.target, incarnation, action, c.for_s);
}

// Joins the swarm, waits for it (and for --at-s), and lists or makes the change.
int act(const FaultCommand& c, Checked& k) {
  const int domain = c.swarm.domain;
  SwarmLink swarm(c, k.scenario);
  swarm.wait_for_swarm(c.timeout_s);
  if (c.at_s && !swarm.wait_for_time(*c.at_s, c.timeout_s, domain)) return 1;
  const Seen seen = swarm.seen();
  if (!seen.status) {
    spdlog::error("no swarm on domain {}: no world status within {} s", domain, c.timeout_s);
    return 1;
  }
  if (!seen.status->realtime) {
    spdlog::error("the swarm on domain {} runs in lockstep: live faults need a realtime run "
                  "(a lockstep run is deterministic; put its faults in the scenario's faults section)", domain);
    return 2;
  }
  if (seen.status->phase == erc::wire::WorldPhase::kEnded) {
    spdlog::error("the run on domain {} has ended", domain);
    return 1;
  }
  if (!k.scenario) {  // the robots heard stand for the scenario's
    k.scenario.emplace();
    for (const auto& [id, incarnation] : seen.incarnations) k.scenario->robots.push_back(erc::RobotSpec{id});
  }
  const double now_s = seen.status->sim_time_s;
  ft::LiveFaults live = seen.current ? to_live(*seen.current, *k.scenario) : ft::LiveFaults{};
  if (c.list->parsed()) {
    std::cout << ft::list_report(live, now_s);
    return 0;
  }
  std::vector<std::string> after_ack;
  int rc = 0;
  const std::optional<std::string> change = make_change(c, k, seen, live, after_ack, rc);
  if (!change) return rc;
  ++live.revision;
  erc::wire::FaultControlMessage m = to_message(live, *change, *k.scenario, now_s);
  m.header = erc::dds::HeaderStamper(erc::dds::new_incarnation()).next(seen.status->header.step);
  if (!swarm.publish(m, c.timeout_s)) {
    spdlog::error("revision {} was not acknowledged by every reader within {} s", live.revision, c.timeout_s);
    return 1;
  }
  if (!after_ack.empty() && !run_nft(c.cut_name, after_ack, "could not be cut off: is nftables installed?")) return 1;
  std::cout << fmt::format("revision {} at t = {:.2f} s: {} ({} readers)\n", live.revision, now_s, *change, swarm.readers());
  return 0;
}

}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{"erc-fault: changes the faults of a running realtime swarm (erc-launch --clock realtime)\n"
               "from another terminal: partitions, lossy or late links, a robot's agent killed,\n"
               "paused or restarted. Times are the run's simulated time; --for S ends a fault S\n"
               "simulated seconds after it starts (default: until cleared).\n"
               "Exit code: 0 done, 1 no swarm or the swarm did not confirm, 2 bad input."};
  FaultCommand command;
  declare(app, command);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-fault", command.log_level)) return *rc;
  Checked checked;
  try {
    checked = check(command);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  try {
    return act(command, checked);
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
