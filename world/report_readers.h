// The agents' reports for the run's summary, as they come on Fast DDS's threads: the counts of
// their incoming links (erc/links) and the samples they refused (erc/rejected), kept in
// RunReports. A report must come from the robot it is about; what fails is refused and counted
// with the world's own refusals.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/dds/fault_transport.h"
#include "common/dds/rejected_reports.h"
#include "common/recording/run_recording.h"
#include "common/run_record.h"
#include "common/sample_check.h"
#include "common/scenario.h"
#include "common/wake_condition.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "world/run_reports.h"

namespace erc::world {

class ReportReaders {
 public:
  // `read_links`: whether the run counts its links (with network faults, or realtime, where
  // erc-fault may set them).
  ReportReaders(dds::Participant& participant, const Scenario& scenario, dds::RejectedReporter& rejected,
                bool read_links);

  // Every link's counts: the agents' reports and the world's own incoming links (`own`: its fault
  // transport's, or its links in simulated time). Waits up to 2 s for the final reports of the
  // robots not in `lost` (ids), which they send when they see the run end.
  std::vector<LinkSummary> links(const std::vector<int>& lost, const std::map<std::pair<int, int>, faults::LinkCounts>& own);
  // What every participant refused: the world's own counts and the agents' reports. An agent that
  // has refused anything sends a final report when it sees the run end; the world waits a second
  // for those of the robots not in `lost` (ids).
  std::vector<RejectedSummary> rejected(const std::vector<int>& lost);
  // From now on each report that passes goes into `recording` too, at `now_s()` (a realtime
  // world's simulated time); nullptr stops that (before the recording is finished).
  void record_into(recording::RunRecording* recording, std::function<double()> now_s = {});

 private:
  bool passes(int receiver, std::int64_t step, const checks::Sender& sender, const char* what);
  void on_links(const msg::LinkReport& wire, const checks::Sender& sender);
  void on_rejected(const msg::RejectedReport& wire, const checks::Sender& sender);
  template <class Write>
  void record(Write write);  // under mutex_

  dds::RejectedReporter& rejected_;
  checks::Envelope envelope_;
  std::mutex mutex_;
  WakeCondition changed_;
  RunReports reports_;  // under mutex_
  recording::RunRecording* recording_ = nullptr;  // under mutex_
  std::function<double()> now_s_;                  // under mutex_
  // Readers last: their callbacks use everything above.
  std::unique_ptr<dds::Reader<msg::LinkReport, msg::LinkReportPubSubType>> links_;
  dds::Reader<msg::RejectedReport, msg::RejectedReportPubSubType> rejected_reader_;
};

}  // namespace erc::world
