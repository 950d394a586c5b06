#include "world/command_links.h"

#include <algorithm>
#include <utility>

namespace erc::world {
CommandLinks::CommandLinks(const Scenario& scenario) : step_s_(scenario.step_s), model_(scenario.faults.network) {
  for (const RobotSpec& r : scenario.robots) links_.push_back({r.id, {}, 0});
}

void CommandLinks::send(int index, const ControlInput& command) {
  Link& link = links_.at(static_cast<std::size_t>(index));
  const double sent_s = static_cast<double>(command.step) * step_s_;
  link.arrivals.send(command, command.step, sent_s, model_, link.robot_id, faults::kWorld, kCommandSampleBytes);
}

std::vector<ControlInput> CommandLinks::pass(std::int64_t step, const std::vector<ControlInput>& newest) {
  for (std::size_t i = 0; i < newest.size(); ++i) {
    if (newest[i].step == step) send(static_cast<int>(i), newest[i]);
  }
  return applied(step);
}

std::vector<ControlInput> CommandLinks::applied(std::int64_t step) {
  const double end_s = static_cast<double>(step + 1) * step_s_;
  std::vector<ControlInput> out;
  out.reserve(links_.size());
  arrived_.clear();
  for (Link& link : links_) {
    // A command applies from the step it was decided at on, whenever it arrived before.
    if (link.arrivals.take(end_s, model_, link.robot_id, faults::kWorld)) {
      link.usable_from = std::max(step, link.arrivals.newest()->step);
      arrived_.push_back(static_cast<int>(out.size()));
    }
    const std::optional<ControlInput>& newest = link.arrivals.newest();
    ControlInput c = newest.value_or(ControlInput{});
    const std::int64_t from = newest ? link.usable_from : -1;
    c.age_s = static_cast<double>(std::max<std::int64_t>(0, step - from)) * step_s_;
    out.push_back(c);
  }
  return out;
}

}  // namespace erc::world
