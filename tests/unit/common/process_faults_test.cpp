#include "common/process_faults.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc {
namespace {

ProcessFault fault(int target, ProcessAction action, double at_s, double for_s = 0.0) {
  return ProcessFault{target, action, at_s, for_s};
}

TEST(ProcessFaults, KillLeavesTheAgentDeadFromItsTime) {
  const std::vector<ProcessFault> f = {fault(2, ProcessAction::kKill, 5.0)};
  EXPECT_EQ(agent_status(f, 2, 4.99).condition, AgentCondition::kRunning);
  EXPECT_EQ(agent_status(f, 2, 5.0).condition, AgentCondition::kDead);
  EXPECT_EQ(agent_status(f, 2, 100.0).condition, AgentCondition::kDead);
  EXPECT_EQ(agent_status(f, 1, 100.0).condition, AgentCondition::kRunning);  // another robot
}

TEST(ProcessFaults, PauseStopsForItsDurationThenResumesTheSameAgent) {
  const std::vector<ProcessFault> f = {fault(0, ProcessAction::kPause, 3.0, 2.0)};
  EXPECT_EQ(agent_status(f, 0, 3.0).condition, AgentCondition::kPaused);
  EXPECT_EQ(agent_status(f, 0, 4.99).condition, AgentCondition::kPaused);
  const AgentStatus after = agent_status(f, 0, 5.0);
  EXPECT_EQ(after.condition, AgentCondition::kRunning);
  EXPECT_EQ(after.restarts, 0);
}

TEST(ProcessFaults, RestartIsDeadForItsDurationThenANewAgent) {
  const std::vector<ProcessFault> f = {fault(1, ProcessAction::kRestart, 10.0, 3.0),
                                       fault(1, ProcessAction::kRestart, 20.0, 1.0)};
  EXPECT_EQ(agent_status(f, 1, 12.9).condition, AgentCondition::kDead);
  EXPECT_EQ(agent_status(f, 1, 13.0).restarts, 1);
  EXPECT_EQ(agent_status(f, 1, 13.0).condition, AgentCondition::kRunning);
  EXPECT_EQ(agent_status(f, 1, 20.5).condition, AgentCondition::kDead);
  EXPECT_EQ(agent_status(f, 1, 21.0).restarts, 2);
  // A pause does not wake a killed agent; a restart does.
  const std::vector<ProcessFault> g = {fault(1, ProcessAction::kKill, 1.0), fault(1, ProcessAction::kPause, 2.0, 1.0),
                                       fault(1, ProcessAction::kRestart, 5.0, 1.0)};
  EXPECT_EQ(agent_status(g, 1, 3.5).condition, AgentCondition::kDead);
  EXPECT_EQ(agent_status(g, 1, 6.0).condition, AgentCondition::kRunning);
}

TEST(ProcessFaults, WorldKillTimeAndEventsInTimeOrder) {
  const std::vector<ProcessFault> f = {fault(faults::kWorld, ProcessAction::kKill, 30.0),
                                       fault(3, ProcessAction::kRestart, 12.0, 3.0), fault(0, ProcessAction::kPause, 2.0, 2.0)};
  EXPECT_EQ(world_kill_time_s(f), 30.0);
  EXPECT_TRUE(std::isinf(world_kill_time_s({})));
  const std::vector<faults::FaultEvent> e = process_fault_events(f);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].what, "robot 0's agent paused for 2 s");
  EXPECT_EQ(e[1].t_s, 4.0);
  EXPECT_EQ(e[1].what, "robot 0's agent resumed");
  EXPECT_EQ(e[2].what, "robot 3's agent killed, restarts in 3 s");
  EXPECT_EQ(e[3].what, "robot 3's agent restarted");
  EXPECT_EQ(e[4].what, "the world killed");
}

TEST(FaultsDue, FireOnlyWhenTheirTimeIsCrossed) {
  const std::vector<ProcessFault> faults = {{2, ProcessAction::kPause, 12.0, 2.0},
                                            {3, ProcessAction::kKill, 12.0, 0.0},
                                            {2, ProcessAction::kRestart, 20.0, 3.0}};
  EXPECT_TRUE(faults_due(faults, 2, 11.90, 11.95).empty());
  ASSERT_EQ(faults_due(faults, 2, 11.95, 12.00).size(), 1u);  // at_s itself is reached
  EXPECT_EQ(faults_due(faults, 2, 11.95, 12.00)[0].action, ProcessAction::kPause);
  EXPECT_TRUE(faults_due(faults, 2, 12.00, 12.05).empty());    // once
  EXPECT_EQ(faults_due(faults, 2, 0.0, 30.0).size(), 2u);      // a jump crosses both
  EXPECT_TRUE(faults_due(faults, 4, 0.0, 30.0).empty());
  // A restarted process starts after the restart's time: its first interval begins there.
  EXPECT_TRUE(faults_due(faults, 2, 23.0, 23.05).empty());
}

}  // namespace
}  // namespace erc
