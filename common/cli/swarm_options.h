// The options by which a program joins a swarm (or, for erc-launch, starts one): the DDS domain
// and profiles, the scenario with its overrides, a secure swarm's directory, the hosts file and
// the host, the discovery. Every program that takes one of them declares it here, so that it
// has one wording and one check everywhere; each program asks only for the ones it has.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/os/paths.h"
#include "common/participant_ids.h"
#include "common/scenario.h"

namespace erc::cli {

// Which of them a program takes, or-ed together; --domain and --dds-profiles every one does.
enum SwarmOption : unsigned {
  kScenarioFile = 1u << 0,     // SCENARIO (positional, required): the scenario the program runs
  kScenario = 1u << 1,         // --scenario FILE: the scenario of the swarm it joins
  kSet = 1u << 2,              // --set KEY=VALUE (needs --scenario where the program has that)
  kSecure = 1u << 3,           // --secure DIR (needs --scenario where the program has that)
  kHosts = 1u << 4,            // --hosts FILE
  kHost = 1u << 5,             // --host NAME
  kDiscovery = 1u << 6,        // --discovery simple|server|single-server (default simple)
  kServerDiscovery = 1u << 7,  // --discovery server|single-server (default server): a server's own
  kAutoDiscovery = 1u << 8,    // --discovery auto|simple|server|single-server (default auto): the launcher's
};

// What the command line gave; the defaults where it gave nothing.
struct SwarmFlags {
  int domain = 0;
  std::string dds_profiles = default_dds_profiles();
  std::string scenario;          // SCENARIO or --scenario; empty: none
  Overrides overrides;           // --set, in the order given
  std::string secure_dir;        // empty: a plain swarm
  std::string hosts_file, host;  // empty: one host, no host named
  std::string discovery;         // the name given, else the default (set when declared)

  // The overrides to load the scenario with: --set, then `extra`, then --secure's
  // run.security=DIR (last: the directory given wins over any --set run.security).
  Overrides scenario_overrides(const Overrides& extra = {}) const;
  ids::Discovery discovery_mode() const { return ids::parse_discovery(discovery); }
};

// The options declared (nullptr: not asked for), for a program's own rules across them.
struct SwarmOptions {
  CLI::Option* scenario = nullptr;  // SCENARIO or --scenario
  CLI::Option* set = nullptr;
  CLI::Option* secure = nullptr;
};

// Declares the options of `which` (SwarmOption values or-ed) on `app`, into `flags`.
SwarmOptions add_swarm_options(CLI::App& app, SwarmFlags& flags, unsigned which);

// --discovery's help for these names (of ids::kDiscoveryNames): what each one does, and the
// default (the first). Throws std::invalid_argument for another name.
std::string discovery_help(const std::vector<std::string>& names);

}  // namespace erc::cli
