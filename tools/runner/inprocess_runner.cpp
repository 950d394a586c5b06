#include "tools/runner/inprocess_runner.h"

#include <chrono>
#include <memory>
#include <optional>

#include "agent/controller.h"
#include "common/dynamics.h"
#include "common/lockstep.h"
#include "world/world.h"

namespace erc::runner {

RunSummary run_inprocess(const Scenario& scenario, const InprocessOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  world::World world(scenario);
  const int n = world.robot_count();
  std::vector<std::unique_ptr<agent::Controller>> controllers;
  for (const RobotSpec& r : scenario.robots) {
    controllers.push_back(agent::make_controller(agent::make_context(scenario, r.id)));
  }
  std::optional<RunRecorder> recorder;
  if (!options.record_dir.empty()) {
    recorder.emplace(options.record_dir, to_yaml(scenario));
    recorder->add(world.rows(), world.step_metrics());
  }
  const LockstepSchedule schedule(scenario);
  const BodyLimits limits{scenario.v_max_mps, scenario.u_max_mps2};
  std::vector<int> decision_order;  // robot indices
  for (int id : schedule.decision_order()) decision_order.push_back(scenario.index_of(id));

  std::vector<BodyState> predicted(n);  // each robot's next state, as its agent predicts it
  std::vector<world::ControlInput> commands(n);
  while (world.outcome() == Outcome::kRunning) {
    const std::int64_t k = world.step();
    for (int i : decision_order) {
      const int self = scenario.robots[i].id;
      std::vector<agent::PeerState> peers;
      for (int j : decision_order) {
        if (j == i) continue;
        const int peer = scenario.robots[j].id;
        const BodyState& seen = schedule.peer_step_seen(self, peer, k) == k ? world.body(j) : predicted[j];
        peers.push_back({peer, seen.position, seen.velocity, 0.0});
      }
      const agent::Decision d =
          controllers[i]->compute(agent::make_observation(k, world.body(i), world.scan(i), std::move(peers)));
      commands[i] = {d.acceleration, d.mode, d.kappa, d.leader, /*age_s=*/0.0};  // every command is the step's own
      if (schedule.predicts_next_state()) {
        predicted[i] = world.body(i);
        integrate(predicted[i], d.acceleration, scenario.step_s, limits);
      }
    }
    world.advance(commands);
    if (recorder) recorder->add(world.rows(), world.step_metrics());
    if (options.on_step && !options.on_step(world.step(), scenario.steps_limit()) &&
        world.outcome() == Outcome::kRunning) {
      world.finish(Outcome::kInterrupted, "interrupted");
    }
  }
  RunSummary summary = world.summary();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (recorder) recorder->finish(summary);
  return summary;
}

}  // namespace erc::runner
