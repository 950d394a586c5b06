// faults.hosts as the launcher's plan: steps in time order, the acting host, and the refusals.
#include "tools/launch/host_faults.h"

#include <gtest/gtest.h>

#include <limits>

namespace erc::launch {
namespace {

const char* kHosts = R"(hosts:
  - {name: base, address: 10.0.0.1, run: {netns: erc-base}}
  - {name: left, address: 10.0.0.2, run: {netns: erc-left}}
  - {name: right, address: 10.0.0.3, run: {netns: erc-right}}
  - {name: robot9, address: 10.0.0.4, run: {ssh: robot@10.0.0.4}}
world: base
robots: {spread: [left, right]}
)";

HostFault fault(const std::string& host, double at_s, double until_s = std::numeric_limits<double>::infinity(),
                double loss = 1.0) {
  HostFault f;
  f.host = host;
  f.loss = loss;
  f.window.at_s = at_s;
  f.window.until_s = until_s;
  return f;
}

std::string refusal(const std::vector<HostFault>& faults) {
  try {
    plan_host_faults(read_hosts(kHosts, "h.yaml"), faults);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(HostFaults, StepsInTimeOrderFromAHostNoneCuts) {
  const HostsFile hosts = read_hosts(kHosts, "h.yaml");
  const HostFaultPlan plan = plan_host_faults(hosts, {fault("right", 4, 16), fault("base", 8, 10, 0.25)});
  ASSERT_EQ(plan.steps.size(), 4u);
  EXPECT_EQ(plan.steps[0].t_s, 4);
  EXPECT_TRUE(plan.steps[0].cut);
  EXPECT_EQ(plan.steps[0].host, 2);
  EXPECT_EQ(plan.steps[1].t_s, 8);
  EXPECT_EQ(plan.steps[1].fault, 1u);
  EXPECT_EQ(plan.steps[2].t_s, 10);
  EXPECT_FALSE(plan.steps[2].cut);
  EXPECT_EQ(plan.steps[3].t_s, 16);
  EXPECT_FALSE(plan.steps[3].cut);
  EXPECT_EQ(plan.acting_host, 1);  // left: the first host neither cuts
  EXPECT_EQ(host_fault_command(hosts, plan.steps[1]), (std::vector<std::string>{"cut-host", "base", "--loss", "0.25"}));
  EXPECT_EQ(host_fault_command(hosts, plan.steps[2]), (std::vector<std::string>{"heal-host", "base"}));
}

TEST(HostFaults, ACutToTheEndOfTheRunHasNoHeal) {
  const HostFaultPlan plan = plan_host_faults(read_hosts(kHosts, "h.yaml"), {fault("left", 2)});
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_TRUE(plan.steps[0].cut);
  EXPECT_EQ(plan.acting_host, 0);
}

TEST(HostFaults, RefusesWhatCannotBeCarriedOut) {
  EXPECT_NE(refusal({fault("middle", 2)}).find("faults.hosts[0].host: "), std::string::npos);
  EXPECT_NE(refusal({fault("robot9", 2)}).find("faults.hosts[0].host: "), std::string::npos);  // ssh: not cut off
  EXPECT_EQ(refusal({fault("right", 2, 6), fault("right", 5)}), "faults.hosts[1]: host right is cut off by faults.hosts[0] meanwhile");
  EXPECT_EQ(refusal({fault("right", 2, 6), fault("right", 7, 9)}), "");  // one after the other
  EXPECT_EQ(refusal({fault("right", 2, 6), fault("left", 6.5)}),
            "faults.hosts[1]: at 6.5 s, 0.5 s after a step of faults.hosts[0]; host faults must be at least 1 s apart");
  EXPECT_NE(refusal({fault("right", 2, 4), fault("left", 6, 8), fault("base", 10)}).find("5 cut-offs and heals, at most 4"),
            std::string::npos);
  // The ssh host is never cut: erc-fault acts from there.
  EXPECT_EQ(plan_host_faults(read_hosts(kHosts, "h.yaml"), {fault("base", 2), fault("left", 4), fault("right", 6)}).acting_host, 3);
}

TEST(HostFaults, RefusesToCutEveryHost) {
  const HostsFile two = read_hosts(R"(hosts:
  - {name: a, address: 10.0.0.1, run: {netns: erc-a}}
  - {name: b, address: 10.0.0.2, run: {netns: erc-b}}
world: a
robots: {spread: [b]}
)",
                                   "two.yaml");
  try {
    plan_host_faults(two, {fault("a", 2, 4), fault("b", 6)});
    FAIL() << "every host cut";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "faults.hosts cuts every host of two.yaml: erc-fault needs one that stays connected to act from");
  }
}

}  // namespace
}  // namespace erc::launch
