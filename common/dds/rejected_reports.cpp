#include "common/dds/rejected_reports.h"

#include <spdlog/spdlog.h>

namespace erc::dds {

checks::Sender sender_of(const fdds::SampleInfo& info) {
  return checks::Sender::of(info.sample_identity.writer_guid().guidPrefix.value);
}

RejectedReporter::RejectedReporter(Participant& participant, int receiver, std::uint64_t incarnation)
    : receiver_(receiver), stamper_(incarnation), writer_(participant, wire::kRejectedTopic, "control_writer") {}

void RejectedReporter::refuse(const checks::Sender& sender, checks::Reason reason, const char* what) {
  counts_.count(sender, reason);
  std::lock_guard<std::mutex> lock(logged_mutex_);
  if (logged_.insert({sender.label(), reason}).second) {
    spdlog::warn("refused a {} from {}: {} (further ones are counted, not logged)", what, sender.label(),
                 checks::reason_name(reason));
  }
}

void RejectedReporter::maybe_report(std::int64_t step) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ < std::chrono::milliseconds(500)) return;
  if (!counts_.changed_since_last_look()) return;
  last_report_ = now;
  report(step, false);
}

void RejectedReporter::final_report(std::int64_t step) {
  if (counts_.total() == 0) return;
  spdlog::warn("{}", counts_.describe());
  report(step, true);
  if (!writer_.wait_for_acknowledgments(1.0)) spdlog::warn("no reader acknowledged the final report of refused samples");
}

void RejectedReporter::report(std::int64_t step, bool final) {
  wire::RejectedReportMessage r;
  r.receiver = receiver_;
  r.header = stamper_.next(step);
  r.final = final;
  for (const checks::Rejections::Row& row : counts_.rows()) r.entries.push_back({row.sender, row.reason, row.count});
  msg::RejectedReport m = wire::to_wire(r);
  writer_.write(m);
}

}  // namespace erc::dds
