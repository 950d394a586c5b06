// erc-launch: starts one erc-world and one erc-agent per robot from a scenario, supervises them,
// forwards Ctrl-C, and leaves no process behind. Its checks before anything starts are in
// preflight.h, the run in swarm_run.h.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "common/os/paths.h"
#include "tools/launch/host_part.h"
#include "tools/launch/preflight.h"
#include "tools/launch/swarm_run.h"

int main(int argc, char** argv) {
  // The launcher's part on an ssh host, started by the launcher over its connection there.
  if (argc == 3 && std::string(argv[1]) == "--host-part") return erc::launch::run_host_part(argv[2]);
  CLI::App app{"erc-launch: runs a scenario as a decentralized swarm: one erc-world process and one\n"
               "erc-agent process per robot, talking over DDS on this host's loopback, or on\n"
               "several hosts (--hosts).\n"
               "Exit code: 0 success, 1 collision, timeout or agent lost, 2 bad input or failed\n"
               "start, 130 interrupted."};
  erc::launch::LaunchRequest request;
  request.agent_bin = erc::program_path("erc-agent");
  erc::launch::RunFlags& run = request.run;
  erc::cli::add_swarm_options(app, request.swarm,
                              erc::cli::kScenarioFile | erc::cli::kSet | erc::cli::kSecure | erc::cli::kHosts | erc::cli::kAutoDiscovery);
  app.add_option("--clock", run.clock, "lockstep (default) or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--update", run.update, "simultaneous (default) or sequential (lockstep only)")
      ->check(CLI::IsMember({"simultaneous", "sequential"}));
  app.add_option("--time-scale", run.time_scale, "realtime: simulated seconds per wall second")->check(CLI::PositiveNumber);
  app.add_option("--pace", run.pace, "lockstep: at most this many simulated seconds per wall second (to watch; same trajectory)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--summary", request.summary_path, "write the run's summary JSON to this file");
  app.add_option("--record", request.record_dir, "write the run's recording to this directory (steps.csv, metrics.csv, summary.json, scenario.yaml, run.mcap)");
  CLI::Option* agent_bin =
      app.add_option("--agent-bin", request.agent_bin, "the agent program to start for every robot (default: the built erc-agent)");
  app.add_flag("--quiet", request.quiet, "no progress line");
  app.add_flag("--monitor", request.monitor, "show the live dashboard (erc-monitor) on this terminal while the swarm runs");
  app.add_option("--foxglove", request.foxglove,
                 "serve the live view to Foxglove on [ADDR:]PORT (erc-monitor --foxglove, on the world's host; "
                 "127.0.0.1 unless ADDR is given)");
  erc::cli::add_log_level_option(app, request.log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-launch", request.log_level)) return *rc;
  request.agent_bin_given = agent_bin->count() > 0;

  std::optional<erc::launch::SwarmSetup> setup;
  try {
    setup = erc::launch::preflight(request);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return erc::launch::run_swarm(*setup);
}
