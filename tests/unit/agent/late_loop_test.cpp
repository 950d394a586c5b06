// A robot whose own control loop is late: its odometry reaches it `sensors_delay` steps after
// the world integrated it, and its commands reach the world `command_delay` steps after it
// decided them. The world here is one body and a wall, integrated as the world integrates.
#include <gtest/gtest.h>

#include <deque>
#include <map>

#include "agent/controller.h"
#include "agent/own_latency.h"
#include "common/dynamics.h"
#include "tests/unit/shipped_sources.h"

namespace erc::agent {
namespace {

struct LateLoop {
  int sensors_delay = 0, command_delay = 0;
  std::vector<Vec3> obstacle_points;  // fixed
  double min_gap_m = 1e9;             // to the wall at x = wall_x, less the radius
  double wall_x = 1e9;
  int flips = 0;                      // sign changes of the x command larger than u_max
  BodyState end;
};

// command_delay: every command's; with jitter > 0, each command's own delay is command_delay plus
// 0 to jitter steps (a fixed pseudo-random sequence), and the world applies the newest arrived.
LateLoop run_late(const std::string& preset, int sensors_delay, int command_delay, double wall_x, int steps,
                  int jitter = 0) {
  const Scenario s = load_scenario_text("preset: " + preset + "\nrobots: {starts: [[0, 3, 0]]}\n"
                                        "map: {arena: {x: [-5, 60], y: [0, 6]}}\n",
                                        "late.yaml", {}, test::shipped_sources());
  std::unique_ptr<Controller> c = make_controller(make_context(s, 0));
  const BodyLimits limits{s.v_max_mps, s.u_max_mps2};
  LateLoop out;
  out.wall_x = wall_x;
  std::vector<BodyState> bodies{BodyState{Vec3(0, 3, 0), Vec3::Zero()}};  // by step
  std::vector<std::int64_t> held{-1};                                      // command the world held, by body step
  std::map<std::int64_t, Vec3> commands;                                   // by the step decided at
  std::map<std::int64_t, std::int64_t> arrives;                            // by the step decided at
  std::uint64_t random = 12345;
  double previous_ux = 0.0;
  for (std::int64_t t = 0; t < steps; ++t) {
    const std::int64_t o = std::max<std::int64_t>(0, t - sensors_delay);
    std::vector<Vec3> points;
    const Vec3 p = bodies[o].position;
    if (wall_x - p.x() < s.sensing_range_m) points.push_back(Vec3(wall_x, p.y(), 0));
    const Decision d = c->compute(make_observation(t, {o, bodies[o], held[o]}, points, {}, {}));
    commands[t] = d.acceleration;
    random = random * 6364136223846793005ULL + 1442695040888963407ULL;
    arrives[t] = t + command_delay + (jitter > 0 ? static_cast<int>((random >> 33) % static_cast<std::uint64_t>(jitter + 1)) : 0);
    if (d.acceleration.x() * previous_ux < 0 && std::abs(d.acceleration.x() - previous_ux) > s.u_max_mps2) ++out.flips;
    previous_ux = d.acceleration.x();
    // The world integrates step t with the newest command that has arrived (decided at t - dc).
    std::int64_t applied = -1;
    for (const auto& [k, a] : commands) {
      if (arrives[k] <= t) applied = k;
    }
    BodyState next = bodies[t];
    integrate(next, applied >= 0 ? commands[applied] : Vec3::Zero(), s.step_s, limits);
    bodies.push_back(next);
    held.push_back(applied);
    out.min_gap_m = std::min(out.min_gap_m, wall_x - next.position.x() - s.radius_m);
  }
  out.end = bodies.back();
  return out;
}

TEST(LateLoop, OnTimeNothingChanges) {
  const LateLoop a = run_late("safe-late-loop", 0, 0, 12.0, 300);
  const LateLoop b = run_late("safe-late-loop-no-prediction", 0, 0, 12.0, 300);
  EXPECT_EQ(a.end.position, b.end.position);
  EXPECT_GT(a.min_gap_m, 0.0);
}

// 100 ms from the world and 50 ms back: each command takes effect 3 steps after the odometry it
// was decided on. Steering from its odometry the robot overshoots every correction and its
// commands swing from one bound to the other; from its predicted state they do not.
TEST(LateLoop, OwnStatePredictionKeepsALateLoopFromSwinging) {
  const LateLoop with = run_late("safe-late-loop", 2, 1, 12.0, 300);
  const LateLoop without = run_late("safe-late-loop-no-prediction", 2, 1, 12.0, 300);
  EXPECT_LE(with.flips, 5);
  EXPECT_GT(without.flips, 20);
  EXPECT_GT(with.min_gap_m, 0.1);
}

// The commands' own delay varies (1 to 4 steps): the prediction is off by which command the world
// applied when. The speed cap still keeps the robot its margin (0.1 m) from the wall only when
// it takes that into account.
TEST(LateLoop, LatencyCapKeepsTheMarginWhenTheDelayVaries) {
  const LateLoop with = run_late("safe-late-loop", 2, 1, 12.0, 300, 3);
  const LateLoop without = run_late("safe-late-loop-no-latency-cap", 2, 1, 12.0, 300, 3);
  EXPECT_GE(with.min_gap_m, 0.1);
  EXPECT_LT(without.min_gap_m, 0.1);
}

}  // namespace
}  // namespace erc::agent
