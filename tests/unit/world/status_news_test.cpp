#include "world/status_news.h"

#include <gtest/gtest.h>

namespace erc::world {
namespace {

using std::chrono::milliseconds;
enum class Phase { kUnknown, kWaiting, kRunning, kEnded };
using News = StatusNews<Phase>;

TEST(StatusNews, TheFirstStatusAndEveryChangeAreNews) {
  News news;
  EXPECT_TRUE(news.is_news(Phase{}, Outcome::kRunning, {}));  // whatever it says
  EXPECT_TRUE(news.is_news(Phase::kWaiting, Outcome::kRunning, {}));
  news.told(Phase::kWaiting, Outcome::kRunning, {});
  EXPECT_FALSE(news.is_news(Phase::kWaiting, Outcome::kRunning, {}));
  EXPECT_TRUE(news.is_news(Phase::kRunning, Outcome::kRunning, {}));
  news.told(Phase::kRunning, Outcome::kRunning, {});
  EXPECT_TRUE(news.is_news(Phase::kRunning, Outcome::kRunning, {2}));  // a robot lost
  news.told(Phase::kRunning, Outcome::kRunning, {2});
  EXPECT_FALSE(news.is_news(Phase::kRunning, Outcome::kRunning, {2}));
  EXPECT_TRUE(news.is_news(Phase::kRunning, Outcome::kRunning, {}));  // back
  EXPECT_TRUE(news.is_news(Phase::kRunning, Outcome::kSuccess, {2}));
}

// The running status: once a period, at a collision, and at once when it is news for the agents
// (the first running status among them, even right after a waiting one).
TEST(StatusNews, TheRunningStatusIsPacedButNewsGoesAtOnce) {
  News news;
  const News::Clock::time_point t0 = News::Clock::time_point{} + std::chrono::hours(1);
  EXPECT_TRUE(news.running_status_due(t0, 0, Phase::kRunning, Outcome::kRunning, {}));
  news.told(Phase::kWaiting, Outcome::kRunning, {});
  EXPECT_TRUE(news.running_status_due(t0 + milliseconds(1), 0, Phase::kRunning, Outcome::kRunning, {}));
  news.told(Phase::kRunning, Outcome::kRunning, {});
  EXPECT_FALSE(news.running_status_due(t0 + milliseconds(5), 0, Phase::kRunning, Outcome::kRunning, {}));
  EXPECT_TRUE(news.running_status_due(t0 + milliseconds(6), 1, Phase::kRunning, Outcome::kRunning, {}));  // a collision
  EXPECT_FALSE(news.running_status_due(t0 + milliseconds(25), 1, Phase::kRunning, Outcome::kRunning, {}));
  EXPECT_TRUE(news.running_status_due(t0 + milliseconds(26), 1, Phase::kRunning, Outcome::kRunning, {}));  // a period on
  EXPECT_TRUE(news.running_status_due(t0 + milliseconds(27), 1, Phase::kRunning, Outcome::kRunning, {0}));
}

}  // namespace
}  // namespace erc::world
