// What the world says at a step, as the wire's values: each robot's sensors and the world's
// status. The world node publishes them and the recordings (common/recording) write them, the
// in-process runner's too, so that both hold the same messages.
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

}  // namespace erc::world
