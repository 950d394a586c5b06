// A condition variable for one waiting thread whose notifiers first test what it waits for: the
// waiter wakes once, when its predicate holds (or its time is up), not at every sample that
// changes something. In a lockstep step an agent used to wake once per peer state and per
// sensor message, the world once per command; each needless wake-up is two context switches on
// a machine where six processes share two cores.
//
// Every call is made with the same mutex held (the one the waiter passes in its lock).
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace erc {

class WakeCondition {
 public:
  // As std::condition_variable::wait_for with a predicate; `done` is also what notify() tests.
  template <class Rep, class Period, class Predicate>
  bool wait_for(std::unique_lock<std::mutex>& lock, const std::chrono::duration<Rep, Period>& timeout, Predicate done) {
    Waiting waiting(*this, done);
    return cv_.wait_for(lock, timeout, done);
  }
  template <class Clock, class Duration, class Predicate>
  bool wait_until(std::unique_lock<std::mutex>& lock, const std::chrono::time_point<Clock, Duration>& deadline,
                  Predicate done) {
    Waiting waiting(*this, done);
    return cv_.wait_until(lock, deadline, done);
  }

  // Something changed: wakes the waiter if what it waits for now holds. No waiter, no wake-up.
  void notify() {
    if (done_ && done_()) cv_.notify_all();
  }
  // Whether a thread waits now (tests).
  bool waiting() const { return static_cast<bool>(done_); }

 private:
  // The waiter's predicate, for as long as it waits (it lives on the waiter's stack).
  class Waiting {
   public:
    template <class Predicate>
    Waiting(WakeCondition& c, Predicate& done) : c_(c) {
      c_.done_ = std::ref(done);
    }
    ~Waiting() { c_.done_ = nullptr; }
    Waiting(const Waiting&) = delete;
    Waiting& operator=(const Waiting&) = delete;

   private:
    WakeCondition& c_;
  };

  std::condition_variable cv_;
  std::function<bool()> done_;
};

}  // namespace erc
