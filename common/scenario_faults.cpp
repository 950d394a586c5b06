// The faults section: network link rules and partitions, process faults and host faults, read
// with their checks against the scenario's robots (common/scenario_keys.h); and the section
// alone, the form in which live faults travel.
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "common/scenario_keys.h"

namespace erc {
namespace keys {
namespace {

// The faults section's lists (common/fault_model.h has what each value does). A link rule's
// numbers are described by the fault model's link_fields().
const std::vector<ItemKey> kLinkFaultKeys = [] {
  std::vector<ItemKey> keys = {
      {"from", "\"*\", robots, an id, world or a list", "", "the senders the rule applies to (default \"*\": all)"},
      {"to", "\"*\", robots, an id, world or a list", "", "the receivers the rule applies to (default \"*\": all)"},
  };
  for (const faults::LinkField& f : faults::link_fields()) {
    keys.push_back({std::string(f.key), "number",
                    f.bounds_note.empty() ? yaml::within(f.low, f.high).text() : std::string(f.bounds_note),
                    std::string(f.doc)});
  }
  keys.push_back({"at_s", "number", ">= 0", "simulated time the rule starts (default 0)"});
  keys.push_back({"until_s", "number or null", "> at_s", "when it ends; null (default): at the end of the run"});
  return keys;
}();
const std::vector<ItemKey> kPartitionKeys = {
    {"groups", "[[ids], ...]", ">= 2 groups, disjoint", "no message passes between groups; ids or world"},
    {"at_s", "number", ">= 0", "simulated time the partition starts (default 0)"},
    {"until_s", "number or null", "> at_s", "when it heals; null (default): never"},
};
const std::vector<ItemKey> kProcessFaultKeys = {
    {"robot", "an id or world", "", "whose process: a robot's agent, or the world (kill only)"},
    {"action", "kill | pause | restart", "", "SIGKILL; SIGSTOP for for_s; SIGKILL and a new agent for_s later"},
    {"at_s", "number", ">= 0", "simulated time of the fault"},
    {"for_s", "number", "(0, 10000000] for pause, restart", "pause: stopped this long; restart: dead this long"},
};
const std::vector<ItemKey> kHostFaultKeys = {
    {"host", "text", "a host of the hosts file", "the host cut off (a network-namespace host of erc-launch --hosts)"},
    {"loss", "number", "[0.001, 1]", "share of its packets to and from the other hosts dropped; 1 (default): all"},
    {"at_s", "number", ">= 0", "simulated time the cut-off starts (default 0)"},
    {"until_s", "number or null", "> at_s", "when it heals; null (default): at the end of the run"},
};

std::string robot_ids_text(const Scenario& s) { return yaml::join(s.robot_ids()); }

// A robot id of the scenario, or world.
int read_endpoint(const Node& n, const std::string& path, const Scenario& s) {
  const std::string expected = "a robot id of the scenario (" + robot_ids_text(s) + ") or world";
  if (n.kind == Node::Kind::kScalar && n.text == "world") return faults::kWorld;
  const int id = static_cast<int>(as_int(n, path, 0, std::numeric_limits<int>::max(), expected));
  if (s.index_of(id) < 0) fail(n.loc, path, expected, n.text);
  return id;
}

std::string endpoint_text(int endpoint) {
  return endpoint == faults::kWorld ? std::string("world") : std::to_string(endpoint);
}

std::string id_list_text(const std::vector<int>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + endpoint_text(ids[i]);
  return out + "]";
}

// "*" (every endpoint), robots (every robot), one endpoint, or a list of them.
faults::EndpointSet read_endpoints(const Node& n, const std::string& path, const Scenario& s) {
  if (n.kind == Node::Kind::kScalar && n.text == "*") return faults::EndpointSet::any();
  if (n.kind == Node::Kind::kScalar && n.text == "robots") return faults::EndpointSet::robots();
  if (n.kind != Node::Kind::kSequence) return faults::EndpointSet::of({read_endpoint(n, path, s)});
  std::vector<int> ids;
  for (std::size_t i = 0; i < n.items.size(); ++i) ids.push_back(read_endpoint(n.items[i], index_path(path, i), s));
  if (ids.empty()) fail(n.loc, path, "\"*\", an endpoint or a non-empty list of them", describe(n));
  return faults::EndpointSet::of(std::move(ids));
}

std::string endpoints_yaml(const faults::EndpointSet& set) {
  return set.kind == faults::EndpointSet::Kind::kAll ? "\"*\"" : faults::endpoints_text(set);
}

// A rule whose ends name no link (from: 3, to: 3) would do nothing: refused at its receivers.
void check_names_a_link(const faults::LinkRule& r, const MapView& m, const Scenario& s) {
  const std::vector<int> robots = s.robot_ids();
  if (faults::names_a_link(r.from, r.to, robots)) return;
  int sender = faults::kWorld;
  for (int id : robots) {
    if (r.from.contains(id)) sender = id;
  }
  const Node& to = *m.find("to");  // both ends are given: "*" at either end names a link
  fail(to.loc, m.key_path("to"),
       "a receiver other than the only sender " + endpoint_text(sender) + " (a link joins two endpoints)", describe(to));
}

// at_s and until_s of a list item.
faults::TimeWindow read_window(const MapView& m) {
  faults::TimeWindow w;
  if (const Node* n = m.find("at_s")) w.at_s = as_number(*n, m.key_path("at_s"), kNonNegative);
  if (const Node* n = m.find("until_s"); n && n->kind != Node::Kind::kNull) {
    w.until_s = as_number(*n, m.key_path("until_s"), yaml::greater(w.at_s));
  }
  return w;
}

std::string window_text(const faults::TimeWindow& w) {
  return "at_s: " + format_double(w.at_s) +
         ", until_s: " + (std::isinf(w.until_s) ? std::string("null") : format_double(w.until_s));
}

void read_link_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of link rules");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kLinkFaultKeys));
    faults::LinkRule r;
    if (const Node* v = m.find("from")) r.from = read_endpoints(*v, m.key_path("from"), s);
    if (const Node* v = m.find("to")) r.to = read_endpoints(*v, m.key_path("to"), s);
    check_names_a_link(r, m, s);
    for (const faults::LinkField& f : faults::link_fields()) {
      if (const Node* v = m.find(f.key)) r.*f.member = as_number(*v, m.key_path(f.key), yaml::within(f.low, f.high));
    }
    if (const std::string needs = faults::burst_len_needs(r); !needs.empty()) {
      const Node& v = *m.find("burst_len");
      fail(v.loc, m.key_path("burst_len"), needs, v.text);
    }
    r.window = read_window(m);
    s.faults.network.links.push_back(r);
  }
}

std::string link_fault_text(const faults::LinkRule& r) {
  std::string out = "{from: " + endpoints_yaml(r.from) + ", to: " + endpoints_yaml(r.to);
  for (const faults::LinkField& f : faults::link_fields()) out += ", " + std::string(f.key) + ": " + format_double(r.*f.member);
  return out + ", " + window_text(r.window) + "}";
}

void read_partitions(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of partitions");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kPartitionKeys));
    faults::Partition p;
    const std::string gpath = m.key_path("groups");
    const std::string expected = "at least 2 groups of endpoints [[ids], ...]";
    const Node& groups = m.need("groups", expected);
    const auto& group_items = as_sequence(groups, gpath, expected);
    if (group_items.size() < 2) fail(groups.loc, gpath, expected, describe(groups));
    std::map<int, std::size_t> seen;  // endpoint -> group index
    for (std::size_t g = 0; g < group_items.size(); ++g) {
      const std::string path_g = index_path(gpath, g);
      const auto& members = as_sequence(group_items[g], path_g, "a non-empty list of endpoints");
      if (members.empty()) fail(group_items[g].loc, path_g, "a non-empty list of endpoints", "an empty sequence");
      std::vector<int> group;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const int e = read_endpoint(members[k], index_path(path_g, k), s);
        if (const auto it = seen.find(e); it != seen.end()) {
          fail(members[k].loc, index_path(path_g, k), "each endpoint in one group",
               endpoint_text(e) + " (already in " + index_path(gpath, it->second) + ")");
        }
        seen.emplace(e, g);
        group.push_back(e);
      }
      p.groups.push_back(std::move(group));
    }
    p.window = read_window(m);
    s.faults.network.partitions.push_back(std::move(p));
  }
}

std::string partition_text(const faults::Partition& p) {
  std::string groups = "[";
  for (std::size_t g = 0; g < p.groups.size(); ++g) groups += (g ? ", " : "") + id_list_text(p.groups[g]);
  return "{groups: " + groups + "], " + window_text(p.window) + "}";
}

void read_process_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of process faults");
  const std::vector<ProcessAction> actions = {ProcessAction::kKill, ProcessAction::kPause, ProcessAction::kRestart};
  std::vector<std::string_view> names;
  for (const ProcessAction a : actions) names.push_back(to_string(a));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kProcessFaultKeys));
    ProcessFault f;
    f.target = read_endpoint(m.need("robot", "a robot id of the scenario or world"), m.key_path("robot"), s);
    const Node& action = m.need("action", "one of kill, pause, restart");
    f.action = actions[as_choice(action, m.key_path("action"), names)];
    f.at_s = as_number(m.need("at_s", kNonNegative.expected()), m.key_path("at_s"), kNonNegative);
    const bool timed = f.action != ProcessAction::kKill;
    if (const Node* v = m.find("for_s")) {
      f.for_s = as_number(*v, m.key_path("for_s"), timed ? yaml::kDuration : yaml::within(0.0, 1e7));
    } else if (timed) {
      fail(items[i].loc, m.key_path("for_s"), std::string("how long, for ") + to_string(f.action), "none");
    }
    if (f.target == faults::kWorld && f.action != ProcessAction::kKill) {
      fail(action.loc, m.key_path("action"), "kill for the world", action.text);
    }
    s.faults.processes.push_back(f);
  }
}

void read_host_faults(const Node& n, const std::string& path, Scenario& s) {
  if (n.kind == Node::Kind::kNull) return;
  const auto& items = as_sequence(n, path, "a list of host faults");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const MapView m(items[i], index_path(path, i), key_names(kHostFaultKeys));
    HostFault f;
    const Node& host = m.need("host", "a host's name");
    if (host.kind != Node::Kind::kScalar || host.text.empty()) fail(host.loc, m.key_path("host"), "a host's name", host.text);
    f.host = host.text;
    if (const Node* v = m.find("loss")) f.loss = as_number(*v, m.key_path("loss"), yaml::within(0.001, 1.0));
    f.window = read_window(m);
    s.faults.hosts.push_back(std::move(f));
  }
}

std::string host_fault_text(const HostFault& f) {
  return "{host: " + f.host + ", loss: " + format_double(f.loss) + ", " + window_text(f.window) + "}";
}

std::string process_fault_text(const ProcessFault& f) {
  return "{robot: " + endpoint_text(f.target) + ", action: " + to_string(f.action) + ", at_s: " + format_double(f.at_s) +
         ", for_s: " + format_double(f.for_s) + "}";
}

}  // namespace

Key faults_section() {
  Key network = value("network", "[{from, to, loss, ...}, ...]", "", read_link_faults,
                      [](const Scenario& s) { return block_list(s.faults.network.links, link_fault_text); },
                      "rules for directed links from -> to, each for a time window");
  network.items = {{"[]", &kLinkFaultKeys}};
  Key partitions = value("partitions", "[{groups, at_s, until_s}, ...]", "", read_partitions,
                         [](const Scenario& s) { return block_list(s.faults.network.partitions, partition_text); },
                         "the swarm cut into groups for a time window");
  partitions.items = {{"[]", &kPartitionKeys}};
  Key processes = value("processes", "[{robot, action, at_s, for_s}, ...]", "", read_process_faults,
                        [](const Scenario& s) { return block_list(s.faults.processes, process_fault_text); },
                        "agents killed, paused or restarted, and the world killed");
  processes.items = {{"[]", &kProcessFaultKeys}};
  Key hosts = value("hosts", "[{host, loss, at_s, until_s}, ...]", "", read_host_faults,
                    [](const Scenario& s) { return block_list(s.faults.hosts, host_fault_text); },
                    "hosts of erc-launch --hosts cut off, or lossy, for a time window (realtime runs)");
  hosts.items = {{"[]", &kHostFaultKeys}};
  Key faults_section = section(
      "faults",
      {value(
           "seed", "integer", ">= 0",
           [](const Node& n, const std::string& path, Scenario& s) { s.faults.network.seed = as_uint64(n, path); },
           [](const Scenario& s) { return std::to_string(s.faults.network.seed); },
           "seeds every link's random stream (loss, jitter, duplication)"),
       network, partitions, processes, hosts});
  // A run without faults writes no faults section: its scenario.yaml stays as it was.
  faults_section.omit = [](const Scenario& s) { return s.faults.empty() && s.faults.network.seed == 1; };
  return faults_section;
}

namespace {
const Key& faults_key() {
  for (const Key& k : description()) {
    if (k.key == "faults") return k;
  }
  throw std::logic_error("the key table has no faults section");
}
}  // namespace

}  // namespace keys

std::string faults_yaml(const Scenario& s) {
  std::string out;
  keys::write_keys({keys::faults_key()}, s, "", out);
  return out;
}

FaultSpec read_faults_yaml(const Scenario& scenario, const std::string& yaml_text, const std::string& origin) {
  const yaml::Node root = yaml::parse_document(yaml_text, origin);
  if (root.kind == yaml::Node::Kind::kNull) return {};
  if (root.kind != yaml::Node::Kind::kMap) {
    yaml::fail(root.loc, "(top level)", "a mapping with a faults section", yaml::describe(root));
  }
  Scenario s = scenario;
  s.faults = {};
  const yaml::MapView top(root, "", {"faults"});
  keys::read_key(keys::faults_key(), top, s);
  return s.faults;
}

}  // namespace erc
