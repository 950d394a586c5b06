// The paper's Table 1 metrics, computed incrementally from the per-step rows
// (definitions: docs/paper-reference.md, "Metrics").
#pragma once

#include <vector>

#include "common/geometry.h"
#include "common/run_record.h"

namespace erc {

struct StepOrder {
  double polarization = 0.0;
  double pairwise = 0.0;
};
StepOrder step_order(const std::vector<Vec3>& velocities);

// Robots per mode and the mean kappa of those in formation, into `metrics`.
void count_modes(const std::vector<StepRow>& rows, StepMetrics& metrics);

class MetricsAccumulator {
 public:
  MetricsAccumulator(int robot_count, double step_s);

  // Velocities and applied accelerations of every robot after step k >= 1, in robot order.
  // Returns the step's order (order_polarization and order_pairwise of a StepMetrics).
  StepOrder add_step(const std::vector<Vec3>& velocities, const std::vector<Vec3>& accelerations);
  // Ground-truth distances at a step (the start included).
  void add_distances(double min_robot_distance_m, double min_obstacle_clearance_m);

  // Fills the metric fields of `summary`; travel time = steps * step_s.
  void fill(RunSummary& summary) const;

  long steps() const { return steps_; }
  double min_robot_distance_m() const { return min_robot_distance_m_; }
  double min_obstacle_clearance_m() const { return min_obstacle_clearance_m_; }
  // Order over steps 1..k so far (0 before the first step), as fill() reports it.
  double mean_polarization() const {
    return steps_ > 0 ? polarization_sum_ / static_cast<double>(steps_) : 0.0;
  }
  double mean_pairwise() const {
    return steps_ > 0 ? pairwise_sum_ / static_cast<double>(steps_) : 0.0;
  }

 private:
  int n_;
  double step_s_;
  long steps_ = 0;
  double polarization_sum_ = 0.0;
  double pairwise_sum_ = 0.0;
  double speed_sum_ = 0.0;               // sum over i, k of |v_i(k)|
  std::vector<double> speed_sq_sum_;     // per robot, sum over k of |v_i(k)|^2
  std::vector<double> accel_sq_sum_;     // per robot, sum over k of |u_i(k)|^2
  double min_robot_distance_m_;
  double min_obstacle_clearance_m_;
};

// Order at one step: |(1/n) sum_i v_i/|v_i|| over planar velocities (robots at rest count 0).
double polarization(const std::vector<Vec3>& velocities);
// The paper's printed formula: mean pairwise cosine of planar velocities.
double pairwise_order(const std::vector<Vec3>& velocities);

}  // namespace erc
