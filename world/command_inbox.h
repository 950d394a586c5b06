// The commands the world keeps, each robot's newest with when it came, and what the world decides
// from them at a step: in lockstep whether the step's commands are all in, in realtime how old
// each command is and which robots fell silent, in both which lost robots are back. The world
// node feeds it from Fast DDS's threads under its own mutex (this class takes no lock) and reads
// the clock for it, so that every decision can be tested at chosen times.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "common/lockstep.h"
#include "common/sample_check.h"
#include "common/scenario.h"
#include "world/world.h"

namespace erc::world {

class CommandInbox {
 public:
  using Clock = std::chrono::steady_clock;

  // A command as it came.
  struct Command {
    int robot_id = 0;
    std::int64_t step = 0;
    std::uint64_t incarnation = 0;  // of the agent that sent it
    std::uint64_t seq = 0;
    ControlInput input;
  };
  // What take() did with a command.
  struct Taken {
    std::optional<checks::Reason> refused;  // dropped, for this reason
    bool new_agent = false;  // kept, from another agent (incarnation) than the robot's last command
  };

  explicit CommandInbox(const Scenario& scenario);

  // Checks `command` and keeps it. It arrived at `now`, from its robot's participant or not
  // (`from_its_robot`), while the sensors of `sensors_step` were the newest out. Checked are its
  // content (common/sample_check.h), its sender, a step whose sensors are out, then against the
  // robot's newest command: not of an earlier step (late, or an old agent's) and, from the same
  // agent, newer (seq).
  Taken take(const Command& command, bool from_its_robot, std::int64_t sensors_step, Clock::time_point now);
  // The world's step from now on: a command kept from here on arrived at it.
  void set_world_step(std::int64_t step) { world_step_ = step; }

  // The ids of the robots no command was ever kept from.
  std::vector<int> never_heard() const;

  // Loss as the world declares it (the world node decides when, `now`): a lost robot is back with
  // the first command that arrives after that.
  void set_lost(int index, bool lost, Clock::time_point now);
  bool any_lost() const;
  // The lost robots (indices) heard from since they were declared lost.
  std::vector<int> back() const;

  // Lockstep: the robots (indices) not lost whose command for `step` is not in (the lockstep
  // schedule says which step's command the world awaits). A lost robot is not waited for: it
  // was once, for the whole agent timeout.
  std::vector<int> missing(std::int64_t step) const;
  // Lockstep: every robot's newest command, applied at `step`: the step's own is 0 s old, an
  // older one (a lost or missing robot's) the steps since it times tau.
  std::vector<ControlInput> lockstep_commands(std::int64_t step) const;

  // Realtime, at a tick of the world at `now`: every robot's newest command, held until the
  // watchdog's timeout; a robot silent for run.agent_timeout_s of wall time is lost, and back
  // when heard again.
  struct Tick {
    std::vector<ControlInput> commands;  // by index, aged by realtime_command_age_s
    std::vector<int> silent;             // robots not lost that sent nothing for the agent timeout
    std::vector<int> back;               // lost robots heard again
    long applied = 0;                    // commands of the robots not lost
    long late = 0;                       // of those, the ones not for the world's current step
  };
  Tick realtime_tick(Clock::time_point now) const;

 private:
  struct Latest {
    std::int64_t step = -1;
    ControlInput input;
    Clock::time_point received;
    std::int64_t received_at_step = 0;  // the world's step then
    std::uint64_t incarnation = 0;      // of the agent that sent it
    std::uint64_t seq = 0;
  };
  // Robot `index`'s newest command; one that never sent any: step -1, received long ago.
  const Latest& latest(int index) const;
  bool heard_since_lost(int index) const;

  Scenario scenario_;
  checks::Envelope envelope_;
  LockstepSchedule schedule_;
  std::map<int, Latest> latest_;  // by robot id
  std::int64_t world_step_ = 0;
  std::vector<std::optional<Clock::time_point>> lost_since_;  // by robot index
};

}  // namespace erc::world
