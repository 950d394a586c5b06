#include "agent/lockstep_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace erc::agent {
namespace {

constexpr double kTimeout = 0.2;  // the start-up timeout: what step 0 and step 1 may wait

// Robots 0, 1 and 2; the runner is robot 1's.
Scenario three_robots(double startup_timeout_s = kTimeout) {
  Scenario s;
  s.robots = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(2, 0, 0)}};
  s.step_s = 0.05;
  s.run.startup_timeout_s = startup_timeout_s;
  s.run.agent_timeout_s = 5.0;
  return s;
}

const checks::Sender kWorld{ids::Identity{ids::Role::kWorld, -1}};

// Says what the steps did, from whichever thread.
class Recorder : public LockstepRunner::Steps {
 public:
  void begin(const LockstepDrive::StepStart& start) override {
    note("begin " + std::to_string(start.step));
    if (subscribe_at_begin) runner->subscribe_later({2});
  }
  void decide(LockstepDrive::StepInputs in) override {
    std::string peers;
    for (const PeerState& p : in.peers) peers += " " + std::to_string(p.id);
    note("decide " + std::to_string(in.step) + " with" + peers);
    if (throw_at_decide) throw std::runtime_error("the controller failed");
  }
  void subscribe(const std::vector<int>& peers) override { note("subscribe " + std::to_string(peers.at(0))); }
  // Due at repeat_at while it is set; each repeat is due `repeat_every` after the one before.
  std::optional<LockstepDrive::Clock::time_point> repeat_due() override { return repeat_at; }
  void repeat_state() override {
    note("repeat");
    repeat_at = LockstepDrive::Clock::now() + repeat_every;
  }

  std::vector<std::string> done() {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_;
  }
  // Until `n` things were done, for at most 5 s.
  void wait_for(std::size_t n) {
    for (int i = 0; i < 5000 && done().size() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  LockstepRunner* runner = nullptr;
  std::optional<LockstepDrive::Clock::time_point> repeat_at;  // read and set in run's thread only
  std::chrono::milliseconds repeat_every{1000};
  bool subscribe_at_begin = false;
  bool throw_at_decide = false;

 private:
  void note(std::string what) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_.push_back(std::move(what));
  }
  std::mutex mutex_;
  std::vector<std::string> done_;
};

struct Fixture {
  explicit Fixture(double startup_timeout_s = kTimeout)
      : scenario(three_robots(startup_timeout_s)), inputs(scenario, 1), runner(scenario, 1, mutex, changed, inputs, steps) {
    steps.runner = &runner;
  }

  // As a reader does: takes the sample under the mutex, notifies, then lets the runner drive.
  void sensors(std::int64_t step) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      Sensors s;
      s.step = step;
      ASSERT_FALSE(inputs.take_sensors(s, 1, 3.0, kWorld));
      changed.notify();
    }
    runner.sample_taken();
  }
  void state(int peer, std::int64_t step) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      PeerSample s;
      s.id = peer;
      s.seq = static_cast<std::uint64_t>(step + 1);
      s.step = step;
      ASSERT_TRUE(inputs.take_state(s, {ids::Identity{ids::Role::kRobot, peer}}, 0.0).taken);
      changed.notify();
    }
    runner.sample_taken();
  }
  void end() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ASSERT_FALSE(inputs.take_status(0, true, {}, kWorld));
      changed.notify();
    }
    runner.sample_taken();
  }

  Scenario scenario;
  std::mutex mutex;
  WakeCondition changed;
  AgentInputs inputs;
  Recorder steps;
  LockstepRunner runner;
  std::atomic<bool> stop{false};
};

using Done = std::vector<std::string>;

TEST(LockstepRunner, WithoutSensorsTheWorldIsLostAfterTheStartupTimeout) {
  Fixture f;
  const LockstepRunner::End end = f.runner.run(f.stop, false);
  EXPECT_TRUE(end.world_lost);
  EXPECT_EQ(end.step, 0);
  EXPECT_DOUBLE_EQ(end.waited_s, kTimeout);
  EXPECT_EQ(f.steps.done(), Done{});
}

TEST(LockstepRunner, DrivesWhatArrivedBeforeThenGivesUpOnASilentPeer) {
  Fixture f;
  f.sensors(0);  // not listener-driven yet: nothing happens
  f.state(0, 0);
  EXPECT_EQ(f.steps.done(), Done{});
  // Robot 2 never sends: step 0 is decided without it at the timeout, then step 1's sensors
  // do not come.
  const LockstepRunner::End end = f.runner.run(f.stop, false);
  EXPECT_EQ(f.steps.done(), (Done{"begin 0", "decide 0 with 0"}));
  EXPECT_TRUE(end.world_lost);
  EXPECT_EQ(end.step, 1);
}

TEST(LockstepRunner, SubscribesInItsOwnThreadWhatAStepAskedFor) {
  Fixture f;
  f.steps.subscribe_at_begin = true;
  f.sensors(0);
  f.state(0, 0);
  f.state(2, 0);
  const std::thread::id runs = std::this_thread::get_id();
  f.runner.run(f.stop, false);
  EXPECT_EQ(f.steps.done(), (Done{"begin 0", "decide 0 with 0 2", "subscribe 2"}));
  EXPECT_EQ(std::this_thread::get_id(), runs);
}

TEST(LockstepRunner, AStepsErrorIsThrownByRunAndNothingIsDrivenAfterIt) {
  Fixture f;
  f.steps.throw_at_decide = true;
  f.sensors(0);
  f.state(0, 0);
  f.state(2, 0);
  try {
    f.runner.run(f.stop, false);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the controller failed");
  }
  f.sensors(1);
  EXPECT_EQ(f.steps.done(), (Done{"begin 0", "decide 0 with 0 2"}));
}

TEST(LockstepRunner, ListenerDrivenTheThreadThatBringsTheLastInputDrives) {
  Fixture f(60.0);  // run's thread would give up on nothing before the test does
  f.sensors(0);
  LockstepRunner::End end{true, -1, 0.0};
  std::thread run([&] { end = f.runner.run(f.stop, true); });
  // Once run's thread has done what arrived before, the samples drive the steps (the thread
  // that drives last may still be at it when another's sample is taken: wait for it).
  f.steps.wait_for(1);
  ASSERT_EQ(f.steps.done(), Done{"begin 0"});
  for (std::int64_t k = 0; k < 3; ++k) {
    f.state(0, k);
    f.state(2, k);
    f.sensors(k + 1);
  }
  f.steps.wait_for(7);
  EXPECT_EQ(f.steps.done(), (Done{"begin 0", "decide 0 with 0 2", "begin 1", "decide 1 with 0 2", "begin 2",
                                  "decide 2 with 0 2", "begin 3"}));
  f.end();
  run.join();
  EXPECT_FALSE(end.world_lost);
}

TEST(LockstepRunner, StopsWhenAsked) {
  Fixture f(60.0);
  std::thread run([&] { EXPECT_FALSE(f.runner.run(f.stop, false).world_lost); });
  f.stop = true;
  {
    std::lock_guard<std::mutex> lock(f.mutex);
    f.changed.notify();
  }
  run.join();
}

TEST(LockstepRunner, RepeatsTheStateWhenDueInItsOwnThreadWhileItWaits) {
  Fixture f;  // robot 2 never sends: step 0 waits for it until the timeout
  f.steps.repeat_every = std::chrono::milliseconds(30);
  f.steps.repeat_at = LockstepDrive::Clock::now();
  f.sensors(0);
  f.state(0, 0);
  f.runner.run(f.stop, false);
  const Done done = f.steps.done();
  ASSERT_GE(done.size(), 3u);
  EXPECT_EQ(done[0], "begin 0");  // what arrived before the run, driven first
  EXPECT_EQ(done[1], "repeat");   // due at once
  const auto repeats = std::count(done.begin(), done.end(), "repeat");
  // Every 30 ms while step 0 waits for robot 2 and step 1 for its sensors (the timeouts): a few,
  // not hundreds (a wait that did not move on would spin).
  EXPECT_GE(repeats, 3);
  EXPECT_LE(repeats, static_cast<long>(2 * kTimeout / 0.030) + 2);
  EXPECT_NE(std::find(done.begin(), done.end(), "decide 0 with 0"), done.end());
}

}  // namespace
}  // namespace erc::agent
