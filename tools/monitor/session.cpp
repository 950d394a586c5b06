#include "tools/monitor/session.h"

#include <algorithm>

namespace erc::monitor {

Session::Refresh Session::refresh(double now_s, bool seen, bool ended) {
  if (seen && !first_seen_s_) first_seen_s_ = now_s;
  if (ended && !ended_at_s_) ended_at_s_ = now_s;
  Refresh r;
  switch (params_.output) {
    case Output::kDashboard:
      if (ended_at_s_ && params_.exit_after_end_s >= 0 && now_s - *ended_at_s_ >= params_.exit_after_end_s) {
        r.leave = true;
      } else {
        r.write_csv = seen;
      }
      return r;
    case Output::kOnce:
      // Let a first round of states come in after the first sample.
      if (first_seen_s_ && now_s - *first_seen_s_ >= std::min(1.0, params_.interval_s)) {
        r.print_json = r.write_csv = r.leave = true;
        return r;
      }
      break;
    case Output::kJson:
      if (seen) {
        r.print_json = r.write_csv = true;
        r.leave = ended;
        return r;
      }
      break;
  }
  if (!seen && now_s > params_.timeout_s) r.leave = r.no_swarm = true;
  return r;
}

double Session::period_s() const {
  return params_.output == Output::kDashboard ? std::min(params_.interval_s, 0.1) : params_.interval_s;
}

}  // namespace erc::monitor
