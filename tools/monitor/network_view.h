// What erc-monitor shows of network faults: the faults open at a simulated time (the scenario's
// schedule and erc-fault's live lines) as short text, and per directed link what the newest
// link reports say. Pure: no middleware types; the DDS edge and the replay feed it values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/fault_model.h"

namespace erc::monitor {

// One fault with the window it is open in, as the header names it ("loss 0.2 * -> *").
struct FaultWindow {
  std::string what;
  faults::TimeWindow window;
};

// The scenario's link rules and partitions, one window each, in the scenario's order.
std::vector<FaultWindow> fault_windows(const faults::NetworkFaults& network);
// Short forms for a narrow header: "loss 0.2 delay 100+-20ms [0,1] -> robots", "partition [0,1]|[2,W]".
std::string short_text(const faults::LinkRule& rule);
std::string short_text(const faults::Partition& partition);

// A live fault line of erc/fault_control: open in [at_s, until_s), until_s < 0 meaning until
// cleared.
struct LiveFault {
  std::string what;
  double at_s = 0.0;
  double until_s = -1.0;
};
bool open_at(const LiveFault& fault, double t_s);

// The faults open at t_s: scheduled ones first (in their order), then live ones.
std::vector<std::string> faults_open_at(const std::vector<FaultWindow>& scheduled,
                                        const std::vector<LiveFault>& live, double t_s);
// `items` joined by " | ", cut to `width` characters (ending in "...") when longer.
std::string join_to_width(const std::vector<std::string>& items, std::size_t width);

// One incoming link in a receiver's report (erc/links).
struct LinkSample {
  int from = 0;  // robot id or faults::kWorld
  faults::LinkCounts counts;
  double age_s = -1.0;  // of the newest state from `from`, simulated s; < 0: none
};

// One link as the monitor shows it: cumulative counts, the loss over the last report interval
// and whether the link was cut then.
struct LinkView {
  int from = 0, to = 0;
  std::uint64_t sent = 0, delivered = 0, dropped = 0, overtaken = 0;
  double loss_recent = 0.0;  // delta dropped / delta sent; NaN when nothing was sent
  double age_s = -1.0;
  bool cut = false;          // partitioned in the interval and nothing delivered
};

// `newest` on the link into `to`, measured against the same link's counts in the receiver's
// previous report (`previous` null: none, the counts since the start count). Counts below the
// previous ones (a restarted reporter) count from zero too.
LinkView link_view(int to, const LinkSample& newest, const faults::LinkCounts* previous);

}  // namespace erc::monitor
