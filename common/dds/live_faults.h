// A swarm participant's end of erc/fault_control (erc-fault's live faults): each new revision
// replaces the live network faults on top of the scenario's in the participant's fault transport,
// and hands the node the process commands meant for it. Read in every realtime participant.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/rejected_reports.h"
#include "common/wire/wire.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::dds {

struct LiveFaultChange {
  std::uint32_t revision = 0;
  std::string change;                        // erc-fault's description of it
  faults::NetworkFaults live;                // now applied on top of the scenario's
  std::vector<wire::LiveProcessCommand> commands;  // new commands, for anyone
  std::vector<wire::LiveProcessCommand> mine;      // of those, the ones for this process (its incarnation)
  wire::FaultControlMessage message;               // as received
};

class LiveFaultReceiver {
 public:
  // self: faults::kWorld or a robot id; link_faults: this participant's fault transport model.
  // on_change runs on a DDS thread after the network faults are applied. Live faults are taken
  // only from erc-fault (a tool) or the world, which repeats them; others are counted in
  // `rejected`.
  LiveFaultReceiver(Participant& participant, const Scenario& scenario, int self, std::uint64_t incarnation,
                    std::shared_ptr<LinkFaults> link_faults, RejectedReporter& rejected,
                    std::function<void(const LiveFaultChange&)> on_change);

  // Whether any revision has been applied (then the run reports its links).
  bool changed() const;

 private:
  void on_control(const wire::FaultControlMessage& m);

  const Scenario& scenario_;
  const int self_;
  const std::uint64_t incarnation_;
  const std::shared_ptr<LinkFaults> link_faults_;
  RejectedReporter& rejected_;
  const std::function<void(const LiveFaultChange&)> on_change_;
  mutable std::mutex mutex_;
  std::uint32_t revision_ = 0;
  std::uint32_t last_command_ = 0;
  Reader<msg::FaultControl, msg::FaultControlPubSubType> reader_;  // last: its callback uses the above
};

}  // namespace erc::dds
