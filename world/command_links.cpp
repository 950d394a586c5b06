#include "world/command_links.h"

#include <algorithm>
#include <utility>

namespace erc::world {
namespace {
// Arrival times are sums of send times and delays: a command due exactly at a step's end must
// not miss it by a rounding error.
constexpr double kTimeSlackS = 1e-9;
}  // namespace

CommandLinks::CommandLinks(const Scenario& scenario) : step_s_(scenario.step_s), model_(scenario.faults.network) {
  for (const RobotSpec& r : scenario.robots) links_.push_back({r.id, {}, std::nullopt, 0});
}

void CommandLinks::send(int index, const ControlInput& command) {
  Link& link = links_.at(static_cast<std::size_t>(index));
  const double sent_s = static_cast<double>(command.step) * step_s_;
  if (command.step == 0) {
    link.held.push_back({sent_s, std::nullopt, command});
    return;
  }
  const faults::Fate fate = model_.send(link.robot_id, faults::kWorld, sent_s, kCommandSampleBytes);
  // The copy that arrives first decides; the other is a copy (a reader drops it).
  if (fate.arrives()) {
    link.held.push_back({sent_s + fate.delay_s[static_cast<std::size_t>(fate.first_copy())], fate, command});
  }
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
  for (Link& link : links_) {
    // Arrived by the step's end, in arrival order (equal times: sending order): taken if newer
    // than what was taken before, else overtaken.
    std::stable_sort(link.held.begin(), link.held.end(),
                     [](const Held& a, const Held& b) { return a.arrive_s < b.arrive_s; });
    auto it = link.held.begin();
    for (; it != link.held.end() && it->arrive_s <= end_s + kTimeSlackS; ++it) {
      if (!link.newest || it->command.step > link.newest->step) {
        link.newest = it->command;
        // A command applies from the step it was decided at on, whenever it arrived before.
        link.usable_from = std::max(step, it->command.step);
      } else {
        model_.overtake(link.robot_id, faults::kWorld, *it->fate);  // step 0 is the first: never overtaken
      }
    }
    link.held.erase(link.held.begin(), it);
    ControlInput c = link.newest.value_or(ControlInput{});
    const std::int64_t from = link.newest ? link.usable_from : -1;
    c.age_s = static_cast<double>(std::max<std::int64_t>(0, step - from)) * step_s_;
    out.push_back(c);
  }
  return out;
}

}  // namespace erc::world
