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
#include <string_view>
#include <utility>
#include <vector>

namespace erc::faults {

// The world's end of a link. Robots are named by their scenario ids (>= 0).
constexpr int kWorld = -1;

// "robot 3", "world".
std::string endpoint_name(int endpoint);

// The endpoints a rule applies to: all of them ("*": the robots and the world), every robot
// ("robots": not the world), or the listed ones.
struct EndpointSet {
  enum class Kind { kAll, kRobots, kList };
  Kind kind = Kind::kAll;
  std::vector<int> ids;  // kList: robot ids and/or kWorld

  bool contains(int endpoint) const;
  static EndpointSet any() { return {}; }
  static EndpointSet robots() { return {Kind::kRobots, {}}; }
  static EndpointSet of(std::vector<int> ids) { return {Kind::kList, std::move(ids)}; }
};

// "*", "robots" or "[0, world]", as describe() writes a rule's ends.
std::string endpoints_text(const EndpointSet& set);

// Whether a rule from -> to matches at least one link of a swarm of robots `robot_ids` and the
// world: a sender and a receiver that is another endpoint ({from: 3, to: 3} matches none).
bool names_a_link(const EndpointSet& from, const EndpointSet& to, const std::vector<int>& robot_ids);

// [at_s, until_s) in the run's simulated time; until_s infinite: to the end of the run.
struct TimeWindow {
  double at_s = 0.0;
  double until_s = std::numeric_limits<double>::infinity();

  bool active(double t_s) const { return t_s >= at_s && t_s < until_s; }
};

// What one rule does to every message on the links it names while its window is open.
// Rules that match the same link apply one after the other: their losses are independent draws,
// their delays add up, any one of them may duplicate, and the smallest bandwidth limits.
// Each number's name, unit, bounds and meaning are stated once, in link_fields().
struct LinkRule {
  EndpointSet from;
  EndpointSet to;
  double loss = 0.0;
  // 1: every message is lost independently (the bursts of independent losses then average
  // 1 / (1 - loss)). Above 1: a two-state Gilbert-Elliott chain that loses every message in its
  // bad state, leaves it after each message with probability 1 / burst_len and enters it with
  // the probability that keeps the long-run loss at `loss`; that needs burst_len >= 1 / (1 - loss).
  double burst_len = 1.0;
  double delay_ms = 0.0;
  double jitter_ms = 0.0;  // the delay is drawn in delay_ms +- jitter_ms, at least 0
  double duplicate = 0.0;
  // Messages leave one after the other at this rate; one that would wait more than kMaxQueueS
  // is dropped (a full radio queue).
  double bandwidth_kbps = 0.0;
  TimeWindow window;
};

// One number of a link rule, described once: the scenario's faults.network items and erc-fault
// link's options (--KEY, dashes for underscores) read it, validate() and the scenario reader
// check it, and the YAML and the texts of describe() and the monitor write it.
struct LinkField {
  std::string_view key;  // "delay_ms"
  double LinkRule::*member;
  double low, high;  // the values it may take, [low, high]
  std::string_view bounds_note;  // the bounds as the key table says them when [low, high] is not all
  std::string_view unit;         // "ms", "kbps", "" for none
  // In texts: the word before the value ("delay"), and the monitor's shorter one ("dup"). A
  // field without words goes with the one before it, as "+- value" (the jitter of the delay).
  std::string_view word, brief_word;
  std::string_view doc;  // one line
};
// In the order the YAML and the texts give them.
const std::vector<LinkField>& link_fields();

// "" when the rule's burst_len can be had with its loss, else what it needs ("1 or at least
// 1 / (1 - loss) = 2"): below 1 / (1 - loss) the bad state alone loses more than `loss` in the
// long run.
std::string burst_len_needs(const LinkRule& rule);

// What a rule does, one phrase per field that differs from its default (the value at which it
// does nothing), in link_fields() order: "loss 0.2", "delay 100 +- 20 ms". `brief`: the
// monitor's words, numbers to 3 digits and units without a space ("delay 100+-20ms", "dup 0.05").
std::vector<std::string> link_effects(const LinkRule& rule, bool brief);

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

// "* -> [1, 2] loss 0.2 delay 100 +- 20 ms", "[0, 1] | [2, 3, 4]": what a rule or partition does
// ("* -> * no effect" for a rule that sets nothing).
std::string describe(const LinkRule& rule);
std::string describe(const Partition& partition);

// The faults while `live` ones (set on a running swarm) apply on top of the `planned` ones: both
// rule lists and both partition lists, with the planned seed.
NetworkFaults with_live(const NetworkFaults& planned, const NetworkFaults& live);

// Throws std::invalid_argument naming the first bad field (e.g. "links[1].loss: expected a
// number in [0, 1], found 1.5"). The scenario loader reports the same with file and line.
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
  // The copy that arrives first: the one with the smaller delay (equal: copy 0). It decides
  // whether the message is delivered or overtaken; the other is a copy.
  int first_copy() const { return copies == 2 && delay_s[1] < delay_s[0] ? 1 : 0; }
};

// Per directed link, since the model was made. Each message counts once: sent = delivered +
// dropped + overtaken. A duplicated message's copy that arrives after the first is a copy, not
// a new message: it is counted nowhere but in `duplicated` (the receiver drops it, as it is not
// newer than what it has). Which of the two copies arrives first decides the message's fate.
struct LinkCounts {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;    // messages that reached the receiver
  std::uint64_t dropped = 0;      // lost, cut or queued out by the faults
  std::uint64_t delayed = 0;      // of delivered: later than sent (delay or queueing > 0)
  std::uint64_t duplicated = 0;   // of delivered: arrived twice
  std::uint64_t partitioned = 0;  // of dropped: cut by a partition
  // Arrived after a newer message of the same sender (writer) had arrived, and dropped for it:
  // the receiver keeps only what is newer than what it has (the jitter of the delays reorders).
  std::uint64_t overtaken = 0;

  LinkCounts& operator+=(const LinkCounts& o) {
    sent += o.sent;
    delivered += o.delivered;
    dropped += o.dropped;
    delayed += o.delayed;
    duplicated += o.duplicated;
    partitioned += o.partitioned;
    overtaken += o.overtaken;
    return *this;
  }
  // One more message, whose fate was `fate`.
  void count(const Fate& fate);
  // A message counted as delivered with `fate` turned out overtaken when it arrived.
  void overtake(const Fate& fate);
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
  // The same decision, counted nowhere: for a caller that counts only some of what it sends.
  Fate decide(int from, int to, double t_s, std::size_t bytes);

  // The message on from -> to whose fate send() gave as `fate` arrived overtaken (its receiver
  // had a newer one of the same sender): it moves from delivered to overtaken. Draws nothing.
  void overtake(int from, int to, const Fate& fate);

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
