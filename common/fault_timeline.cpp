#include "common/fault_timeline.h"

#include <algorithm>

#include "common/process_faults.h"

namespace erc {

std::vector<faults::FaultEvent> fault_timeline(const FaultSpec& faults, const FaultTimelineParts& parts) {
  std::vector<faults::FaultEvent> out;
  if (!faults.network.empty()) out = faults::FaultModel(faults.network).schedule();
  if (parts.processes) {
    for (const faults::FaultEvent& e : process_fault_events(faults.processes)) {
      if (e.t_s <= parts.ended_s) out.push_back(e);
    }
  }
  out.insert(out.end(), parts.observed.begin(), parts.observed.end());
  std::stable_sort(out.begin(), out.end(), [](const faults::FaultEvent& a, const faults::FaultEvent& b) { return a.t_s < b.t_s; });
  return out;
}

double live_change_time_s(std::int64_t stamped_step, double step_s, double now_s) {
  const double stamped_s = static_cast<double>(stamped_step) * step_s;
  return stamped_step >= 0 && stamped_s < now_s ? stamped_s : now_s;
}

}  // namespace erc
