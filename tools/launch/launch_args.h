// What erc-launch's own flags become for the processes it starts: scenario overrides whose
// numbers read back to exactly the double the user gave (no rounding on the way), and the
// dashboard's start delay.
#pragma once

#include <string>
#include <vector>

namespace erc::launch {

struct RunFlags {
  std::string clock;         // empty: the scenario's
  std::string update;        // empty: the scenario's
  double time_scale = 0.0;   // <= 0: the scenario's
  double pace = -1.0;        // < 0: the scenario's
};

// "run.clock=...", "run.update=...", "run.time_scale=...", "run.lockstep_pace=..." for the
// flags that were given, in that order; numbers as the shortest text that reads back to exactly
// the same double (erc::yaml::format_double: 2, 0.1, 1e-07).
std::vector<std::string> run_overrides(const RunFlags& flags);

// With the dashboard: "run.start_delay_s=2" first, unless `overrides` set a delay already (the
// dashboard needs a moment to find every agent before a lockstep run gets going).
std::vector<std::string> with_dashboard_delay(std::vector<std::string> overrides);

}  // namespace erc::launch
