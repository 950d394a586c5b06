// The threads of a lockstep agent around its drive (agent/lockstep_drive.h). drive() does the
// work of a step as far as what has arrived allows, in whichever thread brings the inputs; run()
// keeps the time, and ends the run or gives up on the peers when a step's inputs do not come in
// time. When the agent is listener-driven, the DDS listener that brings a step's last missing
// sample drives, and run's thread only wakes for the end and its deadlines.
//
// One thread drives at a time: one that finds another driving leaves it to that one, which looks
// at the inputs again, under the mutex, before it stops. What a step throws is thrown again in
// run's thread (a DDS listener's thread must not end in an exception), and no step is driven
// any more.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <vector>

#include "agent/agent_inputs.h"
#include "agent/lockstep_drive.h"
#include "common/scenario.h"
#include "common/wake_condition.h"

namespace erc::agent {

class LockstepRunner {
 public:
  // What a step does outside the drive (the node's writers).
  class Steps {
   public:
    virtual ~Steps() = default;
    // In the thread that drives, without the mutex.
    virtual void begin(const LockstepDrive::StepStart& start) = 0;
    virtual void decide(LockstepDrive::StepInputs inputs) = 0;
    // In run's thread, without the mutex: the peers whose states to subscribe to, as a step
    // asked (subscribe_later).
    virtual void subscribe(const std::vector<int>& peers) = 0;
    // In run's thread, with the mutex: when the newest state is due to go out again
    // (agent/state_repeat.h); nullopt: it is not.
    virtual std::optional<LockstepDrive::Clock::time_point> repeat_due() = 0;
    // In run's thread, without the mutex: the newest state again.
    virtual void repeat_state() = 0;
  };

  // `mutex` guards `inputs`, and every call of `changed` holds it: whoever changes the inputs
  // notifies `changed`, then calls sample_taken() without the mutex.
  LockstepRunner(const Scenario& scenario, int self_id, std::mutex& mutex, WakeCondition& changed, AgentInputs& inputs,
                 Steps& steps);

  // Runs the steps until the world ends the run or `stop` is set, or the world is lost; throws
  // what a step threw. `listener_driven`: the thread that takes a sample may drive.
  struct End {
    bool world_lost = false;
    std::int64_t step = 0;  // world lost: the step whose sensors did not come, and for how long
    double waited_s = 0.0;
  };
  End run(const std::atomic<bool>& stop, bool listener_driven);
  // After a sample was taken (without the mutex): drives, when listener-driven.
  void sample_taken();
  // From Steps::begin: run's thread is to subscribe to `peers`.
  void subscribe_later(std::vector<int> peers);

  // What the drive has heard: under the mutex, or in the thread that drives (the inbox changes
  // only there), or after run().
  const LockstepDrive& drive() const { return drive_; }

 private:
  void drive(bool give_up_on_peers);
  template <class Work>
  bool hand_errors_on(Work work);
  End close(std::unique_lock<std::mutex>& lock, End end);

  std::mutex& mutex_;
  WakeCondition& changed_;
  AgentInputs& inputs_;
  Steps& steps_;
  LockstepDrive drive_;  // under mutex_
  bool driving_ = false;  // a thread is in drive(); under mutex_
  bool closed_ = false;   // the run is over: nobody drives; under mutex_
  std::exception_ptr error_;  // what a step threw; under mutex_
  std::optional<std::vector<int>> subscriptions_due_;  // under mutex_
  std::atomic<bool> listener_driven_{false};
};

}  // namespace erc::agent
