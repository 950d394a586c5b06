// Who takes a lockstep step: the world's own thread, or the command listener that brings the
// step's last command (world/world_node.cpp says why). This is the state the two share and what
// each decides from it: when a listener may step, when the world's thread stops waiting for a
// step's commands, whether a listener took the step it waited for. The world node keeps it under
// its mutex, with the command inbox (this class takes no lock).
#pragma once

#include <chrono>
#include <cstdint>
#include <exception>

#include "common/scenario.h"

namespace erc::world {

class LockstepTurns {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LockstepTurns(const RunSpec& run) : run_(run) {}

  // The world's thread, after a step of its own: listeners may take the next steps, unless the
  // run is paced (paced steps wait in the world's thread).
  void open() { open_ = run_.lockstep_pace <= 0.0; }
  // The world's thread takes the step, or the run is over: no listener steps from now.
  void close() { open_ = false; }

  // The current step's sensors went out at `t`: its commands are awaited from then.
  void sensors_out(Clock::time_point t) { sensors_out_ = t; }
  // When the world's thread stops waiting for the commands of `step`: run.startup_timeout_s
  // after the first step's sensors went out, run.agent_timeout_s after a later step's.
  Clock::time_point deadline(std::int64_t step) const {
    const double timeout_s = step == 0 ? run_.startup_timeout_s : run_.agent_timeout_s;
    return sensors_out_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  }
  // Whether the world's thread stops waiting at `now`: past its deadline, with no listener in a
  // step (that one's step is the world's too).
  bool timed_out(Clock::time_point now, Clock::time_point deadline) const { return now >= deadline && !driving_; }

  // Whether a listener takes a step whose commands are all in: when the world's thread allows
  // it, the run is not being stopped and no robot is lost (losses and returns are the world's
  // thread's).
  bool listener_may_step(bool stopping, bool any_lost) const { return open_ && !stopping && !any_lost; }
  // One listener at a time is in a step, from listener_starts() to listener_ends().
  bool driving() const { return driving_; }
  void listener_starts() { driving_ = true; }
  // A listener's step is over: it threw `error` (a recording that cannot go on) or nothing, and
  // it ended the run or not.
  void listener_ends(std::exception_ptr error, bool run_ended) {
    driving_ = false;
    ++listener_steps_;
    error_ = error;
    ended_ = run_ended;
  }
  // The steps the listeners have taken so far.
  std::uint64_t listener_steps() const { return listener_steps_; }
  // Whether a listener is in a step or has taken one since listener_steps() was `before`: then
  // the world's thread does not take the step it waited for.
  bool listener_took(std::uint64_t before) const { return driving_ || listener_steps_ != before; }

  // What stopped the listeners' steps: one that threw, or one that ended the run.
  const std::exception_ptr& error() const { return error_; }
  bool ended() const { return ended_; }

 private:
  RunSpec run_;
  bool open_ = false;
  bool driving_ = false;
  std::uint64_t listener_steps_ = 0;
  std::exception_ptr error_;
  bool ended_ = false;
  Clock::time_point sensors_out_{};
};

}  // namespace erc::world
