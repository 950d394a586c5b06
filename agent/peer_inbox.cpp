#include "agent/peer_inbox.h"

#include <algorithm>
#include <map>

namespace erc::agent {
namespace {
// Arrival times are sums of send times and delays: a sample due exactly at a step must not miss
// it by a rounding error.
constexpr double kTimeSlackS = 1e-9;
}  // namespace

PeerInbox::PeerInbox(int self_id, const faults::NetworkFaults& faults) : self_id_(self_id), model_(faults) {}

void PeerInbox::send(const PeerSample& sample, double sent_s, std::size_t bytes) {
  const faults::Fate fate = model_.send(sample.id, self_id_, sent_s, bytes);
  for (int copy = 0; copy < fate.copies; ++copy) {
    held_.push_back({sent_s + fate.delay_s[static_cast<std::size_t>(copy)], sent_++, copy != fate.first_copy(), fate, sample});
  }
}

std::vector<PeerSample> PeerInbox::take_arrived(double now_s) {
  const auto due = std::stable_partition(held_.begin(), held_.end(),
                                         [&](const Held& h) { return h.arrive_s > now_s + kTimeSlackS; });
  std::vector<Held> arrived(std::make_move_iterator(due), std::make_move_iterator(held_.end()));
  held_.erase(due, held_.end());
  std::sort(arrived.begin(), arrived.end(), [](const Held& a, const Held& b) {
    return a.arrive_s != b.arrive_s ? a.arrive_s < b.arrive_s : a.order < b.order;
  });
  std::vector<PeerSample> out;
  out.reserve(arrived.size());
  for (Held& h : arrived) {
    if (h.copy) continue;
    const auto [it, first] = newest_.try_emplace({h.sample.id, h.sample.incarnation}, h.sample.seq);
    if (!first) {
      // Older than what was delivered: overtaken. The same again: a copy.
      if (h.sample.seq < it->second) model_.overtake(h.sample.id, self_id_, h.fate);
      if (h.sample.seq <= it->second) continue;
      it->second = h.sample.seq;
    }
    out.push_back(std::move(h.sample));
  }
  return out;
}

PeerSample state_sample(int id, std::int64_t step, const BodyState& body) {
  PeerSample s;
  s.id = id;
  s.incarnation = 1;
  s.seq = static_cast<std::uint64_t>(step) + 1;
  s.step = step;
  // The step as the sender's clock, for a stamp that grows like a wall clock's (PeerTable orders
  // incarnations by step).
  s.stamp_ns = step;
  s.position = body.position;
  s.velocity = body.velocity;
  return s;
}

std::vector<LinkSummary> link_summaries(const std::vector<PeerInbox>& inboxes) {
  std::map<std::pair<int, int>, faults::LinkCounts> sum;
  for (const PeerInbox& inbox : inboxes) {
    for (const auto& [link, counts] : inbox.model().counts()) sum[link] += counts;
  }
  return erc::link_summaries(sum);
}

}  // namespace erc::agent
