// The swarm's processes as erc-launch starts them: their order, command lines, hosts, groups and
// output files.
#include "tools/launch/swarm_processes.h"

#include <gtest/gtest.h>

#include <limits>

namespace erc::launch {
namespace {

using Args = std::vector<std::string>;

const char* kHosts = R"(hosts:
  - {name: base, address: 10.0.0.1, run: {netns: erc-base}}
  - {name: left, address: 10.0.0.2, run: {netns: erc-left}}
  - {name: right, address: 10.0.0.3, run: {netns: erc-right}}
world: base
robots: {spread: [left, right]}
)";

SwarmSetup one_host() {
  SwarmSetup s;
  s.scenario = load_scenario(ERC_SCENARIO_DIR "/paper-pentagon.yaml");
  s.programs = {"/b/erc-world", "/b/erc-agent", "/b/erc-discovery", "/b/erc-fault", "/b/erc-monitor", "/b/erc-launch"};
  s.options.domain = 7;
  s.options.dds_profiles = "/p.xml";
  return s;
}

const RunFiles kFiles{"/tmp/erc-launch-x"};

TEST(SwarmProcesses, OneHostTheWorldThenEveryAgent) {
  SwarmSetup s = one_host();
  s.options.summary_path = "s.json";
  s.options.record_dir = "rec";
  s.options.quiet = true;
  const std::vector<SwarmProcess> ps = swarm_processes(s, kFiles);
  ASSERT_EQ(ps.size(), 6u);
  EXPECT_EQ(ps[0].name, "erc-world");
  EXPECT_EQ(ps[0].role, Role::kWorld);
  EXPECT_EQ(ps[0].spec.argv, (Args{"/b/erc-world", "/tmp/erc-launch-x/scenario.yaml", "--domain", "7", "--dds-profiles",
                                   "/p.xml", "--summary", "s.json", "--record", "rec", "--quiet"}));
  EXPECT_EQ(ps[0].spec.group, ProcessGroup::kSwarm);
  EXPECT_EQ(ps[0].spec.out, "");
  for (int i = 0; i < 5; ++i) {
    const SwarmProcess& a = ps[static_cast<std::size_t>(i) + 1];
    EXPECT_EQ(a.name, "erc-agent " + std::to_string(i));
    EXPECT_EQ(a.role, Role::kAgent);
    EXPECT_EQ(a.spec.argv, (Args{"/b/erc-agent", "/tmp/erc-launch-x/scenario.yaml", "--id", std::to_string(i), "--domain",
                                 "7", "--dds-profiles", "/p.xml"}));
    EXPECT_EQ(a.spec.group, ProcessGroup::kSwarm);
    EXPECT_EQ(a.spec.err, "");
    EXPECT_FALSE(a.killed_by_plan);
  }
}

TEST(SwarmProcesses, ServersFirstInGroupsOfTheirOwn) {
  SwarmSetup s = one_host();
  s.options.discovery = "server";
  s.options.log_level = log::Level::debug;
  const std::vector<SwarmProcess> ps = swarm_processes(s, kFiles);
  ASSERT_EQ(ps.size(), 8u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(ps[static_cast<std::size_t>(i)].name, "erc-discovery " + std::to_string(i));
    EXPECT_EQ(ps[static_cast<std::size_t>(i)].role, Role::kServer);
    EXPECT_EQ(ps[static_cast<std::size_t>(i)].spec.group, ProcessGroup::kOwn);
    // The servers get no --log-level.
    EXPECT_EQ(ps[static_cast<std::size_t>(i)].spec.argv, (Args{"/b/erc-discovery", "--domain", "7", "--index", std::to_string(i),
                                                               "--discovery", "server", "--dds-profiles", "/p.xml"}));
  }
  EXPECT_EQ(ps[2].spec.argv, (Args{"/b/erc-world", "/tmp/erc-launch-x/scenario.yaml", "--domain", "7", "--dds-profiles",
                                   "/p.xml", "--log-level", "debug", "--discovery", "server"}));
  EXPECT_EQ(ps[3].spec.argv.back(), "server");
}

TEST(SwarmProcesses, TheDashboardOnTheTerminalAndTheSwarmsOutputInFiles) {
  SwarmSetup s = one_host();
  s.options.monitor = true;
  s.scenario.faults.processes = {{2, ProcessAction::kRestart, 5.0, 1.0}, {3, ProcessAction::kPause, 5.0, 1.0},
                                 {4, ProcessAction::kKill, 6.0, 0.0}};
  const std::vector<SwarmProcess> ps = swarm_processes(s, kFiles);
  ASSERT_EQ(ps.size(), 7u);
  EXPECT_EQ(ps[0].spec.argv.back(), "--quiet");  // the dashboard shows the progress
  EXPECT_EQ(ps[0].spec.out, "/tmp/erc-launch-x/world.out");
  EXPECT_EQ(ps[0].spec.err, "/tmp/erc-launch-x/world.err");
  EXPECT_EQ(ps[1].spec.out, "/tmp/erc-launch-x/agents.err");
  EXPECT_EQ(ps[1].spec.err, "/tmp/erc-launch-x/agents.err");
  // A kill or a restart ends the agent with SIGKILL; a pause does not.
  EXPECT_FALSE(ps[2].killed_by_plan);
  EXPECT_TRUE(ps[3].killed_by_plan);
  EXPECT_FALSE(ps[4].killed_by_plan);
  EXPECT_TRUE(ps[5].killed_by_plan);
  const SwarmProcess& m = ps[6];
  EXPECT_EQ(m.name, "erc-monitor");
  EXPECT_EQ(m.role, Role::kMonitor);
  EXPECT_EQ(m.spec.group, ProcessGroup::kTerminal);
  EXPECT_EQ(m.spec.out, "");
  EXPECT_EQ(m.spec.argv, (Args{"/b/erc-monitor", "--scenario", "/tmp/erc-launch-x/scenario.yaml", "--exit-after-end", "3",
                               "--domain", "7", "--dds-profiles", "/p.xml"}));
}

TEST(SwarmProcesses, SeveralHostsWithHostFaults) {
  SwarmSetup s = one_host();
  s.hosts = read_hosts(kHosts, "h.yaml");
  s.placement = place_swarm(*s.hosts, s.scenario);
  HostFault cut;
  cut.host = "right";
  cut.window.at_s = 4;
  cut.window.until_s = 9.5;
  cut.loss = 0.5;
  s.host_faults = plan_host_faults(*s.hosts, {cut});
  s.options.discovery = "single-server";
  s.options.monitor = true;
  const std::vector<SwarmProcess> ps = swarm_processes(s, kFiles);
  ASSERT_EQ(ps.size(), 10u);  // a server, the world, 5 agents, 2 steps, the dashboard
  EXPECT_EQ(ps[0].spec.host, 0);
  EXPECT_EQ(ps[0].spec.argv.back(), "/tmp/erc-launch-x/hosts.yaml");
  EXPECT_EQ(ps[1].spec.host, 0);
  EXPECT_EQ(ps[2].spec.host, 1);  // robots 0-2 on left, 3-4 on right
  EXPECT_EQ(ps[5].spec.host, 2);
  EXPECT_EQ(ps[2].spec.argv, (Args{"/b/erc-agent", "/tmp/erc-launch-x/scenario.yaml", "--id", "0", "--domain", "7",
                                   "--dds-profiles", "/p.xml", "--hosts", "/tmp/erc-launch-x/hosts.yaml", "--discovery",
                                   "single-server"}));
  const SwarmProcess& cut_step = ps[7];
  EXPECT_EQ(cut_step.name, "erc-fault cut-host right (faults.hosts[0])");
  EXPECT_EQ(cut_step.role, Role::kHostFault);
  EXPECT_EQ(cut_step.step, 0u);
  EXPECT_EQ(cut_step.spec.host, 0);  // base: the first host no step cuts
  EXPECT_EQ(cut_step.spec.group, ProcessGroup::kSwarm);
  EXPECT_EQ(cut_step.spec.argv,
            (Args{"/b/erc-fault", "--domain", "7", "--hosts", "/tmp/erc-launch-x/hosts.yaml", "--host", "base", "--scenario",
                  "/tmp/erc-launch-x/scenario.yaml", "--timeout", "60", "--at-s", "4", "--dds-profiles", "/p.xml",
                  "--discovery", "single-server", "cut-host", "right", "--loss", "0.5"}));
  EXPECT_EQ(ps[8].name, "erc-fault heal-host right (faults.hosts[0])");
  EXPECT_EQ(ps[8].step, 1u);
  EXPECT_EQ(ps[8].spec.argv[12], "9.5");
  // The dashboard joins from the world's host.
  EXPECT_EQ(ps[9].spec.host, 0);
  EXPECT_EQ((Args(ps[9].spec.argv.end() - 2, ps[9].spec.argv.end())), (Args{"--host", "base"}));
  // A secure swarm's keys: each host only its own members'.
  EXPECT_EQ(members_on(s, 0), (Args{"world", "monitor", "tool"}));
  EXPECT_EQ(members_on(s, 1), (Args{"robot_0", "robot_1", "robot_2"}));
  EXPECT_EQ(members_on(s, 2), (Args{"robot_3", "robot_4"}));
  s.hosts.reset();
  EXPECT_EQ(members_on(s, 0), (Args{"world", "robot_0", "robot_1", "robot_2", "robot_3", "robot_4", "monitor", "tool"}));
}

}  // namespace
}  // namespace erc::launch
