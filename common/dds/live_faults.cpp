#include "common/dds/live_faults.h"

#include <spdlog/spdlog.h>

namespace erc::dds {

LiveFaultReceiver::LiveFaultReceiver(Participant& participant, const Scenario& scenario, int self,
                                     std::uint64_t incarnation, std::shared_ptr<LinkFaults> link_faults,
                                     RejectedReporter& rejected, std::function<void(const LiveFaultChange&)> on_change)
    : scenario_(scenario),
      self_(self),
      incarnation_(incarnation),
      link_faults_(std::move(link_faults)),
      rejected_(rejected),
      on_change_(std::move(on_change)),
      reader_(participant, wire::kFaultControlTopic, "lockstep_reader", [this](const msg::FaultControl& m, const fdds::SampleInfo& i) {
        const checks::Sender sender = sender_of(i);
        if (sender.is_world() || (sender.identity && sender.identity->role == ids::Role::kTool)) {
          on_control(wire::from_wire(m));
        } else {
          rejected_.refuse(sender, checks::Reason::kWrongSender, "live fault change");
        }
      }) {}

bool LiveFaultReceiver::changed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return revision_ > 0;
}

void LiveFaultReceiver::on_control(const wire::FaultControlMessage& m) {
  LiveFaultChange change;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m.revision <= revision_) return;  // an older sample (a late joiner gets several)
    try {
      change.live = read_faults_yaml(scenario_, m.network_yaml, "live faults revision " + std::to_string(m.revision)).network;
      if (link_faults_) link_faults_->replace(faults::with_live(scenario_.faults.network, change.live));
    } catch (const std::exception& e) {
      // erc-fault checks before it sends: this is a tool of another version or a forged sample.
      spdlog::error("live faults refused: {}", e.what());
      return;
    }
    revision_ = m.revision;
    change.revision = m.revision;
    change.change = m.change;
    change.message = m;
    for (const wire::LiveProcessCommand& c : m.processes) {
      if (c.command_id <= last_command_) continue;
      last_command_ = c.command_id;
      change.commands.push_back(c);
      if (c.target == self_ && c.incarnation == incarnation_) change.mine.push_back(c);
    }
  }
  on_change_(change);
}

}  // namespace erc::dds
