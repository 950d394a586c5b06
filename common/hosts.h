// The hosts file of a swarm spread over several machines (erc-launch --hosts, and every program's
// --hosts): the hosts, how a command is run on each, where the world and each robot run, and so
// where each participant sits (common/participant_ids.h) on which address. Pure: reading,
// validating and placing; the programs act on it.
//
//   hosts:
//     - {name: base,  address: 10.0.0.1, run: local}
//     - {name: left,  address: 10.0.0.2, run: {netns: erc-left}}
//     - {name: right, address: 10.0.0.3, run: {ssh: robot@10.0.0.3}}
//   world: base
//   robots: {spread: [left, right]}     # or: spread (over every host), or {0: left, 1: right, ...}
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/participant_ids.h"
#include "common/scenario.h"
#include "common/yaml_reader.h"

namespace erc {

struct HostAccess {
  enum class Kind { kLocal, kNetns, kSsh };
  Kind kind = Kind::kLocal;
  std::string target;  // the namespace's name, or ssh's destination (user@host)
};

struct Host {
  std::string name;
  std::string address;  // IPv4, the one its processes bind and its peers reach
  HostAccess run;
  yaml::Loc loc;
};

struct HostsFile {
  std::string origin;  // the file
  std::vector<Host> hosts;
  std::string world_host;
  yaml::Loc world_loc;
  // Robots: spread evenly over `spread_over` (host names, in order), or placed one by one.
  bool spread = true;
  std::vector<std::string> spread_over;
  std::map<int, std::string> robot_host;  // robot id -> host name
  std::map<int, yaml::Loc> robot_loc;
  yaml::Loc robots_loc;
};

// Throws ScenarioError "FILE:LINE: KEY: expected X, found Y" for anything wrong in the file alone.
HostsFile read_hosts(const std::string& text, const std::string& origin);
HostsFile load_hosts(const std::string& path);

// Where every process of `scenario` runs: indexes into hosts.
struct Placement {
  int world_host = 0;
  std::vector<int> robot_host;  // by the robot's index in the scenario
};

// Checks the file against the scenario (every robot placed once, only its robots) and spreads
// the rest: "spread" gives each host a contiguous block of robots in scenario order, the first
// hosts one more when they do not divide evenly. Throws ScenarioError naming the file's line, and
// std::invalid_argument when a host holds more robots than one address can.
Placement place_swarm(const HostsFile& hosts, const Scenario& scenario);
// The ids of the robots on host `h`, in scenario order.
std::vector<int> robots_on(const Placement& placement, const Scenario& scenario, int h);
// The port slots every participant's initial peers must cover on each peer address: the world's
// and the most robots any one host holds.
int peers_range(const Placement& placement, const Scenario& scenario);
// The index of the host named `name`; throws std::invalid_argument naming the known ones.
int host_index(const HostsFile& hosts, const std::string& name);

// Where each participant sits: its slot on its host's address, its host's address bound, every
// host's address an initial peer.
ids::Place world_place(const HostsFile& hosts, const Placement& placement, const Scenario& scenario);
ids::Place robot_place(const HostsFile& hosts, const Placement& placement, const Scenario& scenario, int robot_id);
ids::Place tool_place(const HostsFile& hosts, int host, int slot);

// The command that runs `argv` on `host`: as is when local, under `ip netns exec NAME`, or
// through ssh (batch mode, every word quoted for the remote shell).
std::vector<std::string> command_on(const Host& host, const std::vector<std::string>& argv);

// The same for a process the launcher supervises until it ends (the world, an agent, a server,
// a tool). ssh forwards no signal: a remote program outlives the connection, and a Ctrl-C to
// the local ssh ends only ssh. So on an ssh host the program runs under a small shell that
// waits for the end of its standard input: give the local ssh a pipe as input, with SIGINT
// ignored (ssh then leaves it alone), and close the pipe to interrupt the program: it gets
// SIGINT (each second), and SIGKILL if still there 5 s later, also when the connection or this
// process dies. ssh then ends with the program's exit code (255 if a signal killed it). Local and
// network namespace hosts: command_on.
std::vector<std::string> supervised_command_on(const Host& host, const std::vector<std::string>& argv);

// Cutting a host off the others: nftables rules in the host's own network namespace that drop
// every packet in and out but on loopback (its processes still talk among themselves), or with
// `loss` < 1 that share of them, each packet on its own (nftables' numgen random, in steps of
// 0.001), and their removal. Only for network-namespace hosts: on a local host the rules would
// cut this machine off, on an ssh host the very connection that must heal it. Throws
// std::invalid_argument naming why not, and for a loss outside (0, 1].
std::vector<std::string> cut_off_command(const Host& host, double loss = 1.0);
std::vector<std::string> heal_command(const Host& host);

// A program's view (its --hosts FILE, empty for a swarm on this one host): where the world's
// participant (`robot_id` nullopt) or a robot's sits. Throws with the file's errors.
ids::Place swarm_place(const Scenario& scenario, const std::string& hosts_file, std::optional<int> robot_id);
// Where a tool in `slot` sits on host `host` of `hosts_file` (both empty: this one host).
ids::Place tool_place_on(const std::string& hosts_file, const std::string& host, int slot);

// The discovery servers of a swarm (--discovery server): server 0 on the world's host, its
// backup 1 on the first other host of the file (on the world's when it is the only one).
int server_host(const HostsFile& hosts, int index);
std::vector<ids::ServerLocation> server_locations(const HostsFile& hosts, int domain);
// A program's view (`hosts_file` empty: this one host): `place` made a client of the swarm's
// servers on `domain` with server discovery (both, or server 0 alone), as it is with simple
// discovery.
ids::Place with_discovery(ids::Place place, ids::Discovery discovery, const std::string& hosts_file, int domain);
// Where discovery server `index` of the swarm sits (on server_host of `hosts_file`; empty: this
// one host), knowing the other server (server) or none (single-server: index 0 only).
ids::Place server_place_on(const std::string& hosts_file, int domain, int index,
                           ids::Discovery discovery = ids::Discovery::kServer);

}  // namespace erc
