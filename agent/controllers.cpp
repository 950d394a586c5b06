// The controllers selectable by name. ERC follows the paper; APF and IAPF are the baselines as
// in docs/paper-reference.md (formation + migration + avoidance, no modes, a random term).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "agent/behaviors.h"
#include "agent/body_track.h"
#include "agent/own_latency.h"
#include "agent/slot_assignment.h"
#include "agent/stall_escape.h"
#include "common/formation.h"

namespace erc::agent {

ControllerContext make_context(const Scenario& scenario, int robot_id) {
  ControllerContext ctx;
  ctx.self_id = robot_id;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    ctx.task_offsets[scenario.robots[i].id] = scenario.task.offsets.at(i);
  }
  ctx.slots = scenario.task.offsets;
  ctx.formation_width_m = formation_width(scenario.task.offsets, scenario.controller.u_ref);
  ctx.formation_spacing_m = formation_spacing(scenario.task.offsets);
  ctx.formation_depth_m = formation_depth(scenario.task.offsets, scenario.controller.u_ref);
  ctx.radius_m = scenario.radius_m;
  ctx.step_s = scenario.step_s;
  ctx.u_max_mps2 = scenario.u_max_mps2;
  ctx.v_max_mps = scenario.v_max_mps;
  ctx.goal_x_m = scenario.goal_x_m;
  ctx.sensing_range_m = scenario.sensing_range_m;
  ctx.seed = scenario.seed;
  ctx.params = builtin_params(scenario);
  ctx.own = scenario.controller.params;
  return ctx;
}

Observation make_observation(std::int64_t step, const Odometry& odometry, std::vector<Vec3> obstacle_points,
                             std::vector<Vec3> robot_points, std::vector<PeerState> peers, double comm_range_m) {
  const BodyState& body = odometry.body;
  if (comm_range_m > 0.0) {
    std::erase_if(peers, [&](const PeerState& p) { return (p.position - body.position).norm() > comm_range_m; });
  }
  std::sort(peers.begin(), peers.end(), [](const PeerState& a, const PeerState& b) { return a.id < b.id; });
  Observation obs;
  obs.step = step;
  obs.position = body.position;
  obs.velocity = body.velocity;
  obs.odometry_step = odometry.step;
  obs.command_step = odometry.command_step;
  obs.peers = std::move(peers);
  obs.obstacle_points = std::move(obstacle_points);
  obs.robot_points = std::move(robot_points);
  return obs;
}

bool settle_slots(ControllerContext& ctx, const Observation& obs, bool& settled) {
  if (settled || !ctx.params.slot_assignment) return settled = true;
  if (obs.peers.size() + 1 != ctx.slots.size()) return false;  // not everyone seen yet
  std::map<int, Vec3> positions;
  positions[ctx.self_id] = obs.position;
  for (const PeerState& p : obs.peers) positions[p.id] = p.position;
  if (positions.size() != ctx.slots.size()) return false;
  for (const auto& [id, slot] : assign_slots(positions, ctx.slots)) ctx.task_offsets[id] = ctx.slots[slot];
  return settled = true;
}

namespace {

// How fast (1/s) a robot past a narrow space may still fall back, per metre of room it has left.
constexpr double kFallBackGain = 2.0;

class ErcController final : public Controller {
 public:
  explicit ErcController(ControllerContext ctx) : ctx_(std::move(ctx)) {}

  Decision compute(const Observation& measured) override {
    const ControllerParams& p = ctx_.params;
    // A late loop (faults on the robot's own links): its odometry is old, and its command takes
    // effect `delay` steps after that odometry. On time, the observation as it is.
    // A loop that did not run for a while (its process paused, or no odometry for a second) is
    // not late: what it measured before says nothing of its links, and its last command may have
    // left only when it ran again.
    if (measured.step - last_decided_ > OwnLatency::kWindow) latency_ = OwnLatency{};
    last_decided_ = measured.step;
    latency_.measured(measured.odometry_step, measured.command_step);
    const bool knows_latency = p.own_state_prediction || p.latency_cap;
    // Integrations from the odometry until the command decided now takes effect.
    const int delay = knows_latency ? static_cast<int>(measured.step - measured.odometry_step) +
                                          latency_.command_delay_steps()
                                    : 0;
    const bool late = delay > 0;
    // Late, the robot sees everything as of its odometry (peers' ages counted from it), one
    // picture in which the scan, its peers and its own body are of one time.
    const Observation frame = late ? odometry_view(measured, ctx_) : Observation{};
    const Observation& observed = late ? frame : measured;
    OwnSlack slack;
    OwnLatency::Pending pending;
    if (late) pending = latency_.pending(measured.step, measured.odometry_step, ctx_.step_s, ctx_.u_max_mps2);
    if (late && p.own_state_prediction) slack.prediction = own_prediction(measured, pending.accelerations, ctx_);
    if (late && p.latency_cap) {
      slack.others_age_s = static_cast<double>(delay) * ctx_.step_s;
      if (slack.prediction) {
        slack.spread = &pending;
      } else {
        slack.unknown_s = static_cast<double>(delay) * ctx_.step_s;
      }
    }
    settle_slots(ctx_, observed, slots_settled_);
    // The behaviours steer by where the peers are now, as far as the robot can tell, and only by
    // peers heard lately; the speed cap takes the worst of where any remembered peer could be
    // (from the states as received).
    const bool own_view = p.extrapolate_peers || p.remember_peers;
    const Observation steering = own_view ? behaviour_view(observed, ctx_) : Observation{};
    const Observation& obs = own_view ? steering : observed;
    Decision d;
    const ModeChoice choice = choose_mode(obs.position, obs.obstacle_points, ctx_);
    d.mode = choice.mode;
    d.kappa = choice.kappa;
    Vec3 v = migration(p.v_ref_mps, p.u_ref);
    const std::optional<EscapeStep> escape = escape_.update(obs, ctx_);
    if (escape) {
      v = escape->velocity;
    } else if (choice.mode == Mode::kFormation) {
      v += formation(obs, ctx_, p.apply_kappa ? choice.kappa : 1.0);
      if (last_mode_ == Mode::kTailgating) past_narrow_ = true;
      if (p.wait_past_narrow && past_narrow_) v = waiting_past_narrow(v, obs.position.dot(p.u_ref));
    } else {
      d.leader = select_leader(obs, p.u_ref);
      v += tailgating(obs, ctx_, d.leader);
    }
    // Summed left to right, ((v^m + v^f|t) + v^o) + v^i, as the published implementation does.
    Vec3 obstacle_term = obstacle_avoidance(obs, ctx_);
    if (escape && escape->through_opening) obstacle_term -= obstacle_term.dot(p.u_ref) * p.u_ref;
    v += obstacle_term;
    v += inter_agent_avoidance(obs, ctx_);
    d.desired_velocity = v;
    last_mode_ = d.mode;
    // The command changes the velocity the robot will have when it takes effect.
    const Vec3 velocity = slack.prediction ? slack.prediction->velocity : obs.velocity;
    if (p.speed_cap) {
      // Tracked bodies: their velocities from this scan and the one before, for a scan of now
      // (a late scan's bodies have moved on since: the caps then keep the peers' states).
      const bool track = p.track_sensed_robots && p.avoid_sensed_robots;
      Observation capped;
      if (track) {
        capped = observed;
        std::vector<std::optional<Vec3>> velocities = bodies_.update(observed, ctx_);
        if (measured.odometry_step == measured.step) capped.robot_velocities = std::move(velocities);
      }
      const Observation& seen = track ? capped : observed;
      d.acceleration = acceleration_with_limits(v, velocity, speed_limits(seen, ctx_, slack), ctx_.step_s,
                                                ctx_.u_max_mps2);
    } else {
      d.acceleration = acceleration_toward(v, velocity, ctx_.step_s, ctx_.u_max_mps2);
    }
    latency_.sent(measured.step, d.acceleration);
    return d;
  }

 private:
  // Past a narrow space the formation does not draw the robot back into it after a straggler:
  // it may fall back as far as the formation is deep (to re-form, when it came out of the
  // narrow space ahead of its place), no further; there it waits for the others. The backward
  // speed allowed falls to 0 at that depth behind the furthest point it reached.
  Vec3 waiting_past_narrow(const Vec3& v, double along_m) {
    const Vec3& u = ctx_.params.u_ref;
    furthest_along_m_ = std::max(furthest_along_m_, along_m);
    const double room = std::max(0.0, along_m - (furthest_along_m_ - ctx_.formation_depth_m));
    const double back_allowed = kFallBackGain * room;
    const double along_v = v.dot(u);
    return along_v < -back_allowed ? Vec3(v - (along_v + back_allowed) * u) : v;
  }

  ControllerContext ctx_;
  OwnLatency latency_;
  std::int64_t last_decided_ = 0;
  bool slots_settled_ = false;
  StallEscape escape_;
  BodyTrack bodies_;
  Mode last_mode_ = Mode::kFormation;
  bool past_narrow_ = false;  // it has gone from tailgating to formation once
  double furthest_along_m_ = -std::numeric_limits<double>::infinity();  // since then
};

// Random term of the baselines: 0.02 * (U[0,1), U[0,1), 0), one generator per robot and seed.
class RandomTerm {
 public:
  RandomTerm(std::uint64_t seed, int robot_id)
      : gen_(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(robot_id) + 1) {}
  Vec3 next(double gain) {
    const double a = uniform(), b = uniform();
    return gain * Vec3(a, b, 0.0);
  }

 private:
  // 53 random bits: the same sequence on every standard library.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 gen_;
};

enum class Baseline { kApf, kIapf };

class BaselineController final : public Controller {
 public:
  BaselineController(ControllerContext ctx, Baseline kind)
      : ctx_(std::move(ctx)), kind_(kind), random_(ctx_.seed, ctx_.self_id) {
    // The baselines are defined without the ERC options (paper-reference.md, note 5): no "+ v_j".
    ctx_.params.inter_agent_peer_velocity = false;
  }

  Decision compute(const Observation& obs) override {
    settle_slots(ctx_, obs, slots_settled_);
    const ControllerParams& p = ctx_.params;
    Decision d;
    d.mode = Mode::kNone;
    Vec3 v = migration(p.v_ref_mps, p.u_ref) + formation(obs, ctx_, 1.0);
    if (kind_ == Baseline::kIapf) {
      v += obstacle_avoidance(obs, p);
      v += inter_agent_avoidance(obs, p);
    } else {
      v += apf_obstacle(obs);
      v += apf_inter_agent(obs);
    }
    v += random_.next(p.random_gain);
    d.desired_velocity = v;
    d.acceleration = acceleration_toward(v, obs.velocity, ctx_.step_s, ctx_.u_max_mps2);
    return d;
  }

 private:
  // k_o * 2 (r_a - d) / (r_a - r) p_hat, for obstacle points within r_a.
  Vec3 apf_obstacle(const Observation& obs) const {
    const ControllerParams& p = ctx_.params;
    Vec3 sum = Vec3::Zero();
    for (const Vec3& o : obs.obstacle_points) {
      const Vec3 rel = obs.position - o;
      const double dist = rel.norm();
      if (dist < p.alert_radius_m && dist > 0.0) {
        sum += 2.0 * (p.alert_radius_m - dist) / (p.alert_radius_m - ctx_.radius_m) * (rel / dist);
      }
    }
    return p.k_o * sum;
  }
  // k_i (r_a - d) / (r_a - 2r) p_hat, for peers within r_a.
  Vec3 apf_inter_agent(const Observation& obs) const {
    const ControllerParams& p = ctx_.params;
    Vec3 sum = Vec3::Zero();
    for (const PeerState& peer : obs.peers) {
      const Vec3 rel = obs.position - peer.position;
      const double dist = rel.norm();
      if (dist < p.alert_radius_m && dist > 0.0) {
        sum += (p.alert_radius_m - dist) / (p.alert_radius_m - 2.0 * ctx_.radius_m) * (rel / dist);
      }
    }
    return p.k_i * sum;
  }

  ControllerContext ctx_;
  Baseline kind_;
  RandomTerm random_;
  bool slots_settled_ = false;
};

}  // namespace

namespace {
std::map<std::string, ControllerFactory>& registry() {
  static std::map<std::string, ControllerFactory> factories;
  return factories;
}
}  // namespace

void register_controller(const std::string& name, ControllerFactory factory,
                         std::shared_ptr<const ControllerTable> parameters) {
  struct NoParameters {};
  add_controller_table(ControllerName{ControllerKind::kExternal, name}.text(),
                       parameters ? std::move(parameters) : controller_table<NoParameters>({}));
  registry()[name] = std::move(factory);
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const BuiltinController& b : kBuiltinControllers) names.emplace_back(b.name);
  for (const auto& [name, factory] : registry()) names.push_back(ControllerName{ControllerKind::kExternal, name}.text());
  return names;
}

std::unique_ptr<Controller> make_controller(const ControllerContext& context) {
  switch (context.params.name.kind) {
    case ControllerKind::kErc:
      return std::make_unique<ErcController>(context);
    case ControllerKind::kApf:
      return std::make_unique<BaselineController>(context, Baseline::kApf);
    case ControllerKind::kIapf:
      return std::make_unique<BaselineController>(context, Baseline::kIapf);
    case ControllerKind::kExternal:
      if (const auto it = registry().find(context.params.name.external); it != registry().end()) {
        return it->second(context);
      }
      break;
  }
  std::string known;
  for (const std::string& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + context.params.name.text() + "': expected one of " + known);
}

}  // namespace erc::agent
