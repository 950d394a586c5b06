#include "world/command_links.h"

#include <gtest/gtest.h>

#include "tests/unit/shipped_sources.h"

namespace erc::world {
namespace {

Scenario two_robots(const std::string& faults = "") {
  return load_scenario_text("robots: {count: 2}\ntime: {step_s: 0.05}\n" + faults, "test.yaml", {}, test::shipped_sources());
}

ControlInput command(std::int64_t step, double ax) {
  ControlInput c{Vec3(ax, 0, 0)};
  c.step = step;
  return c;
}

TEST(CommandLinks, WithoutFaultsEveryStepsOwnCommandAtOnce) {
  CommandLinks links(two_robots());
  for (std::int64_t k = 0; k < 20; ++k) {
    const std::vector<ControlInput> applied = links.pass(k, {command(k, 1.0), command(k, 2.0)});
    ASSERT_EQ(applied.size(), 2u);
    EXPECT_EQ(applied[0].step, k);
    EXPECT_EQ(applied[1].acceleration.x(), 2.0);
    EXPECT_EQ(applied[0].age_s, 0.0);
  }
}

// 70 ms late at 50 ms a step: step k's command arrives within step k + 1, which applies it, 0 s
// old from there (as a realtime world counts a command's age from its arrival).
TEST(CommandLinks, ALateCommandAppliesFromTheStepItArrivesIn) {
  CommandLinks links(two_robots("faults: {network: [{from: 0, to: world, delay_ms: 70}]}\n"));
  for (std::int64_t k = 0; k < 20; ++k) {
    const std::vector<ControlInput> applied = links.pass(k, {command(k, static_cast<double>(k)), command(k, 0.0)});
    EXPECT_EQ(applied[0].step, k == 0 ? 0 : k - 1) << k;  // the start is at once
    EXPECT_EQ(applied[0].age_s, k == 1 ? 0.05 : 0.0) << k;  // at step 1 the start's command, a step on
    EXPECT_EQ(applied[1].step, k);
  }
}

// What reached the world (a recording's /erc/command): each command once, at the step it first
// applies in; robot 0's late by a step, robot 1's at once.
TEST(CommandLinks, ArrivedNamesEachCommandOnceWhenItFirstApplies) {
  CommandLinks links(two_robots("faults: {network: [{from: 0, to: world, delay_ms: 70}]}\n"));
  for (std::int64_t k = 0; k < 20; ++k) {
    links.pass(k, {command(k, 0.0), command(k, 0.0)});
    const std::vector<int> expected = k == 1 ? std::vector<int>{1} : std::vector<int>{0, 1};  // step 1: robot 0's is underway
    EXPECT_EQ(links.arrived(), expected) << k;
  }
  CommandLinks lossy(two_robots("faults: {network: [{from: 1, to: world, loss: 1}]}\n"));
  lossy.pass(0, {command(0, 0.0), command(0, 0.0)});
  EXPECT_EQ(lossy.arrived(), (std::vector<int>{0, 1}));  // the start's always arrive
  for (std::int64_t k = 1; k < 10; ++k) {
    lossy.pass(k, {command(k, 0.0), command(k, 0.0)});
    EXPECT_EQ(lossy.arrived(), std::vector<int>{0}) << k;
  }
}

// Commands that never arrive: the robot's newest is held and ages (the watchdog brakes it), and
// a robot that never commanded has none at all, as old as the run.
TEST(CommandLinks, LostCommandsAgeAndNoneIsAsOldAsTheRun) {
  CommandLinks links(two_robots("faults: {network: [{from: 0, to: world, loss: 1}]}\n"));
  for (std::int64_t k = 0; k < 5; ++k) {
    std::vector<ControlInput> newest = {command(k, 1.0), ControlInput{}};
    const std::vector<ControlInput> applied = links.pass(k, newest);
    EXPECT_EQ(applied[0].step, 0);
    EXPECT_NEAR(applied[0].age_s, 0.05 * static_cast<double>(k), 1e-12);
    EXPECT_EQ(applied[1].step, -1);
    EXPECT_NEAR(applied[1].age_s, 0.05 * static_cast<double>(k + 1), 1e-12);
  }
  EXPECT_EQ(links.model().counts().at({0, faults::kWorld}).dropped, 4u);
}

// With jitter commands overtake each other: the world never goes back to an older command, and
// one that arrives after a newer one is counted overtaken.
TEST(CommandLinks, AnOvertakenCommandIsNotApplied) {
  CommandLinks links(two_robots("faults: {seed: 3, network: [{from: 1, to: world, delay_ms: 60, jitter_ms: 50}]}\n"));
  std::int64_t newest = 0;
  for (std::int64_t k = 0; k < 400; ++k) {
    const std::int64_t got = links.pass(k, {command(k, 0.0), command(k, 1.0)})[1].step;
    EXPECT_GE(got, newest) << k;
    newest = got;
  }
  const faults::LinkCounts& c = links.model().counts().at({1, faults::kWorld});
  EXPECT_GT(c.overtaken, 20u);
  EXPECT_EQ(c.delivered + c.overtaken, c.sent);
}

// A command already passed is not sent again when it is still a robot's newest.
TEST(CommandLinks, ACommandLeavesItsRobotOnce) {
  CommandLinks links(two_robots("faults: {network: [{from: \"*\", to: \"*\", delay_ms: 10}]}\n"));
  links.pass(0, {command(0, 1.0), command(0, 1.0)});
  links.pass(1, {command(1, 1.0), command(0, 1.0)});  // robot 1 missed step 1
  links.pass(2, {command(2, 1.0), command(0, 1.0)});
  EXPECT_EQ(links.model().counts().at({0, faults::kWorld}).sent, 2u);
  EXPECT_EQ(links.model().counts().count({1, faults::kWorld}), 0u);
}

}  // namespace
}  // namespace erc::world
