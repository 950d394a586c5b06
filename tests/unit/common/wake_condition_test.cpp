#include "common/wake_condition.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace erc {
namespace {

// The waiter's predicate is evaluated by the waiter itself only at the start and once woken:
// three notifications of which only the third makes it hold wake it once.
TEST(WakeCondition, WakesTheWaiterOnlyWhenItsPredicateHolds) {
  std::mutex mutex;
  WakeCondition wake;
  int samples = 0;
  int waiter_checks = 0;
  std::thread::id waiter_id;
  std::atomic<bool> ready{false};
  bool ok = false;
  std::thread waiter([&] {
    std::unique_lock<std::mutex> lock(mutex);
    waiter_id = std::this_thread::get_id();
    ready = true;
    ok = wake.wait_for(lock, std::chrono::seconds(10), [&] {
      if (std::this_thread::get_id() == waiter_id) ++waiter_checks;
      return samples >= 3;
    });
  });
  while (true) {  // until the waiter waits
    std::lock_guard<std::mutex> lock(mutex);
    if (ready && wake.waiting()) break;
  }
  for (int i = 0; i < 3; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++samples;
      wake.notify();
    }
    // Time for a woken waiter to check (a plain notify_all would give it four checks).
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  waiter.join();
  EXPECT_TRUE(ok);
  // One check before it slept, one when woken; a spurious wake-up may add one.
  EXPECT_GE(waiter_checks, 2);
  EXPECT_LE(waiter_checks, 3);
  EXPECT_FALSE(wake.waiting());
}

TEST(WakeCondition, NotifyWithoutAWaiterDoesNothing) {
  std::mutex mutex;
  WakeCondition wake;
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_FALSE(wake.waiting());
  wake.notify();
}

TEST(WakeCondition, TimesOutWithThePredicatesValue) {
  std::mutex mutex;
  WakeCondition wake;
  std::unique_lock<std::mutex> lock(mutex);
  EXPECT_FALSE(wake.wait_for(lock, std::chrono::milliseconds(5), [] { return false; }));
  EXPECT_TRUE(wake.wait_until(lock, std::chrono::steady_clock::now(), [] { return true; }));
  EXPECT_FALSE(wake.waiting());
}

}  // namespace
}  // namespace erc
