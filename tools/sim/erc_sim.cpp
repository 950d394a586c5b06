// erc-sim: the in-process runner on the command line. Same world and controllers as a
// distributed lockstep run, in one process, without DDS.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "agent/controller_params.h"
#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/run_record.h"
#include "common/os/paths.h"
#include "common/scenario.h"
#include "tools/sim/inprocess_runner.h"

int main(int argc, char** argv) {
  CLI::App app{"erc-sim: runs a scenario in one process without DDS (the reference for the\n"
               "distributed lockstep run). Exit code: 0 success, 1 collision or timeout, 2 bad input."};
  std::string scenario_path, update, summary_path, record_dir;
  std::vector<std::string> overrides;
  bool quiet = false, describe_keys = false, robot_ids = false;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("scenario", scenario_path, "scenario YAML file");
  app.add_flag("--describe-keys", describe_keys,
               "print every scenario key (type, default, bounds, doc) as a Markdown table and exit");
  app.add_flag("--robot-ids", robot_ids,
               "print the scenario's robot ids (after --set), one per line, and exit (deploy/security/make-certs.sh)");
  app.add_option("--update", update, "simultaneous (default) or sequential")
      ->check(CLI::IsMember({"simultaneous", "sequential"}));
  app.add_option("--set", overrides, "override a scenario key, e.g. --set controller.lambda=8");
  app.add_option("--summary", summary_path, "write the summary JSON here");
  app.add_option("--record", record_dir, "write the run's recording here (steps.csv, metrics.csv, summary.json, scenario.yaml, run.mcap)");
  app.add_flag("--quiet", quiet, "print nothing but errors");
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-sim", log_level)) return *rc;
  if (describe_keys) {
    std::cout << erc::scenario_keys_markdown(&erc::agent::controller_catalog()) << std::flush;
    return 0;
  }
  if (scenario_path.empty()) {
    spdlog::error("scenario is required (or --describe-keys)");
    return 2;
  }
  if (!update.empty()) overrides.push_back("run.update=" + update);
  try {
    const erc::Scenario scenario = erc::load_scenario(scenario_path, overrides,
                                                      erc::agent::scenario_sources(erc::data_path("presets.yaml")));
    if (!scenario.faults.hosts.empty()) {
      spdlog::warn("faults.hosts: {} host fault(s) not carried out: they cut hosts of a swarm on several hosts "
                   "(erc-launch --hosts, realtime)",
                   scenario.faults.hosts.size());
    }
    if (robot_ids) {
      for (int id : scenario.robot_ids()) std::cout << id << '\n';
      std::cout << std::flush;
      return 0;
    }
    const erc::RunSummary summary = erc::runner::run_inprocess(scenario, {record_dir, nullptr});
    if (!summary_path.empty()) erc::write_file_atomically(summary_path, erc::to_json(summary));
    if (!quiet) std::cout << erc::format_result_table(summary) << std::flush;
    return summary.outcome == erc::Outcome::kSuccess ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
