#include "agent/agent_main.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <csignal>
#include <iostream>
#include <string_view>

#include "agent/agent_node.h"
#include "agent/controller.h"
#include "common/dds/dds_node.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/os/paths.h"
#include "common/log.h"
#include "common/scenario.h"

namespace erc::agent {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// erc-agent --check: 0 when this program runs the scenario as given, else 2, saying why on stdout
// (erc-launch shows it).
int check_scenario(const cli::SwarmFlags& swarm) {
  try {
    const Scenario scenario = load_scenario(swarm.scenario, swarm.scenario_overrides(), scenario_sources(data_path("presets.yaml")));
    const std::vector<std::string> names = controller_names();
    const std::string wanted = scenario.controller.name.text();
    if (std::find(names.begin(), names.end(), wanted) == names.end()) {
      std::string runs;
      for (const std::string& n : names) runs += (runs.empty() ? "" : ", ") + n;
      throw ScenarioError(swarm.scenario + ": controller.name: expected one of " + runs + ", found " + wanted);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cout << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int agent_main(int argc, char** argv) {
  CLI::App app{"erc-agent: one robot of a swarm. Reads its own odometry and range scan and its\n"
               "peers' states over DDS, runs its controller, publishes its state and command.\n"
               "Exit code: 0 the run ended, 1 the world was lost, 2 bad input or failed start."};
  cli::SwarmFlags swarm;
  int robot_id = -1;
  cli::add_swarm_options(app, swarm, cli::kScenarioFile | cli::kSet | cli::kHosts | cli::kDiscovery);
  // Checking a scenario needs no robot.
  const bool checking =
      std::any_of(argv + 1, argv + argc, [](const char* a) { return std::string_view(a) == "--check"; });
  app.add_option("--id", robot_id, "this robot's id in the scenario")->required(!checking);
  bool check = false;
  app.add_flag("--check", check,
               "read the scenario (with --set) as this program runs it, its controller's own keys too, and exit: 0 "
               "when it runs it, 2 printing why not (erc-launch asks this of a program running an external controller)");
  double clock_offset_s = 0.0;
  app.add_option("--clock-offset-s", clock_offset_s,
                 "shift this agent's wall clock stamps by this many seconds (tests: a host whose clock is off)");
  // Runs while parsing, before the required options are checked, like --help.
  app.add_flag_callback(
      "--list-controllers",
      [] {
        for (const std::string& name : controller_names()) std::cout << name << "\n";
        throw CLI::Success();
      },
      "print the controller names this program runs (built-in and registered), one per line");
  log::Level log_level = log::Level::info;
  cli::add_log_level_option(app, log_level);
  if (const auto rc = cli::parse_command_line(app, argc, argv)) return *rc;
  if (check) return check_scenario(swarm);
  log::setup("erc-agent " + std::to_string(robot_id), log_level);

  dds::set_wall_clock_offset_s(clock_offset_s);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const Scenario scenario = load_scenario(swarm.scenario, swarm.scenario_overrides(), scenario_sources(data_path("presets.yaml")));
    // A restart (a process fault) runs this program again with the same arguments.
    std::vector<std::string> restart_argv(argv, argv + argc);
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) restart_argv[0] = self.string();
    return run_agent_node(scenario, {swarm.domain, swarm.dds_profiles, robot_id, restart_argv, swarm.hosts_file, swarm.discovery_mode()},
                          g_stop);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace erc::agent
