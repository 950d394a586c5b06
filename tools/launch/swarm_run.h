// A swarm that passed erc-launch's checks (preflight.h), run to its end: its files staged in a
// temporary directory (and on every ssh host), its processes started and supervised
// (supervisor.h) with the decisions of run_watch.h, signals forwarded, nothing left behind.
#pragma once

#include "tools/launch/swarm_processes.h"

namespace erc::launch {

// Returns erc-launch's exit code: 0 success, 1 collision, timeout or agent lost, 2 a failed
// start, 130 interrupted.
int run_swarm(const SwarmSetup& setup);

}  // namespace erc::launch
