// The world and every robot's controller stepped in one process, without DDS: the reference
// that a distributed lockstep run must equal, and the fast path for batch work.
#pragma once

#include <functional>
#include <string>

#include "common/run_record.h"
#include "common/scenario.h"

namespace erc::runner {

struct InprocessOptions {
  std::string record_dir;  // empty: no recording
  // Called after every step with (step, steps limit); return false to stop (interrupted).
  std::function<bool(long, long)> on_step;
};

RunSummary run_inprocess(const Scenario& scenario, const InprocessOptions& options = {});

}  // namespace erc::runner
