#include "common/fault_model.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/yaml_reader.h"

namespace erc::faults {
namespace {

// splitmix64: a tiny generator whose output is fixed by its definition (unlike the standard
// library's distributions), so a seed gives the same draws with any compiler.
std::uint64_t next(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Each directed link's stream: the seed mixed with both endpoints, so that links are
// independent and adding traffic on one link leaves every other link's draws unchanged.
std::uint64_t link_seed(std::uint64_t seed, int from, int to) {
  std::uint64_t s = seed;
  s ^= next(s) + static_cast<std::uint64_t>(static_cast<std::int64_t>(from) + 2);
  s ^= next(s) * 31 + static_cast<std::uint64_t>(static_cast<std::int64_t>(to) + 2);
  next(s);
  return s;
}

std::string ids_text(const std::vector<int>& ids) {
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out << (i ? ", " : "") << (ids[i] == kWorld ? "world" : std::to_string(ids[i]));
  out << "]";
  return out.str();
}

// Up to `digits` significant digits, no trailing zeros (6: as a stream writes it).
std::string number(double x, int digits = 6) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

[[noreturn]] void bad(const std::string& field, const std::string& expected, double found) {
  throw std::invalid_argument(field + ": expected " + expected + ", found " + number(found));
}

void check_window(const TimeWindow& w, const std::string& path) {
  if (!std::isfinite(w.at_s) || w.at_s < 0.0) bad(path + ".at_s", "a time >= 0", w.at_s);
  if (!(w.until_s > w.at_s)) bad(path + ".until_s", "a time after at_s = " + number(w.at_s), w.until_s);
}

}  // namespace

const std::vector<LinkField>& link_fields() {
  static const std::vector<LinkField> fields = {
      {"loss", &LinkRule::loss, 0.0, 1.0, "", "", "loss", "loss", "long-run fraction of messages lost"},
      {"burst_len", &LinkRule::burst_len, 1.0, 1e9, "1, or 1 / (1 - loss) to 1000000000", "", "burst", "burst",
       "mean losses in a row; above 1: Gilbert-Elliott bursts"},
      {"delay_ms", &LinkRule::delay_ms, 0.0, 1e7, "", "ms", "delay", "delay",
       "added to every message that arrives (simulated ms)"},
      {"jitter_ms", &LinkRule::jitter_ms, 0.0, 1e7, "", "ms", "", "",
       "the delay is uniform in delay_ms +- jitter_ms: messages may overtake"},
      {"duplicate", &LinkRule::duplicate, 0.0, 1.0, "", "", "duplicate", "dup", "probability that a message arrives twice"},
      {"bandwidth_kbps", &LinkRule::bandwidth_kbps, 0.0, 1e9, "", "kbps", "bandwidth", "bw",
       "link capacity, messages queue behind each other; 0: unlimited"},
  };
  return fields;
}

std::string burst_len_needs(const LinkRule& r) {
  if (r.burst_len <= 1.0 || r.loss >= 1.0 || r.burst_len >= 1.0 / (1.0 - r.loss)) return "";
  return "1 or at least 1 / (1 - loss) = " + yaml::format_double(1.0 / (1.0 - r.loss));
}

std::vector<std::string> link_effects(const LinkRule& r, bool brief) {
  const std::vector<LinkField>& fields = link_fields();
  const LinkRule none;
  const auto set = [&](std::size_t i) { return r.*fields[i].member != none.*fields[i].member; };
  const auto value = [&](std::size_t i) { return number(r.*fields[i].member, brief ? 3 : 6); };
  const std::string space = brief ? "" : " ";
  std::vector<std::string> out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const LinkField& f = fields[i];
    if (f.word.empty()) continue;  // written with the field before it
    const bool spread = i + 1 < fields.size() && fields[i + 1].word.empty();
    if (!set(i) && !(spread && set(i + 1))) continue;
    std::string phrase = std::string(brief ? f.brief_word : f.word) + " " + value(i);
    if (spread && set(i + 1)) phrase += space + "+-" + space + value(i + 1);
    if (!f.unit.empty()) phrase += space + std::string(f.unit);
    out.push_back(std::move(phrase));
  }
  return out;
}

std::string endpoint_name(int endpoint) {
  return endpoint == kWorld ? "world" : "robot " + std::to_string(endpoint);
}

bool EndpointSet::contains(int endpoint) const {
  switch (kind) {
    case Kind::kAll: return true;
    case Kind::kRobots: return endpoint != kWorld;
    case Kind::kList: break;
  }
  return std::find(ids.begin(), ids.end(), endpoint) != ids.end();
}

std::string endpoints_text(const EndpointSet& set) {
  switch (set.kind) {
    case EndpointSet::Kind::kAll: return "*";
    case EndpointSet::Kind::kRobots: return "robots";
    case EndpointSet::Kind::kList: break;
  }
  return ids_text(set.ids);
}

bool names_a_link(const EndpointSet& from, const EndpointSet& to, const std::vector<int>& robot_ids) {
  std::vector<int> endpoints = robot_ids;
  endpoints.push_back(kWorld);
  for (int a : endpoints) {
    if (!from.contains(a)) continue;
    for (int b : endpoints) {
      if (a != b && to.contains(b)) return true;
    }
  }
  return false;
}

int Partition::group_of(int endpoint) const {
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (std::find(groups[g].begin(), groups[g].end(), endpoint) != groups[g].end()) return static_cast<int>(g);
  }
  return -1;
}

bool Partition::separates(int from, int to) const {
  const int a = group_of(from), b = group_of(to);
  return a >= 0 && b >= 0 && a != b;
}

const char* to_string(DropCause cause) {
  switch (cause) {
    case DropCause::kNone: return "none";
    case DropCause::kLoss: return "loss";
    case DropCause::kPartition: return "partition";
    case DropCause::kQueue: return "queue";
  }
  return "?";
}

NetworkFaults with_live(const NetworkFaults& planned, const NetworkFaults& live) {
  NetworkFaults out = planned;
  out.links.insert(out.links.end(), live.links.begin(), live.links.end());
  out.partitions.insert(out.partitions.end(), live.partitions.begin(), live.partitions.end());
  return out;
}

void validate(const NetworkFaults& faults) {
  for (std::size_t i = 0; i < faults.links.size(); ++i) {
    const LinkRule& r = faults.links[i];
    const std::string path = "links[" + std::to_string(i) + "]";
    for (const LinkField& f : link_fields()) {
      const yaml::Range range = yaml::within(f.low, f.high);
      if (!range.admits(r.*f.member)) bad(path + "." + std::string(f.key), range.expected(), r.*f.member);
    }
    if (const std::string needs = burst_len_needs(r); !needs.empty()) bad(path + ".burst_len", needs, r.burst_len);
    check_window(r.window, path);
  }
  for (std::size_t i = 0; i < faults.partitions.size(); ++i) {
    const Partition& p = faults.partitions[i];
    const std::string path = "partitions[" + std::to_string(i) + "]";
    if (p.groups.size() < 2) bad(path + ".groups", "at least 2 groups", static_cast<double>(p.groups.size()));
    std::vector<int> seen;
    for (const auto& group : p.groups) {
      for (int id : group) {
        if (std::find(seen.begin(), seen.end(), id) != seen.end()) {
          throw std::invalid_argument(path + ".groups: expected each endpoint in one group, found " +
                                      endpoint_name(id) + " twice");
        }
        seen.push_back(id);
      }
    }
    check_window(p.window, path);
  }
}

FaultModel::FaultModel(NetworkFaults faults) : faults_(std::move(faults)) { validate(faults_); }

FaultModel::LinkState& FaultModel::state_of(int from, int to) {
  auto [it, added] = links_.try_emplace({from, to});
  if (added) {
    it->second.rng = link_seed(faults_.seed, from, to);
    it->second.in_burst.assign(faults_.links.size(), false);
  }
  return it->second;
}

double FaultModel::uniform01(LinkState& link) {
  return static_cast<double>(next(link.rng) >> 11) * 0x1.0p-53;
}

bool FaultModel::lose(const LinkRule& rule, bool& in_burst, LinkState& link) {
  if (rule.loss <= 0.0) return false;
  if (rule.burst_len <= 1.0 || rule.loss >= 1.0) return uniform01(link) < rule.loss;
  // Gilbert-Elliott: the chain moves first, then the message shares the state's fate.
  const double leave_bad = 1.0 / rule.burst_len;
  const double enter_bad = rule.loss / (rule.burst_len * (1.0 - rule.loss));
  const double u = uniform01(link);
  in_burst = in_burst ? u >= leave_bad : u < enter_bad;
  return in_burst;
}

bool FaultModel::cut(int from, int to, double t_s) const {
  return std::any_of(faults_.partitions.begin(), faults_.partitions.end(),
                     [&](const Partition& p) { return p.window.active(t_s) && p.separates(from, to); });
}

Fate FaultModel::send(int from, int to, double t_s, std::size_t bytes) {
  const Fate fate = decide(from, to, t_s, bytes);
  counts_[{from, to}].count(fate);
  return fate;
}

Fate FaultModel::decide(int from, int to, double t_s, std::size_t bytes) {
  Fate fate;
  const auto drop = [&](DropCause cause) {
    fate.dropped = cause;
    fate.copies = 0;
    return fate;
  };
  if (cut(from, to, t_s)) return drop(DropCause::kPartition);

  LinkState& link = state_of(from, to);
  double bandwidth_kbps = 0.0;
  for (const LinkRule& rule : faults_.links) {
    if (rule.bandwidth_kbps > 0.0 && rule.window.active(t_s) && rule.from.contains(from) && rule.to.contains(to)) {
      bandwidth_kbps = bandwidth_kbps > 0.0 ? std::min(bandwidth_kbps, rule.bandwidth_kbps) : rule.bandwidth_kbps;
    }
  }
  // The sender's queue: a message leaves when the ones before it have been sent.
  double queued_s = 0.0;
  if (bandwidth_kbps > 0.0) {
    const double departs_s = std::max(t_s, link.busy_until_s);
    if (departs_s - t_s > kMaxQueueS) return drop(DropCause::kQueue);
    const double transmit_s = static_cast<double>(bytes) * 8.0 / (bandwidth_kbps * 1000.0);
    link.busy_until_s = departs_s + transmit_s;
    queued_s = link.busy_until_s - t_s;
  }

  fate.delay_s = {queued_s, queued_s};
  bool duplicate = false;
  for (std::size_t i = 0; i < faults_.links.size(); ++i) {
    const LinkRule& rule = faults_.links[i];
    if (!rule.window.active(t_s) || !rule.from.contains(from) || !rule.to.contains(to)) continue;
    bool in_burst = link.in_burst[i];
    const bool lost = lose(rule, in_burst, link);
    link.in_burst[i] = in_burst;
    if (lost) return drop(DropCause::kLoss);
    const auto draw_delay = [&] {
      if (rule.jitter_ms <= 0.0) return rule.delay_ms * 1e-3;
      const double ms = rule.delay_ms + (2.0 * uniform01(link) - 1.0) * rule.jitter_ms;
      return std::max(0.0, ms) * 1e-3;
    };
    fate.delay_s[0] += draw_delay();
    if (rule.duplicate > 0.0 && uniform01(link) < rule.duplicate) duplicate = true;
    fate.delay_s[1] += draw_delay();
  }
  fate.copies = duplicate ? 2 : 1;
  return fate;
}

std::string describe(const LinkRule& r) {
  std::string out = endpoints_text(r.from) + " -> " + endpoints_text(r.to);
  const std::vector<std::string> effects = link_effects(r, false);
  if (effects.empty()) return out + " no effect";
  for (const std::string& e : effects) out += " " + e;
  return out;
}

void LinkCounts::count(const Fate& fate) {
  ++sent;
  if (!fate.arrives()) {
    ++dropped;
    if (fate.dropped == DropCause::kPartition) ++partitioned;
    return;
  }
  ++delivered;
  if (fate.delay_s[0] > 0.0) ++delayed;
  if (fate.copies == 2) ++duplicated;
}

void LinkCounts::overtake(const Fate& fate) {
  assert(delivered > 0 && fate.arrives());
  --delivered;
  ++overtaken;
  if (fate.delay_s[0] > 0.0) --delayed;
  if (fate.copies == 2) --duplicated;
}

void FaultModel::overtake(int from, int to, const Fate& fate) { counts_.at({from, to}).overtake(fate); }

std::string describe(const Partition& p) {
  std::string groups;
  for (const auto& g : p.groups) groups += (groups.empty() ? "" : " | ") + ids_text(g);
  return groups;
}

std::vector<FaultEvent> FaultModel::schedule() const {
  std::vector<FaultEvent> events;
  const auto add = [&](const TimeWindow& w, const std::string& name, const std::string& detail,
                       const char* end) {
    events.push_back({w.at_s, name + " starts: " + detail});
    if (std::isfinite(w.until_s)) events.push_back({w.until_s, name + " " + end});
  };
  for (std::size_t i = 0; i < faults_.links.size(); ++i) {
    add(faults_.links[i].window, "link rule " + std::to_string(i), describe(faults_.links[i]), "ends");
  }
  for (std::size_t i = 0; i < faults_.partitions.size(); ++i) {
    add(faults_.partitions[i].window, "partition " + std::to_string(i), describe(faults_.partitions[i]), "heals");
  }
  std::stable_sort(events.begin(), events.end(), [](const FaultEvent& a, const FaultEvent& b) { return a.t_s < b.t_s; });
  return events;
}

}  // namespace erc::faults
