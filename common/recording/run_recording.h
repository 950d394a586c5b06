// Everything a recorded run writes into its directory: scenario.yaml, steps.csv, metrics.csv and
// summary.json (RunRecorder), and run.mcap (McapRecording), fed by the same calls from the world
// node and the in-process runner. The files are written by a thread of their own, in the order
// of the calls: formatting and compressing a step take longer than the step itself in a fast
// lockstep run, and the world must not keep its robots waiting for its recording.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/recording/mcap_recording.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "common/wire/wire.h"

namespace erc::recording {

class RunRecording {
 public:
  // Creates `dir` and the files at once (RecordError naming the path when it cannot). A write
  // that fails later is a RecordError too, thrown by the next call after it (or by finish()).
  RunRecording(const std::string& dir, const Scenario& scenario);
  // Without finish(): what was handed over and not yet written is dropped.
  ~RunRecording();
  RunRecording(const RunRecording&) = delete;
  RunRecording& operator=(const RunRecording&) = delete;

  // One step's ground truth (row 0: the start).
  void step(const std::vector<StepRow>& rows, const StepMetrics& metrics);
  // What the world sent at the step (McapRecording::sensors and ::status).
  void sensors(wire::SensorsMessage message);
  void status(const wire::StatusMessage& message);
  // A robot's command as it reached the world, at simulated time `at_s` (McapRecording::command).
  void command(const wire::CommandMessage& message, double at_s);
  // An agent's report as it reached a realtime world (McapRecording::link_report, ::rejected_report).
  void link_report(const wire::LinkReportMessage& message, double at_s);
  void rejected_report(const wire::RejectedReportMessage& message, double at_s);
  // Writes the summary and closes the files; returns when everything is written.
  void finish(const RunSummary& summary);

 private:
  // Hands `write` to the writing thread; `ends_step` counts the steps it has to write. Waits
  // while the thread is far behind.
  void post(std::function<void()> write, bool ends_step);
  void run();
  bool writer_has_work() const;  // under mutex_

  RunRecorder files_;
  McapRecording mcap_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> queue_;
  std::size_t queued_steps_ = 0;
  std::exception_ptr error_;  // the first write that failed
  bool idle_ = true;  // nothing queued and nothing being written
  bool finishing_ = false;
  bool stopping_ = false;
  std::thread writer_;
};

}  // namespace erc::recording
