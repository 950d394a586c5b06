#include "common/recording/run_recording.h"

#include <utility>

namespace erc::recording {
namespace {
// Writes the producer may be ahead by: a few steps of a hundred robots.
constexpr std::size_t kMaxQueued = 4096;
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

void RunRecording::sensors(const wire::SensorsMessage& message) {
  post([this, message] { mcap_.sensors(message); }, false);
}

void RunRecording::status(const wire::StatusMessage& message) {
  post([this, message] { mcap_.status(message); }, false);
}

void RunRecording::finish(const RunSummary& summary) {
  post([this, summary] {
    files_.finish(summary);
    mcap_.finish(summary);
  }, true);
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return idle_ || error_; });
  if (error_) std::rethrow_exception(error_);
}

void RunRecording::post(std::function<void()> write, bool wake) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(std::move(write));
  idle_ = false;
  // The writer is woken once a step (a wake-up per message cost more than the writing), and
  // whenever the queue is full.
  if (wake || queue_.size() >= kMaxQueued) changed_.notify_all();
}

void RunRecording::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    std::function<void()> write = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    std::exception_ptr error;
    try {
      write();
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !error_) error_ = error;
    if (error_) queue_.clear();
    idle_ = queue_.empty();
    changed_.notify_all();
  }
}

}  // namespace erc::recording
