#include "world/world_live_faults.h"

#include <cmath>

#include <spdlog/spdlog.h>

#include "common/fault_timeline.h"
#include "common/os/process_signals.h"

namespace erc::world {

void carry_out_world_fault(const char* source, ProcessAction action, double t_s) {
  if (action != ProcessAction::kKill) return;  // only a kill is meant for the world
  spdlog::warn("{}: kill of the world at t = {:.2f} s", source, t_s);
  spdlog::default_logger()->flush();
  carry_out_on_self(ProcessAction::kKill, 0.0, {});
}

WorldLiveFaults::WorldLiveFaults(dds::Participant& participant, const Scenario& scenario, std::uint64_t incarnation,
                                 std::shared_ptr<dds::LinkFaults> link_faults, dds::RejectedReporter& rejected,
                                 std::function<double()> sim_time_s, OnChange on_change)
    : scenario_(scenario),
      sim_time_s_(std::move(sim_time_s)),
      on_change_(std::move(on_change)),
      echo_stamper_(incarnation),
      echo_(participant, wire::kFaultControlTopic, "control_writer"),
      receiver_(participant, scenario, faults::kWorld, incarnation, std::move(link_faults), rejected,
                [this](const dds::LiveFaultChange& c) { this->on_change(c); }) {}

void WorldLiveFaults::on_change(const dds::LiveFaultChange& c) {
  const double t = live_change_time_s(c.message.header.step, scenario_.step_s, sim_time_s_());
  spdlog::info("live faults, revision {} at t = {:.2f} s: {}", c.revision, t, c.change);
  on_change_(t, c);
  wire::FaultControlMessage echo = c.message;
  echo.header = echo_stamper_.next(std::llround(t / scenario_.step_s));
  msg::FaultControl m = wire::to_wire(echo);
  echo_.write(m);
  for (const wire::LiveProcessCommand& command : c.mine) carry_out_world_fault("erc-fault", command.action, sim_time_s_());
}

}  // namespace erc::world
