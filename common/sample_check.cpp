#include "common/sample_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/scenario.h"

namespace erc::checks {

namespace {

// In the order of the enum.
constexpr const char* kReasonNames[kReasonCount] = {"unknown_robot", "future_step",  "past_step",
                                                    "non_finite",    "out_of_bounds", "wrong_sender",
                                                    "old_sequence",  "stale_incarnation"};

bool finite(const Vec3& v) { return v.allFinite(); }

// Within the box every body stays in, along every axis.
bool reachable(const Envelope& e, const Vec3& position) { return position.cwiseAbs().maxCoeff() <= e.max_abs_coordinate_m; }

std::optional<Reason> check_id_and_step(const Envelope& e, int robot_id, std::int64_t step) {
  if (!e.has_robot(robot_id)) return Reason::kUnknownRobot;
  if (step > e.last_step) return Reason::kFutureStep;
  return std::nullopt;
}

std::optional<Reason> check_leader(const Envelope& e, int leader) {
  if (leader != -1 && !e.has_robot(leader)) return Reason::kUnknownRobot;
  return std::nullopt;
}

}  // namespace

const char* reason_name(Reason reason) {
  const int i = static_cast<int>(reason);
  return i >= 0 && i < kReasonCount ? kReasonNames[i] : "?";
}

std::optional<Reason> reason_from_name(const std::string& name) {
  for (int i = 0; i < kReasonCount; ++i) {
    if (name == kReasonNames[i]) return static_cast<Reason>(i);
  }
  return std::nullopt;
}

Sender Sender::of(const std::uint8_t (&prefix)[12]) {
  Sender s;
  std::copy(std::begin(prefix), std::end(prefix), s.prefix.begin());
  if (const std::optional<std::uint32_t> code = ids::identity_in_prefix(prefix)) s.identity = ids::decode(*code);
  return s;
}

std::string Sender::label() const {
  if (identity) return ids::describe(*identity);
  std::string text = "participant ";
  char byte[4];
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    std::snprintf(byte, sizeof byte, i ? ".%02x" : "%02x", prefix[i]);
    text += byte;
  }
  return text;
}

bool Sender::is_world() const { return identity && identity->role == ids::Role::kWorld; }
bool Sender::is_robot(int robot_id) const {
  return identity && identity->role == ids::Role::kRobot && identity->robot_id == robot_id;
}

Envelope Envelope::of(const Scenario& s) {
  Envelope e;
  e.robot_ids = s.robot_ids();
  std::sort(e.robot_ids.begin(), e.robot_ids.end());
  double extent = std::max({std::abs(s.map.x_min_m), std::abs(s.map.x_max_m), std::abs(s.map.y_min_m),
                            std::abs(s.map.y_max_m), std::abs(s.goal_x_m)});
  for (const RobotSpec& r : s.robots) extent = std::max(extent, r.start.cwiseAbs().maxCoeff());
  e.max_abs_coordinate_m = extent + s.v_max_mps * s.time_limit_s + s.radius_m + 1.0;
  e.max_speed_mps = s.v_max_mps * (1.0 + 1e-9) + 1e-9;
  e.max_command_accel_mps2 = kCommandAccelFactor * s.u_max_mps2;
  e.last_step = s.steps_limit();
  return e;
}

bool Envelope::has_robot(int id) const { return std::binary_search(robot_ids.begin(), robot_ids.end(), id); }

std::optional<Reason> check_state(const Envelope& e, int robot_id, std::int64_t step, std::int64_t odometry_step,
                                  const Vec3& position, const Vec3& velocity, double kappa, int leader) {
  if (auto r = check_id_and_step(e, robot_id, step)) return r;
  if (odometry_step < 0 || odometry_step > step) return Reason::kFutureStep;
  if (auto r = check_leader(e, leader)) return r;
  if (!finite(position) || !finite(velocity) || !std::isfinite(kappa)) return Reason::kNonFinite;
  if (!reachable(e, position) || velocity.norm() > e.max_speed_mps || kappa < 0.0 || kappa > 1.0) {
    return Reason::kOutOfBounds;
  }
  return std::nullopt;
}

std::optional<Reason> check_sensors(const Envelope& e, int robot_id, std::int64_t step, const Vec3& position,
                                    const Vec3& velocity, double range_m) {
  if (auto r = check_id_and_step(e, robot_id, step)) return r;
  if (!finite(position) || !finite(velocity) || std::isnan(range_m)) return Reason::kNonFinite;  // range +inf: unlimited
  if (!reachable(e, position) || velocity.norm() > e.max_speed_mps || range_m <= 0.0) return Reason::kOutOfBounds;
  return std::nullopt;
}

std::optional<Reason> check_command(const Envelope& e, int robot_id, std::int64_t step, const Vec3& acceleration,
                                    double kappa, int leader) {
  if (auto r = check_id_and_step(e, robot_id, step)) return r;
  if (auto r = check_leader(e, leader)) return r;
  if (!finite(acceleration) || !std::isfinite(kappa)) return Reason::kNonFinite;
  if (acceleration.norm() > e.max_command_accel_mps2) return Reason::kOutOfBounds;
  return std::nullopt;
}

std::optional<Reason> check_status(const Envelope& e, std::int64_t step) {
  if (step > e.last_step) return Reason::kFutureStep;
  return std::nullopt;
}

std::optional<Reason> check_step(const StepWindow& w, std::int64_t step) {
  if (step > w.step + w.ahead) return Reason::kFutureStep;
  if (w.behind >= 0 && step < w.step - w.behind) return Reason::kPastStep;
  return std::nullopt;
}

StepWindow peer_state_window(std::int64_t own_step, bool lockstep, double step_s, double forget_after_s) {
  StepWindow w;
  w.step = own_step;
  w.ahead = lockstep ? 2 : std::max<std::int64_t>(2, std::llround(1.0 / step_s));
  // A state older than the receiver forgets peers after is of no use to it.
  if (std::isfinite(forget_after_s)) w.behind = std::llround(std::ceil(forget_after_s / step_s));
  return w;
}

void Rejections::count(const Sender& sender, Reason reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_[{sender.label(), reason}];
  ++total_;
}

std::uint64_t Rejections::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

std::uint64_t Rejections::of(const std::string& sender_label, Reason reason) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = counts_.find({sender_label, reason});
  return it == counts_.end() ? 0 : it->second;
}

std::vector<Rejections::Row> Rejections::rows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Row> out;
  for (const auto& [key, n] : counts_) out.push_back(Row{key.first, key.second, n});
  return out;
}

bool Rejections::changed_since_last_look() {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool changed = total_ != looked_at_total_;
  looked_at_total_ = total_;
  return changed;
}

std::string Rejections::describe() const {
  const std::vector<Row> all = rows();
  std::uint64_t n = 0;
  for (const Row& r : all) n += r.count;
  std::string out = std::to_string(n) + (n == 1 ? " sample refused" : " samples refused");
  std::string sender;
  for (const Row& r : all) {
    if (r.sender != sender) {
      std::uint64_t of_sender = 0;
      for (const Row& s : all) of_sender += s.sender == r.sender ? s.count : 0;
      out += (sender.empty() ? ": " : "), ") + std::to_string(of_sender) + " from " + r.sender + " (";
      sender = r.sender;
    } else {
      out += ", ";
    }
    out += std::string(reason_name(r.reason)) + " " + std::to_string(r.count);
  }
  if (!sender.empty()) out += ")";
  return out;
}

}  // namespace erc::checks
