// A robot's sensors as it gets them in simulated time (lockstep agents and the in-process
// runner), through the network fault model of its link from the world (faults::kWorld -> robot):
// each step's sample leaves the world at the step's time, and the robot decides at a step with
// the newest sample that has arrived by then. A sample that arrives after a newer one is of no
// use any more: it is dropped and counted overtaken, as a best-effort reader drops it on real
// packets. The start (step 0) is the handshake a world repeats until every robot has it: it
// always arrives, at once.
// Without faults on the link every step's own sample is the newest, and nothing changes.
//
// Realtime runs apply the same model to the real datagrams (common/dds/fault_transport.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "agent/sensors.h"
#include "common/fault_model.h"
#include "common/newest_arrival.h"

namespace erc::agent {

// The size the bandwidth limit counts for one sensors sample in simulated runs: about what one
// Sensors takes on the wire (RTPS header and submessages, CDR payload of its points and lists).
std::size_t sensors_sample_bytes(const Sensors& sensors);

class SensorsLink {
 public:
  SensorsLink(int self_id, const faults::NetworkFaults& faults, double step_s);

  // The world sends `sensors` (of its step) at the step's time; returns the newest sample the
  // robot has by then (the step's own, or an older one when it is late or lost).
  const Sensors& deliver(Sensors sensors);

  const faults::FaultModel& model() const { return model_; }

 private:
  int self_id_;
  double step_s_;
  faults::FaultModel model_;
  faults::NewestArrival<Sensors> arrivals_;
};

}  // namespace erc::agent
