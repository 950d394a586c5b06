#include "common/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace erc {
namespace {

TEST(Order, PolarizationAndPairwise) {
  const std::vector<Vec3> aligned = {Vec3(1, 0, 0), Vec3(2, 0, 5)};
  EXPECT_DOUBLE_EQ(polarization(aligned), 1.0);
  EXPECT_DOUBLE_EQ(pairwise_order(aligned), 1.0);
  const std::vector<Vec3> crossed = {Vec3(1, 0, 0), Vec3(0, 3, 0)};
  EXPECT_NEAR(polarization(crossed), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(pairwise_order(crossed), 0.0, 1e-15);
  const std::vector<Vec3> opposed = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0)};
  EXPECT_NEAR(polarization(opposed), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(pairwise_order(opposed), (1.0 - 1.0 - 1.0 - 1.0 + 1.0 - 1.0) / 6.0, 1e-15);
  // A robot at rest has no heading: it counts zero, not NaN.
  EXPECT_NEAR(polarization({Vec3(1, 0, 0), Vec3::Zero()}), 0.5, 1e-15);
}

TEST(MetricsAccumulator, PaperDefinitions) {
  MetricsAccumulator m(2, 0.5);
  m.add_distances(3.0, 2.0);
  m.add_step({Vec3(1, 0, 0), Vec3(0, 2, 0)}, {Vec3(2, 0, 0), Vec3(0, 1, 0)});
  m.add_distances(1.0, 4.0);
  m.add_step({Vec3(3, 0, 0), Vec3(0, 2, 0)}, {Vec3(0, 2, 0), Vec3(0, 0, 1)});
  RunSummary s;
  m.fill(s);
  EXPECT_EQ(s.steps, 2);
  EXPECT_DOUBLE_EQ(s.travel_time_s, 1.0);
  EXPECT_NEAR(s.order_polarization, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.order_pairwise, 0.0, 1e-15);
  // (1/n) sum_i sqrt(sum_k |v_i(k)|^2) / T = (sqrt(1+9) + sqrt(4+4)) / 2 / 1
  EXPECT_NEAR(s.mean_speed_paper, (std::sqrt(10.0) + std::sqrt(8.0)) / 2.0, 1e-14);
  EXPECT_NEAR(s.mean_speed, (1.0 + 2.0 + 3.0 + 2.0) / 4.0, 1e-15);
  // (sum_i sqrt(sum_k |u_i(k)|^2))^2 / n = (sqrt(8) + sqrt(2))^2 / 2
  EXPECT_NEAR(s.energy_paper, std::pow(std::sqrt(8.0) + std::sqrt(2.0), 2) / 2.0, 1e-13);
  EXPECT_DOUBLE_EQ(s.min_robot_distance_m, 1.0);
  EXPECT_DOUBLE_EQ(s.min_obstacle_clearance_m, 2.0);
}

TEST(RunSummaryJson, HasTheDocumentedFields) {
  RunSummary s;
  s.outcome = Outcome::kCollision;
  s.collisions.push_back({1.5, 30, CollisionKind::kRobotRobot, 1, 3, "", 0.55});
  const std::string json = to_json(s);
  for (const char* key : {"\"outcome\": \"collision\"", "\"steps\"", "\"travel_time_s\"",
                          "\"order_polarization\"", "\"order_pairwise\"", "\"mean_speed_paper\"",
                          "\"mean_speed\"", "\"energy_paper\"", "\"min_robot_distance_m\"",
                          "\"min_obstacle_clearance_m\"", "\"robots\": [1, 3]", "\"controller\"",
                          "\"scenario\"", "\"seed\"", "\"wall_time_s\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
  }
}

}  // namespace
}  // namespace erc
