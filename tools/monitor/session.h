// When erc-monitor prints and records what it has seen, refresh by refresh, and when it leaves:
// the dashboard until q, or --exit-after-end S after the run's end; --once one snapshot a moment
// after the swarm is first seen; --json a line per interval until the run ends. Without a swarm,
// --once and --json give up after --timeout. Pure: the program asks at each refresh.
#pragma once

#include <optional>

namespace erc::monitor {

enum class Output { kDashboard, kOnce, kJson };

struct SessionParams {
  Output output = Output::kDashboard;
  double interval_s = 0.1;         // between refreshes (dashboard: at most 0.1) and JSON lines
  double timeout_s = 10.0;         // --once, --json: no swarm seen this long (since the start)
  double exit_after_end_s = -1.0;  // dashboard: < 0 stays until q
};

class Session {
 public:
  explicit Session(SessionParams params) : params_(params) {}

  struct Refresh {
    bool print_json = false;  // a snapshot line on stdout
    bool write_csv = false;   // its rows into --csv
    bool leave = false;
    bool no_swarm = false;    // leaving because no swarm was seen within the timeout (exit 1)
  };
  // The refresh at `now_s` (s since the start), the swarm seen (now) and its run ended or not.
  Refresh refresh(double now_s, bool seen, bool ended);
  double period_s() const;

 private:
  SessionParams params_;
  std::optional<double> first_seen_s_, ended_at_s_;
};

}  // namespace erc::monitor
