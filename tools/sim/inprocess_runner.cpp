#include "tools/sim/inprocess_runner.h"

#include <chrono>
#include <memory>
#include <optional>

#include "agent/controller.h"
#include "agent/peer_inbox.h"
#include "agent/peer_table.h"
#include "agent/sensors_link.h"
#include "common/dynamics.h"
#include "common/fault_timeline.h"
#include "common/lockstep.h"
#include "common/process_faults.h"
#include "common/recording/run_recording.h"
#include "world/command_links.h"
#include "world/world.h"
#include "world/world_messages.h"

namespace erc::runner {

RunSummary run_inprocess(const Scenario& scenario, const InprocessOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  world::World world(scenario);
  const int n = world.robot_count();
  std::vector<std::unique_ptr<agent::Controller>> controllers;
  for (const RobotSpec& r : scenario.robots) {
    controllers.push_back(agent::make_controller(agent::make_context(scenario, r.id)));
  }
  std::optional<recording::RunRecording> recorder;
  if (!options.record_dir.empty()) {
    recorder.emplace(options.record_dir, scenario);
    recorder->step(world.rows(), world.step_metrics());
  }
  const LockstepSchedule schedule(scenario);
  const BodyLimits limits{scenario.v_max_mps, scenario.u_max_mps2};
  std::vector<int> decision_order;  // robot indices
  for (int id : schedule.decision_order()) decision_order.push_back(scenario.index_of(id));

  // What each robot hears of the others: every state its peers in communication range publish
  // passes the network fault model of its link into the robot's inbox, as in a lockstep agent
  // (agent/lockstep_drive.h).
  const std::vector<int> ids = scenario.robot_ids();
  std::vector<agent::PeerInbox> inboxes;
  std::vector<agent::PeerTable> heard;
  // What each robot measures: its sensors through its link from the world, and what the world
  // applies: each command through its robot's link to the world (in simulated time, as a lockstep
  // agent and the world node do).
  std::vector<agent::SensorsLink> sensors_links;
  for (int id : ids) {
    inboxes.emplace_back(id, scenario.faults.network);
    heard.emplace_back(id, ids);
    sensors_links.emplace_back(id, scenario.faults.network, scenario.step_s);
  }
  world::CommandLinks command_links(scenario);
  std::vector<agent::Sensors> measured(n);  // at the step, each robot's newest sensors
  const double forget_after_s = agent::forget_peer_after_s(agent::builtin_params(scenario), scenario.step_s);

  // Process faults in simulated time: a dead or paused agent neither publishes nor commands (the
  // world's watchdog brakes its robot, which is lost after run.agent_timeout_s); a restarted one
  // is a new controller and a new incarnation to its peers.
  const std::vector<ProcessFault>& process_faults = scenario.faults.processes;
  const double world_killed_s = world_kill_time_s(process_faults);
  std::vector<AgentStatus> agents(n);
  std::vector<std::int64_t> commanded_step(n, 0);  // of each robot's newest command

  std::vector<BodyState> predicted(n);  // each robot's next state, as its agent predicts it
  std::vector<world::ControlInput> commands(n);
  while (world.outcome() == Outcome::kRunning) {
    const std::int64_t k = world.step();
    const double now_s = world.time_s();
    if (now_s >= world_killed_s) {
      world.finish(Outcome::kInterrupted, "the world was killed (faults.processes)");
      break;
    }
    for (int i = 0; i < n && !process_faults.empty(); ++i) {
      const AgentStatus st = agent_status(process_faults, ids[i], now_s);
      if (st.restarts > agents[i].restarts) controllers[i] = agent::make_controller(agent::make_context(scenario, ids[i]));
      agents[i] = st;
    }
    const auto running = [&](int i) { return agents[i].condition == AgentCondition::kRunning; };
    for (int i = 0; i < n; ++i) {
      // The recording has every robot's sensors, as the world node sends them (its headers'
      // stamps are 0 in a lockstep recording).
      if (!running(i) && !recorder) continue;
      world::SensorScan scan = world.scan(i);
      if (recorder) recorder->sensors(world::sensors_message(world, scenario, i, scan, wire::Header{0, 0, k, 0}));
      if (!running(i)) continue;
      agent::Sensors s{k, world.body(i), {}, {}, std::move(scan.obstacle_points), std::move(scan.robot_points),
                       world.command_step(i)};
      measured[i] = sensors_links[i].deliver(std::move(s));
    }
    if (recorder) {
      recorder->status(world::status_message(world, scenario, wire::WorldPhase::kRunning, wire::Header{0, 0, k, 0}));
    }
    for (int i : decision_order) {
      const int self = ids[i];
      for (int j : decision_order) {
        if (j == i || !running(j) || !world.in_comm_range(j, i)) continue;  // the radio, as the world's odometry says
        const std::int64_t seen_step = schedule.peer_step_seen(self, ids[j], k);
        agent::PeerSample sample = agent::state_sample(ids[j], seen_step, seen_step == k ? measured[j].body : predicted[j]);
        if (seen_step == k) sample.odometry_step = measured[j].step;
        sample.incarnation += static_cast<std::uint64_t>(agents[j].restarts);
        inboxes[i].send(sample, now_s, agent::kStateSampleBytes);
      }
      if (!running(i)) {
        for (const agent::PeerSample& s : inboxes[i].take_arrived(now_s)) heard[i].update(s, now_s);
        if (static_cast<double>(k - commanded_step[i]) * scenario.step_s > scenario.run.agent_timeout_s && !world.lost(i)) {
          world.set_lost(i, true);
        }
        continue;
      }
      if (world.lost(i)) world.set_lost(i, false);
      commanded_step[i] = k;
      for (const agent::PeerSample& s : inboxes[i].take_arrived(now_s)) heard[i].update(s, now_s);
      const agent::Decision d = controllers[i]->compute(
          agent::make_observation(k, {measured[i].step, measured[i].body, measured[i].command_step}, measured[i].points, measured[i].robot_points,
                                  heard[i].known_peers(k, scenario.step_s, forget_after_s), scenario.comm_range_m));
      commands[i] = {d.acceleration, d.mode, d.kappa, d.leader, /*age_s=*/0.0, k};
      if (schedule.predicts_next_state()) {
        predicted[i] = world.body(i);
        integrate(predicted[i], d.acceleration, scenario.step_s, limits);
      }
    }
    if (world.outcome() != Outcome::kRunning) break;  // every robot lost
    const std::vector<world::ControlInput> applied = command_links.pass(k, commands);
    if (recorder) {
      for (int i : command_links.arrived()) recorder->command(world::command_message(scenario, i, applied[i]), now_s);
    }
    world.advance(applied);
    if (recorder) recorder->step(world.rows(), world.step_metrics());
    if (options.on_step && !options.on_step(world.step(), scenario.steps_limit()) &&
        world.outcome() == Outcome::kRunning) {
      world.finish(Outcome::kInterrupted, "interrupted");
    }
  }
  RunSummary summary = world.summary();
  if (!scenario.faults.network.empty()) {
    std::map<std::pair<int, int>, faults::LinkCounts> counts = command_links.model().counts();
    for (const agent::PeerInbox& inbox : inboxes) {
      for (const auto& [link, c] : inbox.model().counts()) counts[link] += c;
    }
    for (const agent::SensorsLink& link : sensors_links) {
      for (const auto& [l, c] : link.model().counts()) counts[l] += c;
    }
    summary.links = link_summaries(counts);
  }
  FaultTimelineParts timeline;
  timeline.ended_s = world.time_s();
  summary.faults = fault_timeline(scenario.faults, timeline);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (recorder) {
    recorder->status(world::status_message(world, scenario, wire::WorldPhase::kEnded, wire::Header{0, 0, world.step(), 0}));
    recorder->finish(summary);
  }
  return summary;
}

}  // namespace erc::runner
