#include "agent/lockstep_drive.h"

#include <gtest/gtest.h>

#include <chrono>
#include <variant>
#include <vector>

namespace erc::agent {
namespace {

using Clock = LockstepDrive::Clock;
using Progress = LockstepDrive::Progress;
using Wake = LockstepDrive::Wake;

constexpr double kStartup = 10.0;
constexpr double kAgentTimeout = 1.0;
const Clock::time_point t0{};

Clock::time_point at(double s) {
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Robots 0, 1 and 2; the tests drive robot 1, whose peers decide before it (0) and after it (2).
Scenario three_robots(UpdateOrder update = UpdateOrder::kSimultaneous) {
  Scenario s;
  s.robots = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(2, 0, 0)}};
  s.step_s = 0.05;
  s.run.update = update;
  s.run.startup_timeout_s = kStartup;
  s.run.agent_timeout_s = kAgentTimeout;
  return s;
}

const checks::Sender kWorld{ids::Identity{ids::Role::kWorld, -1}};
checks::Sender robot(int id) { return {ids::Identity{ids::Role::kRobot, id}}; }

void give_sensors(AgentInputs& in, std::int64_t step) {
  Sensors s;
  s.step = step;
  s.body.position = Vec3(1.0 + static_cast<double>(step), 0, 0);
  s.points = {Vec3(3, 0, 0)};
  ASSERT_FALSE(in.take_sensors(s, 1, 3.0, kWorld));
}
void give_state(AgentInputs& in, int peer, std::int64_t step) {
  PeerSample s;
  s.id = peer;
  s.incarnation = 1;
  s.seq = static_cast<std::uint64_t>(step + 1);
  s.step = step;
  s.position = Vec3(static_cast<double>(peer), static_cast<double>(step), 0);
  ASSERT_TRUE(in.take_state(s, robot(peer), 0.0).taken);
}

struct Fixture {
  explicit Fixture(const Scenario& s = three_robots()) : scenario(s), inputs(scenario, 1), drive(scenario, 1) {
    drive.start(t0);
  }
  LockstepDrive::Work next(bool give_up = false, double now_s = 0.0) {
    return drive.next(inputs, give_up, at(now_s));
  }
  Scenario scenario;
  AgentInputs inputs;
  LockstepDrive drive;
};

std::vector<int> ids_of(const std::vector<PeerState>& peers) {
  std::vector<int> ids;
  for (const PeerState& p : peers) ids.push_back(p.id);
  return ids;
}

TEST(LockstepDrive, AStepTakesItsSensorsThenWaitsForEveryPeersState) {
  Fixture f;
  EXPECT_EQ(f.drive.progress(), (Progress{0, false}));
  EXPECT_TRUE(std::holds_alternative<std::monostate>(f.next()));

  give_sensors(f.inputs, 0);
  LockstepDrive::Work w = f.next();
  ASSERT_TRUE(std::holds_alternative<LockstepDrive::StepStart>(w));
  const auto& start = std::get<LockstepDrive::StepStart>(w);
  EXPECT_EQ(start.step, 0);
  EXPECT_TRUE(start.publish_state);
  EXPECT_EQ(start.body.position, Vec3(1, 0, 0));
  EXPECT_EQ(f.drive.progress(), (Progress{0, true}));

  // Robot 0's state alone is not enough; robot 2's completes the step.
  give_state(f.inputs, 0, 0);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(f.next()));
  give_state(f.inputs, 2, 0);
  w = f.next();
  ASSERT_TRUE(std::holds_alternative<LockstepDrive::StepInputs>(w));
  const auto& in = std::get<LockstepDrive::StepInputs>(w);
  EXPECT_EQ(in.step, 0);
  EXPECT_EQ(ids_of(in.peers), (std::vector<int>{0, 2}));
  EXPECT_EQ(in.points, (std::vector<Vec3>{Vec3(3, 0, 0)}));
  EXPECT_EQ(f.drive.progress(), (Progress{1, false}));

  // The simultaneous update publishes every step's state from odometry.
  give_sensors(f.inputs, 1);
  w = f.next();
  ASSERT_TRUE(std::holds_alternative<LockstepDrive::StepStart>(w));
  EXPECT_TRUE(std::get<LockstepDrive::StepStart>(w).publish_state);
  EXPECT_FALSE(f.drive.next_state(BodyState{}, Vec3(1, 0, 0)));
}

TEST(LockstepDrive, APeerTheWorldReportsLostIsNotWaitedFor) {
  Fixture f;
  give_sensors(f.inputs, 0);
  f.next();
  give_state(f.inputs, 0, 0);
  EXPECT_FALSE(f.drive.inputs_ready(f.inputs));
  ASSERT_FALSE(f.inputs.take_status(0, false, {2}, kWorld));
  EXPECT_TRUE(f.drive.inputs_ready(f.inputs));
  EXPECT_EQ(ids_of(std::get<LockstepDrive::StepInputs>(f.next()).peers), (std::vector<int>{0}));
}

TEST(LockstepDrive, GivingUpOnPeersDecidesWithWhatCameAndOnlyAtThePeersStage) {
  Fixture f;
  bool give_up = true;
  EXPECT_TRUE(std::holds_alternative<std::monostate>(f.drive.next(f.inputs, give_up, t0)));
  EXPECT_TRUE(give_up);  // no sensors yet: nothing to give up
  give_sensors(f.inputs, 0);
  give_state(f.inputs, 2, 0);
  EXPECT_TRUE(std::holds_alternative<LockstepDrive::StepStart>(f.drive.next(f.inputs, give_up, t0)));
  EXPECT_TRUE(give_up);
  const LockstepDrive::Work w = f.drive.next(f.inputs, give_up, t0);
  ASSERT_TRUE(std::holds_alternative<LockstepDrive::StepInputs>(w));
  EXPECT_FALSE(give_up);
  EXPECT_EQ(ids_of(std::get<LockstepDrive::StepInputs>(w).peers), (std::vector<int>{2}));

  // At the next step robot 2 is silent: it is known by its state of step 0, one step old.
  give_sensors(f.inputs, 1);
  f.next();
  give_state(f.inputs, 0, 1);
  const auto in = std::get<LockstepDrive::StepInputs>(f.next(true));
  ASSERT_EQ(ids_of(in.peers), (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(in.peers[0].age_s, 0.0);
  EXPECT_DOUBLE_EQ(in.peers[1].age_s, 0.05);
  // Its old state passed the fault model once, not at every step.
  EXPECT_EQ(f.drive.link_counts().at({2, 1}).sent, 1u);
  EXPECT_EQ(f.drive.heard().latest(2)->step, 0);
}

TEST(LockstepDrive, TheSequentialUpdateSeesEarlierPeersNextStateAndPredictsItsOwn) {
  Fixture f(three_robots(UpdateOrder::kSequential));
  give_sensors(f.inputs, 0);
  EXPECT_TRUE(std::get<LockstepDrive::StepStart>(f.next()).publish_state);  // the first state, from odometry
  give_state(f.inputs, 0, 0);
  give_state(f.inputs, 2, 0);
  EXPECT_FALSE(f.drive.inputs_ready(f.inputs));  // robot 0 decides first: its state of step 1 is due
  give_state(f.inputs, 0, 1);
  EXPECT_TRUE(f.drive.inputs_ready(f.inputs));
  f.next();
  give_sensors(f.inputs, 1);
  EXPECT_FALSE(std::get<LockstepDrive::StepStart>(f.next()).publish_state);  // predicted instead

  // Robot 1 is not the last to decide: its predicted state goes before its command.
  BodyState body;
  body.velocity = Vec3(1, 0, 0);
  const std::optional<LockstepDrive::NextState> next = f.drive.next_state(body, Vec3(2, 0, 0));
  ASSERT_TRUE(next);
  EXPECT_TRUE(next->before_command);
  BodyState expected = body;
  integrate(expected, Vec3(2, 0, 0), 0.05, BodyLimits{});
  EXPECT_EQ(next->body.position, expected.position);
  EXPECT_EQ(next->body.velocity, expected.velocity);
  // Robot 2, the last, commands first.
  const LockstepDrive last(three_robots(UpdateOrder::kSequential), 2);
  EXPECT_FALSE(last.next_state(body, Vec3(2, 0, 0))->before_command);
}

TEST(LockstepDrive, TimeoutsForTheStartTheSensorsAndThePeers) {
  Fixture f;
  EXPECT_DOUBLE_EQ(f.drive.timeout_s(), kStartup);  // step 0's sensors
  EXPECT_EQ(f.drive.deadline(), at(kStartup));
  give_sensors(f.inputs, 0);
  f.next(false, 1.0);
  EXPECT_DOUBLE_EQ(f.drive.timeout_s(), kStartup);  // step 0's peers: the start
  EXPECT_EQ(f.drive.deadline(), at(1.0 + kStartup));
  f.next(true, 2.0);
  EXPECT_DOUBLE_EQ(f.drive.timeout_s(), kStartup);  // step 1's sensors: the world waits for the last robot
  EXPECT_EQ(f.drive.deadline(), at(2.0 + kStartup));
  give_sensors(f.inputs, 1);
  f.next(false, 3.0);
  EXPECT_DOUBLE_EQ(f.drive.timeout_s(), 0.5 * kAgentTimeout);  // a silent peer
  EXPECT_EQ(f.drive.deadline(), at(3.5));
  f.next(true, 4.0);
  EXPECT_DOUBLE_EQ(f.drive.timeout_s(), 2 * kAgentTimeout);  // later sensors
  EXPECT_EQ(f.drive.deadline(), at(4.0 + 2 * kAgentTimeout));
}

TEST(LockstepDrive, AWakeDrivesGivesUpOrLosesTheWorld) {
  Fixture f;
  const Progress waiting_for_sensors = f.drive.progress();
  const Clock::time_point late = at(kStartup);
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, true, false, at(1)), Wake::kDrive);
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, true, true, at(1)), Wake::kWait);  // a listener drives
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, false, false, at(1)), Wake::kWait);
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, false, false, late), Wake::kWorldLost);
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, false, true, late), Wake::kWorldLost);

  give_sensors(f.inputs, 0);
  f.next(false, 0.0);
  // The step moved on while this thread waited: not late.
  EXPECT_EQ(f.drive.wake(waiting_for_sensors, false, false, late), Wake::kWait);
  const Progress waiting_for_peers = f.drive.progress();
  EXPECT_EQ(f.drive.wake(waiting_for_peers, false, false, late), Wake::kGiveUpOnPeers);
}

}  // namespace
}  // namespace erc::agent
