#include "tools/fault/live_edit.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "common/yaml_reader.h"

namespace erc::fault_tool {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

faults::TimeWindow window_from(double now_s, double for_s) { return {now_s, for_s > 0 ? now_s + for_s : kForever}; }

std::string window_text(double now_s, double for_s) {
  std::ostringstream out;
  out.precision(2);
  out << std::fixed << " from " << now_s << " s";
  if (for_s > 0) {
    out << " for " << for_s << " s";
  } else {
    out << " until cleared";
  }
  return out.str();
}

void drop_ended(LiveFaults& live, double now_s) {
  auto ended = [&](const faults::TimeWindow& w) { return w.until_s <= now_s; };
  std::erase_if(live.network.links, [&](const faults::LinkRule& r) { return ended(r.window); });
  std::erase_if(live.network.partitions, [&](const faults::Partition& p) { return ended(p.window); });
}

std::string now_text(double now_s) {
  std::ostringstream out;
  out.precision(2);
  out << std::fixed << now_s;
  return out.str();
}

}  // namespace

std::vector<int> parse_ids(const std::string& text) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "world" || item == "w" || item == "W") {
      ids.push_back(faults::kWorld);
      continue;
    }
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || id < 0) {
      throw std::invalid_argument("expected robot ids or world separated by commas (e.g. 0,1,world), found \"" +
                                  text + "\"");
    }
    ids.push_back(id);
  }
  if (ids.empty()) throw std::invalid_argument("expected at least one robot id or world, found \"" + text + "\"");
  return ids;
}

faults::EndpointSet parse_endpoints(const std::string& text) {
  if (text == "*") return faults::EndpointSet::any();
  if (text == "robots") return faults::EndpointSet::robots();
  return faults::EndpointSet::of(parse_ids(text));
}

void check_link_ends(const faults::LinkRule& rule, const std::optional<std::vector<int>>& robot_ids) {
  using Kind = faults::EndpointSet::Kind;
  if (!robot_ids && (rule.from.kind != Kind::kList || rule.to.kind != Kind::kList)) return;
  // Lists name their endpoints whatever the swarm (an id it does not have is refused later).
  std::vector<int> ids = robot_ids.value_or(std::vector<int>{});
  for (const faults::EndpointSet* set : {&rule.from, &rule.to}) ids.insert(ids.end(), set->ids.begin(), set->ids.end());
  std::erase(ids, faults::kWorld);
  if (faults::names_a_link(rule.from, rule.to, ids)) return;
  throw std::invalid_argument("link --from " + faults::endpoints_text(rule.from) + " --to " +
                              faults::endpoints_text(rule.to) +
                              ": expected a receiver other than the only sender (a link joins two endpoints)");
}

std::string add_partition(LiveFaults& live, std::vector<std::vector<int>> groups, double now_s, double for_s) {
  drop_ended(live, now_s);
  faults::Partition p{std::move(groups), window_from(now_s, for_s)};
  const std::string text = "partition " + faults::describe(p) + window_text(now_s, for_s);
  live.network.partitions.push_back(std::move(p));
  return text;
}

std::string heal(LiveFaults& live, double now_s) {
  drop_ended(live, now_s);
  const std::size_t n = live.network.partitions.size();
  for (faults::Partition& p : live.network.partitions) p.window.until_s = std::max(p.window.at_s, now_s);
  drop_ended(live, now_s);
  return "heal " + std::to_string(n) + " partition" + (n == 1 ? "" : "s") + " at " + now_text(now_s) + " s";
}

std::string add_link_rule(LiveFaults& live, faults::LinkRule rule, double now_s, double for_s) {
  drop_ended(live, now_s);
  rule.window = window_from(now_s, for_s);
  const std::string text = "link " + faults::describe(rule) + window_text(now_s, for_s);
  live.network.links.push_back(std::move(rule));
  return text;
}

std::string clear(LiveFaults& live, double now_s) {
  const std::size_t n = live.network.links.size() + live.network.partitions.size();
  live.network.links.clear();
  live.network.partitions.clear();
  return "clear " + std::to_string(n) + " live fault" + (n == 1 ? "" : "s") + " at " + now_text(now_s) + " s";
}

std::string add_process_command(LiveFaults& live, int target, std::uint64_t incarnation, ProcessAction action,
                                double for_s) {
  const std::uint32_t id = live.commands.empty() ? 1 : live.commands.back().command_id + 1;
  live.commands.push_back({id, target, incarnation, action, for_s});
  std::string text = std::string(to_string(action)) + " of " + faults::endpoint_name(target);
  if (action != ProcessAction::kKill) text += " for " + now_text(for_s) + " s";
  return text;
}

std::vector<ActiveLine> active_lines(const LiveFaults& live, double now_s) {
  std::vector<ActiveLine> lines;
  auto until = [](const faults::TimeWindow& w) { return std::isfinite(w.until_s) ? w.until_s : -1.0; };
  for (const faults::LinkRule& r : live.network.links) {
    if (r.window.until_s > now_s) lines.push_back({"link " + faults::describe(r), r.window.at_s, until(r.window)});
  }
  for (const faults::Partition& p : live.network.partitions) {
    if (p.window.until_s > now_s) lines.push_back({"partition " + faults::describe(p), p.window.at_s, until(p.window)});
  }
  return lines;
}

std::string list_report(const LiveFaults& live, double now_s) {
  const std::vector<ActiveLine> lines = active_lines(live, now_s);
  std::string out = fmt::format("live faults at t = {:.2f} s (revision {}): {}\n", now_s, live.revision,
                                lines.empty() ? "none" : std::to_string(lines.size()));
  for (const ActiveLine& l : lines) {
    const std::string until = l.until_s < 0 ? std::string("until cleared") : fmt::format("to {:.2f} s", l.until_s);
    out += fmt::format("  {}, from {:.2f} s {}\n", l.what, l.at_s, until);
  }
  return out;
}

std::string host_holds(bool world, const std::vector<int>& robots) {
  std::string what = world ? "the world" : "";
  if (!robots.empty()) what += (what.empty() ? "robots " : ", robots ") + yaml::join(robots);
  return what.empty() ? "nothing of the swarm" : what;
}

std::string cut_host_change(const std::string& host, double loss, const std::string& holds) {
  if (loss >= 1.0) return "cut off host " + host + " (" + holds + ")";
  return "loss " + yaml::format_double(loss) + " on host " + host + "'s links (" + holds + ")";
}

std::string heal_host_change(const std::string& host, const std::string& holds) {
  return "healed host " + host + " (" + holds + ")";
}

}  // namespace erc::fault_tool
