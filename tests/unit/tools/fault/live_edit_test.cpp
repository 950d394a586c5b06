#include "tools/fault/live_edit.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc::fault_tool {
namespace {

TEST(LiveEdit, ParsesIdsAndEndpoints) {
  EXPECT_EQ(parse_ids("0,1,w"), (std::vector<int>{0, 1, faults::kWorld}));
  EXPECT_EQ(parse_ids("world"), std::vector<int>{faults::kWorld});
  EXPECT_EQ(parse_endpoints("*").kind, faults::EndpointSet::Kind::kAll);
  EXPECT_EQ(parse_endpoints("3").ids, std::vector<int>{3});
  EXPECT_THROW(parse_ids(""), std::invalid_argument);
  EXPECT_THROW(parse_ids("1,,2"), std::invalid_argument);
  EXPECT_THROW(parse_ids("1x"), std::invalid_argument);
  EXPECT_THROW(parse_ids("-2"), std::invalid_argument);
}

TEST(LiveEdit, APartitionOpensNowAndHealsLater) {
  LiveFaults live;
  const std::string text = add_partition(live, {{0, 1}, {2, 3, 4}}, 12.0, 0.0);
  EXPECT_EQ(text, "partition [0, 1] | [2, 3, 4] from 12.00 s until cleared");
  ASSERT_EQ(live.network.partitions.size(), 1u);
  EXPECT_TRUE(live.network.partitions[0].window.active(12.0));
  EXPECT_TRUE(std::isinf(live.network.partitions[0].window.until_s));
  ASSERT_EQ(active_lines(live, 13.0).size(), 1u);
  EXPECT_EQ(active_lines(live, 13.0)[0].until_s, -1.0);
  EXPECT_EQ(heal(live, 15.0), "heal 1 partition at 15.00 s");
  EXPECT_TRUE(live.network.partitions.empty());
  EXPECT_TRUE(active_lines(live, 15.0).empty());
}

TEST(LiveEdit, AFaultForAWhileEndsByItselfAndIsDroppedOnTheNextEdit) {
  LiveFaults live;
  faults::LinkRule rule;
  rule.loss = 0.3;
  rule.from = faults::EndpointSet::of({1});
  EXPECT_EQ(add_link_rule(live, rule, 5.0, 2.0), "link [1] -> * loss 0.3 from 5.00 s for 2.00 s");
  EXPECT_DOUBLE_EQ(live.network.links[0].window.until_s, 7.0);
  EXPECT_EQ(active_lines(live, 6.9).size(), 1u);
  EXPECT_TRUE(active_lines(live, 7.0).empty());
  add_partition(live, {{0}, {1}}, 8.0, 1.0);
  EXPECT_TRUE(live.network.links.empty());  // over by then
  EXPECT_EQ(clear(live, 8.5), "clear 1 live fault at 8.50 s");
  EXPECT_TRUE(live.network.empty());
}

TEST(LiveEdit, ProcessCommandsAreNumberedAndMeanOneIncarnation) {
  LiveFaults live;
  EXPECT_EQ(add_process_command(live, 2, 77, ProcessAction::kPause, 2.0), "pause of robot 2 for 2.00 s");
  EXPECT_EQ(add_process_command(live, faults::kWorld, 5, ProcessAction::kKill, 0.0), "kill of world");
  ASSERT_EQ(live.commands.size(), 2u);
  EXPECT_EQ(live.commands[0].command_id, 1u);
  EXPECT_EQ(live.commands[1].command_id, 2u);
  EXPECT_EQ(live.commands[0].incarnation, 77u);
}

TEST(LiveEdit, TheLiveFaultsGoOnTheWireInTheScenarioSyntax) {
  // What erc-fault sends is read back by the swarm with the scenario's checks.
  Scenario robots;
  for (int id : {0, 1, 2, 3, 4}) robots.robots.push_back(RobotSpec{id});
  LiveFaults live;
  add_partition(live, {{0, 1}, {2, 3, 4}}, 12.0, 10.0);
  faults::LinkRule rule;
  rule.loss = 0.2;
  rule.delay_ms = 100;
  rule.jitter_ms = 20;
  add_link_rule(live, rule, 12.0, 0.0);
  Scenario s = robots;
  s.faults.network = live.network;
  const FaultSpec back = read_faults_yaml(robots, faults_yaml(s), "wire");
  ASSERT_EQ(back.network.partitions.size(), 1u);
  EXPECT_EQ(back.network.partitions[0].groups, live.network.partitions[0].groups);
  EXPECT_DOUBLE_EQ(back.network.partitions[0].window.until_s, 22.0);
  ASSERT_EQ(back.network.links.size(), 1u);
  EXPECT_DOUBLE_EQ(back.network.links[0].delay_ms, 100);
  EXPECT_TRUE(std::isinf(back.network.links[0].window.until_s));
}

TEST(LiveEdit, ListReport) {
  LiveFaults live;
  live.revision = 3;
  EXPECT_EQ(list_report(live, 5.0), "live faults at t = 5.00 s (revision 3): none\n");
  add_partition(live, {{0, 1}, {2}}, 5.0, 0.0);
  faults::LinkRule rule;
  rule.loss = 0.5;
  add_link_rule(live, rule, 6.0, 2.5);
  EXPECT_EQ(list_report(live, 7.0),
            "live faults at t = 7.00 s (revision 3): 2\n"
            "  link * -> * loss 0.5, from 6.00 s to 8.50 s\n"
            "  partition [0, 1] | [2], from 5.00 s until cleared\n");
}

TEST(LiveEdit, HostChangesNameWhatTheHostHolds) {
  EXPECT_EQ(host_holds(true, {}), "the world");
  EXPECT_EQ(host_holds(true, {0, 1}), "the world, robots 0, 1");
  EXPECT_EQ(host_holds(false, {3}), "robots 3");
  EXPECT_EQ(host_holds(false, {}), "nothing of the swarm");
  EXPECT_EQ(cut_host_change("right", 1.0, "robots 3, 4"), "cut off host right (robots 3, 4)");
  EXPECT_EQ(cut_host_change("right", 0.25, "robots 3, 4"), "loss 0.25 on host right's links (robots 3, 4)");
  EXPECT_EQ(heal_host_change("right", "robots 3, 4"), "healed host right (robots 3, 4)");
}

}  // namespace
}  // namespace erc::fault_tool
