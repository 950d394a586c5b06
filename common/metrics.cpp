#include "common/metrics.h"

#include <cmath>
#include <limits>

namespace erc {
namespace {

// Planar unit vector, or zero for a robot at rest (numpy would give NaN there).
Vec3 planar_unit(const Vec3& v) {
  const Vec3 planar(v.x(), v.y(), 0.0);
  const double n = planar.norm();
  return n > 0.0 ? Vec3(planar / n) : Vec3::Zero();
}

}  // namespace

double polarization(const std::vector<Vec3>& velocities) {
  if (velocities.empty()) return 0.0;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& v : velocities) sum += planar_unit(v);
  return sum.norm() / static_cast<double>(velocities.size());
}

double pairwise_order(const std::vector<Vec3>& velocities) {
  const std::size_t n = velocities.size();
  if (n < 2) return 1.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i != j) sum += planar_unit(velocities[i]).dot(planar_unit(velocities[j]));
    }
  }
  return sum / static_cast<double>(n * (n - 1));
}

MetricsAccumulator::MetricsAccumulator(int robot_count, double step_s)
    : n_(robot_count),
      step_s_(step_s),
      speed_sq_sum_(robot_count, 0.0),
      accel_sq_sum_(robot_count, 0.0),
      min_robot_distance_m_(std::numeric_limits<double>::infinity()),
      min_obstacle_clearance_m_(std::numeric_limits<double>::infinity()) {}

StepOrder step_order(const std::vector<Vec3>& velocities) {
  return {polarization(velocities), pairwise_order(velocities)};
}

void count_modes(const std::vector<StepRow>& rows, StepMetrics& m) {
  m.formation = m.tailgating = m.none = 0;
  double kappa_sum = 0.0;
  for (const StepRow& r : rows) {
    switch (r.mode) {
      case Mode::kFormation:
        ++m.formation;
        kappa_sum += r.kappa;
        break;
      case Mode::kTailgating: ++m.tailgating; break;
      case Mode::kNone: ++m.none; break;
    }
  }
  m.kappa_mean_formation =
      m.formation > 0 ? kappa_sum / m.formation : std::numeric_limits<double>::quiet_NaN();
}

StepOrder MetricsAccumulator::add_step(const std::vector<Vec3>& velocities,
                                       const std::vector<Vec3>& accelerations) {
  ++steps_;
  const StepOrder order = step_order(velocities);
  polarization_sum_ += order.polarization;
  pairwise_sum_ += order.pairwise;
  for (int i = 0; i < n_; ++i) {
    speed_sum_ += velocities[i].norm();
    speed_sq_sum_[i] += velocities[i].squaredNorm();
    accel_sq_sum_[i] += accelerations[i].squaredNorm();
  }
  return order;
}

void MetricsAccumulator::add_distances(double min_robot_distance_m,
                                       double min_obstacle_clearance_m) {
  min_robot_distance_m_ = std::min(min_robot_distance_m_, min_robot_distance_m);
  min_obstacle_clearance_m_ = std::min(min_obstacle_clearance_m_, min_obstacle_clearance_m);
}

void MetricsAccumulator::fill(RunSummary& summary) const {
  summary.steps = steps_;
  summary.travel_time_s = static_cast<double>(steps_) * step_s_;
  summary.min_robot_distance_m = min_robot_distance_m_;
  summary.min_obstacle_clearance_m = min_obstacle_clearance_m_;
  if (steps_ == 0 || n_ == 0) return;
  const double k = static_cast<double>(steps_);
  summary.order_polarization = mean_polarization();
  summary.order_pairwise = mean_pairwise();
  summary.mean_speed = speed_sum_ / (k * n_);
  double speed_norms = 0.0, accel_norms = 0.0;
  for (int i = 0; i < n_; ++i) {
    speed_norms += std::sqrt(speed_sq_sum_[i]);
    accel_norms += std::sqrt(accel_sq_sum_[i]);
  }
  summary.mean_speed_paper = speed_norms / n_ / summary.travel_time_s;
  summary.energy_paper = accel_norms * accel_norms / n_;
}

}  // namespace erc
