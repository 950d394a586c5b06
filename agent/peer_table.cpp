#include "agent/peer_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace erc::agent {

PeerTable::PeerTable(int self_id, const std::vector<int>& swarm_ids) : self_id_(self_id) {
  for (int id : swarm_ids) {
    if (id == self_id) continue;
    peer_ids_.push_back(id);
    entries_[id] = std::nullopt;
  }
  std::sort(peer_ids_.begin(), peer_ids_.end());
  audible_ = peer_ids_;
}

void PeerTable::set_audible(const std::vector<int>& ids) {
  audible_.clear();
  for (int id : ids) {
    if (entries_.count(id) > 0) audible_.push_back(id);
  }
  std::sort(audible_.begin(), audible_.end());
  audible_.erase(std::unique(audible_.begin(), audible_.end()), audible_.end());
}

PeerVerdict PeerTable::update(const PeerSample& s, double now_s) {
  if (s.id == self_id_) return PeerVerdict::kSelf;
  auto it = entries_.find(s.id);
  if (it == entries_.end()) return PeerVerdict::kUnknownId;
  if (!s.position.allFinite() || !s.velocity.allFinite() || !std::isfinite(s.kappa)) {
    return PeerVerdict::kNonFinite;
  }
  std::optional<Entry>& entry = it->second;
  PeerVerdict verdict = PeerVerdict::kAccepted;
  if (entry) {
    if (s.incarnation == entry->sample.incarnation) {
      if (s.seq <= entry->sample.seq) return PeerVerdict::kStaleSeq;
    } else {
      // A different incarnation binds the id only if its state is of a later step than the
      // bound one's newest: a late packet from before a restart must not win. Steps are the
      // run's simulated time, the same on every host; wall-clock stamps are not (a restarted
      // agent on a host whose clock is behind would be ignored for good).
      if (s.step <= entry->sample.step) return PeerVerdict::kStaleIncarnation;
      verdict = PeerVerdict::kNewIncarnation;
    }
  } else {
    verdict = PeerVerdict::kNewIncarnation;
  }
  entry = Entry{s, now_s};
  return verdict;
}

const PeerSample* PeerTable::latest(int id) const {
  auto it = entries_.find(id);
  return it != entries_.end() && it->second ? &it->second->sample : nullptr;
}

std::vector<PeerState> PeerTable::known_peers(std::int64_t step, double step_s, double forget_after_s) const {
  std::vector<PeerState> out;
  for (int id : peer_ids_) {
    const std::optional<Entry>& e = entries_.at(id);
    if (!e) continue;
    const double age = static_cast<double>(std::max<std::int64_t>(0, step - e->sample.odometry())) * step_s;
    if (age > forget_after_s) continue;
    out.push_back(PeerState{id, e->sample.position, e->sample.velocity, age});
  }
  return out;
}

double forget_peer_after_s(const ControllerParams& params, double step_s) {
  return params.remember_peers ? std::numeric_limits<double>::infinity() : lost_peer_age_s(step_s);
}

bool PeerTable::heard_from_all() const {
  for (int id : audible_) {
    if (!entries_.at(id)) return false;
  }
  return true;
}

bool PeerTable::awaits_state_of(std::int64_t step, int patience_steps) const {
  for (int id : audible_) {
    const std::optional<Entry>& entry = entries_.at(id);
    if (!entry) continue;
    const std::int64_t behind = step - entry->sample.step;
    if (behind > 0 && behind <= patience_steps) return true;
  }
  return false;
}

PeerTable::Delivery PeerTable::delivery_of(std::int64_t step, const std::vector<int>& skip) const {
  Delivery d;
  for (int id : audible_) {
    if (std::find(skip.begin(), skip.end(), id) != skip.end()) continue;
    const std::optional<Entry>& entry = entries_.at(id);
    ++d.peers;
    if (entry && entry->sample.step >= step) ++d.delivered;
  }
  return d;
}

}  // namespace erc::agent
