// The rules of erc-launch's checks: the port slots of a swarm on one host, and an agent
// program's controllers.
#include "tools/launch/launch_checks.h"

#include <gtest/gtest.h>

#include "common/participant_ids.h"

namespace erc::launch {
namespace {

TEST(LaunchChecks, PortSlotsTheWorldsTheRobotsAndTheServers) {
  const Scenario s = load_scenario(ERC_SCENARIO_DIR "/paper-pentagon.yaml");
  const std::vector<PortSlot> plain = swarm_port_slots(s, 0);
  ASSERT_EQ(plain.size(), 6u);
  EXPECT_EQ(plain[0], (PortSlot{0, "the world"}));
  EXPECT_EQ(plain[3], (PortSlot{3, "robot 2"}));
  const std::vector<PortSlot> served = swarm_port_slots(s, 2);
  ASSERT_EQ(served.size(), 8u);
  EXPECT_EQ(served[6], (PortSlot{ids::server_slot(0), "discovery server 0"}));
  EXPECT_EQ(served[7], (PortSlot{ids::server_slot(1), "discovery server 1"}));
}

TEST(LaunchChecks, ListedControllers) {
  EXPECT_EQ(listed_controllers("erc\napf\n\niapf"), (std::vector<std::string>{"erc", "apf", "iapf"}));
  EXPECT_TRUE(listed_controllers("").empty());
  EXPECT_TRUE(listed_controllers("\n\n").empty());
}

TEST(LaunchChecks, ControllerRefusal) {
  EXPECT_EQ(controller_refusal("/b/agent", {"apf", "erc"}, "erc"), "");
  EXPECT_EQ(controller_refusal("/b/agent", {"apf", "iapf"}, "erc"),
            "--agent-bin /b/agent: expected a program that runs controller erc, found one that lists apf, iapf");
  EXPECT_EQ(controller_refusal("/b/agent", {}, "erc"),
            "--agent-bin /b/agent: expected a program that runs controller erc, found one that lists none");
}

}  // namespace
}  // namespace erc::launch
