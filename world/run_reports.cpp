#include "world/run_reports.h"

#include <algorithm>
#include <string>
#include <tuple>

namespace erc::world {
namespace {

bool among(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

RunReports::RunReports(std::vector<int> robot_ids) : robot_ids_(std::move(robot_ids)) {}

void RunReports::add(LinkReport report) {
  const std::pair<int, std::uint64_t> key{report.receiver, report.incarnation};
  links_[key] = std::move(report);
}

void RunReports::add(RejectedReport report) {
  const std::pair<int, std::uint64_t> key{report.receiver, report.incarnation};
  rejections_[key] = std::move(report);
}

bool RunReports::links_final(const std::vector<int>& lost) const {
  for (int id : robot_ids_) {
    if (among(lost, id)) continue;
    const LinkReport* newest = nullptr;
    for (const auto& [key, report] : links_) {
      if (key.first == id && (!newest || report.step > newest->step)) newest = &report;
    }
    if (!newest || !newest->final) return false;
  }
  return true;
}

bool RunReports::rejections_final(const std::vector<int>& lost) const {
  for (const auto& [key, report] : rejections_) {
    if (!report.final && !among(lost, key.first)) return false;
  }
  return true;
}

std::vector<LinkSummary> RunReports::links(const std::map<std::pair<int, int>, faults::LinkCounts>& world) const {
  std::map<std::pair<int, int>, faults::LinkCounts> sum;
  for (const auto& [key, report] : links_) {
    for (const auto& [from, counts] : report.links) sum[{from, report.receiver}] += counts;
  }
  for (const auto& [link, counts] : world) sum[link] += counts;
  return link_summaries(sum);
}

std::vector<RejectedSummary> RunReports::rejected(const std::vector<checks::Rejections::Row>& world) const {
  std::map<std::tuple<int, std::string, checks::Reason>, std::uint64_t> sum;
  for (const checks::Rejections::Row& row : world) sum[{faults::kWorld, row.sender, row.reason}] += row.count;
  for (const auto& [key, report] : rejections_) {
    for (const checks::Rejections::Row& row : report.counts) sum[{report.receiver, row.sender, row.reason}] += row.count;
  }
  std::vector<RejectedSummary> out;
  for (const auto& [key, count] : sum) {
    out.push_back({std::get<0>(key), std::get<1>(key), checks::reason_name(std::get<2>(key)), count});
  }
  return out;
}

}  // namespace erc::world
