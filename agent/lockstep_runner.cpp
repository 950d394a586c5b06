#include "agent/lockstep_runner.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace erc::agent {
namespace {

using Clock = LockstepDrive::Clock;

// Listener-driven, run's thread is not told of progress (that would cost the wake-up a listener
// saves): it looks again this often for a step that is late.
constexpr auto kDriveCheck = std::chrono::milliseconds(50);

}  // namespace

LockstepRunner::LockstepRunner(const Scenario& scenario, int self_id, std::mutex& mutex, WakeCondition& changed,
                               AgentInputs& inputs, Steps& steps)
    : mutex_(mutex), changed_(changed), inputs_(inputs), steps_(steps), drive_(scenario, self_id) {}

LockstepRunner::End LockstepRunner::run(const std::atomic<bool>& stop, bool listener_driven) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    drive_.start(Clock::now());
  }
  listener_driven_ = listener_driven;
  drive(false);  // what arrived before
  while (true) {
    bool give_up_on_peers = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const LockstepDrive::Progress waited_on = drive_.progress();
      const Clock::time_point deadline = drive_.deadline();
      auto wake_at = listener_driven_ ? std::min(deadline, Clock::now() + kDriveCheck) : deadline;
      const std::optional<Clock::time_point> repeat_at = steps_.repeat_due();
      if (repeat_at) wake_at = std::min(wake_at, *repeat_at);
      const bool ready = changed_.wait_until(lock, wake_at, [&] {
        return inputs_.ended() || stop || error_ || subscriptions_due_ ||
               (!listener_driven_ && drive_.inputs_ready(inputs_));
      });
      if (error_) {
        close(lock, End{});
        std::rethrow_exception(error_);
      }
      if (inputs_.ended() || stop) return close(lock, End{});
      if (subscriptions_due_) {
        const std::vector<int> peers = std::move(*subscriptions_due_);
        subscriptions_due_.reset();
        lock.unlock();
        hand_errors_on([&] { steps_.subscribe(peers); });
        continue;
      }
      if (repeat_at && Clock::now() >= *repeat_at) {
        lock.unlock();
        hand_errors_on([&] { steps_.repeat_state(); });
        continue;
      }
      const LockstepDrive::Wake wake = drive_.wake(waited_on, ready, listener_driven_, Clock::now());
      if (wake == LockstepDrive::Wake::kWorldLost) return close(lock, End{true, waited_on.step, drive_.timeout_s()});
      if (wake == LockstepDrive::Wake::kWait) continue;
      give_up_on_peers = wake == LockstepDrive::Wake::kGiveUpOnPeers;
    }
    drive(give_up_on_peers);
  }
}

void LockstepRunner::sample_taken() {
  if (listener_driven_) drive(false);
}

void LockstepRunner::subscribe_later(std::vector<int> peers) {
  std::lock_guard<std::mutex> lock(mutex_);
  subscriptions_due_ = std::move(peers);
  changed_.notify();
}

void LockstepRunner::drive(bool give_up_on_peers) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (driving_ || closed_) return;
  driving_ = true;
  while (!inputs_.ended() && !closed_) {
    LockstepDrive::Work work = drive_.next(inputs_, give_up_on_peers, Clock::now());
    if (std::holds_alternative<std::monostate>(work)) break;
    lock.unlock();
    const bool ok = hand_errors_on([&] {
      if (const auto* start = std::get_if<LockstepDrive::StepStart>(&work)) return steps_.begin(*start);
      steps_.decide(std::get<LockstepDrive::StepInputs>(std::move(work)));
    });
    lock.lock();
    if (!ok) break;
  }
  driving_ = false;
  changed_.notify();  // close may wait for this
}

// Runs `work` without the mutex; what it throws is kept for run, and closes the run.
template <class Work>
bool LockstepRunner::hand_errors_on(Work work) {
  try {
    work();
    return true;
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
    closed_ = true;
    return false;
  }
}

// No step is driven any more, by any thread, once this returns.
LockstepRunner::End LockstepRunner::close(std::unique_lock<std::mutex>& lock, End end) {
  closed_ = true;
  while (driving_) changed_.wait_for(lock, std::chrono::milliseconds(100), [&] { return !driving_; });
  return end;
}

}  // namespace erc::agent
