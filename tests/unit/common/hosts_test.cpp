// The hosts file: reading with file:line errors, placing a scenario's robots, the generated
// per-host DDS profiles and the commands that run a program on a host.
#include "common/hosts.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>

#include "common/process_signals.h"


namespace erc {
namespace {

Scenario robots(int n) {
  Scenario s;
  s.name = "test";
  for (int i = 0; i < n; ++i) s.robots.push_back(RobotSpec{i});
  return s;
}

const char* kThree = R"(hosts:
  - {name: base, address: 10.0.0.1, run: local}
  - {name: left, address: 10.0.0.2, run: {netns: erc-left}}
  - {name: right, address: 10.0.0.3, run: {ssh: robot@10.0.0.3}}
world: base
robots: {spread: [left, right]}
)";

// The message of the ScenarioError that reading `text` throws ("" if none).
std::string error_of(const std::string& text, const Scenario& s = robots(5)) {
  try {
    place_swarm(read_hosts(text, "h.yaml"), s);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Hosts, ReadsHostsAndSpreadsTheRobotsInBlocks) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  ASSERT_EQ(f.hosts.size(), 3u);
  EXPECT_EQ(f.hosts[1].run.kind, HostAccess::Kind::kNetns);
  EXPECT_EQ(f.hosts[1].run.target, "erc-left");
  EXPECT_EQ(f.hosts[2].run.kind, HostAccess::Kind::kSsh);
  const Scenario s = robots(5);
  const Placement p = place_swarm(f, s);
  EXPECT_EQ(p.world_host, 0);
  EXPECT_EQ(robots_on(p, s, 0), std::vector<int>{});
  EXPECT_EQ(robots_on(p, s, 1), (std::vector<int>{0, 1, 2}));  // the first host takes the odd one
  EXPECT_EQ(robots_on(p, s, 2), (std::vector<int>{3, 4}));
  EXPECT_EQ(peers_range(p, s), 4);  // the world's slot and three robots
}

TEST(Hosts, SpreadWithoutHostsMeansEveryHost) {
  const Scenario s = robots(6);
  const Placement p = place_swarm(read_hosts("hosts: [{name: a, address: 10.0.0.1}, {name: b, address: 10.0.0.2}]\n"
                                       "world: b\nrobots: spread\n",
                                       "h.yaml"),
                            s);
  EXPECT_EQ(p.world_host, 1);
  EXPECT_EQ(robots_on(p, s, 0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(robots_on(p, s, 1), (std::vector<int>{3, 4, 5}));
}

TEST(Hosts, PlacesRobotsOneByOne) {
  const std::string text = "hosts: [{name: a, address: 10.0.0.1}, {name: b, address: 10.0.0.2}]\nworld: a\n"
                           "robots: {0: b, 1: a, 2: b}\n";
  const Scenario s = robots(3);
  const Placement p = place_swarm(read_hosts(text, "h.yaml"), s);
  EXPECT_EQ(robots_on(p, s, 0), std::vector<int>{1});
  EXPECT_EQ(robots_on(p, s, 1), (std::vector<int>{0, 2}));
  EXPECT_EQ(error_of(text, robots(4)),
            "h.yaml:3: robots: expected a host for every robot of scenario test, found none for robot 3");
  Scenario other;
  other.name = "other";
  other.robots = {RobotSpec{0}, RobotSpec{2}};
  EXPECT_EQ(error_of(text, other), "h.yaml:3: robots.1: expected a robot of scenario other (2 robots), found robot 1");
}

TEST(Hosts, ErrorsNameTheLineAndTheKey) {
  const std::string two_hosts = "hosts:\n  - {name: a, address: 10.0.0.1}\n";
  EXPECT_EQ(error_of(two_hosts + "  - {name: a, address: 10.0.0.2}\nworld: a\n"),
            "h.yaml:3: hosts[1].name: expected a name no other host has, found a");
  EXPECT_EQ(error_of(two_hosts + "  - {name: b, address: 10.0.0.1}\nworld: a\n"),
            "h.yaml:3: hosts[1].address: expected an address no other host has, found 10.0.0.1");
  EXPECT_EQ(error_of("hosts:\n  - {name: a, address: 10.0.0.300}\nworld: a\n"),
            "h.yaml:2: hosts[0].address: expected a unicast IPv4 address, found \"10.0.0.300\"");
  EXPECT_EQ(error_of("hosts:\n  - {name: a, address: 239.255.0.1}\nworld: a\n"),
            "h.yaml:2: hosts[0].address: expected a unicast IPv4 address, found \"239.255.0.1\"");
  EXPECT_EQ(error_of(two_hosts + "world: c\n"), "h.yaml:3: world: expected one of the hosts (a), found \"c\"");
  EXPECT_EQ(error_of(two_hosts + "world: a\nrobots: {spread: [a, a]}\n"),
            "h.yaml:4: robots.spread[1]: expected each host once, found a again");
  EXPECT_EQ(error_of(two_hosts + "world: a\nrobots: everywhere\n"),
            "h.yaml:4: robots: expected spread, {spread: [HOST, ...]} or {ROBOT_ID: HOST, ...}, found \"everywhere\"");
  EXPECT_EQ(error_of("hosts:\n  - {name: a, address: 10.0.0.1, run: {docker: x}}\nworld: a\n").substr(0, 28),
            "h.yaml:2: hosts[0].run.docke");
  EXPECT_EQ(error_of("hosts:\n  - {name: 'a b', address: 10.0.0.1}\nworld: a\n"),
            "h.yaml:2: hosts[0].name: expected a name of letters, digits, - and _, found \"a b\"");
  EXPECT_NE(error_of("hosts: []\nworld: a\n"), "");
  EXPECT_NE(error_of(two_hosts).find("world"), std::string::npos);  // missing world
  EXPECT_NE(error_of(two_hosts + "world: a\nrobts: spread\n").find("robts"), std::string::npos);
}

TEST(Hosts, AHostHoldsWhatOneAddressCan) {
  const std::string one = "hosts: [{name: a, address: 10.0.0.1}]\nworld: a\n";
  EXPECT_NO_THROW(place_swarm(read_hosts(one, "h.yaml"), robots(111)));
  EXPECT_THROW(place_swarm(read_hosts(one, "h.yaml"), robots(112)), std::invalid_argument);
  const std::string two = "hosts: [{name: a, address: 10.0.0.1}, {name: b, address: 10.0.0.2}]\nworld: a\n";
  const Scenario s = robots(200);
  EXPECT_EQ(peers_range(place_swarm(read_hosts(two, "h.yaml"), s), s), 101);  // 100 robots on each
}

TEST(Hosts, EachParticipantSitsOnItsHostsAddress) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const Scenario s = robots(5);
  const Placement p = place_swarm(f, s);
  const std::vector<std::string> all = {"10.0.0.1", "10.0.0.2", "10.0.0.3"};
  const ids::Place world = world_place(f, p, s);
  EXPECT_EQ(world.port_slot, 0);
  EXPECT_EQ(world.address, "10.0.0.1");
  EXPECT_EQ(world.peer_addresses, all);
  EXPECT_EQ(world.peers_range, 4);
  const ids::Place r3 = robot_place(f, p, s, 3);
  EXPECT_EQ(r3.port_slot, 1);  // the first robot on host right
  EXPECT_EQ(r3.address, "10.0.0.3");
  EXPECT_EQ(r3.peers_range, 4);
  EXPECT_EQ(ids::decode(r3.identity)->robot_id, 3);
  const ids::Place tool = tool_place(f, host_index(f, "left"), ids::tool_slots().front());
  EXPECT_EQ(tool.address, "10.0.0.2");
  EXPECT_EQ(tool.peers_range, ids::kPortSlots);
  EXPECT_THROW(host_index(f, "middle"), std::invalid_argument);
  EXPECT_THROW(robot_place(f, p, s, 9), std::invalid_argument);
}

TEST(Hosts, DiscoveryServersOnTheWorldsHostAndTheNext) {
  const HostsFile f = read_hosts(kThree, "h.yaml");  // the world on base, the first host
  EXPECT_EQ(server_host(f, 0), 0);
  EXPECT_EQ(server_host(f, 1), 1);
  const std::vector<ids::ServerLocation> servers = server_locations(f, 3);
  EXPECT_EQ(servers[0].address, "10.0.0.1");
  EXPECT_EQ(servers[1].address, "10.0.0.2");
  EXPECT_EQ(servers[1].port, ids::discovery_port(3, ids::server_slot(1)));
  // The world on the last host: the backup goes to the first other one.
  const HostsFile g = read_hosts(
      "hosts:\n  - {name: a, address: 10.0.0.1, run: local}\n  - {name: b, address: 10.0.0.2, run: local}\nworld: b\n", "g.yaml");
  EXPECT_EQ(server_host(g, 0), 1);
  EXPECT_EQ(server_host(g, 1), 0);
  // One host: both servers there.
  const HostsFile one = read_hosts("hosts:\n  - {name: a, address: 10.0.0.1, run: local}\nworld: a\n", "one.yaml");
  EXPECT_EQ(server_host(one, 1), 0);
  // Simple discovery leaves a place as it is; server discovery makes it both servers' client.
  const ids::Place plain = ids::world_place({0, 1});
  EXPECT_TRUE(with_discovery(plain, ids::Discovery::kSimple, "", 3).servers.empty());
  const ids::Place client = with_discovery(plain, ids::Discovery::kServer, "", 3);
  EXPECT_EQ(client.servers, ids::server_locations(3));
  EXPECT_EQ(client.serves, -1);
  // Single-server discovery: server 0 alone, for its clients and for itself; there is no server 1.
  const ids::Place lone_client = with_discovery(plain, ids::Discovery::kSingleServer, "", 3);
  EXPECT_EQ(lone_client.servers, std::vector<ids::ServerLocation>{ids::server_location(3, 0, "")});
  const ids::Place lone = server_place_on("", 3, 0, ids::Discovery::kSingleServer);
  EXPECT_EQ(lone.servers, lone_client.servers);
  EXPECT_EQ(lone.serves, 0);
  EXPECT_EQ(server_place_on("", 3, 1).servers, ids::server_locations(3));
  EXPECT_THROW(server_place_on("", 3, 1, ids::Discovery::kSingleServer), std::invalid_argument);
}

TEST(Hosts, CommandsOnAHost) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const std::vector<std::string> argv = {"/opt/erc/bin/erc-agent", "--scenario", "it's.yaml"};
  EXPECT_EQ(command_on(f.hosts[0], argv), argv);
  EXPECT_EQ(command_on(f.hosts[1], argv),
            (std::vector<std::string>{"ip", "netns", "exec", "erc-left", "/opt/erc/bin/erc-agent", "--scenario", "it's.yaml"}));
  const std::vector<std::string> ssh = command_on(f.hosts[2], argv);
  ASSERT_FALSE(ssh.empty());
  EXPECT_EQ(ssh.front(), "ssh");
  EXPECT_EQ(ssh[ssh.size() - 2], "--");
  EXPECT_EQ(ssh.back(), "exec '/opt/erc/bin/erc-agent' '--scenario' 'it'\\''s.yaml'");
}

// What the remote shell of an ssh host runs for a supervised program, run here by sh with its
// input from a pipe that ends after 0.5 s: the end interrupts the program with SIGINT, and its
// exit code comes back; one that ignores SIGINT is killed 5 s later.
int remote_shell_status(const std::vector<std::string>& program, const std::string& input_for = "0.5") {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  EXPECT_EQ(supervised_command_on(f.hosts[0], program), program);
  EXPECT_EQ(supervised_command_on(f.hosts[1], program), command_on(f.hosts[1], program));
  const std::vector<std::string> ssh = supervised_command_on(f.hosts[2], program);
  const std::vector<std::string> plain = command_on(f.hosts[2], program);
  EXPECT_EQ(std::vector<std::string>(ssh.begin(), ssh.end() - 1), std::vector<std::string>(plain.begin(), plain.end() - 1));
  return run_to_end({"sh", "-c", "sleep " + input_for + " | " + ssh.back()}, 20.0);
}

TEST(Hosts, ASupervisedSshProgramEndsWithItsInput) {
  const auto start = std::chrono::steady_clock::now();
  const int status = remote_shell_status({"sh", "-c", "trap 'exit 7' INT; while :; do sleep 0.1; done"});
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(4));
}

TEST(Hosts, ASupervisedSshProgramThatIgnoresSigintIsKilled) {
  const int status = remote_shell_status({"sh", "-c", "trap '' INT; exec sleep 30"});
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGKILL);  // sh's code for a command killed (ssh says 255)
}

// A program that ends by itself while its input is still open: its own exit code, and the
// reader, no longer its parent's child when the input ends, signals nobody.
TEST(Hosts, ASupervisedSshProgramThatEndsKeepsItsExitCode) {
  const int status = remote_shell_status({"sh", "-c", "exit 3"}, "1");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
}

TEST(Hosts, CutOffCommands) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const Host& left = f.hosts[1];  // a network namespace
  const std::vector<std::string> cut = cut_off_command(left);
  ASSERT_EQ(cut.size(), 6u);
  EXPECT_EQ((std::vector<std::string>(cut.begin(), cut.begin() + 5)),
            (std::vector<std::string>{"ip", "netns", "exec", "erc-left", "nft"}));
  EXPECT_NE(cut[5].find("input iifname != \"lo\" drop"), std::string::npos) << cut[5];
  EXPECT_NE(cut[5].find("output oifname != \"lo\" drop"), std::string::npos) << cut[5];
  // A share of the packets, each on its own, both ways.
  const std::string lossy = cut_off_command(left, 0.3)[5];
  EXPECT_NE(lossy.find("input iifname != \"lo\" numgen random mod 1000 < 300 drop"), std::string::npos) << lossy;
  EXPECT_NE(lossy.find("output oifname != \"lo\" numgen random mod 1000 < 300 drop"), std::string::npos) << lossy;
  EXPECT_EQ(cut_off_command(left, 1.0), cut);
  EXPECT_THROW(cut_off_command(left, 0.0), std::invalid_argument);
  EXPECT_THROW(cut_off_command(left, 1.5), std::invalid_argument);
  EXPECT_THROW(cut_off_command(f.hosts[0]), std::invalid_argument);  // local: this machine
  EXPECT_THROW(cut_off_command(f.hosts[2]), std::invalid_argument);  // ssh: the connection
  EXPECT_EQ(heal_command(left).back(), "delete table inet erc_cut");
}

}  // namespace
}  // namespace erc
