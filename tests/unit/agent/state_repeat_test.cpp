#include "agent/state_repeat.h"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

namespace erc::agent {
namespace {

using std::chrono::milliseconds;
const StateRepeat::Clock::time_point kT0{std::chrono::seconds(100)};

TEST(StateRepeat, NothingIsDueBeforeTheFirstState) {
  const StateRepeat r(milliseconds(50), milliseconds(1000));
  EXPECT_FALSE(r.due(-1));
  EXPECT_FALSE(r.due(0));
  EXPECT_EQ(r.step(), -1);
}

TEST(StateRepeat, DueUntilTheSensorsOfALaterStepComeWithTheWaitDoublingToTheLongest) {
  StateRepeat r(milliseconds(50), milliseconds(1000));
  r.wrote(0, kT0);  // no step before it: the shortest wait
  EXPECT_EQ(r.due(0), kT0 + milliseconds(50));
  EXPECT_EQ(r.due(-1), kT0 + milliseconds(50));  // this robot's sensors of step 0 are late
  EXPECT_FALSE(r.due(1));                        // every robot decided step 0
  // Each repeat after twice the wait before, at most 1 s.
  StateRepeat::Clock::time_point t = kT0;
  for (const int wait_ms : {50, 100, 200, 400, 800, 1000, 1000}) {
    EXPECT_EQ(r.due(0), t + milliseconds(wait_ms));
    t += milliseconds(wait_ms);
    r.repeated(t);
  }
}

TEST(StateRepeat, TheFirstRepeatWaitsTwiceTheLastStepWithinTheBounds) {
  StateRepeat r(milliseconds(50), milliseconds(1000));
  r.wrote(4, kT0);
  r.wrote(5, kT0 + milliseconds(120));  // a step of 120 ms: the first repeat after 240 ms
  EXPECT_EQ(r.step(), 5);
  EXPECT_EQ(r.due(5), kT0 + milliseconds(360));
  r.wrote(6, kT0 + milliseconds(121));  // a step of 1 ms: at least the shortest
  EXPECT_EQ(r.due(6), kT0 + milliseconds(171));
  r.wrote(7, kT0 + milliseconds(2121));  // a step of 2 s: at most the longest
  EXPECT_EQ(r.due(7), kT0 + milliseconds(3121));
}

TEST(StateRepeat, RefusesWaitsThatCannotBe) {
  EXPECT_THROW(StateRepeat(milliseconds(0), milliseconds(10)), std::invalid_argument);
  EXPECT_THROW(StateRepeat(milliseconds(20), milliseconds(10)), std::invalid_argument);
}

}  // namespace
}  // namespace erc::agent
