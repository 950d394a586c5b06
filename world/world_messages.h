// What the world says at a step, as the wire's values: each robot's sensors and the world's
// status; and, for the recordings, a command as it reached the world in simulated time. The world
// node publishes them and the recordings (common/recording) write them, the in-process runner's
// too, so that both hold the same messages.
#pragma once

#include "common/scenario.h"
#include "common/wire/wire.h"
#include "world/world.h"

namespace erc::world {

// Robot `index`'s sensors at the world's current step, with its scan (World::scan(index)); with a
// communication range, whose states reach it and who is about to come into range.
wire::SensorsMessage sensors_message(const World& world, const Scenario& scenario, int index, SensorScan scan,
                                     const wire::Header& header);

// The world's status at its current step in `phase`.
wire::StatusMessage status_message(const World& world, const Scenario& scenario, wire::WorldPhase phase,
                                   const wire::Header& header);

// Robot `index`'s command as it reached the world in simulated time (CommandLinks::arrived): its
// robot, the step it was decided at and what it asks for; the header's other fields 0, as a
// lockstep recording has them.
wire::CommandMessage command_message(const Scenario& scenario, int index, const ControlInput& command);

}  // namespace erc::world
