// What a robot knows of its peers: their newest valid states, with ages. Filters what the
// network delivers before the controller sees it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "agent/controller.h"

namespace erc::agent {

struct PeerSample {
  int id = 0;
  std::uint64_t incarnation = 0;
  std::uint64_t seq = 0;
  std::int64_t step = 0;
  std::int64_t stamp_ns = 0;  // sender's clock when written
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
  // The step of the odometry the state is from (at most `step`, the step the peer speaks at:
  // below it when the peer's own odometry is late); < 0: `step`. A peer's age counts from it.
  std::int64_t odometry_step = -1;
  std::int64_t odometry() const { return odometry_step < 0 ? step : odometry_step; }
};

enum class PeerVerdict {
  kAccepted,
  kNewIncarnation,    // accepted: the peer restarted (or is seen for the first time)
  kSelf,              // rejected: our own id
  kUnknownId,         // rejected: not in the scenario
  kNonFinite,         // rejected: NaN or infinity in a value
  kStaleSeq,          // rejected: seq not above the last accepted one of this incarnation
  kStaleIncarnation,  // rejected: another incarnation's state, not of a later step than the bound one's
};
inline bool accepted(PeerVerdict v) {
  return v == PeerVerdict::kAccepted || v == PeerVerdict::kNewIncarnation;
}

// How long a robot keeps a peer it no longer hears from in its controller's view: with
// controller.remember_peers for ever (its possible positions keep growing, agent/behaviors.h),
// else kLostPeerSteps control periods.
double forget_peer_after_s(const ControllerParams& params, double step_s);

// A peer whose newest state is more than this many steps behind a robot's own is stale: the
// robot says so, and a realtime robot no longer waits for it (half the lost age, so a stale peer
// is reported well before the controller gives it up).
constexpr int kStalePeerSteps = kLostPeerSteps / 2;

class PeerTable {
 public:
  PeerTable(int self_id, const std::vector<int>& swarm_ids);

  // `now_s` is the receiver's clock (any monotonic origin).
  PeerVerdict update(const PeerSample& sample, double now_s);

  // The radio (sensing.comm_range_m): the peers whose states reach this robot now, as the world
  // says at each step; ids not of the swarm are left out. Until set, every peer. Only these count
  // for heard_from_all, awaits_state_of and delivery_of: the others are out of range, not silent.
  void set_audible(const std::vector<int>& ids);
  bool audible(int id) const { return std::binary_search(audible_.begin(), audible_.end(), id); }
  const std::vector<int>& audible_ids() const { return audible_; }

  const PeerSample* latest(int id) const;
  // Every peer heard from, sorted by id, as the controller wants them, each aged by how many
  // steps its newest state is behind `step` (0 when it is not behind); peers older than
  // forget_after_s are left out.
  std::vector<PeerState> known_peers(std::int64_t step, double step_s, double forget_after_s) const;
  // Whether every audible peer has sent at least one valid sample.
  bool heard_from_all() const;
  // Whether a state of `step` may still come from a peer worth waiting for: one whose newest
  // state is behind `step`, but by no more than `patience_steps`. A peer silent for longer (or
  // never heard) is not waited for: it has stopped or is cut off, and waiting for it at every
  // step would make every other robot's command late.
  bool awaits_state_of(std::int64_t step, int patience_steps) const;
  // Of the audible peers not in `skip`: how many there are, and how many have sent a state of `step` or
  // later (a realtime robot asks at its next step: were the peers' states one period on time?).
  struct Delivery {
    int peers = 0;
    int delivered = 0;
  };
  Delivery delivery_of(std::int64_t step, const std::vector<int>& skip) const;

  const std::vector<int>& peer_ids() const { return peer_ids_; }

 private:
  struct Entry {
    PeerSample sample;
    double received_s = 0.0;
  };
  int self_id_;
  std::vector<int> peer_ids_;
  std::vector<int> audible_;  // sorted
  std::map<int, std::optional<Entry>> entries_;
};

}  // namespace erc::agent
