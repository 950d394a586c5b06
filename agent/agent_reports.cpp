#include "agent/agent_reports.h"

#include <algorithm>

namespace erc::agent {

std::vector<IncomingLink> incoming_links(int self_id, std::map<std::pair<int, int>, faults::LinkCounts> counts,
                                         const PeerTable& known, std::int64_t step, double step_s) {
  for (int peer : known.peer_ids()) counts.try_emplace({peer, self_id});
  std::vector<IncomingLink> links;
  for (const auto& [link, c] : counts) {
    if (link.second != self_id) continue;
    IncomingLink l{link.first, c, -1.0};
    if (link.first != faults::kWorld) {
      if (const PeerSample* s = known.latest(link.first)) {
        l.age_s = static_cast<double>(std::max<std::int64_t>(0, step - s->step)) * step_s;
      }
    }
    links.push_back(l);
  }
  return links;
}

std::string unheard_peers(const PeerTable& peers) {
  std::string ids;
  for (int peer : peers.audible_ids()) {
    if (peers.latest(peer) != nullptr) continue;
    if (!ids.empty()) ids += ' ';
    ids += std::to_string(peer);
  }
  return ids.empty() ? "none" : ids;
}

}  // namespace erc::agent
