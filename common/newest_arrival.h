// One link's messages in simulated time of which only the newest is of use (a robot's sensors,
// its commands): each passes the fault model once when it leaves and is held until it arrives;
// what arrives after a newer one was taken is overtaken (counted in the model), as a best-effort
// reader drops it on real packets. The start (step 0) is a handshake that is repeated until it
// arrives: it always arrives, at once, and counts nowhere.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "common/fault_model.h"

namespace erc::faults {

template <class T>
class NewestArrival {
 public:
  // `message` of `step` leaves at sent_s on the link from -> to of `model`, `bytes` long.
  void send(T message, std::int64_t step, double sent_s, FaultModel& model, int from, int to, std::size_t bytes) {
    if (step == 0) return hold({sent_s, step, std::nullopt, std::move(message)});
    const Fate fate = model.send(from, to, sent_s, bytes);
    // The copy that arrives first decides; the other is a copy (a reader drops it).
    if (fate.arrives()) {
      hold({sent_s + fate.delay_s[static_cast<std::size_t>(fate.first_copy())], step, fate, std::move(message)});
    }
  }
  // Takes what has arrived by until_s, in arrival order (equal times: sending order): each is
  // taken if it is newer than what was taken before, else it was overtaken. Whether a newer one
  // was taken.
  bool take(double until_s, FaultModel& model, int from, int to) {
    bool took = false;
    auto it = held_.begin();
    for (; it != held_.end() && it->arrive_s <= until_s + kTimeSlackS; ++it) {
      if (!newest_ || it->step > newest_step_) {
        newest_ = std::move(it->message);
        newest_step_ = it->step;
        took = true;
      } else {
        model.overtake(from, to, *it->fate);  // step 0 is the first: never overtaken
      }
    }
    held_.erase(held_.begin(), it);
    return took;
  }
  const std::optional<T>& newest() const { return newest_; }

 private:
  // Arrival times are sums of send times and delays: a message due exactly at a step must not
  // miss it by a rounding error.
  static constexpr double kTimeSlackS = 1e-9;
  struct Held {
    double arrive_s = 0.0;
    std::int64_t step = 0;
    std::optional<Fate> fate;  // none for the start's
    T message;
  };
  // After every held message that arrives no later: arrival order, equal times in sending order.
  void hold(Held held) {
    const auto at = std::upper_bound(held_.begin(), held_.end(), held.arrive_s,
                                     [](double t, const Held& h) { return t < h.arrive_s; });
    held_.insert(at, std::move(held));
  }

  std::vector<Held> held_;  // in arrival order until taken
  std::optional<T> newest_;
  std::int64_t newest_step_ = 0;
};

}  // namespace erc::faults
