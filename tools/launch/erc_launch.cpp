// erc-launch: starts one erc-world and one erc-agent per robot from a scenario, supervises them,
// forwards Ctrl-C, and leaves no process behind.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "agent/controller_params.h"
#include "common/hosts.h"
#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/participant_ids.h"
#include "common/os/host_commands.h"
#include "common/os/paths.h"
#include "common/os/process_signals.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "common/security/security.h"
#include "tools/launch/host_faults.h"
#include "tools/launch/launch_args.h"

namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

// Starts `argv` in process group `pgid` (0: a new group led by the child; -1: ours, for a child
// that needs the terminal). With `out`/`err`, its output goes to those files. With `input` (an
// ssh child, erc::supervised_command_on), its input is the read end of that pipe and it ignores
// SIGINT. Returns its pid.
pid_t spawn(const std::vector<std::string>& argv, pid_t pgid, const std::string& out = "",
            const std::string& err = "", const int* input = nullptr) {
  const pid_t self = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // This launcher killed (kill -9): the swarm ends as on Ctrl-C. (An ssh child needs no signal:
    // the end of its input, whose other end only this launcher holds, interrupts its program.)
    if (input == nullptr) prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != self) _exit(1);  // it died before the line above
    if (pgid >= 0) setpgid(0, pgid);
    if (input != nullptr) dup2(input[0], STDIN_FILENO);  // both ends close on exec; 0 stays
    auto redirect = [](const std::string& path, int fd) {
      if (path.empty()) return;
      const int f = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (f >= 0) dup2(f, fd), close(f);
    };
    redirect(out, STDOUT_FILENO);
    redirect(err, STDERR_FILENO);
    signal(SIGINT, input != nullptr ? SIG_IGN : SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());  // "ip" and "ssh" (a host's command) from PATH
    spdlog::error("cannot start {}: {}", args[0], std::strerror(errno));
    _exit(127);
  }
  if (pgid >= 0) setpgid(pid, pgid == 0 ? pid : pgid);  // also from the parent: no race
  return pid;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

// Every host in use must answer and have its program, before anything starts; an ssh host gets
// `files` (in `tmp_dir`) at the same paths. Throws std::runtime_error naming the host and how it
// was reached.
void prepare_hosts(const erc::HostsFile& hosts, const erc::Placement& placement, const erc::Scenario& scenario,
                   const std::string& tmp_dir, const std::vector<std::string>& files, const std::string& world_bin,
                   const std::string& agent_bin, const std::string& discovery_bin, int server_count) {
  for (std::size_t h = 0; h < hosts.hosts.size(); ++h) {
    const erc::Host& host = hosts.hosts[h];
    const bool world_here = placement.world_host == static_cast<int>(h);
    const bool robots_here = !erc::robots_on(placement, scenario, static_cast<int>(h)).empty();
    bool server_here = false;
    for (int i = 0; i < server_count; ++i) server_here = server_here || erc::server_host(hosts, i) == static_cast<int>(h);
    if (!world_here && !robots_here && !server_here) continue;
    const std::string name = "host " + host.name +
                             (host.run.kind == erc::HostAccess::Kind::kNetns ? " (network namespace " + host.run.target + ")"
                              : host.run.kind == erc::HostAccess::Kind::kSsh ? " (ssh " + host.run.target + ")"
                                                                             : "");
    auto run = [&](const std::vector<std::string>& argv, const std::string& input = "") {
      return erc::run_to_end(erc::command_on(host, argv), 20.0, input);
    };
    const int answer = run({"true"});
    if (answer < 0) throw std::runtime_error(name + " does not answer (20 s)");
    if (answer != 0) throw std::runtime_error(name + ": cannot run a command there (" + describe(answer) + ")");
    if (host.run.kind == erc::HostAccess::Kind::kSsh) {
      for (const std::string& file : files) {
        // Through a temporary name: a host that shares this file system (ssh to this machine)
        // would otherwise truncate the file it is reading.
        const int rc = run({"sh", "-c", "mkdir -p '" + tmp_dir + "' && cat > '" + file + ".part' && mv '" + file + ".part' '" + file + "'"}, file);
        if (rc != 0) throw std::runtime_error(name + ": cannot copy " + file + " there: " + (rc < 0 ? "no answer in 20 s" : describe(rc)));
      }
    }
    for (const std::string& bin : {world_here ? world_bin : std::string(), robots_here ? agent_bin : std::string(),
                                   server_here ? discovery_bin : std::string()}) {
      if (bin.empty()) continue;
      const int rc = run({"test", "-x", bin});
      if (rc != 0) throw std::runtime_error(name + ": " + bin + " is not an executable program there (" + describe(rc) + ")");
    }
  }
}

// `text` as one word of a shell command line.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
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

// The controller names `agent_bin --list-controllers` prints, one per line. A program that does
// not answer within 10 s is an error, not a launcher that hangs.
std::vector<std::string> agent_controllers(const std::string& agent_bin) {
  int status = 0;
  std::stringstream lines(
      output_of("timeout 10 " + quoted(agent_bin) + " --list-controllers 2>/dev/null", agent_bin, status));
  if (status != 0) throw std::runtime_error(agent_bin + " --list-controllers: " + describe(status));
  std::vector<std::string> names;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) names.push_back(line);
  }
  return names;
}

// The agent program's own reading of the scenario (`--check`): "" when it runs it, else its error
// ("FILE:LINE: KEY: expected ..."). A controller's own keys are known only to the program that
// registers it.
std::string agent_check(const std::string& agent_bin, const std::string& scenario_path,
                        const std::vector<std::string>& overrides) {
  std::string command = "timeout 10 " + quoted(agent_bin) + " " + quoted(scenario_path) + " --check";
  for (const std::string& o : overrides) command += " --set " + quoted(o);
  int status = 0;
  std::string error = output_of(command + " 2>/dev/null", agent_bin, status);
  if (status == 0) return "";
  while (!error.empty() && error.back() == '\n') error.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 2 || error.empty()) {
    throw std::runtime_error(agent_bin + " --check: " + describe(status));
  }
  return error;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"erc-launch: runs a scenario as a decentralized swarm: one erc-world process and one\n"
               "erc-agent process per robot, talking over DDS on this host's loopback, or on\n"
               "several hosts (--hosts).\n"
               "Exit code: 0 success, 1 collision, timeout or agent lost, 2 bad input or failed\n"
               "start, 130 interrupted."};
  std::string scenario_path, summary_path, record_dir, profiles = erc::default_dds_profiles();
  std::string agent_bin = erc::program_path("erc-agent");
  erc::launch::RunFlags run_flags;
  std::vector<std::string> overrides;
  int domain = 0;
  bool quiet = false, monitor = false;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("scenario", scenario_path, "scenario YAML file")->required();
  app.add_option("--clock", run_flags.clock, "lockstep (default) or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--update", run_flags.update, "simultaneous (default) or sequential (lockstep only)")
      ->check(CLI::IsMember({"simultaneous", "sequential"}));
  app.add_option("--time-scale", run_flags.time_scale, "realtime: simulated seconds per wall second")->check(CLI::PositiveNumber);
  app.add_option("--pace", run_flags.pace, "lockstep: at most this many simulated seconds per wall second (to watch; same trajectory)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--set", overrides, "override a scenario key, e.g. --set controller.lambda=8 (repeatable)");
  app.add_option("--domain", domain, "DDS domain id (distinct per concurrent run)")->check(CLI::Range(0, 231));
  app.add_option("--summary", summary_path, "write the run's summary JSON to this file");
  app.add_option("--record", record_dir, "write steps.csv, summary.json and scenario.yaml to this directory");
  app.add_option("--dds-profiles", profiles, "Fast DDS XML profiles file (default: the loopback profiles)")
      ->check(CLI::ExistingFile);
  std::string hosts_path;
  app.add_option("--hosts", hosts_path,
                 "hosts file: run the world and the agents on several hosts (local, network namespaces, ssh)")
      ->check(CLI::ExistingFile);
  std::string discovery = "simple";
  app.add_option("--discovery", discovery,
                 "simple (default); server: start the swarm's discovery servers (erc-discovery 0 and its backup 1) "
                 "first, and every process is their client; single-server: erc-discovery 0 alone (half the discovery "
                 "traffic, no backup)")
      ->check(CLI::IsMember(erc::ids::kDiscoveryNames));
  std::string secure_dir;
  app.add_option("--secure", secure_dir,
                 "run a secure swarm with the certificates, governance and permissions in this directory "
                 "(deploy/security/make-certs.sh): every participant authenticated, every topic access-controlled "
                 "and encrypted; the same as --set run.security=DIR")
      ->check(CLI::ExistingDirectory);
  app.add_option("--agent-bin", agent_bin, "the agent program to start for every robot (default: the built erc-agent)");
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_flag("--monitor", monitor, "show the live dashboard (erc-monitor) on this terminal while the swarm runs");
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-launch", log_level);
  if (monitor && !(isatty(STDIN_FILENO) && isatty(STDOUT_FILENO))) {
    spdlog::warn("--monitor needs a terminal; going on without it");
    monitor = false;
  }

  // Numbers go on as the exact text of the double given (std::to_string kept 6 decimals).
  for (const std::string& o : erc::launch::run_overrides(run_flags)) overrides.push_back(o);
  // The dashboard needs a moment to find every agent before a lockstep run gets going.
  if (monitor && std::none_of(overrides.begin(), overrides.end(), [](const std::string& o) {
        return o.rfind("run.start_delay_s=", 0) == 0;
      })) {
    overrides.insert(overrides.begin(), "run.start_delay_s=2");
  }

  if (!secure_dir.empty()) overrides.push_back("run.security=" + secure_dir);
  // Validate everything before anything starts.
  erc::Scenario scenario;
  try {
    scenario = erc::load_scenario(scenario_path, overrides,
                                  erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    if (!scenario.run.security.empty()) {
      // Every child finds the directory wherever it starts; every member's certificate is there.
      scenario.run.security = std::filesystem::absolute(scenario.run.security).lexically_normal().string();
      erc::security::certificate_book(scenario.run.security, scenario.robot_ids());
      if (discovery != "simple") {
        throw std::invalid_argument("--discovery " + discovery + ": a secure swarm runs with simple discovery only (the discovery "
                                    "servers would need certificates and permissions of their own)");
      }
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  // Several hosts: where every process runs, checked against the scenario.
  std::optional<erc::HostsFile> hosts;
  erc::Placement placement;
  try {
    if (!hosts_path.empty()) {
      hosts = erc::load_hosts(hosts_path);
      placement = erc::place_swarm(*hosts, scenario);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const int server_count = erc::ids::server_count(erc::ids::parse_discovery(discovery));
  const bool with_servers = server_count > 0;
  // On this host alone, the swarm's participants take fixed port slots (common/participant_ids.h):
  // it must fit one address, and no other swarm may hold them on this domain. (On several hosts,
  // place_swarm checked each host, and each participant checks its own ports where it runs.)
  if (!hosts) {
    try {
      erc::ids::world_place(scenario.robot_ids());
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", scenario_path, e.what());
      return 2;
    }
    std::vector<std::pair<int, std::string>> slots;  // and whose
    for (int slot = 0; slot <= scenario.robot_count(); ++slot) {
      slots.emplace_back(slot, slot == 0 ? "the world" : "robot " + std::to_string(scenario.robots[slot - 1].id));
    }
    if (with_servers) {
      for (int i = 0; i < server_count; ++i) slots.emplace_back(erc::ids::server_slot(i), "discovery server " + std::to_string(i));
    }
    for (const auto& [slot, who] : slots) {
      if (erc::ids::port_slot_free(domain, slot)) continue;
      const int port = erc::ids::discovery_port(domain, slot);
      // Below the ephemeral range only a listening program holds a port; in it, any outgoing
      // socket may, for a while (Fast DDS then moves the participant to the next free ports).
      if (erc::ids::in_ephemeral_range(port)) {
        spdlog::warn("DDS domain {}: the UDP ports of {} ({}-{}) are taken for now; they lie in this host's ephemeral "
                     "range, where any program's outgoing socket may hold one (domains 0-100 keep clear of it)",
                     domain, who, port, port + 1);
        continue;
      }
      spdlog::error("DDS domain {}: the UDP ports of {} ({}-{}) are taken on this host: does another swarm run on this "
                    "domain? choose another --domain",
                    domain, who, port, port + 1);
      return 2;
    }
  }
  // Measured on two cores (README, "Scale on one host"): simple discovery started 50 robots, never
  // 100 (every newcomer makes every participant announce itself to every other again).
  constexpr int kSimpleDiscoveryRobots = 50;
  if (discovery == "simple" && scenario.robot_count() > kSimpleDiscoveryRobots) {
    spdlog::warn("{} robots with simple discovery: past about {} its start floods the network and may never finish "
                 "(--discovery single-server and a communication range, sensing.comm_range_m, started 100 robots in "
                 "about 10 s on two cores: README, \"Scale on one host\")",
                 scenario.robot_count(), kSimpleDiscoveryRobots);
  }
  if (!scenario.faults.processes.empty() && scenario.run.clock == erc::ClockMode::kLockstep) {
    spdlog::warn("faults.processes: {} process fault(s) not carried out: a lockstep swarm waits for every "
                 "agent at every step; run it with --clock realtime, or simulated (erc-sim)",
                 scenario.faults.processes.size());
  }
  // faults.hosts: erc-fault runs, one per cut-off and heal, each waiting for its time (host_faults.h).
  erc::launch::HostFaultPlan host_plan;
  if (!scenario.faults.hosts.empty()) {
    if (scenario.run.clock == erc::ClockMode::kLockstep) {
      spdlog::warn("faults.hosts: {} host fault(s) not carried out: a lockstep swarm waits for every agent at every "
                   "step; run it with --clock realtime",
                   scenario.faults.hosts.size());
    } else if (!hosts) {
      spdlog::error("{}: faults.hosts cuts hosts of a swarm on several hosts: give --hosts FILE", scenario_path);
      return 2;
    } else {
      try {
        host_plan = erc::launch::plan_host_faults(*hosts, scenario.faults.hosts);
      } catch (const std::invalid_argument& e) {
        spdlog::error("{}: {}", scenario_path, e.what());
        return 2;
      }
    }
  }
  const std::string world_bin = erc::program_path("erc-world");
  const std::string fault_bin = erc::program_path("erc-fault");
  const std::string monitor_bin = erc::program_path("erc-monitor");
  const std::string discovery_bin = with_servers ? erc::program_path("erc-discovery") : "";
  std::vector<std::string> bins = {world_bin, agent_bin};
  if (monitor) bins.push_back(monitor_bin);
  if (with_servers) bins.push_back(discovery_bin);
  if (!host_plan.steps.empty()) bins.push_back(fault_bin);
  for (const std::string& bin : bins) {
    if (access(bin.c_str(), X_OK) != 0) {
      spdlog::error("{}: not an executable program: {}", bin, std::strerror(errno));
      return 2;
    }
  }
  // The agent program must know the scenario's controller, or every robot would fail to start.
  // The built erc-agent runs every built-in controller; another program (--agent-bin), or an
  // external controller, is asked (a run of the program, which added about 8 ms to every launch).
  const bool ask_agent = app.count("--agent-bin") > 0 || scenario.controller.name.kind == erc::ControllerKind::kExternal;
  if (ask_agent) {
    try {
      const std::vector<std::string> names = agent_controllers(agent_bin);
      const std::string wanted = scenario.controller.name.text();
      if (std::find(names.begin(), names.end(), wanted) == names.end()) {
        std::string listed;
        for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
        spdlog::error("--agent-bin {}: expected a program that runs controller {}, found one that lists {}", agent_bin,
                      wanted, listed.empty() ? "none" : listed);
        return 2;
      }
      // This launcher keeps the keys of a controller it does not know as given: the program
      // that runs it checks them, before anything starts.
      if (scenario.controller.name.kind == erc::ControllerKind::kExternal) {
        if (const std::string error = agent_check(agent_bin, scenario_path, overrides); !error.empty()) {
          spdlog::error("{}", error);
          return 2;
        }
      }
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  // Where the results go must take them before anything starts: the world would find out only
  // when it writes (an ssh host's world writes on its own host, which is not checked here).
  if (!hosts || hosts->hosts[static_cast<std::size_t>(placement.world_host)].run.kind != erc::HostAccess::Kind::kSsh) {
    const auto writable_dir = [](const std::string& dir, const std::string& what) {
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) return what + " " + dir + ": cannot create the directory: " + ec.message();
      if (access(dir.c_str(), W_OK) != 0) return what + " " + dir + ": cannot write there: " + std::strerror(errno);
      return std::string();
    };
    std::string problem;
    if (!record_dir.empty()) problem = writable_dir(record_dir, "--record");
    if (problem.empty() && !summary_path.empty()) {
      const std::filesystem::path parent = std::filesystem::path(summary_path).parent_path();
      problem = writable_dir(parent.empty() ? "." : parent.string(), "--summary");
    }
    if (!problem.empty()) {
      spdlog::error("{}", problem);
      return 2;
    }
  }
  // Children read the resolved scenario, so all of them run exactly what was validated here.
  char tmpl[] = "/tmp/erc-launch-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    spdlog::error("cannot create a temporary directory: {}", std::strerror(errno));
    return 2;
  }
  const std::string tmp_dir = tmpl;
  const std::string resolved = tmp_dir + "/scenario.yaml";
  const std::string hosts_copy = tmp_dir + "/hosts.yaml";
  // Where a process runs: its host's command around it.
  auto on_host = [&](int h, std::vector<std::string> argv) {
    return hosts ? erc::command_on(hosts->hosts[static_cast<std::size_t>(h)], argv) : argv;
  };
  // A process of the swarm on host h, supervised until it ends. An ssh child's input is a pipe
  // whose write end only this launcher holds: closing it (or this launcher's death) interrupts
  // the remote program, which a signal to the local ssh cannot.
  std::map<pid_t, int> remote_inputs;  // ssh child -> the write end of its input
  auto start_on_host = [&](int h, const std::vector<std::string>& argv, pid_t pgid, const std::string& out,
                           const std::string& err) {
    if (!hosts || hosts->hosts[static_cast<std::size_t>(h)].run.kind != erc::HostAccess::Kind::kSsh) {
      return spawn(on_host(h, argv), pgid, out, err);
    }
    int input[2];
    if (pipe2(input, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = spawn(erc::supervised_command_on(hosts->hosts[static_cast<std::size_t>(h)], argv), pgid, out, err, input);
    close(input[0]);
    remote_inputs[pid] = input[1];
    return pid;
  };
  auto interrupt_remote = [&](pid_t pid) {
    const auto it = remote_inputs.find(pid);
    if (it == remote_inputs.end()) return;
    close(it->second);
    remote_inputs.erase(it);
  };
  // A signal to the swarm's process group: its ssh children are interrupted first, through their
  // input (the signal then ends the local ssh, not the remote program's shutdown). The servers,
  // in groups of their own, go last.
  std::set<pid_t> server_pids;  // stopped once everything else has left
  auto signal_swarm = [&](pid_t group, int sig) {
    std::vector<pid_t> remote;
    for (const auto& input : remote_inputs) {
      if (!server_pids.count(input.first)) remote.push_back(input.first);
    }
    for (pid_t p : remote) interrupt_remote(p);
    if (group > 0) kill(-group, sig);
  };
  // The temporary directory, here and on every ssh host that got a copy.
  auto remove_tmp = [&] {
    std::filesystem::remove_all(tmp_dir);
    for (std::size_t h = 0; hosts && h < hosts->hosts.size(); ++h) {
      if (hosts->hosts[h].run.kind == erc::HostAccess::Kind::kSsh) erc::run_to_end(on_host(static_cast<int>(h), {"rm", "-rf", tmp_dir}), 20.0);
    }
  };
  try {
    erc::write_file_atomically(resolved, erc::to_yaml(scenario));
    if (hosts) std::filesystem::copy_file(hosts_path, hosts_copy);
    if (hosts) prepare_hosts(*hosts, placement, scenario, tmp_dir, {resolved, hosts_copy}, world_bin, agent_bin, discovery_bin,
                             server_count);
  } catch (const std::exception& e) {
    remove_tmp();
    spdlog::error("{}", e.what());
    return 2;
  }

  // Standard input, output and error open (on /dev/null if this launcher got them closed): an ssh
  // child's input pipe must not become descriptor 0 here, where the child's dup2 would keep its
  // close-on-exec flag and ssh would start without input, an end that interrupts its program.
  for (int fd = STDIN_FILENO; fd <= STDERR_FILENO; ++fd) {
    if (fcntl(fd, F_GETFD) < 0 && errno == EBADF && open("/dev/null", O_RDWR) != fd) break;
  }

  // A restarted agent (a process fault) is started by a process its dying predecessor forked:
  // as the subreaper, this launcher becomes its parent, waits for it and stops it at the end.
  prctl(PR_SET_CHILD_SUBREAPER, 1);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  // Output into a pipe whose reader has gone (`erc-launch ... | head`): stop the swarm as on
  // Ctrl-C. By default SIGPIPE ended this launcher alone, and the swarm ran on without it.
  sigaction(SIGPIPE, &sa, nullptr);

  // One profiles file for the whole swarm, also for an agent program built elsewhere
  // (--agent-bin), which has no shipped data beside it.
  std::vector<std::string> common = {"--domain", std::to_string(domain), "--dds-profiles", profiles};
  // Passed on only when not the default, which every child has anyway.
  if (log_level != erc::log::Level::info) {
    common.insert(common.end(), {"--log-level", std::string(erc::log::level_name(log_level))});
  }

  if (hosts) common.insert(common.end(), {"--hosts", hosts_copy});
  if (with_servers) common.insert(common.end(), {"--discovery", discovery});

  std::vector<std::string> world_args = {world_bin, resolved};
  world_args.insert(world_args.end(), common.begin(), common.end());
  if (!summary_path.empty()) world_args.insert(world_args.end(), {"--summary", summary_path});
  if (!record_dir.empty()) world_args.insert(world_args.end(), {"--record", record_dir});
  if (quiet || monitor) world_args.push_back("--quiet");
  // With the dashboard on the terminal, the swarm's own output goes to files, shown afterwards.
  const std::string world_out = monitor ? tmp_dir + "/world.out" : "";
  const std::string world_err = monitor ? tmp_dir + "/world.err" : "";
  const std::string agents_err = monitor ? tmp_dir + "/agents.err" : "";

  std::map<pid_t, std::string> children;  // still running
  pid_t group = 0;
  int world_status = -1;
  pid_t world_pid = -1, monitor_pid = -1;
  std::map<pid_t, std::size_t> host_fault_pids;  // the step of host_plan each carries out
  std::set<int> maybe_cut;  // hosts whose last step to end was a cut-off, or a heal that failed
  try {
    // The servers first, each in a process group of its own: a Ctrl-C forwarded to the swarm
    // must not end them while the others still say goodbye.
    for (int i = 0; i < server_count; ++i) {
      std::vector<std::string> s = {discovery_bin, "--domain", std::to_string(domain), "--index", std::to_string(i),
                                    "--discovery", discovery};
      s.insert(s.end(), {"--dds-profiles", profiles});
      if (hosts) s.insert(s.end(), {"--hosts", hosts_copy});
      const pid_t pid = start_on_host(hosts ? erc::server_host(*hosts, i) : 0, s, 0, agents_err, agents_err);
      server_pids.insert(pid);
      children[pid] = "erc-discovery " + std::to_string(i);
    }
    world_pid = start_on_host(placement.world_host, world_args, 0, world_out, world_err);
    group = world_pid;
    children[world_pid] = "erc-world";
    for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
      const int id = scenario.robots[i].id;
      std::vector<std::string> a = {agent_bin, resolved, "--id", std::to_string(id)};
      a.insert(a.end(), common.begin(), common.end());
      const int host = hosts ? placement.robot_host[i] : 0;
      children[start_on_host(host, a, group, agents_err, agents_err)] = "erc-agent " + std::to_string(id);
    }
    for (std::size_t k = 0; k < host_plan.steps.size(); ++k) {
      const erc::launch::HostFaultStep& step = host_plan.steps[k];
      std::vector<std::string> f = {fault_bin, "--domain", std::to_string(domain), "--hosts", hosts_copy,
                                    "--host", hosts->hosts[static_cast<std::size_t>(host_plan.acting_host)].name,
                                    "--scenario", resolved, "--timeout", "60", "--at-s", erc::yaml::format_double(step.t_s)};
      f.insert(f.end(), {"--dds-profiles", profiles});
      if (with_servers) f.insert(f.end(), {"--discovery", discovery});
      const std::vector<std::string> command = erc::launch::host_fault_command(*hosts, step);
      f.insert(f.end(), command.begin(), command.end());
      const pid_t pid = start_on_host(host_plan.acting_host, f, group, agents_err, agents_err);
      children[pid] = "erc-fault " + command[0] + " " + command[1] + " (faults.hosts[" + std::to_string(step.fault) + "])";
      host_fault_pids[pid] = k;
    }
    if (monitor) {
      std::vector<std::string> m = {monitor_bin, "--scenario", resolved, "--exit-after-end", "3"};
      m.insert(m.end(), common.begin(), common.end());
      // On several hosts, the dashboard joins from the world's host.
      if (hosts) m.insert(m.end(), {"--host", hosts->hosts[static_cast<std::size_t>(placement.world_host)].name});
      monitor_pid = spawn(on_host(placement.world_host, m), -1);
      children[monitor_pid] = "erc-monitor";
      erc::log::hold();  // the dashboard owns the terminal until it closes
    }
  } catch (const std::exception& e) {
    erc::log::release();
    spdlog::error("{}", e.what());
    signal_swarm(group, SIGKILL);
    for (pid_t pid : server_pids) {
      interrupt_remote(pid);
      kill(-pid, SIGKILL);
    }
    while (waitpid(-1, nullptr, 0) > 0) {}
    remove_tmp();
    return 2;
  }

  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> world_done;
  bool forwarded = false, terminated = false, killed = false, failed_start = false, servers_stopped = false;
  auto planned_fault = [&](const std::string& name) {
    for (const erc::ProcessFault& f : scenario.faults.processes) {
      if (name == "erc-agent " + std::to_string(f.target) && f.action != erc::ProcessAction::kPause) return true;
    }
    return false;
  };
  while (true) {
    if (g_signal != 0 && !forwarded) {
      forwarded = true;
      signal_swarm(group, SIGINT);  // the world writes its summary and ends the run for everyone
    }
    // The discovery servers go last, when nothing else of the swarm is left.
    if (!server_pids.empty() && !servers_stopped &&
        std::all_of(children.begin(), children.end(), [&](const auto& c) { return server_pids.count(c.first) > 0; })) {
      servers_stopped = true;
      for (pid_t p : server_pids) {
        if (!children.count(p)) continue;
        if (remote_inputs.count(p)) {
          interrupt_remote(p);
        } else {
          kill(-p, SIGTERM);
        }
      }
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno == ECHILD) break;  // no child left, restarted ones included
    if (pid < 0) continue;                  // interrupted by a signal: handled above
    if (pid > 0 && !children.count(pid)) {  // a restarted agent, adopted
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) && !world_done && !forwarded) {
        spdlog::error("a restarted agent (pid {}) {}", pid, describe(status));
      }
      continue;
    }
    if (pid > 0) {
      const std::string name = children[pid];
      children.erase(pid);
      interrupt_remote(pid);  // (gone: only its pipe is left)
      if (server_pids.count(pid)) {
        // A server that cannot start fails the start; one that dies later leaves its backup.
        if (!servers_stopped && !world_done && !forwarded) {
          spdlog::error("{} {}", name, describe(status));
          if (WIFEXITED(status) && WEXITSTATUS(status) == 2) {
            failed_start = true;
            signal_swarm(group, SIGTERM);
          }
        }
      } else if (const auto step = host_fault_pids.find(pid); step != host_fault_pids.end()) {
        const erc::launch::HostFaultStep& st = host_plan.steps[step->second];
        const bool done = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        // One host's steps end in time order. A cut-off step that ended in any way may have cut.
        if (st.cut) maybe_cut.insert(st.host);
        if (done && !st.cut) maybe_cut.erase(st.host);
        if (!done) {
          if (world_done || forwarded) {
            spdlog::info("{}: not carried out, the run ended first", name);
          } else {
            spdlog::error("{} {}", name, describe(status));
          }
        }
      } else if (pid == monitor_pid) {
        erc::log::release();
        if (!world_done) spdlog::info("monitor closed; the run goes on");
      } else if (pid == world_pid) {
        world_status = status;
        world_done = Clock::now();
        if (!WIFEXITED(status)) spdlog::error("erc-world {}", describe(status));
      } else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL && planned_fault(name)) {
        spdlog::info("{} {} (faults.processes)", name, describe(status));
      } else if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) && !world_done && !forwarded) {
        spdlog::error("{} {}", name, describe(status));
        // An agent that could not start (exit 2) fails the whole start at once. One that dies
        // mid-run is for the world to notice, as it would be on real robots: agent_lost.
        if (WIFEXITED(status) && WEXITSTATUS(status) == 2) {
          failed_start = true;
          signal_swarm(group, SIGTERM);
        }
      }
      continue;
    }
    // Once the world has ended the run, agents get 3 s to leave, then SIGTERM, then SIGKILL.
    if (world_done) {
      const double since = std::chrono::duration<double>(Clock::now() - *world_done).count();
      if (since > 3.0 && !terminated) {
        terminated = true;
        signal_swarm(group, SIGTERM);
      } else if (since > 5.0 && !killed) {
        killed = true;
        signal_swarm(group, SIGKILL);
      }
      // The dashboard leaves by itself 3 s after the end; if it missed the end, it goes now.
      if (since > 8.0 && children.count(monitor_pid)) kill(monitor_pid, SIGTERM);
    }
    // Once the world has ended, the user waits for the last process to leave: look more often.
    std::this_thread::sleep_for(std::chrono::milliseconds(world_done ? 2 : 20));
  }
  erc::log::release();
  // No host stays cut off after the run: a cut-off without a heal, or one whose heal failed.
  for (const int h : maybe_cut) {
    const erc::Host& host = hosts->hosts[static_cast<std::size_t>(h)];
    if (erc::run_to_end(erc::heal_command(host), 10.0) == 0) {
      spdlog::info("host {}: its cut-off (faults.hosts) removed at the end of the run", host.name);
    }
  }
  if (monitor) {  // what the swarm said while the dashboard had the terminal
    for (const std::string& f : {agents_err, world_err, world_out}) {
      std::ifstream in(f);
      // (Streaming an empty file's rdbuf would set failbit on std::cout.)
      if (in && in.peek() != std::ifstream::traits_type::eof()) std::cout << in.rdbuf();
    }
    std::cout << std::flush;
  }
  remove_tmp();

  if (failed_start || world_status < 0) return 2;
  if (WIFEXITED(world_status)) return WEXITSTATUS(world_status);
  return forwarded ? 130 : 1;
}
