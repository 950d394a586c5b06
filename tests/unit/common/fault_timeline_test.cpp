#include "common/fault_timeline.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace erc {
namespace {

// A partition of robots 0 | 1 over [4, 9) and robot 2's agent paused at 3 s for 3 s, the world
// killed at 20 s.
FaultSpec spec() {
  FaultSpec f;
  faults::Partition p;
  p.groups = {{0}, {1}};
  p.window = {4.0, 9.0};
  f.network.partitions.push_back(p);
  f.processes = {ProcessFault{2, ProcessAction::kPause, 3.0, 3.0}, ProcessFault{faults::kWorld, ProcessAction::kKill, 20.0, 0.0}};
  return f;
}

std::vector<std::string> whats(const std::vector<faults::FaultEvent>& events) {
  std::vector<std::string> out;
  for (const faults::FaultEvent& e : events) out.push_back(std::to_string(static_cast<int>(e.t_s)) + " " + e.what);
  return out;
}

TEST(FaultTimeline, NetworkScheduleAndProcessEventsInTimeOrder) {
  EXPECT_EQ(whats(fault_timeline(spec())),
            (std::vector<std::string>{"3 robot 2's agent paused for 3 s", "4 partition 0 starts: [0] | [1]",
                                      "6 robot 2's agent resumed", "9 partition 0 heals", "20 the world killed"}));
}

// The lockstep swarm's agents carry out no process fault: only the network's schedule is left.
TEST(FaultTimeline, WithoutProcessFaultsOnlyTheNetworkSchedule) {
  FaultTimelineParts parts;
  parts.processes = false;
  EXPECT_EQ(whats(fault_timeline(spec(), parts)),
            (std::vector<std::string>{"4 partition 0 starts: [0] | [1]", "9 partition 0 heals"}));
}

// A process fault's event after the run's end never happened; the network's schedule is listed
// whole (the heal at 9 s of a run that ended at 6 s).
TEST(FaultTimeline, ProcessEventsAfterTheEndAreLeftOut) {
  FaultTimelineParts parts;
  parts.ended_s = 6.0;
  EXPECT_EQ(whats(fault_timeline(spec(), parts)),
            (std::vector<std::string>{"3 robot 2's agent paused for 3 s", "4 partition 0 starts: [0] | [1]",
                                      "6 robot 2's agent resumed", "9 partition 0 heals"}));
}

// Observed events go in time order too, after the scheduled ones of the same time.
TEST(FaultTimeline, ObservedEventsAfterScheduledOnesOfTheirTime) {
  FaultTimelineParts parts;
  parts.processes = false;
  parts.observed = {{9.0, "live: heal"}, {1.0, "live: cut 0"}};
  EXPECT_EQ(whats(fault_timeline(spec(), parts)),
            (std::vector<std::string>{"1 live: cut 0", "4 partition 0 starts: [0] | [1]", "9 partition 0 heals",
                                      "9 live: heal"}));
}

TEST(FaultTimeline, NoFaultsNoEvents) {
  EXPECT_TRUE(fault_timeline(FaultSpec{}).empty());
}

// A live change is on the timeline when erc-fault acted (the world's step it had seen), unless
// it carries no step or one the receiver has not reached.
TEST(FaultTimeline, ALiveChangeIsAtTheStepErcFaultHadSeen) {
  EXPECT_DOUBLE_EQ(live_change_time_s(40, 0.1, 4.5), 4.0);
  EXPECT_DOUBLE_EQ(live_change_time_s(-1, 0.1, 4.5), 4.5);
  EXPECT_DOUBLE_EQ(live_change_time_s(45, 0.1, 4.5), 4.5);
  EXPECT_DOUBLE_EQ(live_change_time_s(60, 0.1, 4.5), 4.5);
  EXPECT_DOUBLE_EQ(live_change_time_s(0, 0.1, 4.5), 0.0);
}

}  // namespace
}  // namespace erc
