#include "tools/monitor/network_view.h"

#include <cmath>
#include <limits>

namespace erc::monitor {
namespace {

std::string endpoint(int id) { return id == faults::kWorld ? "W" : std::to_string(id); }

std::string ids(const std::vector<int>& list) {
  std::string out = "[";
  for (std::size_t i = 0; i < list.size(); ++i) out += (i ? "," : "") + endpoint(list[i]);
  return out + "]";
}

// One robot alone reads as its id, more as a list.
std::string set_text(const faults::EndpointSet& set) {
  if (set.kind != faults::EndpointSet::Kind::kList) return faults::endpoints_text(set);
  return set.ids.size() == 1 ? endpoint(set.ids.front()) : ids(set.ids);
}

}  // namespace

std::string short_text(const faults::LinkRule& r) {
  std::string out;
  for (const std::string& effect : faults::link_effects(r, true)) out += effect + " ";
  if (out.empty()) out = "no effect ";
  return out + set_text(r.from) + " -> " + set_text(r.to);
}

std::string short_text(const faults::Partition& p) {
  std::string groups;
  for (const auto& g : p.groups) groups += (groups.empty() ? "" : "|") + ids(g);
  return "partition " + groups;
}

std::vector<FaultWindow> fault_windows(const faults::NetworkFaults& network) {
  std::vector<FaultWindow> out;
  for (const faults::LinkRule& r : network.links) out.push_back({short_text(r), r.window});
  for (const faults::Partition& p : network.partitions) out.push_back({short_text(p), p.window});
  return out;
}

bool open_at(const LiveFault& f, double t_s) { return t_s >= f.at_s && (f.until_s < 0.0 || t_s < f.until_s); }

std::vector<std::string> faults_open_at(const std::vector<FaultWindow>& scheduled,
                                        const std::vector<LiveFault>& live, double t_s) {
  std::vector<std::string> out;
  for (const FaultWindow& f : scheduled) {
    if (f.window.active(t_s)) out.push_back(f.what);
  }
  for (const LiveFault& f : live) {
    if (open_at(f, t_s)) out.push_back(f.what);
  }
  return out;
}

std::string join_to_width(const std::vector<std::string>& items, std::size_t width) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : " | ") + s;
  if (out.size() <= width) return out;
  if (width <= 3) return out.substr(0, width);
  return out.substr(0, width - 3) + "...";
}

LinkView link_view(int to, const LinkSample& newest, const faults::LinkCounts* previous) {
  const faults::LinkCounts& now = newest.counts;
  faults::LinkCounts before;
  // What arrives overtaken leaves delivered: delivered + overtaken only grows (counted as sent).
  const auto passed = [](const faults::LinkCounts& c) { return c.delivered + c.overtaken; };
  if (previous != nullptr && previous->sent <= now.sent && passed(*previous) <= passed(now) &&
      previous->dropped <= now.dropped && previous->partitioned <= now.partitioned &&
      previous->overtaken <= now.overtaken) {
    before = *previous;
  }
  LinkView v;
  v.from = newest.from;
  v.to = to;
  v.sent = now.sent;
  v.delivered = now.delivered;
  v.dropped = now.dropped;
  v.overtaken = now.overtaken;
  v.age_s = newest.age_s;
  const std::uint64_t sent = now.sent - before.sent;
  v.loss_recent = sent > 0 ? static_cast<double>(now.dropped - before.dropped) / static_cast<double>(sent)
                           : std::numeric_limits<double>::quiet_NaN();
  v.cut = now.partitioned > before.partitioned && passed(now) == passed(before);
  return v;
}

}  // namespace erc::monitor
