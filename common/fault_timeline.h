// The run's fault timeline: every fault event in time order, as the summary and faults.csv list
// them and the monitor expects them. One definition for the world, the in-process runner and the
// monitor, so that a run's events read the same wherever they were gathered.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "common/fault_model.h"
#include "common/scenario.h"

namespace erc {

struct FaultTimelineParts {
  // Whether the runtime carries out the scenario's process faults (the in-process runner and
  // realtime swarms do; the agents of a lockstep swarm do not).
  bool processes = true;
  // The simulated time the run ended: a process fault's event after it never happened. The
  // network faults' schedule is listed whole, as it was set.
  double ended_s = std::numeric_limits<double>::infinity();
  // What happened in the run itself (erc-fault's live changes, an agent back as a new
  // incarnation), in the order it happened.
  std::vector<faults::FaultEvent> observed;
};

// The scheduled network faults, then the process faults' events, then the observed ones, sorted
// by time; events of equal time keep that order.
std::vector<faults::FaultEvent> fault_timeline(const FaultSpec& faults, const FaultTimelineParts& parts = {});

// When a live change (erc-fault's) happened on the run's timeline, seen by a process whose
// simulated time was `now_s` when the change arrived: at the time erc-fault acted, the step of
// the last world status it had (`stamped_step`, < 0: none), not when the change arrived (a heal
// is announced after its nftables rules are gone, and the healed robots may be heard first);
// never later than now_s.
double live_change_time_s(std::int64_t stamped_step, double step_s, double now_s);

}  // namespace erc
