#include "agent/peer_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace erc::agent {

const char* to_string(PeerVerdict v) {
  switch (v) {
    case PeerVerdict::kAccepted: return "accepted";
    case PeerVerdict::kNewIncarnation: return "new incarnation";
    case PeerVerdict::kSelf: return "own id";
    case PeerVerdict::kUnknownId: return "unknown id";
    case PeerVerdict::kNonFinite: return "non-finite value";
    case PeerVerdict::kStaleSeq: return "sequence regression";
    case PeerVerdict::kStaleIncarnation: return "stale incarnation";
  }
  return "?";
}

PeerTable::PeerTable(int self_id, const std::vector<int>& swarm_ids) : self_id_(self_id) {
  for (int id : swarm_ids) {
    if (id == self_id) continue;
    peer_ids_.push_back(id);
    entries_[id] = std::nullopt;
  }
  std::sort(peer_ids_.begin(), peer_ids_.end());
}

PeerVerdict PeerTable::update(const PeerSample& s, double now_s) {
  auto reject = [this](PeerVerdict v) {
    ++rejected_;
    return v;
  };
  if (s.id == self_id_) return reject(PeerVerdict::kSelf);
  auto it = entries_.find(s.id);
  if (it == entries_.end()) return reject(PeerVerdict::kUnknownId);
  if (!s.position.allFinite() || !s.velocity.allFinite() || !std::isfinite(s.kappa)) {
    return reject(PeerVerdict::kNonFinite);
  }
  std::optional<Entry>& entry = it->second;
  PeerVerdict verdict = PeerVerdict::kAccepted;
  int incarnations = 1;
  if (entry) {
    incarnations = entry->incarnations;
    if (s.incarnation == entry->sample.incarnation) {
      if (s.seq <= entry->sample.seq) return reject(PeerVerdict::kStaleSeq);
    } else {
      // A different incarnation binds the id only if it was written after the bound one's
      // newest sample: a late packet from before a restart must not win.
      if (s.stamp_ns <= entry->sample.stamp_ns) return reject(PeerVerdict::kStaleIncarnation);
      verdict = PeerVerdict::kNewIncarnation;
      ++incarnations;
    }
  } else {
    verdict = PeerVerdict::kNewIncarnation;
  }
  entry = Entry{s, now_s, incarnations};
  return verdict;
}

const PeerSample* PeerTable::latest(int id) const {
  auto it = entries_.find(id);
  return it != entries_.end() && it->second ? &it->second->sample : nullptr;
}

double PeerTable::age_s(int id, double now_s) const {
  auto it = entries_.find(id);
  if (it == entries_.end() || !it->second) return std::numeric_limits<double>::infinity();
  return now_s - it->second->received_s;
}

int PeerTable::restarts(int id) const {
  auto it = entries_.find(id);
  return it != entries_.end() && it->second ? it->second->incarnations - 1 : 0;
}

std::vector<PeerState> PeerTable::fresh_peers(double now_s, double max_age_s) const {
  std::vector<PeerState> out;
  for (int id : peer_ids_) {
    const std::optional<Entry>& e = entries_.at(id);
    if (!e) continue;
    const double age = now_s - e->received_s;
    if (age > max_age_s) continue;
    out.push_back(PeerState{id, e->sample.position, e->sample.velocity, age});
  }
  return out;
}

bool PeerTable::heard_from_all() const {
  for (const auto& [id, entry] : entries_) {
    if (!entry) return false;
  }
  return true;
}

void PeerTable::forget(int id) {
  auto it = entries_.find(id);
  if (it == entries_.end() || !it->second) return;
  // Keep the incarnation count so a return shows as a restart, but accept any next sample.
  it->second->sample.seq = 0;
  it->second->sample.stamp_ns = std::numeric_limits<std::int64_t>::min();
  it->second->received_s = -std::numeric_limits<double>::infinity();
}

}  // namespace erc::agent
