#include "common/cli/swarm_options.h"

#include <stdexcept>
#include <utility>

namespace erc::cli {
namespace {

// What each discovery does, as --discovery's help says it.
const std::vector<std::pair<std::string, std::string>> kDiscoveryWhat = {
    {"auto", "simple up to " + std::to_string(ids::kSimpleDiscoveryMaxRobots) +
                 " robots and for a secure swarm, single-server for more; the launcher says which"},
    {"simple", "each announces itself to every peer"},
    {"server", "through the swarm's discovery server, erc-discovery 0, and its backup 1"},
    {"single-server", "through erc-discovery 0 alone: half the discovery traffic, no backup"},
};

const std::string& what_discovery(const std::string& name) {
  for (const auto& [n, what] : kDiscoveryWhat) {
    if (n == name) return what;
  }
  throw std::invalid_argument("--discovery: no such discovery: " + name);
}

}  // namespace

Overrides SwarmFlags::scenario_overrides(const Overrides& extra) const {
  Overrides out = overrides;
  out.insert(out.end(), extra.begin(), extra.end());
  if (!secure_dir.empty()) out.push_back("run.security=" + secure_dir);
  return out;
}

std::string discovery_help(const std::vector<std::string>& names) {
  std::string text = "how the swarm's participants find each other: ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? (names.size() > 2 ? ", or " : " or ") : ", ";
    text += names[i] + " (" + what_discovery(names[i]) + ")";
  }
  return names.empty() ? text : text + "; default " + names.front();
}

SwarmOptions add_swarm_options(CLI::App& app, SwarmFlags& flags, unsigned which) {
  SwarmOptions declared;
  if (which & kScenarioFile) {
    // No check of the file here: the scenario's loader names a missing one as it names any
    // other problem of it.
    declared.scenario = app.add_option("scenario", flags.scenario, "scenario YAML file")->required();
  }
  app.add_option("--domain", flags.domain, "DDS domain id of the swarm (one per swarm running at the same time)")
      ->check(CLI::Range(0, ids::kMaxDomainId));
  app.add_option("--dds-profiles", flags.dds_profiles,
                 "Fast DDS XML profiles file (default: $ERC_DDS_PROFILES, else the shipped loopback-only profiles)")
      ->check(CLI::ExistingFile);
  CLI::Option* joined_scenario = nullptr;
  if (which & kScenario) {
    joined_scenario = app.add_option("--scenario", flags.scenario,
                                     "the swarm's scenario YAML file (its robots, map and faults), as the swarm was started with");
    declared.scenario = joined_scenario;
  }
  if (which & kSet) {
    declared.set = app.add_option("--set", flags.overrides,
                                  "override a scenario key, e.g. --set controller.lambda=8 (repeatable); every process "
                                  "of a swarm has the same ones");
    if (joined_scenario != nullptr) declared.set->needs(joined_scenario);
  }
  if (which & kSecure) {
    declared.secure = app.add_option("--secure", flags.secure_dir,
                                     "a secure swarm's directory of certificates, governance and permissions "
                                     "(deploy/security/make-certs.sh): every participant authenticated, every topic "
                                     "access-controlled and encrypted; the same as --set run.security=DIR")
                          ->check(CLI::ExistingDirectory);
    if (joined_scenario != nullptr) declared.secure->needs(joined_scenario);
  }
  if (which & kHosts) {
    app.add_option("--hosts", flags.hosts_file,
                   "hosts file of a swarm on several hosts (local, network namespaces, ssh): where each process runs "
                   "and the address its participant binds")
        ->check(CLI::ExistingFile);
  }
  if (which & kHost) app.add_option("--host", flags.host, "the host of the --hosts file this program runs on");
  if (which & (kDiscovery | kServerDiscovery | kAutoDiscovery)) {
    std::vector<std::string> names = {"server", "single-server"};
    if (which & kDiscovery) names = ids::kDiscoveryNames;
    if (which & kAutoDiscovery) {
      names = {ids::kAutoDiscovery};
      names.insert(names.end(), ids::kDiscoveryNames.begin(), ids::kDiscoveryNames.end());
    }
    flags.discovery = names.front();
    app.add_option("--discovery", flags.discovery, discovery_help(names))->check(CLI::IsMember(names));
  }
  return declared;
}

}  // namespace erc::cli
