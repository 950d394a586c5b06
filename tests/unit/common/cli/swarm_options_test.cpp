#include "common/cli/swarm_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace erc::cli {
namespace {

// Parses `args` with the options of `which`; throws CLI11's errors.
SwarmFlags parse(unsigned which, std::vector<std::string> args) {
  CLI::App app{"t"};
  SwarmFlags flags;
  add_swarm_options(app, flags, which);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return flags;
}

// The message of the CLI11 error that parsing `args` throws ("" if it parses).
std::string error_of(unsigned which, const std::vector<std::string>& args) {
  try {
    parse(which, args);
  } catch (const CLI::Error& e) {
    return e.what();
  }
  return "";
}

const std::string kFile = ERC_SOURCE_DIR "/deploy/scenarios/paper-pentagon.yaml";

TEST(SwarmOptions, DefaultsWithoutFlags) {
  const SwarmFlags flags = parse(kDiscovery, {});
  EXPECT_EQ(flags.domain, 0);
  EXPECT_EQ(flags.dds_profiles, default_dds_profiles());
  EXPECT_EQ(flags.discovery, "simple");
  EXPECT_EQ(flags.discovery_mode(), ids::Discovery::kSimple);
  EXPECT_TRUE(flags.scenario.empty());
  EXPECT_TRUE(flags.hosts_file.empty());
  EXPECT_TRUE(flags.scenario_overrides().empty());
}

TEST(SwarmOptions, OnlyTheOptionsAskedFor) {
  // --domain and --dds-profiles always; every other one only when asked for.
  EXPECT_EQ(parse(0, {"--domain", "7"}).domain, 7);
  EXPECT_EQ(parse(0, {"--dds-profiles", kFile}).dds_profiles, kFile);
  for (const char* flag : {"--scenario", "--set", "--secure", "--hosts", "--host", "--discovery"}) {
    EXPECT_NE(error_of(0, {flag, "x"}).find("not expected"), std::string::npos) << flag;
  }
  EXPECT_EQ(parse(kHost, {"--host", "a"}).host, "a");
  EXPECT_EQ(parse(kScenarioFile, {kFile}).scenario, kFile);
  EXPECT_EQ(parse(kScenario, {"--scenario", kFile}).scenario, kFile);
}

TEST(SwarmOptions, Checks) {
  EXPECT_NE(error_of(0, {"--domain", "232"}).find("--domain"), std::string::npos);
  EXPECT_NE(error_of(0, {"--dds-profiles", "/no/such.xml"}).find("File does not exist: /no/such.xml"), std::string::npos);
  EXPECT_NE(error_of(kHosts, {"--hosts", "/no/hosts.yaml"}).find("File does not exist"), std::string::npos);
  EXPECT_NE(error_of(kSecure, {"--secure", "/no/certs"}).find("Directory does not exist"), std::string::npos);
  EXPECT_NE(error_of(kScenarioFile, {}).find("scenario is required"), std::string::npos);
  // A scenario file that is not there is for the scenario's loader to name.
  EXPECT_EQ(error_of(kScenarioFile, {"/no/scenario.yaml"}), "");
  EXPECT_NE(error_of(kDiscovery, {"--discovery", "magic"}).find("magic"), std::string::npos);
  // erc-discovery's own: a server has no simple discovery.
  EXPECT_NE(error_of(kServerDiscovery, {"--discovery", "simple"}).find("simple"),
            std::string::npos);
  EXPECT_EQ(parse(kServerDiscovery, {}).discovery, "server");
}

TEST(SwarmOptions, SetAndSecureNeedTheJoinedScenario) {
  const unsigned joins = kScenario | kSet | kSecure;
  const std::string dir = ERC_SOURCE_DIR "/deploy";
  EXPECT_NE(error_of(joins, {"--set", "a=1"}).find("--set requires --scenario"), std::string::npos);
  EXPECT_NE(error_of(joins, {"--secure", dir}).find("--secure requires --scenario"), std::string::npos);
  EXPECT_EQ(error_of(joins, {"--scenario", kFile, "--set", "a=1", "--secure", dir}), "");
  // A program that runs its own scenario (SCENARIO) takes them alone.
  EXPECT_EQ(error_of(kSet | kSecure, {"--set", "a=1", "--secure", dir}), "");
}

TEST(SwarmOptions, ScenarioOverridesEndWithTheSecureDirectory) {
  const SwarmFlags flags =
      parse(kSet | kSecure,
            {"--set", "run.security=elsewhere", "--secure", ERC_SOURCE_DIR "/deploy", "--set", "controller.lambda=8"});
  EXPECT_EQ(flags.scenario_overrides({"run.clock=realtime"}),
            (Overrides{"run.security=elsewhere", "controller.lambda=8", "run.clock=realtime",
                       "run.security=" ERC_SOURCE_DIR "/deploy"}));
}

TEST(SwarmOptions, DiscoveryHelpSaysWhatEachDoes) {
  EXPECT_EQ(discovery_help(ids::kDiscoveryNames),
            "how the swarm's participants find each other: simple (each announces itself to every peer), server "
            "(through the swarm's discovery server, erc-discovery 0, and its backup 1), or single-server (through "
            "erc-discovery 0 alone: half the discovery traffic, no backup); default simple");
  EXPECT_EQ(discovery_help({"server", "single-server"}),
            "how the swarm's participants find each other: server (through the swarm's discovery server, "
            "erc-discovery 0, and its backup 1) or single-server (through erc-discovery 0 alone: half the discovery "
            "traffic, no backup); default server");
  try {
    discovery_help({"magic"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--discovery: no such discovery: magic");
  }
}

}  // namespace
}  // namespace erc::cli
