// What an agent says of its links besides its state and command: under network faults what
// its incoming links delivered and how old its newest state of each peer is (erc/links, for
// the world's summary and the monitor), and at a slow start which peers it has not heard.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "agent/peer_table.h"
#include "common/fault_model.h"

namespace erc::agent {

struct IncomingLink {
  int from = 0;  // robot id or faults::kWorld
  faults::LinkCounts counts;
  double age_s = -1.0;  // of the newest state of peer `from` at the report's step; < 0: none
  bool operator==(const IncomingLink&) const = default;
};

// The links into robot `self_id` among `counts` (a fault model's, by (from, to)), sorted by
// sender; every peer of `known` (what the robot knows of its peers) has one, counted or not.
std::vector<IncomingLink> incoming_links(int self_id, std::map<std::pair<int, int>, faults::LinkCounts> counts,
                                         const PeerTable& known, std::int64_t step, double step_s);

// The peers in range not heard from yet, by id: "1 3", or "none".
std::string unheard_peers(const PeerTable& peers);

}  // namespace erc::agent
