// The hosts file of a swarm spread over several machines (erc-launch --hosts, and every program's
// --hosts): the hosts, how a command is run on each, where the world and each robot run, and so
// where each participant sits (common/participant_ids.h) on which address. Pure: reading,
// validating and placing; the commands that reach a host are common/os/host_commands.h.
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
