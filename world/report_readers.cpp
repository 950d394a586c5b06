#include "world/report_readers.h"

#include <chrono>
#include <map>
#include <optional>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/wire/wire.h"

namespace erc::world {

ReportReaders::ReportReaders(dds::Participant& participant, const Scenario& scenario, dds::RejectedReporter& rejected,
                             bool read_links)
    : rejected_(rejected),
      envelope_(checks::Envelope::of(scenario)),
      reports_(scenario.robot_ids()),
      links_(read_links ? std::make_unique<dds::Reader<msg::LinkReport, msg::LinkReportPubSubType>>(
                              participant, wire::kLinksTopic, "lockstep_reader",
                              [this](const msg::LinkReport& m, const dds::fdds::SampleInfo& i) { on_links(m, dds::sender_of(i)); })
                        : nullptr),
      rejected_reader_(participant, wire::kRejectedTopic, "lockstep_reader",
                       [this](const msg::RejectedReport& m, const dds::fdds::SampleInfo& i) { on_rejected(m, dds::sender_of(i)); }) {}

// An agent's report comes from the robot it is about; what fails is counted, and false is
// returned.
bool ReportReaders::passes(int receiver, std::int64_t step, const checks::Sender& sender, const char* what) {
  std::optional<checks::Reason> refused =
      envelope_.has_robot(receiver) ? checks::check_status(envelope_, step) : checks::Reason::kUnknownRobot;
  if (!refused && !sender.is_robot(receiver)) refused = checks::Reason::kWrongSender;
  if (refused) rejected_.refuse(sender, *refused, what);
  return !refused;
}

void ReportReaders::on_links(const msg::LinkReport& wire, const checks::Sender& sender) {
  const wire::LinkReportMessage r = wire::from_wire(wire);
  if (!passes(r.receiver, r.header.step, sender, "link report")) return;
  LinkReport report{r.receiver, r.header.incarnation, r.header.step, r.final, {}};
  for (const wire::LinkEntry& e : r.entries) report.links.emplace_back(e.from, e.counts);
  std::lock_guard<std::mutex> lock(mutex_);
  reports_.add(std::move(report));
  changed_.notify();
  record([&] { recording_->link_report(r, now_s_()); });
}

void ReportReaders::on_rejected(const msg::RejectedReport& wire, const checks::Sender& sender) {
  const wire::RejectedReportMessage r = wire::from_wire(wire);
  if (r.receiver == faults::kWorld && sender.is_world()) return;  // its own, on the same topic
  if (!passes(r.receiver, r.header.step, sender, "report of refused samples")) return;
  RejectedReport report{r.receiver, r.header.incarnation, r.final, {}};
  for (const wire::RejectedCountEntry& e : r.entries) report.counts.push_back({e.sender, e.reason, e.count});
  std::lock_guard<std::mutex> lock(mutex_);
  reports_.add(std::move(report));
  changed_.notify();
  record([&] { recording_->rejected_report(r, now_s_()); });
}

void ReportReaders::record_into(recording::RunRecording* recording, std::function<double()> now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = recording;
  now_s_ = std::move(now_s);
}

// Under mutex_, on Fast DDS's thread: a recording that failed is the run loop's to report (its
// next write throws too).
template <class Write>
void ReportReaders::record(Write write) {
  if (!recording_) return;
  try {
    write();
  } catch (const RecordError&) {
  }
}

std::vector<LinkSummary> ReportReaders::links(const std::vector<int>& lost,
                                              const std::map<std::pair<int, int>, faults::LinkCounts>& own) {
  const RunReports reports = [&] {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::seconds(2), [&] { return reports_.links_final(lost); })) {
      spdlog::warn("not every agent's final link report came within 2 s: the summary's link counts are short");
    }
    return reports_;
  }();
  return reports.links(own);
}

std::vector<RejectedSummary> ReportReaders::rejected(const std::vector<int>& lost) {
  const std::vector<checks::Rejections::Row> own = rejected_.counts().rows();
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_for(lock, std::chrono::seconds(1), [&] { return reports_.rejections_final(lost); })) {
    spdlog::warn("not every agent's final report of refused samples came within 1 s: the summary's counts are short");
  }
  return reports_.rejected(own);
}

}  // namespace erc::world
