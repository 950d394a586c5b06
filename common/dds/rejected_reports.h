// A participant's refused samples (common/sample_check.h) at its DDS edge: who wrote a sample,
// the counts, the first refusal of each kind in the log, and erc/rejected reports for the world's
// summary and the monitors.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include "common/dds/dds_node.h"
#include "common/wire/wire.h"
#include "common/sample_check.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::dds {

// The sender of a received sample, from its writer's GUID prefix.
checks::Sender sender_of(const fdds::SampleInfo& info);

class RejectedReporter {
 public:
  // `receiver`: this participant's robot id, or faults::kWorld.
  RejectedReporter(Participant& participant, int receiver, std::uint64_t incarnation);

  // Counts a refused sample; the first of each sender and reason also goes to the log. Any thread.
  void refuse(const checks::Sender& sender, checks::Reason reason, const char* what);
  const checks::Rejections& counts() const { return counts_; }

  // Publishes the counts if they changed and the last report is half a second old.
  void maybe_report(std::int64_t step);
  // The last report, when anything was ever refused, acknowledged by the readers within 1 s; and
  // a line in the log.
  void final_report(std::int64_t step);

 private:
  void report(std::int64_t step, bool final);

  int receiver_;
  HeaderStamper stamper_;
  checks::Rejections counts_;
  std::mutex logged_mutex_;
  std::set<std::pair<std::string, checks::Reason>> logged_;
  std::chrono::steady_clock::time_point last_report_{};
  Writer<msg::RejectedReport, msg::RejectedReportPubSubType> writer_;
};

}  // namespace erc::dds
