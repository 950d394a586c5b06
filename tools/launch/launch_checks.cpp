#include "tools/launch/launch_checks.h"

#include <algorithm>

#include "common/participant_ids.h"

namespace erc::launch {

std::vector<PortSlot> swarm_port_slots(const Scenario& scenario, int server_count) {
  std::vector<PortSlot> slots;
  for (int slot = 0; slot <= scenario.robot_count(); ++slot) {
    slots.push_back({slot, slot == 0 ? "the world" : "robot " + std::to_string(scenario.robots[slot - 1].id)});
  }
  for (int i = 0; i < server_count; ++i) slots.push_back({ids::server_slot(i), "discovery server " + std::to_string(i)});
  return slots;
}

std::vector<std::string> listed_controllers(const std::string& output) {
  std::vector<std::string> names;
  std::string line;
  for (const char c : output) {
    if (c != '\n') {
      line += c;
    } else if (!line.empty()) {
      names.push_back(line);
      line.clear();
    }
  }
  if (!line.empty()) names.push_back(line);
  return names;
}

std::string controller_refusal(const std::string& agent_bin, const std::vector<std::string>& names,
                               const std::string& wanted) {
  if (std::find(names.begin(), names.end(), wanted) != names.end()) return "";
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
  return "--agent-bin " + agent_bin + ": expected a program that runs controller " + wanted + ", found one that lists " +
         (listed.empty() ? "none" : listed);
}

}  // namespace erc::launch
