#include "tools/runner/inprocess_runner.h"

#include <chrono>
#include <memory>
#include <optional>

#include "agent/controller.h"
#include "agent/peer_inbox.h"
#include "agent/peer_table.h"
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

  // What each robot hears of the others: every state its peers publish passes the network fault
  // model of its link into the robot's inbox, as in a lockstep agent (agent/agent_node.cpp).
  std::vector<int> ids;
  for (const RobotSpec& r : scenario.robots) ids.push_back(r.id);
  std::vector<agent::PeerInbox> inboxes;
  std::vector<agent::PeerTable> heard;
  for (int id : ids) {
    inboxes.emplace_back(id, scenario.faults.network);
    heard.emplace_back(id, ids);
  }
  const double forget_after_s = agent::forget_peer_after_s(scenario.controller, scenario.step_s);

  std::vector<BodyState> predicted(n);  // each robot's next state, as its agent predicts it
  std::vector<world::ControlInput> commands(n);
  while (world.outcome() == Outcome::kRunning) {
    const std::int64_t k = world.step();
    const double now_s = world.time_s();
    for (int i : decision_order) {
      const int self = ids[i];
      for (int j : decision_order) {
        if (j == i) continue;
        const std::int64_t seen_step = schedule.peer_step_seen(self, ids[j], k);
        const BodyState& seen = seen_step == k ? world.body(j) : predicted[j];
        inboxes[i].send(agent::state_sample(ids[j], seen_step, seen), now_s, agent::kStateSampleBytes);
      }
      for (const agent::PeerSample& s : inboxes[i].take_arrived(now_s)) heard[i].update(s, now_s);
      world::SensorScan scan = world.scan(i);
      const agent::Decision d = controllers[i]->compute(
          agent::make_observation(k, world.body(i), std::move(scan.obstacle_points), std::move(scan.robot_points),
                                  heard[i].known_peers(k, scenario.step_s, forget_after_s)));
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
  if (!scenario.faults.network.empty()) {
    summary.faults = faults::FaultModel(scenario.faults.network).schedule();
    summary.links = agent::link_summaries(inboxes);
  }
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (recorder) recorder->finish(summary);
  return summary;
}

}  // namespace erc::runner
