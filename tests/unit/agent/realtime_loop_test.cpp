#include "agent/realtime_loop.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace erc::agent {
namespace {

constexpr double kStartup = 10.0;
constexpr double kAgentTimeout = 1.0;  // the world counts as lost after 2 s without odometry once running

Scenario three_robots() {
  Scenario s;
  s.robots = {{0, Vec3(0, 0, 0)}, {1, Vec3(1, 0, 0)}, {2, Vec3(2, 0, 0)}};
  s.step_s = 0.05;
  s.run.clock = ClockMode::kRealtime;
  s.run.startup_timeout_s = kStartup;
  s.run.agent_timeout_s = kAgentTimeout;
  return s;
}

std::string join(const std::vector<int>& ids) {
  std::string text;
  for (int id : ids) text += (text.empty() ? "" : ",") + std::to_string(id);
  return text;
}

// Says what the loop had done, in order, and answers its questions as the test sets them.
class Recorder : public RealtimeActions {
 public:
  explicit Recorder(double& clock_s) : clock_s_(clock_s) {}

  void carry_out(const ProcessFault& f) override {
    done.push_back(std::string(to_string(f.action)) + " at " + std::to_string(clock_s_));
    clock_s_ += pause_s;  // a pause stops the whole process, its clock goes on
  }
  void follow_radio(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby) override {
    done.push_back("radio " + std::to_string(step) + " [" + join(in_range) + "] [" + join(nearby) + "]");
  }
  PeerTable::Delivery delivery_of(std::int64_t step, const std::vector<int>& came_in_range) override {
    done.push_back("delivery " + std::to_string(step) + " skip [" + join(came_in_range) + "]");
    return delivery;
  }
  void publish_state(std::int64_t step, const BodyState& body) override {
    done.push_back("state " + std::to_string(step) + " x " + std::to_string(static_cast<int>(body.position.x())));
  }
  bool heard_from_all() override {
    done.push_back("heard?");
    return heard_all;
  }
  void command(std::int64_t step, const BodyState&, const std::vector<int>& came_in_range) override {
    done.push_back("command " + std::to_string(step) + " came [" + join(came_in_range) + "]");
  }
  void repeat_command(std::int64_t step) override { done.push_back("command again " + std::to_string(step)); }
  void report(std::int64_t step) override { done.push_back("report " + std::to_string(step)); }

  // What was done since the last call.
  std::vector<std::string> take() { return std::exchange(done, {}); }

  bool heard_all = false;
  PeerTable::Delivery delivery;
  double pause_s = 0.0;
  std::vector<std::string> done;

 private:
  double& clock_s_;
};

Sensors odometry(std::int64_t step, std::vector<int> in_range = {1, 2}) {
  Sensors s;
  s.step = step;
  s.body.position = Vec3(static_cast<double>(step), 0, 0);
  s.in_range = std::move(in_range);
  return s;
}

// Drives a loop: each call is one sensors sample (or none) and the transition it leads to.
struct Drive {
  explicit Drive(const Scenario& scenario = three_robots())
      : loop(scenario, 0, [this] { return clock_s; }), actions(clock_s) {}

  RealtimeEvent sample(const Sensors& s) {
    newest = s;
    ++count;
    return step();
  }
  RealtimeEvent quiet() { return step(); }
  RealtimeEvent step() {
    const RealtimeEvent e = loop.look(false, count, count > 0 ? &newest : nullptr);
    loop.handle(e, actions);
    return e;
  }

  double clock_s = 0.0;
  RealtimeLoop loop;
  Recorder actions;
  Sensors newest;
  std::uint64_t count = 0;
};

using Done = std::vector<std::string>;

TEST(RealtimeLoop, StartsRunsAndAnswersARepeatedStep) {
  Drive d;
  EXPECT_EQ(d.quiet(), RealtimeEvent::kQuiet);
  EXPECT_EQ(d.actions.take(), (Done{"report 0"}));  // no state to publish yet
  EXPECT_EQ(d.loop.state(), RealtimeState::kStarting);

  // Odometry before every peer was heard: the state goes out, no command.
  EXPECT_EQ(d.sample(odometry(0)), RealtimeEvent::kNewStep);
  EXPECT_EQ(d.actions.take(), (Done{"radio 0 [1,2] []", "state 0 x 0", "heard?"}));
  EXPECT_EQ(d.loop.state(), RealtimeState::kStarting);
  // The world repeats the start: a new step for the loop, which has not commanded yet.
  EXPECT_EQ(d.sample(odometry(0)), RealtimeEvent::kNewStep);
  d.actions.take();

  // Everyone heard: the first command, and the loop runs.
  d.actions.heard_all = true;
  d.clock_s = 1.0;
  EXPECT_EQ(d.sample(odometry(1)), RealtimeEvent::kNewStep);
  EXPECT_EQ(d.actions.take(),
            (Done{"radio 1 [1,2] []", "state 1 x 1", "heard?", "command 1 came [1,2]", "report 1"}));
  EXPECT_EQ(d.loop.state(), RealtimeState::kRunning);

  // The world waits for that command and repeats the step: the command goes again.
  EXPECT_EQ(d.sample(odometry(1)), RealtimeEvent::kRepeatedStep);
  EXPECT_EQ(d.actions.take(), (Done{"command again 1", "state 1 x 1", "report 1"}));

  // Running, a new step first counts the peers' states of the step before.
  d.actions.delivery = {2, 1};
  EXPECT_EQ(d.sample(odometry(2)), RealtimeEvent::kNewStep);
  EXPECT_EQ(d.actions.take(), (Done{"radio 2 [1,2] []", "delivery 1 skip []", "state 2 x 2", "heard?",
                                    "command 2 came []", "report 2"}));
  EXPECT_EQ(d.sample(odometry(3)), RealtimeEvent::kNewStep);
  EXPECT_EQ(d.loop.states_due(), 4u);
  EXPECT_EQ(d.loop.states_on_time(), 2u);

  // A quiet period keeps the peers informed with the newest state.
  d.actions.take();
  EXPECT_EQ(d.quiet(), RealtimeEvent::kQuiet);
  EXPECT_EQ(d.actions.take(), (Done{"state 3 x 3", "report 3"}));
  EXPECT_EQ(d.loop.state(), RealtimeState::kRunning);
}

TEST(RealtimeLoop, CommandsWithoutEveryPeerOnceTheStartupTimeoutIsOver) {
  Drive d;
  d.clock_s = kStartup - 0.1;
  d.sample(odometry(0));
  EXPECT_EQ(d.loop.state(), RealtimeState::kStarting);
  d.clock_s = kStartup;
  d.actions.take();
  d.sample(odometry(1));
  EXPECT_EQ(d.actions.take(),
            (Done{"radio 1 [1,2] []", "state 1 x 1", "heard?", "command 1 came [1,2]", "report 1"}));
  EXPECT_EQ(d.loop.state(), RealtimeState::kRunning);
}

TEST(RealtimeLoop, TheWorldIsLostAfterTheStartupTimeoutThenTwiceTheAgentTimeout) {
  Drive starting;
  starting.clock_s = kStartup;
  starting.quiet();
  EXPECT_EQ(starting.loop.state(), RealtimeState::kStarting);
  starting.clock_s = kStartup + 0.1;
  starting.quiet();
  EXPECT_EQ(starting.loop.state(), RealtimeState::kWorldLost);
  EXPECT_NEAR(starting.loop.silent_s(), kStartup + 0.1, 1e-12);
  EXPECT_TRUE(starting.loop.over());

  // Odometry that has not led to a command yet leaves the start-up timeout in force.
  Drive waiting;
  waiting.clock_s = 5.0;
  waiting.sample(odometry(0));
  waiting.clock_s = 5.0 + kStartup;
  waiting.quiet();
  EXPECT_EQ(waiting.loop.state(), RealtimeState::kStarting);

  Drive running;
  running.actions.heard_all = true;
  running.clock_s = 1.0;
  running.sample(odometry(0));
  running.clock_s = 1.0 + 2 * kAgentTimeout;
  running.quiet();
  EXPECT_EQ(running.loop.state(), RealtimeState::kRunning);
  // A repeated step is odometry too.
  running.sample(odometry(0));
  EXPECT_EQ(running.loop.state(), RealtimeState::kRunning);
  running.clock_s += 2 * kAgentTimeout + 0.1;
  running.quiet();
  EXPECT_EQ(running.loop.state(), RealtimeState::kWorldLost);
  EXPECT_NEAR(running.loop.silent_s(), 2 * kAgentTimeout + 0.1, 1e-9);
}

TEST(RealtimeLoop, EndsOnTheWorldsEndWithNothingMoreDone) {
  Drive d;
  d.sample(odometry(0));
  d.actions.take();
  EXPECT_EQ(d.loop.look(true, d.count + 1, &d.newest), RealtimeEvent::kEnded);
  EXPECT_EQ(d.loop.handle(RealtimeEvent::kEnded, d.actions), RealtimeState::kEnded);
  EXPECT_TRUE(d.loop.over());
  EXPECT_EQ(d.actions.take(), Done{});
}

TEST(RealtimeLoop, ProcessFaultsAtTheirSimulatedTimeAndTheWorldNotLostOverAPause) {
  Scenario s = three_robots();
  s.faults.processes = {{0, ProcessAction::kPause, 0.1, 3.0}, {1, ProcessAction::kKill, 0.1, 0.0}};
  Drive d(s);
  d.actions.heard_all = true;
  d.actions.pause_s = 3.0;
  d.sample(odometry(0));
  d.sample(odometry(1));
  d.actions.take();
  d.clock_s = 1.0;
  d.sample(odometry(2));  // t = 0.1 s: robot 0's pause, not robot 1's kill
  EXPECT_EQ(d.actions.take(), (Done{"pause at 1.000000", "radio 2 [1,2] []", "delivery 1 skip []", "state 2 x 2",
                                    "heard?", "command 2 came []", "report 2"}));
  // Odometry counts from after the pause: 1.9 s later the world is still there.
  d.clock_s = 4.0 + 2 * kAgentTimeout - 0.1;
  d.quiet();
  EXPECT_EQ(d.loop.state(), RealtimeState::kRunning);
  d.actions.take();
  d.sample(odometry(3));
  EXPECT_EQ(d.actions.take().front(), "radio 3 [1,2] []");  // the pause is not carried out again
}

TEST(RealtimeLoop, APeerThatCameIntoRangeIsNeitherCountedNorCalledStaleForTwoSteps) {
  Drive d;
  d.actions.heard_all = true;
  d.sample(odometry(0, {1}));
  EXPECT_EQ(d.actions.take()[3], "command 0 came [1]");
  d.sample(odometry(1, {1, 2}));
  EXPECT_EQ(d.actions.take()[1], "delivery 0 skip [1,2]");
  d.sample(odometry(2, {1, 2}));
  EXPECT_EQ(d.actions.take()[1], "delivery 1 skip [2]");
  d.sample(odometry(3, {1}));
  EXPECT_EQ(d.actions.take()[1], "delivery 2 skip []");
  d.sample(odometry(4, {1, 2}));  // 2 is back: in range again from step 4
  const Done back = d.actions.take();
  EXPECT_EQ(back[1], "delivery 3 skip [2]");
  EXPECT_EQ(back[4], "command 4 came [2]");
}

TEST(RealtimeLoop, TheStartupReportIsDueOnceAfterHalfTheStartupTimeout) {
  Drive d;
  d.clock_s = 0.5 * kStartup;
  EXPECT_FALSE(d.loop.startup_report_due());
  d.clock_s += 0.1;
  EXPECT_TRUE(d.loop.startup_report_due());
  EXPECT_FALSE(d.loop.startup_report_due());

  Drive running;
  running.actions.heard_all = true;
  running.sample(odometry(0));
  running.clock_s = kStartup;
  EXPECT_FALSE(running.loop.startup_report_due());
}

PeerSample state_of(int id, std::int64_t step) {
  PeerSample s;
  s.id = id;
  s.seq = static_cast<std::uint64_t>(step + 1);
  s.step = step;
  return s;
}

TEST(StalePeers, SaysWhenAPeerFallsBehindAndWhenItIsHeardAgain) {
  PeerTable peers(0, {0, 1, 2, 3});
  peers.update(state_of(1, 0), 0.0);
  peers.update(state_of(3, 0), 0.0);  // 2 never heard: not stale, unknown
  StalePeers stale;
  using Changes = std::vector<StalePeers::Change>;
  EXPECT_EQ(stale.update(peers, kStalePeerSteps, {}), Changes{});
  EXPECT_EQ(stale.update(peers, kStalePeerSteps + 1, {3}), (Changes{{1, true, kStalePeerSteps + 1}}));
  EXPECT_EQ(stale.update(peers, kStalePeerSteps + 2, {3}), Changes{});  // said once
  peers.update(state_of(1, kStalePeerSteps + 3), 1.0);
  EXPECT_EQ(stale.update(peers, kStalePeerSteps + 3, {}),
            (Changes{{1, false, 0}, {3, true, kStalePeerSteps + 3}}));
  // A peer out of range is not looked at.
  peers.set_audible({1});
  EXPECT_EQ(stale.update(peers, 100, {}), (Changes{{1, true, 100 - (kStalePeerSteps + 3)}}));
}

}  // namespace
}  // namespace erc::agent
