#include "common/hosts.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace erc {

namespace {

using yaml::fail;
using yaml::MapView;
using yaml::Node;

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

// A unicast IPv4 address a host's processes can bind: dotted, not 0.0.0.0, broadcast or multicast.
bool valid_address(const std::string& s) {
  in_addr a{};
  if (inet_pton(AF_INET, s.c_str(), &a) != 1) return false;
  const std::uint32_t v = ntohl(a.s_addr);
  return v != 0 && v != 0xFFFFFFFFu && (v >> 28) != 0xE;
}

HostAccess read_access(const Node& n, const std::string& path) {
  if (n.kind == Node::Kind::kScalar) {
    if (n.text == "local") return HostAccess{};
    fail(n.loc, path, "local, {netns: NAME} or {ssh: USER@HOST}", yaml::found_value(n));
  }
  if (n.kind != Node::Kind::kMap) fail(n.loc, path, "local, {netns: NAME} or {ssh: USER@HOST}", yaml::describe(n));
  const MapView m(n, path, {"netns", "ssh"});
  if (m.node().entries.size() != 1) fail(n.loc, path, "one of netns or ssh", yaml::describe(n));
  const yaml::Entry& e = m.node().entries.front();
  const std::string target = yaml::as_string(e.value, m.key_path(e.key));
  if (e.key == "netns") {
    if (!valid_name(target)) fail(e.value.loc, m.key_path(e.key), "a network namespace's name (letters, digits, - and _)", yaml::found_value(e.value));
    return HostAccess{HostAccess::Kind::kNetns, target};
  }
  if (target.empty() || target.front() == '-' || target.find_first_of(" \t'\"") != std::string::npos) {
    fail(e.value.loc, m.key_path(e.key), "an ssh destination (USER@HOST or HOST)", yaml::found_value(e.value));
  }
  return HostAccess{HostAccess::Kind::kSsh, target};
}

ids::Place on_host(ids::Place place, const HostsFile& f, int host, int range) {
  place.peers_range = range;
  place.address = f.hosts[static_cast<std::size_t>(host)].address;
  for (const Host& h : f.hosts) place.peer_addresses.push_back(h.address);
  return place;
}

HostsFile read_hosts_document(const Node& root, const std::string& origin) {
  HostsFile f;
  f.origin = origin;
  const MapView top(root, "", {"hosts", "world", "robots"});
  const std::vector<Node>& items = yaml::as_sequence(top.need("hosts", "a list of hosts"), "hosts", "a list of hosts");
  if (items.empty()) fail(top.need("hosts", "").loc, "hosts", "at least one host", "an empty list");
  std::set<std::string> names, addresses;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = yaml::index_path("hosts", i);
    const MapView m(items[i], path, {"name", "address", "run"});
    Host h;
    h.loc = items[i].loc;
    const Node& name = m.need("name", "a host name");
    h.name = yaml::as_string(name, m.key_path("name"));
    if (!valid_name(h.name)) fail(name.loc, m.key_path("name"), "a name of letters, digits, - and _", yaml::found_value(name));
    if (!names.insert(h.name).second) fail(name.loc, m.key_path("name"), "a name no other host has", h.name);
    const Node& address = m.need("address", "an IPv4 address");
    h.address = yaml::as_string(address, m.key_path("address"));
    if (!valid_address(h.address)) fail(address.loc, m.key_path("address"), "a unicast IPv4 address", yaml::found_value(address));
    if (!addresses.insert(h.address).second) {
      fail(address.loc, m.key_path("address"), "an address no other host has", h.address);
    }
    if (const Node* run = m.find("run")) h.run = read_access(*run, m.key_path("run"));
    f.hosts.push_back(std::move(h));
  }
  const auto check_host = [&](const Node& n, const std::string& path) {
    const std::string name = yaml::as_string(n, path);
    if (!names.count(name)) {
      std::vector<std::string_view> known(names.begin(), names.end());
      fail(n.loc, path, "one of the hosts (" + yaml::join(known) + ")", yaml::found_value(n));
    }
    return name;
  };
  const Node& world = top.need("world", "the world's host");
  f.world_host = check_host(world, "world");
  f.world_loc = world.loc;
  if (const Node* robots = top.find("robots")) {
    f.robots_loc = robots->loc;
    const std::string expected = "spread, {spread: [HOST, ...]} or {ROBOT_ID: HOST, ...}";
    if (robots->kind == Node::Kind::kScalar) {
      if (robots->text != "spread") fail(robots->loc, "robots", expected, yaml::found_value(*robots));
    } else if (robots->kind != Node::Kind::kMap) {
      fail(robots->loc, "robots", expected, yaml::describe(*robots));
    } else if (robots->entries.size() == 1 && robots->entries.front().key == "spread") {
      const Node& over = robots->entries.front().value;
      const std::vector<Node>& list = yaml::as_sequence(over, "robots.spread", "a list of host names");
      if (list.empty()) fail(over.loc, "robots.spread", "at least one host", "an empty list");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = yaml::index_path("robots.spread", i);
        const std::string name = check_host(list[i], path);
        if (std::find(f.spread_over.begin(), f.spread_over.end(), name) != f.spread_over.end()) {
          fail(list[i].loc, path, "each host once", name + " again");
        }
        f.spread_over.push_back(name);
      }
    } else {
      f.spread = false;
      for (const yaml::Entry& e : robots->entries) {
        const std::string path = yaml::child_path("robots", e.key);
        Node key;
        key.kind = Node::Kind::kScalar;
        key.text = e.key;
        key.loc = e.key_loc;
        const int id = static_cast<int>(yaml::as_int(key, path, 0, 0xFFFFFF, "a robot id (an integer >= 0) or spread"));
        if (f.robot_host.count(id)) fail(e.key_loc, path, "each robot once", "robot " + e.key + " again");
        f.robot_host[id] = check_host(e.value, path);
        f.robot_loc[id] = e.value.loc;
      }
    }
  } else {
    f.robots_loc = root.loc;
  }
  if (f.spread && f.spread_over.empty()) {
    for (const Host& h : f.hosts) f.spread_over.push_back(h.name);
  }
  return f;
}

}  // namespace

HostsFile read_hosts(const std::string& text, const std::string& origin) {
  return read_hosts_document(yaml::parse_document(text, origin), origin);
}

HostsFile load_hosts(const std::string& path) { return read_hosts_document(yaml::parse_file(path), path); }

Placement place_swarm(const HostsFile& f, const Scenario& scenario) {
  Placement p;
  p.world_host = host_index(f, f.world_host);
  const int n = scenario.robot_count();
  p.robot_host.assign(static_cast<std::size_t>(n), -1);
  if (f.spread) {
    const int k = static_cast<int>(f.spread_over.size());
    int next = 0;
    for (int h = 0; h < k; ++h) {
      const int block = n / k + (h < n % k ? 1 : 0);
      for (int j = 0; j < block; ++j) p.robot_host[static_cast<std::size_t>(next++)] = host_index(f, f.spread_over[static_cast<std::size_t>(h)]);
    }
  } else {
    for (const auto& [id, host] : f.robot_host) {
      const int i = scenario.index_of(id);
      if (i < 0) {
        yaml::fail(f.robot_loc.at(id), "robots." + std::to_string(id),
                   "a robot of scenario " + scenario.name + " (" + std::to_string(n) + " robots)", "robot " + std::to_string(id));
      }
      p.robot_host[static_cast<std::size_t>(i)] = host_index(f, host);
    }
    for (int i = 0; i < n; ++i) {
      if (p.robot_host[static_cast<std::size_t>(i)] < 0) {
        yaml::fail(f.robots_loc, "robots", "a host for every robot of scenario " + scenario.name,
                   "none for robot " + std::to_string(scenario.robots[static_cast<std::size_t>(i)].id));
      }
    }
  }
  (void)peers_range(p, scenario);  // one address per host: fail here, before anything starts
  return p;
}

std::vector<int> robots_on(const Placement& placement, const Scenario& scenario, int h) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < placement.robot_host.size(); ++i) {
    if (placement.robot_host[i] == h) ids.push_back(scenario.robots[i].id);
  }
  return ids;
}

int peers_range(const Placement& placement, const Scenario& scenario) {
  int most = 0;
  int hosts = placement.world_host + 1;
  for (int h : placement.robot_host) hosts = std::max(hosts, h + 1);
  for (int h = 0; h < hosts; ++h) {
    const std::vector<int> here = robots_on(placement, scenario, h);
    ids::world_place(here);  // throws when they do not fit one address
    most = std::max(most, static_cast<int>(here.size()));
  }
  return 1 + most;
}

int host_index(const HostsFile& f, const std::string& name) {
  std::vector<std::string_view> known;
  for (std::size_t i = 0; i < f.hosts.size(); ++i) {
    if (f.hosts[i].name == name) return static_cast<int>(i);
    known.push_back(f.hosts[i].name);
  }
  throw std::invalid_argument(f.origin + ": no host " + name + " (hosts: " + yaml::join(known) + ")");
}

ids::Place world_place(const HostsFile& f, const Placement& p, const Scenario& s) {
  return on_host(ids::world_place(robots_on(p, s, p.world_host)), f, p.world_host, peers_range(p, s));
}

ids::Place robot_place(const HostsFile& f, const Placement& p, const Scenario& s, int robot_id) {
  const int i = s.index_of(robot_id);
  if (i < 0) throw std::invalid_argument("robot " + std::to_string(robot_id) + " is not in scenario " + s.name);
  const int host = p.robot_host[static_cast<std::size_t>(i)];
  return on_host(ids::robot_place(robots_on(p, s, host), robot_id), f, host, peers_range(p, s));
}

ids::Place tool_place(const HostsFile& f, int host, int slot) {
  return on_host(ids::tool_place(slot), f, host, ids::kPortSlots);
}

ids::Place swarm_place(const Scenario& scenario, const std::string& hosts_file, std::optional<int> robot_id) {
  if (hosts_file.empty()) {
    return robot_id ? ids::robot_place(scenario.robot_ids(), *robot_id) : ids::world_place(scenario.robot_ids());
  }
  const HostsFile f = load_hosts(hosts_file);
  const Placement p = place_swarm(f, scenario);
  return robot_id ? robot_place(f, p, scenario, *robot_id) : world_place(f, p, scenario);
}

ids::Place tool_place_on(const std::string& hosts_file, const std::string& host, int slot) {
  if (hosts_file.empty()) {
    if (!host.empty()) throw std::invalid_argument("--host " + host + " needs --hosts FILE");
    return ids::tool_place(slot);
  }
  const HostsFile f = load_hosts(hosts_file);
  if (host.empty()) throw std::invalid_argument(hosts_file + ": --hosts needs --host NAME (the host this program runs on)");
  return tool_place(f, host_index(f, host), slot);
}

int server_host(const HostsFile& f, int index) {
  const int world = host_index(f, f.world_host);
  if (index == 0) return world;
  for (int h = 0; h < static_cast<int>(f.hosts.size()); ++h) {
    if (h != world) return h;
  }
  return world;
}

std::vector<ids::ServerLocation> server_locations(const HostsFile& f, int domain) {
  return ids::server_locations(domain, f.hosts[static_cast<std::size_t>(server_host(f, 0))].address,
                               f.hosts[static_cast<std::size_t>(server_host(f, 1))].address);
}

namespace {
// The servers a swarm with `discovery` runs (`hosts`: none, this one host).
std::vector<ids::ServerLocation> servers_of(const std::optional<HostsFile>& hosts, int domain, ids::Discovery discovery) {
  std::vector<ids::ServerLocation> servers = hosts ? server_locations(*hosts, domain) : ids::server_locations(domain);
  servers.resize(static_cast<std::size_t>(ids::server_count(discovery)));
  return servers;
}
std::optional<HostsFile> load_if_named(const std::string& hosts_file) {
  if (hosts_file.empty()) return std::nullopt;
  return load_hosts(hosts_file);
}
}  // namespace

ids::Place with_discovery(ids::Place place, ids::Discovery discovery, const std::string& hosts_file, int domain) {
  if (discovery == ids::Discovery::kSimple) return place;
  place.servers = servers_of(load_if_named(hosts_file), domain, discovery);
  return place;
}

ids::Place server_place_on(const std::string& hosts_file, int domain, int index, ids::Discovery discovery) {
  if (index >= ids::server_count(discovery)) {
    throw std::invalid_argument("discovery server " + std::to_string(index) + ": a swarm with single-server "
                                "discovery has server 0 only");
  }
  const std::optional<HostsFile> f = load_if_named(hosts_file);
  const std::string address = f ? f->hosts[static_cast<std::size_t>(server_host(*f, index))].address : "";
  return ids::server_place(index, servers_of(f, domain, discovery), address);
}

}  // namespace erc
