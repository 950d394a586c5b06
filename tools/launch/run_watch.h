// What erc-launch makes of the ends of its children while the swarm runs: which end is news for
// the user and which fails the start, when the discovery servers go, the end sequence once the
// world has ended the run (3 s for the others to leave, then SIGTERM, at 5 s SIGKILL), which
// hosts may still be cut off, and the launcher's exit code. Pure: the supervisor reports exits
// (wait statuses) and times, this decides.
#pragma once

#include <sys/types.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/log.h"
#include "tools/launch/host_faults.h"
#include "tools/launch/swarm_processes.h"

namespace erc::launch {

// A wait status in words: "exited with code 2", "killed by signal 9 (Killed)", "stopped".
std::string describe_exit(int status);

// A line for the launcher's log.
struct Note {
  log::Level level = log::Level::info;
  std::string text;
  bool operator==(const Note&) const = default;
};

class RunWatch {
 public:
  // Once the world has ended the run: the others leave by themselves this long, then get
  // SIGTERM, then SIGKILL; the dashboard, which leaves 3 s after the end by itself, goes after
  // kMonitorGraceS if it missed the end.
  static constexpr double kLeaveS = 3.0, kTerminateS = 5.0, kMonitorGraceS = 8.0;

  // `processes` as started: child i is processes[i]. `host_faults`: the steps the kHostFault
  // ones carry out.
  RunWatch(std::vector<SwarmProcess> processes, HostFaultPlan host_faults);

  // The launcher got a signal: true the first time, when it forwards SIGINT to the swarm (the
  // world writes its summary and ends the run for everyone).
  bool interrupted();

  // The discovery servers still running once nothing else of the swarm is left (once; empty
  // otherwise): they go last.
  std::vector<int> servers_to_stop();

  struct Verdict {
    std::optional<Note> note;
    bool fail_start = false;      // SIGTERM to the swarm: the start failed
    bool monitor_closed = false;  // the dashboard gave the terminal back
  };
  // Child `child` ended with wait status `status` at `now_s` (any steady clock, in s).
  Verdict exited(int child, int status, double now_s);
  // A process the launcher adopted (a restarted agent, whose parent was its dying predecessor).
  std::optional<Note> adopted_exited(pid_t pid, int status) const;

  struct Due {
    int swarm_signal = 0;  // SIGTERM or SIGKILL to the swarm, 0: none
    int stop_child = -1;   // the dashboard to end (SIGTERM), -1: none
  };
  // What the end sequence asks for at `now_s`, one step at a time.
  Due due(double now_s);
  // How long to wait for the next exit: once the world has ended, the user waits for the last
  // process to leave, so look more often.
  int poll_ms() const { return world_done_s_ ? 2 : 20; }

  bool running(int child) const { return running_[static_cast<std::size_t>(child)]; }
  // Hosts whose last step to end was a cut-off, or a heal that failed: to heal after the run.
  const std::set<int>& hosts_maybe_cut() const { return maybe_cut_; }
  // 2 a failed start (or no world end), else the world's exit code; a world killed by a signal:
  // 130 when interrupted, else 1.
  int exit_code() const;

 private:
  bool run_over() const { return world_done_s_.has_value() || forwarded_; }

  std::vector<SwarmProcess> processes_;
  HostFaultPlan host_faults_;
  std::vector<bool> running_;
  std::optional<double> world_done_s_;
  int world_status_ = -1;
  bool forwarded_ = false, terminated_ = false, killed_ = false, failed_start_ = false, servers_stopped_ = false;
  std::set<int> maybe_cut_;
};

}  // namespace erc::launch
