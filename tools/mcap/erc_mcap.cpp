// erc-mcap: writes run.mcap for a run recorded before recordings had one, from its steps.csv,
// metrics.csv, scenario.yaml and summary.json: the scene, frames, metrics and log of a recording,
// and every robot's state at every step as its agent would have sent it. It cannot have the
// world's sensors or status, which the CSV files do not hold.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/recording/mcap_recording.h"
#include "tools/monitor/replay.h"

namespace {

namespace fs = std::filesystem;

// The rows of each step, in step order.
std::map<std::int64_t, std::vector<erc::StepRow>> by_step(std::vector<erc::StepRow> rows) {
  std::map<std::int64_t, std::vector<erc::StepRow>> out;
  for (erc::StepRow& r : rows) out[r.step].push_back(std::move(r));
  return out;
}

// Writes `out` from the recording in `dir` through a temporary file: nothing half-written is left.
void convert(const std::string& dir, const std::string& out) {
  const erc::monitor::Recording recording = erc::monitor::read_recording(dir);  // checks every file
  std::ifstream steps_in(dir + "/steps.csv"), metrics_in(dir + "/metrics.csv");
  const auto rows = by_step(erc::monitor::read_steps_csv(steps_in, dir + "/steps.csv"));
  const std::vector<erc::StepMetrics> metrics = erc::monitor::read_metrics_csv(metrics_in, dir + "/metrics.csv");
  const std::string temporary = out + ".tmp";
  try {
    erc::recording::McapRecording mcap(temporary, recording.scenario, erc::recording::McapRecording::Source::kStepsCsv);
    for (const erc::StepMetrics& m : metrics) {
      const auto found = rows.find(m.step);
      const std::vector<erc::StepRow> none;
      const std::vector<erc::StepRow>& step_rows = found == rows.end() ? none : found->second;
      mcap.step(step_rows, m);
      for (const erc::StepRow& r : step_rows) {
        if (r.braking) continue;  // no agent decided: the watchdog braked the robot
        erc::wire::StateMessage s;
        s.robot_id = r.robot;
        s.header = {0, 0, r.step, 0};
        s.body = {r.p, r.v};
        s.mode = r.mode;
        s.kappa = r.kappa;
        s.leader = r.leader;
        s.controller = recording.summary.controller;
        s.odometry_step = r.step;
        mcap.state(s);
      }
    }
    mcap.finish(recording.summary);
  } catch (...) {
    fs::remove(temporary);
    throw;
  }
  fs::rename(temporary, out);
  spdlog::info("wrote {}: {} steps of {} robots (states, scene, frames, metrics, log; no sensors or world status, "
               "which the CSV files do not hold)",
               out, metrics.size(), recording.scenario.robot_count());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "erc-mcap: writes run.mcap for a run recorded before recordings had one (the scene, frames,\n"
      "metrics, log and every robot's state, from steps.csv, metrics.csv, scenario.yaml and\n"
      "summary.json). Exit code: 0 written, 2 bad input (nothing written)."};
  std::string dir, out;
  bool force = false;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("RUN_DIR", dir, "the recorded run's directory (erc-sim / erc-launch --record DIR)")->required();
  app.add_option("--out", out, "write this file (default: RUN_DIR/run.mcap)");
  app.add_flag("--force", force, "replace the file if it exists");
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-mcap", log_level)) return *rc;
  if (out.empty()) out = dir + "/" + erc::recording::kMcapFile;
  try {
    if (fs::exists(out) && !force) {
      throw std::runtime_error(out + " exists (a recording's own?); --force replaces it, --out writes another file");
    }
    convert(dir, out);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
