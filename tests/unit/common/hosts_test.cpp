// The hosts file: reading with file:line errors, placing a scenario's robots, the generated
// per-host DDS profiles.
#include "common/hosts.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace erc
