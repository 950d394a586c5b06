#include "common/recording/run_recording.h"

#include <pthread.h>

#include <utility>

namespace erc::recording {
namespace {
// Writes the producer may be ahead by: a few steps of a hundred robots.
constexpr std::size_t kMaxQueued = 4096;
// The writer takes the steps in batches: woken for each step, its wake-ups and the lock it
// shared with the producer were a fifth of an in-process recorded run's CPU.
constexpr std::size_t kStepsPerWake = 32;
}  // namespace

RunRecording::RunRecording(const std::string& dir, const Scenario& scenario)
    : files_(dir, to_yaml(scenario)), mcap_(dir + "/" + kMcapFile, scenario), writer_([this] { run(); }) {}

RunRecording::~RunRecording() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  changed_.notify_all();
  writer_.join();
}

void RunRecording::step(const std::vector<StepRow>& rows, const StepMetrics& metrics) {
  post([this, rows, metrics] {
    files_.add(rows, metrics);
    mcap_.step(rows, metrics);
  }, true);
}

void RunRecording::sensors(wire::SensorsMessage message) {
  post([this, m = std::move(message)]() mutable { mcap_.sensors(std::move(m)); }, false);
}

void RunRecording::status(const wire::StatusMessage& message) {
  post([this, message] { mcap_.status(message); }, false);
}

void RunRecording::command(const wire::CommandMessage& message, double at_s) {
  post([this, message, at_s] { mcap_.command(message, at_s); }, false);
}

void RunRecording::link_report(const wire::LinkReportMessage& message, double at_s) {
  post([this, message, at_s] { mcap_.link_report(message, at_s); }, false);
}

void RunRecording::rejected_report(const wire::RejectedReportMessage& message, double at_s) {
  post([this, message, at_s] { mcap_.rejected_report(message, at_s); }, false);
}

void RunRecording::finish(const RunSummary& summary) {
  post([this, summary] {
    files_.finish(summary);
    mcap_.finish(summary);
  }, false);
  std::unique_lock<std::mutex> lock(mutex_);
  finishing_ = true;
  changed_.notify_all();
  changed_.wait(lock, [&] { return idle_ || error_; });
  if (error_) std::rethrow_exception(error_);
}

bool RunRecording::writer_has_work() const {
  return !queue_.empty() && (finishing_ || queued_steps_ >= kStepsPerWake || queue_.size() >= kMaxQueued);
}

void RunRecording::post(std::function<void()> write, bool ends_step) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(std::move(write));
  if (ends_step) ++queued_steps_;
  idle_ = false;
  if (writer_has_work()) changed_.notify_all();
}

void RunRecording::run() {
  pthread_setname_np(pthread_self(), "erc-recording");  // in top -H and perf: the recording's own CPU
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || writer_has_work(); });
    if (stopping_) return;
    // The whole batch out of the queue at once: the producer does not wait for the lock while
    // it is written.
    std::deque<std::function<void()>> batch;
    batch.swap(queue_);
    queued_steps_ = 0;
    lock.unlock();
    changed_.notify_all();  // a producer waiting for room
    std::exception_ptr error;
    for (std::function<void()>& write : batch) {
      try {
        write();
      } catch (...) {
        error = std::current_exception();
        break;
      }
    }
    lock.lock();
    if (error && !error_) error_ = error;
    if (error_) queue_.clear();
    idle_ = queue_.empty();
    changed_.notify_all();
  }
}

}  // namespace erc::recording
