// erc-fault's live faults at the world (realtime runs): each change applied to the world's fault
// transport (common/dds/live_faults.h), put on the run's timeline and kept published. erc-fault
// leaves once its change is delivered: the world keeps the live faults published for later
// erc-fault calls and for agents that start after the change (a restart). A kill meant for the
// world is carried out (the agents then find the world lost).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>

#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/live_faults.h"
#include "common/dds/rejected_reports.h"
#include "common/wire/wire.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::world {

// A process fault meant for the world, from `source` ("erc-fault", "faults.processes") at
// simulated time t_s: a kill is carried out at once; the world takes no other.
void carry_out_world_fault(const char* source, ProcessAction action, double t_s);

class WorldLiveFaults {
 public:
  // Runs on a DDS thread with the change's time on the run's timeline (live_change_time_s),
  // before the change is published again.
  using OnChange = std::function<void(double t_s, const dds::LiveFaultChange& change)>;

  // `sim_time_s`: the world's simulated time now, from any thread.
  WorldLiveFaults(dds::Participant& participant, const Scenario& scenario, std::uint64_t incarnation,
                  std::shared_ptr<dds::LinkFaults> link_faults, dds::RejectedReporter& rejected,
                  std::function<double()> sim_time_s, OnChange on_change);

  // Whether any change has been applied (then the run reports its links).
  bool changed() const { return receiver_.changed(); }

 private:
  void on_change(const dds::LiveFaultChange& c);

  const Scenario& scenario_;
  const std::function<double()> sim_time_s_;
  const OnChange on_change_;
  dds::HeaderStamper echo_stamper_;
  dds::Writer<msg::FaultControl, msg::FaultControlPubSubType> echo_;
  dds::LiveFaultReceiver receiver_;  // last: its callback uses the above
};

}  // namespace erc::world
