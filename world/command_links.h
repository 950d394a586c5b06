// The robots' commands as the world gets them in simulated time (lockstep and the in-process
// runner), through the network fault model of each robot's link to the world (robot ->
// faults::kWorld): a command leaves its robot at the time of the step it was decided at, and the
// world's integration of a step applies each robot's newest command that has arrived by the
// step's end, as a realtime world's tick applies the newest it has. A command that arrives after
// a newer one is of no use any more: it is dropped and counted overtaken. Its age, which the
// robot's watchdog reads, counts from the step it first could apply at (a realtime world counts
// it from its arrival).
// The start's commands (step 0) are a handshake the world repeats until it has every one: they
// always arrive, at once. Without faults on the links every step's own command applies, 0 s old.
//
// Realtime runs apply the same model to the real datagrams (common/dds/fault_transport.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/fault_model.h"
#include "common/newest_arrival.h"
#include "common/scenario.h"
#include "world/world.h"

namespace erc::world {

// The size the bandwidth limit counts for one command in simulated runs: about what one Command
// takes on the wire.
constexpr std::size_t kCommandSampleBytes = 120;

class CommandLinks {
 public:
  explicit CommandLinks(const Scenario& scenario);

  // Robot `index` sends `command` (ControlInput::step: the step it was decided at), once.
  void send(int index, const ControlInput& command);
  // At `step`: of `newest` (each robot's newest command, by index), those decided at this step
  // leave their robots now; then what the integration of the step applies.
  std::vector<ControlInput> pass(std::int64_t step, const std::vector<ControlInput>& newest);
  // What the integration of `step` applies, by robot index: the newest command arrived by the
  // step's end, aged from the step it first could apply at; a robot with none yet gets no
  // acceleration, as old as the run (step -1).
  std::vector<ControlInput> applied(std::int64_t step);
  // The robots (by index) whose newest command arrived in the last applied(): what reached the
  // world then, as its recording has it.
  const std::vector<int>& arrived() const { return arrived_; }

  const faults::FaultModel& model() const { return model_; }

 private:
  struct Link {
    int robot_id = 0;
    faults::NewestArrival<ControlInput> arrivals;
    std::int64_t usable_from = 0;  // the first step the newest could apply at
  };
  double step_s_;
  faults::FaultModel model_;
  std::vector<Link> links_;  // by robot index
  std::vector<int> arrived_;
};

}  // namespace erc::world
