// erc-monitor --replay: a recorded run directory (erc-sim / erc-launch --record) read back as the
// samples a live swarm would have sent the monitor, step by step. Pure: files in, values out.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/fault_model.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "tools/monitor/monitor_model.h"

namespace erc::monitor {

// A recording that cannot be read: "FILE:LINE: expected X, found Y" (FILE alone when the whole
// file is missing or wrong).
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the monitor receives at one recorded step.
struct ReplayStep {
  std::int64_t step = 0;
  double t_s = 0.0;
  // The robots a controller drove at this step; a row the world's watchdog braked has no
  // controller behind it (its agent dead, paused or silent), so it is no state of an agent.
  std::vector<StateSample> states;
  StatusSample status;  // the world's view; the last step carries the outcome
  // The last step: the run's per-link totals (summary.json's links) as one final report per
  // receiver; recordings keep no reports in between.
  std::vector<LinkReportSample> link_reports;
};

struct Recording {
  Scenario scenario;
  RunSummary summary;
  std::vector<ReplayStep> steps;
  std::vector<faults::FaultEvent> fault_events;  // faults.csv; empty when the run had none
};

// The files one by one (`source` names the text in errors).
std::vector<StepRow> read_steps_csv(std::istream& in, const std::string& source);
std::vector<StepMetrics> read_metrics_csv(std::istream& in, const std::string& source);
std::vector<faults::FaultEvent> read_faults_csv(std::istream& in, const std::string& source);

// The samples of a run from its files; the scenario gives the robots and process faults
// (restarts become new incarnations), the summary the collisions, losses and the outcome.
std::vector<ReplayStep> replay_steps(const Scenario& scenario, const RunSummary& summary,
                                     const std::vector<StepRow>& rows,
                                     const std::vector<StepMetrics>& metrics);

// A whole run directory: scenario.yaml, steps.csv, metrics.csv, summary.json, faults.csv if
// present. Throws ReplayError.
Recording read_recording(const std::string& dir);

// A recording played into a model at `speed` times the recorded pace: the replay position moves
// with wall time (not while paused), and the steps it has reached are fed at their own times
// (the model's clock is the recording's, in simulated s), so that ages, rates and staleness read
// as they did in the run. `recording` (with at least one step) must outlive it.
class ReplayCursor {
 public:
  ReplayCursor(const Recording& recording, double speed);
  // `wall_s` of wall time since the last call; returns the model's clock: the time of the last
  // step fed (the first step's before any).
  double advance(double wall_s, bool paused, MonitorModel& model);

 private:
  const Recording& recording_;
  double speed_ = 1.0, position_s_ = 0.0, model_now_s_ = 0.0;
  std::size_t next_ = 0;
};

}  // namespace erc::monitor
