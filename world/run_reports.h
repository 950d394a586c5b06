// What the agents report to the world for the run's summary: the counts of their incoming links
// (erc/links) and the samples they refused (erc/rejected). Each agent incarnation's last report
// counts (a restarted agent counts from zero again); an agent sends a final one when it sees the
// run end, and the world waits a little for those. Not thread-safe: the world node keeps it under
// its mutex, as Fast DDS's threads hand it the reports.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "common/fault_model.h"
#include "common/run_record.h"
#include "common/sample_check.h"

namespace erc::world {

struct LinkReport {
  int receiver = 0;  // robot id
  std::uint64_t incarnation = 0;
  std::int64_t step = 0;  // the world's step the agent was at
  bool final = false;
  std::vector<std::pair<int, faults::LinkCounts>> links;  // by sender: robot id or faults::kWorld
};

struct RejectedReport {
  int receiver = 0;  // robot id
  std::uint64_t incarnation = 0;
  bool final = false;
  std::vector<checks::Rejections::Row> counts;
};

class RunReports {
 public:
  explicit RunReports(std::vector<int> robot_ids);

  // Each replaces the last report of its receiver's incarnation.
  void add(LinkReport report);
  void add(RejectedReport report);

  // Whether every robot not in `lost` (ids) has sent its final link report: the report of its
  // newest incarnation, the one of the latest step (hosts' wall clocks are not comparable).
  bool links_final(const std::vector<int>& lost) const;
  // Whether every report of refused samples is final, but those of the robots in `lost` (ids).
  bool rejections_final(const std::vector<int>& lost) const;

  // Every link's counts, summed over the reports and the world's own incoming links `world`
  // (keyed by (from, to)), by link.
  std::vector<LinkSummary> links(const std::map<std::pair<int, int>, faults::LinkCounts>& world) const;
  // What every participant refused: the world's own counts `world` and the reports' counts, by
  // (receiver, sender, reason).
  std::vector<RejectedSummary> rejected(const std::vector<checks::Rejections::Row>& world) const;

 private:
  std::vector<int> robot_ids_;
  std::map<std::pair<int, std::uint64_t>, LinkReport> links_;          // by (robot, incarnation)
  std::map<std::pair<int, std::uint64_t>, RejectedReport> rejections_;  // by (robot, incarnation)
};

}  // namespace erc::world
