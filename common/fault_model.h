// The network fault model: what each directed link of a swarm does to a message, in time.
// Pure values and arithmetic: no middleware, no clock of its own. The caller says when a message
// is sent on which link and how large it is; the model says whether it arrives, after how long,
// and how many times. The fault transport applies it to real datagrams, lockstep agents and the
// in-process runner apply it in simulated time, so that one seed gives one outcome everywhere.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace erc::faults {

// The world's end of a link. Robots are named by their scenario ids (>= 0).
constexpr int kWorld = -1;

// "robot 3", "world".
std::string endpoint_name(int endpoint);

// The endpoints a rule applies to: all of them ("*"), or the listed ones.
struct EndpointSet {
  bool all = true;
  std::vector<int> ids;  // when !all: robot ids and/or kWorld

  bool contains(int endpoint) const;
  static EndpointSet any() { return {}; }
  static EndpointSet of(std::vector<int> ids) { return {false, std::move(ids)}; }
};

// [at_s, until_s) in the run's simulated time; until_s infinite: to the end of the run.
struct TimeWindow {
  double at_s = 0.0;
  double until_s = std::numeric_limits<double>::infinity();

  bool active(double t_s) const { return t_s >= at_s && t_s < until_s; }
};

// What one rule does to every message on the links it names while its window is open.
// Rules that match the same link apply one after the other: their losses are independent draws,
// their delays add up, any one of them may duplicate, and the smallest bandwidth limits.
struct LinkRule {
  EndpointSet from;
  EndpointSet to;
  double loss = 0.0;       // long-run fraction of messages lost, [0, 1]
  // Mean number of messages lost in a row. 1: every message is lost independently (the bursts
  // of independent losses then average 1 / (1 - loss)). Above 1: a two-state Gilbert-Elliott
  // chain that loses every message in its bad state, leaves it after each message with
  // probability 1 / burst_len and enters it with the probability that keeps the long-run loss
  // at `loss`; that needs burst_len >= 1 / (1 - loss).
  double burst_len = 1.0;
  double delay_ms = 0.0;   // added to every message that arrives
  double jitter_ms = 0.0;  // the delay is drawn uniformly in delay_ms +- jitter_ms (at least 0),
                           // so messages on one link may overtake each other
  double duplicate = 0.0;  // probability that a message that arrives arrives twice
  // Link capacity: messages leave one after the other at this rate and queue behind each other;
  // one that would wait more than kMaxQueueS is dropped (a full radio queue). 0: unlimited.
  double bandwidth_kbps = 0.0;
  TimeWindow window;
};

// While open, no message passes between endpoints of different groups. An endpoint that is in
// no group keeps all its links.
struct Partition {
  std::vector<std::vector<int>> groups;
  TimeWindow window;

  // The group index of `endpoint`, or -1.
  int group_of(int endpoint) const;
  bool separates(int from, int to) const;
};

struct NetworkFaults {
  std::uint64_t seed = 1;
  std::vector<LinkRule> links;
  std::vector<Partition> partitions;

  bool empty() const { return links.empty() && partitions.empty(); }
};

// "* -> [1, 2] loss 0.2 delay 100 +- 20 ms", "[0, 1] | [2, 3, 4]": what a rule or partition does.
std::string describe(const LinkRule& rule);
std::string describe(const Partition& partition);

// The faults while `live` ones (set on a running swarm) apply on top of the `planned` ones: both
// rule lists and both partition lists, with the planned seed.
NetworkFaults with_live(const NetworkFaults& planned, const NetworkFaults& live);

// Throws std::invalid_argument naming the first bad field (e.g. "links[1].loss: expected a
// probability in [0, 1], found 1.5"). The scenario loader reports the same with file and line.
void validate(const NetworkFaults& faults);

// A message waits at most this long for a bandwidth-limited link before it is dropped.
constexpr double kMaxQueueS = 1.0;

enum class DropCause { kNone, kLoss, kPartition, kQueue };
const char* to_string(DropCause cause);

// What becomes of one message.
struct Fate {
  DropCause dropped = DropCause::kNone;
  int copies = 1;  // 0 when dropped, 2 when duplicated
  // Time from sending to each copy's arrival; only the first `copies` are meaningful.
  std::array<double, 2> delay_s{0.0, 0.0};

  bool arrives() const { return copies > 0; }
};

// Per directed link, since the model was made.
struct LinkCounts {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;   // messages that arrive at least once
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;     // delivered later than sent (delay or queueing > 0)
  std::uint64_t duplicated = 0;  // delivered twice
  std::uint64_t partitioned = 0;  // of dropped: cut by a partition

  LinkCounts& operator+=(const LinkCounts& o) {
    sent += o.sent;
    delivered += o.delivered;
    dropped += o.dropped;
    delayed += o.delayed;
    duplicated += o.duplicated;
    partitioned += o.partitioned;
    return *this;
  }
};

// A change of the fault schedule: a rule or a partition that opens or closes.
struct FaultEvent {
  double t_s = 0.0;
  std::string what;  // e.g. "partition 0 starts: [0, 1] | [2, 3, 4]"
};

class FaultModel {
 public:
  // Validates (std::invalid_argument).
  explicit FaultModel(NetworkFaults faults);

  // Decides the fate of one message of `bytes` bytes sent at `t_s` on the link from -> to, and
  // counts it. Deterministic: the same sequence of calls per link gives the same fates, whatever
  // happens on other links (each link draws from its own stream of the seed).
  Fate send(int from, int to, double t_s, std::size_t bytes);

  // True when a partition cuts from -> to at t_s (no randomness, nothing counted).
  bool cut(int from, int to, double t_s) const;

  // Every opening and closing of a rule or partition, in time order (stable for equal times).
  std::vector<FaultEvent> schedule() const;

  const std::map<std::pair<int, int>, LinkCounts>& counts() const { return counts_; }
  const NetworkFaults& faults() const { return faults_; }

 private:
  struct LinkState {
    std::uint64_t rng = 0;
    std::vector<bool> in_burst;  // per rule: the Gilbert-Elliott chain is in its bad state
    double busy_until_s = -std::numeric_limits<double>::infinity();  // bandwidth queue
  };
  LinkState& state_of(int from, int to);
  double uniform01(LinkState& link);
  bool lose(const LinkRule& rule, bool& in_burst, LinkState& link);

  NetworkFaults faults_;
  std::map<std::pair<int, int>, LinkState> links_;
  std::map<std::pair<int, int>, LinkCounts> counts_;
};

}  // namespace erc::faults
