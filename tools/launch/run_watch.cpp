#include "tools/launch/run_watch.h"

#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstring>

namespace erc::launch {
namespace {

bool exited_with(int status, int code) { return WIFEXITED(status) && WEXITSTATUS(status) == code; }

}  // namespace

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  }
  return "stopped";
}

RunWatch::RunWatch(std::vector<SwarmProcess> processes, HostFaultPlan host_faults)
    : processes_(std::move(processes)), host_faults_(std::move(host_faults)), running_(processes_.size(), true) {}

bool RunWatch::interrupted() {
  if (forwarded_) return false;
  forwarded_ = true;
  return true;
}

std::vector<int> RunWatch::servers_to_stop() {
  std::vector<int> servers, others;
  for (std::size_t i = 0; i < processes_.size(); ++i) {
    if (processes_[i].role == Role::kServer) servers.push_back(static_cast<int>(i));
    else if (running_[i]) others.push_back(static_cast<int>(i));
  }
  if (servers.empty() || servers_stopped_ || !others.empty()) return {};
  servers_stopped_ = true;
  std::erase_if(servers, [&](int i) { return !running(i); });
  return servers;
}

RunWatch::Verdict RunWatch::exited(int child, int status, double now_s) {
  running_[static_cast<std::size_t>(child)] = false;
  const SwarmProcess& p = processes_[static_cast<std::size_t>(child)];
  const Note failure{log::Level::err, p.name + " " + describe_exit(status)};
  Verdict v;
  switch (p.role) {
    case Role::kServer:
      // A server that cannot start fails the start; one that dies later leaves its backup.
      if (!servers_stopped_ && !run_over()) {
        v.note = failure;
        v.fail_start = exited_with(status, 2);
      }
      break;
    case Role::kHostFault: {
      const HostFaultStep& step = host_faults_.steps[p.step];
      const bool done = exited_with(status, 0);
      // One host's steps end in time order. A cut-off step that ended in any way may have cut.
      if (step.cut) maybe_cut_.insert(step.host);
      if (done && !step.cut) maybe_cut_.erase(step.host);
      if (!done) v.note = run_over() ? Note{log::Level::info, p.name + ": not carried out, the run ended first"} : failure;
      break;
    }
    case Role::kMonitor:
      v.monitor_closed = true;
      if (!world_done_s_) v.note = Note{log::Level::info, "monitor closed; the run goes on"};
      break;
    case Role::kWorld:
      world_status_ = status;
      world_done_s_ = now_s;
      if (!WIFEXITED(status)) v.note = failure;
      break;
    case Role::kAgent:
      if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL && p.killed_by_plan) {
        v.note = Note{log::Level::info, failure.text + " (faults.processes)"};
      } else if (!exited_with(status, 0) && !run_over()) {
        // An agent that could not start (exit 2) fails the whole start at once. One that dies
        // mid-run is for the world to notice, as it would be on real robots: agent_lost.
        v.note = failure;
        v.fail_start = exited_with(status, 2);
      }
      break;
  }
  if (v.fail_start) failed_start_ = true;
  return v;
}

std::optional<Note> RunWatch::adopted_exited(pid_t pid, int status) const {
  if (exited_with(status, 0) || run_over()) return std::nullopt;
  return Note{log::Level::err, "a restarted agent (pid " + std::to_string(pid) + ") " + describe_exit(status)};
}

RunWatch::Due RunWatch::due(double now_s) {
  Due d;
  if (!world_done_s_) return d;
  const double since = now_s - *world_done_s_;
  if (since > kLeaveS && !terminated_) {
    terminated_ = true;
    d.swarm_signal = SIGTERM;
  } else if (since > kTerminateS && !killed_) {
    killed_ = true;
    d.swarm_signal = SIGKILL;
  }
  if (since > kMonitorGraceS) {
    for (std::size_t i = 0; i < processes_.size(); ++i) {
      if (processes_[i].role == Role::kMonitor && running_[i]) d.stop_child = static_cast<int>(i);
    }
  }
  return d;
}

int RunWatch::exit_code() const {
  if (failed_start_ || world_status_ < 0) return 2;
  if (WIFEXITED(world_status_)) return WEXITSTATUS(world_status_);
  return forwarded_ ? 130 : 1;
}

}  // namespace erc::launch
