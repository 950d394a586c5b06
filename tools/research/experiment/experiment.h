// erc-experiment's core: a plan of scenarios x controllers x presets x trials, the start
// perturbation of each trial, and the aggregation into Table 1's layout. No processes here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/run_record.h"
#include "common/scenario.h"

namespace erc::experiment {

struct StartPerturbation {
  enum class Kind { kNone, kJitter, kRandom } kind = Kind::kNone;
  double jitter_m = 0.0;                 // kJitter: uniform in [-j, j] on x and y
  double x_min = -19.5, x_max = -16.5;   // kRandom: region ...
  double y_min = 0.8, y_max = 5.7;
  double min_separation_m = 1.0;         // ... with this separation between robots
  double contact_m = 0.0;                // kJitter: draws closer than this are drawn again (2r)
};

// One swept key: every trial group runs once per value (--sweep KEY=V1,V2,...). Several
// sweeps multiply: the cells are every combination, the first sweep varying slowest.
struct Sweep {
  std::string key;
  std::vector<std::string> values;
};
// "KEY=V1,V2,..." (values split at commas outside brackets). Throws ScenarioError.
Sweep parse_sweep(const std::string& text);
// Every combination of the sweeps' values as overrides, in order; one empty cell without sweeps.
std::vector<Overrides> sweep_cells(const std::vector<Sweep>& sweeps);

struct Plan {
  std::vector<std::string> scenarios;    // files
  std::vector<std::string> controllers;  // empty: the scenario's own
  std::vector<std::string> presets;      // empty: "paper" (no overrides)
  int trials = 10;
  std::uint64_t seed = 1;
  StartPerturbation start;
  Overrides set;                         // applied to every trial, last
  std::vector<Sweep> sweeps;             // after `set`
};

// What erc-experiment's command line puts over a plan file's (unset: the plan's).
struct PlanFlags {
  std::vector<std::string> scenarios, controllers, presets;
  int trials = 0;                     // <= 0: the plan's
  std::optional<std::uint64_t> seed;
  double jitter_m = -1.0;             // < 0: the plan's start
  bool random_starts = false;
  Overrides set;                      // added to the plan's
  std::vector<std::string> sweeps;    // "KEY=V1,V2,...", added to the plan's
};
// `plan` with the flags over it: each flag given replaces the plan's value, --set and --sweep
// add to its own. Throws ScenarioError for a bad --sweep, and when there is no scenario at all.
Plan with_flags(Plan plan, const PlanFlags& flags);

// Plan file. Throws ScenarioError. (The presets file: load_presets, common/presets.h.)
Plan load_plan(const std::string& path);

struct Trial {
  std::string scenario_file, scenario_name, controller, preset;
  int index = 0;                // 0-based within its group
  std::uint64_t seed = 0;       // the trial's seed (starts, random terms)
  Overrides cell;               // the sweep cell's overrides (empty without sweeps)
  int cell_index = -1;          // -1 without sweeps
  std::string id() const;       // folder name: scenario__controller__preset[__cN]__NNN
  std::string cell_label() const;  // the cell's overrides by their keys' last parts: "loss=0.2, delay_ms=100"
};

// Every trial of the plan; trial i of every group shares its seed, hence its starts. `presets`:
// those the plan's presets and its scenarios' `preset:` keys name.
std::vector<Trial> expand(const Plan& plan, const Presets& presets);
// The scenario a trial runs: file + preset + controller + plan overrides + perturbed starts + seed.
Scenario trial_scenario(const Plan& plan, const Presets& presets, const Trial& t);
// Starts of `n` robots perturbed from `nominal` by `p`, from `seed`. Throws if random starts
// cannot be placed with the separation.
std::vector<Vec3> perturbed_starts(const std::vector<Vec3>& nominal, const StartPerturbation& p,
                                   std::uint64_t seed);

// What a finished trial left (read back from its summary.json for resuming).
struct TrialResult {
  Trial trial;
  RunSummary summary;
  bool ok = false;  // false: the trial could not run (failed start)
  std::string error;
};
std::optional<RunSummary> read_summary_json(const std::string& path);

// The progress bar on stderr: "[####......] 12/40 trials  3.1/min  ETA 9:02", `done` of the
// `todo` trials run in `elapsed_s` (after `resumed` taken over, of `total`); on a terminal one
// line redrawn in place (\r), else a line each time. progress_end: the bar full, with a newline.
std::string progress_line(std::size_t done, std::size_t todo, std::size_t resumed, std::size_t total, double elapsed_s,
                          bool tty);
std::string progress_end(std::size_t done, std::size_t total, bool tty);

struct Interval {
  double low = 0, high = 0;
};
// Wilson score interval, 95 %.
Interval wilson95(int successes, int trials);

struct GroupStats {
  std::string scenario, controller, preset, cell;
  int trials = 0, successes = 0, collisions = 0, robot_collisions = 0, obstacle_collisions = 0,
      timeouts = 0, agent_lost = 0, errors = 0;
  int successes_outside_arena = 0;  // successes in which a robot was wholly outside the arena
  Interval ci;
  // Over successful trials: {mean, sd}; NaN when none succeeded.
  std::map<std::string, std::pair<double, double>> metrics;
  // Over all trials that ran.
  double min_robot_distance_min = 0, min_clearance_min = 0;
};
std::vector<GroupStats> aggregate(const std::vector<TrialResult>& results);
std::string table_csv(const std::vector<GroupStats>& groups);
std::string table_md(const std::vector<GroupStats>& groups, const Plan& plan);

}  // namespace erc::experiment
