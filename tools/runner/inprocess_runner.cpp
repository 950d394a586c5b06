#include "tools/runner/inprocess_runner.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include "agent/controller.h"
#include "common/dynamics.h"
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
  const bool sequential = scenario.run.update == UpdateOrder::kSequential;
  const BodyLimits limits{scenario.v_max_mps, scenario.u_max_mps2};

  // Robots decide in ascending id order (what "earlier" means for the sequential update), and
  // see their peers sorted by id, as an agent's peer table gives them.
  std::vector<int> by_id(n);
  for (int i = 0; i < n; ++i) by_id[i] = i;
  std::sort(by_id.begin(), by_id.end(),
            [&](int a, int b) { return scenario.robots[a].id < scenario.robots[b].id; });

  std::vector<BodyState> published(n);  // what each robot's peers see of it this step
  std::vector<world::ControlInput> commands(n);
  while (world.outcome() == Outcome::kRunning) {
    for (int i = 0; i < n; ++i) published[i] = world.body(i);
    for (int i : by_id) {
      agent::Observation obs;
      obs.step = world.step();
      obs.position = world.body(i).position;
      obs.velocity = world.body(i).velocity;
      for (int j : by_id) {
        if (j == i) continue;
        obs.peers.push_back({scenario.robots[j].id, published[j].position, published[j].velocity, 0.0});
      }
      obs.obstacle_points = world.scan(i);
      const agent::Decision d = controllers[i]->compute(obs);
      commands[i] = {d.acceleration, d.mode, d.kappa, d.leader};
      // Sequential update: robots after i already see i's next state, as the agent predicts it.
      if (sequential) integrate(published[i], d.acceleration, scenario.step_s, limits);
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
