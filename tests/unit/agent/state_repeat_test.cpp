#include "agent/state_repeat.h"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

namespace erc::agent {
namespace {

using std::chrono::milliseconds;
const StateRepeat::Clock::time_point kT0{std::chrono::seconds(100)};

TEST(StateRepeat, NothingIsDueBeforeTheFirstState) {
  const StateRepeat r(milliseconds(250), milliseconds(1000));
  EXPECT_FALSE(r.due(-1));
  EXPECT_FALSE(r.due(0));
  EXPECT_EQ(r.step(), -1);
}

TEST(StateRepeat, DueUntilTheSensorsOfALaterStepComeWithTheWaitDoublingToTheLongest) {
  StateRepeat r(milliseconds(250), milliseconds(1000));
  r.wrote(4, kT0);
  EXPECT_EQ(r.due(4), kT0 + milliseconds(250));
  EXPECT_EQ(r.due(3), kT0 + milliseconds(250));  // this robot's sensors of step 4 are late
  EXPECT_FALSE(r.due(5));                        // every robot decided step 4
  r.repeated(kT0 + milliseconds(250));
  EXPECT_EQ(r.due(4), kT0 + milliseconds(750));
  r.repeated(kT0 + milliseconds(750));
  EXPECT_EQ(r.due(4), kT0 + milliseconds(1750));
  r.repeated(kT0 + milliseconds(1750));
  EXPECT_EQ(r.due(4), kT0 + milliseconds(2750));  // at most the longest
  // A new state starts afresh.
  r.wrote(5, kT0 + milliseconds(3000));
  EXPECT_EQ(r.step(), 5);
  EXPECT_EQ(r.due(5), kT0 + milliseconds(3250));
}

TEST(StateRepeat, RefusesWaitsThatCannotBe) {
  EXPECT_THROW(StateRepeat(milliseconds(0), milliseconds(10)), std::invalid_argument);
  EXPECT_THROW(StateRepeat(milliseconds(20), milliseconds(10)), std::invalid_argument);
}

}  // namespace
}  // namespace erc::agent
