#include "tools/launch/launch_args.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/scenario.h"
#include "tests/unit/shipped_sources.h"

namespace erc::launch {
namespace {

class ExactNumber : public ::testing::TestWithParam<double> {};

TEST_P(ExactNumber, ReadsBackToTheSameDouble) {
  const double x = GetParam();
  const std::string text = yaml::format_double(x);
  EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
}

INSTANTIATE_TEST_SUITE_P(LaunchArgs, ExactNumber,
                         ::testing::Values(1e-7, 0.1, 2.0, 3.0, 1.0 / 3.0, 123456.789, 5e-324,
                                           std::numeric_limits<double>::max(), 0.0000015, 1e21));

TEST(LaunchArgs, ShortestText) {
  EXPECT_EQ(yaml::format_double(2.0), "2");
  EXPECT_EQ(yaml::format_double(0.1), "0.1");
  EXPECT_EQ(yaml::format_double(1e-7), "1e-07");
  EXPECT_EQ(yaml::format_double(0.25), "0.25");
}

TEST(LaunchArgs, OverridesOnlyForGivenFlags) {
  EXPECT_TRUE(run_overrides({}).empty());
  RunFlags f;
  f.clock = "realtime";
  f.update = "sequential";
  f.time_scale = 1e-7;
  f.pace = 0.0;  // given: 0 means as fast as possible
  const std::vector<std::string> want = {"run.clock=realtime", "run.update=sequential",
                                         "run.time_scale=1e-07", "run.lockstep_pace=0"};
  EXPECT_EQ(run_overrides(f), want);
}

TEST(LaunchArgs, TinyTimeScaleAndPaceReachTheScenarioUnchanged) {
  // std::to_string would have written 0.000000 for both: the scenario then rejects the time
  // scale (> 0) and runs unpaced.
  RunFlags f;
  f.time_scale = 1e-7;
  f.pace = 3e-7;
  const Scenario s = load_scenario_text("robots: {count: 2}\n", "t.yaml", run_overrides(f), test::shipped_sources());
  EXPECT_EQ(s.run.time_scale, 1e-7);
  EXPECT_EQ(s.run.lockstep_pace, 3e-7);
  // And through the resolved file the children read.
  const Scenario again = load_scenario_text(to_yaml(s), "resolved.yaml", {}, test::shipped_sources());
  EXPECT_EQ(again.run.time_scale, 1e-7);
  EXPECT_EQ(again.run.lockstep_pace, 3e-7);
}

TEST(LaunchArgs, TheDashboardsStartDelayFirstUnlessOneIsSet) {
  EXPECT_EQ(with_dashboard_delay({"run.clock=realtime"}), (std::vector<std::string>{"run.start_delay_s=2", "run.clock=realtime"}));
  EXPECT_EQ(with_dashboard_delay({"run.clock=realtime", "run.start_delay_s=0"}),
            (std::vector<std::string>{"run.clock=realtime", "run.start_delay_s=0"}));
}

}  // namespace
}  // namespace erc::launch
