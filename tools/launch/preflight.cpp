#include "tools/launch/preflight.h"

#include "common/foxglove/foxglove_server.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "agent/controller_params.h"
#include "common/hosts.h"
#include "common/os/host_commands.h"
#include "common/os/paths.h"
#include "common/os/process_signals.h"
#include "common/participant_ids.h"
#include "common/security/security.h"
#include "tools/launch/host_part.h"
#include "tools/launch/launch_checks.h"
#include "tools/launch/run_watch.h"

namespace erc::launch {
namespace {

// Every override of the scenario: --set, --secure and what the run's flags say. Numbers go on as
// the exact text of the double given (std::to_string kept 6 decimals).
std::vector<std::string> scenario_overrides(const LaunchRequest& request) {
  std::vector<std::string> overrides = request.swarm.scenario_overrides(run_overrides(request.run));
  if (request.monitor) overrides = with_dashboard_delay(std::move(overrides));
  return overrides;
}

// The scenario with every override; a secure swarm's directory made absolute (every child
// finds it wherever it starts) and every member's certificate and private key there (the
// launcher hands each host its members' keys). This launcher keeps the
// keys of a controller it does not know as given: the program that runs it checks them.
Scenario load_checked_scenario(const LaunchRequest& request) {
  Scenario scenario = load_scenario(request.swarm.scenario, scenario_overrides(request),
                                    agent::scenario_sources(data_path("presets.yaml")));
  if (!scenario.run.security.empty()) {
    scenario.run.security = std::filesystem::absolute(scenario.run.security).lexically_normal().string();
    security::certificate_book(scenario.run.security, scenario.robot_ids());
    for (const std::string& member : security::members(scenario.robot_ids())) security::files_of(scenario.run.security, member);
    if (request.swarm.discovery != "simple" && request.swarm.discovery != ids::kAutoDiscovery) {
      throw std::invalid_argument("--discovery " + request.swarm.discovery +
                                  ": a secure swarm runs with simple discovery only (the discovery "
                                  "servers would need certificates and permissions of their own)");
    }
  }
  return scenario;
}

// On this host alone, the swarm's participants take fixed port slots (common/participant_ids.h):
// it must fit one address, and no other swarm may hold them on this domain. (On several hosts,
// place_swarm checked each host, and each participant checks its own ports where it runs.)
void check_ports(const SwarmSetup& setup) {
  try {
    ids::world_place(setup.scenario.robot_ids());
  } catch (const std::exception& e) {
    throw std::runtime_error(setup.scenario_path + ": " + e.what());
  }
  const int domain = setup.options.domain;
  for (const PortSlot& s : swarm_port_slots(setup.scenario, setup.server_count())) {
    if (ids::port_slot_free(domain, s.slot)) continue;
    const int port = ids::discovery_port(domain, s.slot);
    // Below the ephemeral range only a listening program holds a port; in it, any outgoing
    // socket may, for a while (Fast DDS then moves the participant to the next free ports).
    if (ids::in_ephemeral_range(port)) {
      spdlog::warn("DDS domain {}: the UDP ports of {} ({}-{}) are taken for now; they lie in this host's ephemeral "
                   "range, where any program's outgoing socket may hold one (domains 0-100 keep clear of it)",
                   domain, s.who, port, port + 1);
      continue;
    }
    throw std::runtime_error(fmt::format("DDS domain {}: the UDP ports of {} ({}-{}) are taken on this host: does another "
                                         "swarm run on this domain? choose another --domain",
                                         domain, s.who, port, port + 1));
  }
}

void warn_of_the_scenario(const SwarmSetup& setup) {
  const Scenario& scenario = setup.scenario;
  // Measured on two cores (README, "Scale on one host"): simple discovery started 50 robots, never
  // 100 (every newcomer makes every participant announce itself to every other again).
  constexpr int kSimpleDiscoveryRobots = 50;
  if (setup.options.discovery == "simple" && scenario.robot_count() > kSimpleDiscoveryRobots) {
    spdlog::warn("{} robots with simple discovery: past about {} its start floods the network and may never finish "
                 "(--discovery single-server and a communication range, sensing.comm_range_m, started 100 robots in "
                 "about 10 s on two cores: README, \"Scale on one host\")",
                 scenario.robot_count(), kSimpleDiscoveryRobots);
  }
  if (!scenario.faults.processes.empty() && scenario.run.clock == ClockMode::kLockstep) {
    spdlog::warn("faults.processes: {} process fault(s) not carried out: a lockstep swarm waits for every "
                 "agent at every step; run it with --clock realtime, or simulated (erc-sim)",
                 scenario.faults.processes.size());
  }
}

// faults.hosts: erc-fault runs, one per cut-off and heal, each waiting for its time (host_faults.h).
HostFaultPlan plan_the_host_faults(const SwarmSetup& setup) {
  const Scenario& scenario = setup.scenario;
  if (scenario.faults.hosts.empty()) return {};
  if (scenario.run.clock == ClockMode::kLockstep) {
    spdlog::warn("faults.hosts: {} host fault(s) not carried out: a lockstep swarm waits for every agent at every "
                 "step; run it with --clock realtime",
                 scenario.faults.hosts.size());
    return {};
  }
  if (!setup.hosts) {
    throw std::runtime_error(setup.scenario_path + ": faults.hosts cuts hosts of a swarm on several hosts: give --hosts FILE");
  }
  try {
    return plan_host_faults(*setup.hosts, scenario.faults.hosts);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(setup.scenario_path + ": " + e.what());
  }
}

// The programs the run needs, each an executable file.
Programs checked_programs(const SwarmSetup& setup, const std::string& agent_bin) {
  Programs p{program_path("erc-world"), agent_bin, setup.server_count() > 0 ? program_path("erc-discovery") : "",
             program_path("erc-fault"), program_path("erc-monitor"), program_path("erc-launch")};
  std::vector<std::string> needed = {p.world, p.agent};
  if (setup.options.monitor || !setup.options.foxglove.empty()) needed.push_back(p.monitor);
  if (setup.server_count() > 0) needed.push_back(p.discovery);
  if (!setup.host_faults.steps.empty()) needed.push_back(p.fault);
  for (const std::string& bin : needed) {
    if (access(bin.c_str(), X_OK) != 0) throw std::runtime_error(bin + ": not an executable program: " + std::strerror(errno));
  }
  return p;
}

// What the shell command `command` prints (standard output), with its exit status in `status`.
std::string output_of(const std::string& command, const std::string& program, int& status) {
  FILE* out = popen(command.c_str(), "r");
  if (out == nullptr) throw std::runtime_error(program + ": cannot run: " + std::strerror(errno));
  std::string text;
  for (int c; (c = std::fgetc(out)) != EOF;) text += static_cast<char>(c);
  status = pclose(out);
  return text;
}

// The controller names `agent_bin --list-controllers` prints. A program that does not answer
// within 10 s is an error, not a launcher that hangs.
std::vector<std::string> agent_controllers(const std::string& agent_bin) {
  int status = 0;
  const std::string text = output_of("timeout 10 " + quote_for_shell(agent_bin) + " --list-controllers 2>/dev/null", agent_bin, status);
  if (status != 0) throw std::runtime_error(agent_bin + " --list-controllers: " + describe_exit(status));
  return listed_controllers(text);
}

// The agent program's own reading of the scenario (`--check`): "" when it runs it, else its error
// ("FILE:LINE: KEY: expected ..."). A controller's own keys are known only to the program that
// registers it.
std::string agent_check(const std::string& agent_bin, const std::string& scenario_path,
                        const std::vector<std::string>& overrides) {
  std::string command = "timeout 10 " + quote_for_shell(agent_bin) + " " + quote_for_shell(scenario_path) + " --check";
  for (const std::string& o : overrides) command += " --set " + quote_for_shell(o);
  int status = 0;
  std::string error = output_of(command + " 2>/dev/null", agent_bin, status);
  if (status == 0) return "";
  while (!error.empty() && error.back() == '\n') error.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 2 || error.empty()) {
    throw std::runtime_error(agent_bin + " --check: " + describe_exit(status));
  }
  return error;
}

// Where the results go must take them before anything starts: the world would find out only
// when it writes (an ssh host's world writes on its own host, which is not checked here).
void check_outputs(const SwarmSetup& setup) {
  if (setup.hosts && setup.hosts->hosts[static_cast<std::size_t>(setup.placement.world_host)].run.kind == HostAccess::Kind::kSsh) {
    return;
  }
  const auto check_dir = [](const std::string& dir, const std::string& what) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error(what + " " + dir + ": cannot create the directory: " + ec.message());
    if (access(dir.c_str(), W_OK) != 0) throw std::runtime_error(what + " " + dir + ": cannot write there: " + std::strerror(errno));
  };
  const ChildOptions& o = setup.options;
  if (!o.record_dir.empty()) check_dir(o.record_dir, "--record");
  if (!o.summary_path.empty()) {
    const std::filesystem::path parent = std::filesystem::path(o.summary_path).parent_path();
    check_dir(parent.empty() ? "." : parent.string(), "--summary");
  }
}

std::string host_label(const Host& host) {
  switch (host.run.kind) {
    case HostAccess::Kind::kNetns: return "host " + host.name + " (network namespace " + host.run.target + ")";
    case HostAccess::Kind::kSsh: return "host " + host.name + " (ssh " + host.run.target + ")";
    case HostAccess::Kind::kLocal: break;
  }
  return "host " + host.name;
}

}  // namespace

// --discovery auto: the launcher's choice for this swarm, said in one line.
std::string chosen_discovery(const LaunchRequest& request, const Scenario& scenario) {
  if (request.swarm.discovery != ids::kAutoDiscovery) return request.swarm.discovery;
  const bool secure = !scenario.run.security.empty();
  const int robots = scenario.robot_count();
  const std::string& name = ids::discovery_name(ids::auto_discovery(robots, secure));
  const std::string why = secure ? std::string("a secure swarm")
                                 : (robots <= ids::kSimpleDiscoveryMaxRobots ? "at most " : "more than ") +
                                       std::to_string(ids::kSimpleDiscoveryMaxRobots);
  spdlog::info("discovery: {} ({} robots, {}; --discovery to choose another)", name, robots, why);
  return name;
}

SwarmSetup preflight(LaunchRequest request) {
  if (request.monitor && !(isatty(STDIN_FILENO) && isatty(STDOUT_FILENO))) {
    spdlog::warn("--monitor needs a terminal; going on without it");
    request.monitor = false;
  }
  SwarmSetup setup;
  setup.scenario_path = request.swarm.scenario;
  setup.options = {request.swarm.domain, request.swarm.dds_profiles, request.log_level, request.swarm.discovery,
                   request.summary_path, request.record_dir, request.quiet, request.monitor, request.foxglove};
  // Validate everything before anything starts.
  setup.scenario = load_checked_scenario(request);
  if (!request.foxglove.empty()) {
    const foxglove::ServerOptions at = foxglove::parse_address(request.foxglove);
    // On one host the monitor listens here: a port in use is an error now, not a monitor that
    // fails after the swarm started.
    if (request.swarm.hosts_file.empty() && !foxglove::can_listen(at)) {
      throw std::runtime_error("--foxglove: cannot listen on " + at.address + ":" + std::to_string(at.port) +
                               " (in use, or not an address of this host)");
    }
  }
  setup.options.discovery = chosen_discovery(request, setup.scenario);
  // Several hosts: where every process runs, checked against the scenario.
  if (!request.swarm.hosts_file.empty()) {
    setup.hosts_path = request.swarm.hosts_file;
    setup.hosts = load_hosts(setup.hosts_path);
    setup.placement = place_swarm(*setup.hosts, setup.scenario);
  }
  if (!setup.hosts) check_ports(setup);
  warn_of_the_scenario(setup);
  setup.host_faults = plan_the_host_faults(setup);
  setup.programs = checked_programs(setup, request.agent_bin);
  // The agent program must know the scenario's controller, or every robot would fail to start.
  // The built erc-agent runs every built-in controller; another program (--agent-bin), or an
  // external controller, is asked (a run of the program, which added about 8 ms to every launch).
  if (request.agent_bin_given || setup.scenario.controller.name.kind == ControllerKind::kExternal) {
    const std::string refusal = controller_refusal(request.agent_bin, agent_controllers(request.agent_bin),
                                                   setup.scenario.controller.name.text());
    if (!refusal.empty()) throw std::runtime_error(refusal);
    if (setup.scenario.controller.name.kind == ControllerKind::kExternal) {
      const std::string error = agent_check(request.agent_bin, request.swarm.scenario, scenario_overrides(request));
      if (!error.empty()) throw std::runtime_error(error);
    }
  }
  check_outputs(setup);
  return setup;
}

namespace {

std::string file_content(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

void write_copies(const std::string& dir, const std::vector<Supervisor::RunFile>& copies) {
  for (const Supervisor::RunFile& f : copies) {
    const std::string why = write_run_file(dir, f.name, f.mode, f.content);
    if (!why.empty()) throw std::runtime_error(dir + "/" + f.name + ": cannot write: " + why);
  }
}

}  // namespace

std::vector<Supervisor::RunFile> security_copies(const std::string& security_dir, const Scenario& scenario,
                                                 const std::vector<std::string>& members) {
  std::vector<Supervisor::RunFile> copies;
  std::set<std::string> taken;
  const auto add = [&](const std::string& path, const char* mode) {
    const std::string name = "security/" + std::filesystem::path(path).lexically_relative(security_dir).string();
    if (taken.insert(name).second) copies.push_back({name, mode, file_content(path)});
  };
  for (const std::string& member : security::members(scenario.robot_ids())) {
    const security::Files f = security::files_of(security_dir, member);
    for (const std::string& path : {f.identity_ca, f.permissions_ca, f.governance, f.permissions, f.certificate}) add(path, "644");
    if (std::find(members.begin(), members.end(), member) != members.end()) add(f.private_key, "600");
  }
  return copies;
}

void prepare_hosts(const SwarmSetup& setup, const std::string& security_dir, Supervisor& supervisor, const std::string& dir,
                   const std::vector<std::string>& names) {
  const HostsFile& hosts = *setup.hosts;
  std::vector<Supervisor::HostNeeds> ssh_hosts;
  std::vector<std::string> here_members;  // of the hosts that share this file system
  for (std::size_t h = 0; h < hosts.hosts.size(); ++h) {
    const Host& host = hosts.hosts[h];
    const bool world_here = setup.placement.world_host == static_cast<int>(h);
    const bool robots_here = !robots_on(setup.placement, setup.scenario, static_cast<int>(h)).empty();
    bool server_here = false;
    for (int i = 0; i < setup.server_count(); ++i) server_here = server_here || server_host(hosts, i) == static_cast<int>(h);
    const bool ssh = host.run.kind == HostAccess::Kind::kSsh;
    if (!ssh && !security_dir.empty()) {
      for (const std::string& m : members_on(setup, static_cast<int>(h))) here_members.push_back(m);
    }
    if (!world_here && !robots_here && !server_here) continue;
    std::vector<std::string> programs;
    for (const std::string& bin : {world_here ? setup.programs.world : std::string(), robots_here ? setup.programs.agent : std::string(),
                                   server_here ? setup.programs.discovery : std::string()}) {
      if (!bin.empty()) programs.push_back(bin);
    }
    const std::string name = host_label(host);
    if (ssh) {
      // Its part there takes the files and checks the programs, all over one connection.
      Supervisor::HostNeeds needs{static_cast<int>(h), name, {}, programs};
      for (const std::string& file : names) needs.files.push_back({file, "644", file_content(dir + "/" + file)});
      if (!security_dir.empty()) {
        for (Supervisor::RunFile& f : security_copies(security_dir, setup.scenario, members_on(setup, static_cast<int>(h)))) {
          needs.files.push_back(std::move(f));
        }
      }
      ssh_hosts.push_back(std::move(needs));
      continue;
    }
    auto run = [&](const std::vector<std::string>& argv) { return run_to_end(command_on(host, argv), 20.0); };
    const int answer = run({"true"});
    if (answer < 0) throw std::runtime_error(name + " does not answer (20 s)");
    if (answer != 0) throw std::runtime_error(name + ": cannot run a command there (" + describe_exit(answer) + ")");
    for (const std::string& bin : programs) {
      const int rc = run({"test", "-x", bin});
      if (rc != 0) throw std::runtime_error(name + ": " + bin + " is not an executable program there (" + describe_exit(rc) + ")");
    }
  }
  if (!security_dir.empty()) write_copies(dir, security_copies(security_dir, setup.scenario, here_members));
  if (!ssh_hosts.empty()) supervisor.connect(ssh_hosts, setup.programs.launcher, dir);
}

}  // namespace erc::launch
