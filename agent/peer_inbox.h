// Network faults in simulated time, for lockstep and in-process runs: every peer state a robot
// would receive passes the fault model of its link (peer -> robot) once, in the order it was
// sent, and is held until it arrives. What arrives is delivered by one rule, that of a
// best-effort reader on real packets: only a state newer (higher seq) than every state of the
// same sender's incarnation delivered before it; an older one was overtaken (counted), and the
// second copy of a duplicated one is a copy (dropped). Realtime runs apply the same model and count the
// same way on real datagrams (common/dds/fault_transport.h). The lockstep agent and the
// in-process runner feed an inbox the same samples in the same order, so one seed gives the
// same run in both.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "agent/peer_table.h"
#include "common/fault_model.h"

namespace erc::agent {

// The size the bandwidth limit counts for one state sample in simulated runs: about what one
// RobotState takes on the wire (RTPS header, INFO_TS and DATA submessages, CDR payload).
constexpr std::size_t kStateSampleBytes = 180;

// The sample a lockstep peer publishes for `step` (its seq follows its steps, as a writer's
// would: one state a step).
PeerSample state_sample(int id, std::int64_t step, const BodyState& body);

class PeerInbox {
 public:
  // The inbox of robot `self_id` under `faults` (only the links into self_id are used).
  PeerInbox(int self_id, const faults::NetworkFaults& faults);

  // `sample` leaves its sender at simulated time sent_s, `bytes` long on the wire.
  void send(const PeerSample& sample, double sent_s, std::size_t bytes);
  // The held samples that have arrived by now_s, in arrival order (equal times: sending order),
  // removed from the inbox: those newer than what was delivered from their sender before. A
  // duplicated sample comes out once.
  std::vector<PeerSample> take_arrived(double now_s);

  const faults::FaultModel& model() const { return model_; }
  std::size_t held() const { return held_.size(); }

 private:
  struct Held {
    double arrive_s = 0.0;
    std::uint64_t order = 0;
    bool copy = false;  // the copy of a duplicated sample that arrives second
    faults::Fate fate;  // the model's, for the count of an overtaken one
    PeerSample sample;
  };
  int self_id_;
  faults::FaultModel model_;
  std::vector<Held> held_;
  std::uint64_t sent_ = 0;
  // The newest seq delivered per sender and incarnation (a restarted writer counts anew).
  std::map<std::pair<int, std::uint64_t>, std::uint64_t> newest_;
};

// The counts of every inbox's links, summed per link and sorted by (from, to).
std::vector<LinkSummary> link_summaries(const std::vector<PeerInbox>& inboxes);

}  // namespace erc::agent
