// erc-world: the simulator process of a swarm run.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "agent/controller_params.h"
#include "common/dds/dds_node.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/os/paths.h"
#include "common/log.h"
#include "common/scenario.h"
#include "world/world_node.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int run(int argc, char** argv) {
  const auto launched = std::chrono::steady_clock::now();
  CLI::App app{"erc-world: simulates the robots' bodies and range sensors of a scenario and\n"
               "publishes them over DDS; ends the run on success, collision, timeout or a lost agent.\n"
               "Exit code: 0 success, 1 collision/timeout/agent lost, 2 bad input or failed start,\n"
               "130 interrupted."};
  erc::cli::SwarmFlags swarm;
  std::string record_dir, summary_path;
  bool quiet = false;
  erc::log::Level log_level = erc::log::Level::info;
  erc::cli::add_swarm_options(app, swarm, erc::cli::kScenarioFile | erc::cli::kSet | erc::cli::kHosts | erc::cli::kDiscovery);
  app.add_option("--record", record_dir, "write the run's recording here (steps.csv, metrics.csv, summary.json, scenario.yaml, run.mcap)");
  app.add_option("--summary", summary_path, "write the summary JSON here");
  app.add_flag("--quiet", quiet, "no progress line");
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-world", log_level)) return *rc;

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const erc::Scenario scenario = erc::load_scenario(swarm.scenario, swarm.scenario_overrides(),
                                                      erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    erc::world::WorldNodeOptions options{swarm.domain, swarm.dds_profiles, record_dir, summary_path, quiet, swarm.hosts_file,
                                         swarm.discovery_mode(), launched};
    const erc::RunSummary summary = erc::world::run_world_node(scenario, options, g_stop);
    std::cout << erc::format_result_table(summary) << std::flush;
    switch (summary.outcome) {
      case erc::Outcome::kSuccess: return 0;
      case erc::Outcome::kInterrupted: return 130;
      // Agents that never joined: a failed start, not a result.
      case erc::Outcome::kAgentLost: return summary.steps == 0 ? 2 : 1;
      default: return 1;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
}  // namespace

int main(int argc, char** argv) { erc::dds::exit_process(run(argc, argv)); }
