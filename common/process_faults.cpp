#include "common/process_faults.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace erc {
namespace {

std::vector<ProcessFault> of_robot(const std::vector<ProcessFault>& faults, int robot) {
  std::vector<ProcessFault> out;
  for (const ProcessFault& f : faults) {
    if (f.target == robot) out.push_back(f);
  }
  std::stable_sort(out.begin(), out.end(), [](const ProcessFault& a, const ProcessFault& b) { return a.at_s < b.at_s; });
  return out;
}

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g s", s);
  return b;
}

}  // namespace

AgentStatus agent_status(const std::vector<ProcessFault>& faults, int robot, double t_s) {
  AgentStatus st;
  for (const ProcessFault& f : of_robot(faults, robot)) {
    if (t_s < f.at_s) break;
    const bool within = t_s < f.at_s + f.for_s;
    switch (f.action) {
      case ProcessAction::kKill:
        st.condition = AgentCondition::kDead;
        break;
      case ProcessAction::kPause:
        if (st.condition != AgentCondition::kDead) st.condition = within ? AgentCondition::kPaused : AgentCondition::kRunning;
        break;
      case ProcessAction::kRestart:
        if (within) {
          st.condition = AgentCondition::kDead;
        } else {
          st.condition = AgentCondition::kRunning;
          ++st.restarts;
        }
        break;
    }
  }
  return st;
}

double world_kill_time_s(const std::vector<ProcessFault>& faults) {
  double t = std::numeric_limits<double>::infinity();
  for (const ProcessFault& f : faults) {
    if (f.target == faults::kWorld && f.action == ProcessAction::kKill) t = std::min(t, f.at_s);
  }
  return t;
}

std::vector<faults::FaultEvent> process_fault_events(const std::vector<ProcessFault>& faults) {
  std::vector<faults::FaultEvent> out;
  for (const ProcessFault& f : faults) {
    const std::string who = f.target == faults::kWorld ? "the world" : "robot " + std::to_string(f.target) + "'s agent";
    switch (f.action) {
      case ProcessAction::kKill:
        out.push_back({f.at_s, who + " killed"});
        break;
      case ProcessAction::kPause:
        out.push_back({f.at_s, who + " paused for " + seconds(f.for_s)});
        out.push_back({f.at_s + f.for_s, who + " resumed"});
        break;
      case ProcessAction::kRestart:
        out.push_back({f.at_s, who + " killed, restarts in " + seconds(f.for_s)});
        out.push_back({f.at_s + f.for_s, who + " restarted"});
        break;
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const faults::FaultEvent& a, const faults::FaultEvent& b) { return a.t_s < b.t_s; });
  return out;
}

std::vector<ProcessFault> faults_due(const std::vector<ProcessFault>& faults, int target, double before_s, double now_s) {
  std::vector<ProcessFault> due;
  for (const ProcessFault& f : faults) {
    if (f.target == target && before_s < f.at_s && f.at_s <= now_s) due.push_back(f);
  }
  return due;
}

}  // namespace erc
