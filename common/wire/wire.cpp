#include "common/wire/wire.h"

#include <cmath>
#include <limits>
#include <stdexcept>


namespace erc::wire {
namespace {

msg::MsgHeader header_to_wire(const Header& h) {
  msg::MsgHeader out;
  out.incarnation(h.incarnation);
  out.seq(h.seq);
  out.step(static_cast<std::uint32_t>(h.step));
  out.stamp_ns(h.stamp_ns);
  return out;
}

Header header_from_wire(const msg::MsgHeader& h) {
  return Header{h.incarnation(), h.seq(), static_cast<std::int64_t>(h.step()), h.stamp_ns()};
}

std::uint8_t phase_to_wire(WorldPhase phase) {
  switch (phase) {
    case WorldPhase::kWaiting: return msg::PHASE_WAITING;
    case WorldPhase::kRunning: return msg::PHASE_RUNNING;
    case WorldPhase::kEnded: return msg::PHASE_ENDED;
    case WorldPhase::kUnknown: break;
  }
  return 255;
}

WorldPhase phase_from_wire(std::uint8_t code) {
  switch (code) {
    case msg::PHASE_WAITING: return WorldPhase::kWaiting;
    case msg::PHASE_RUNNING: return WorldPhase::kRunning;
    case msg::PHASE_ENDED: return WorldPhase::kEnded;
    default: return WorldPhase::kUnknown;
  }
}

// RobotState and Sensors carry a body the same way: robot_id, header, position, velocity.
template <class Wire>
Wire body_to_wire(int robot_id, const Header& header, const BodyState& body) {
  Wire out;
  out.robot_id(static_cast<std::uint32_t>(robot_id));
  out.header(header_to_wire(header));
  out.position(to_wire(body.position));
  out.velocity(to_wire(body.velocity));
  return out;
}

// The OUTCOME_* codes are Outcome's values in order.
Outcome outcome_from_wire(std::uint8_t code) {
  return code <= static_cast<std::uint8_t>(Outcome::kInterrupted) ? static_cast<Outcome>(code)
                                                                  : Outcome::kRunning;
}

}  // namespace

Vec3 from_wire(const msg::Vector3& v) { return Vec3(v.x(), v.y(), v.z()); }

msg::Vector3 to_wire(const Vec3& v) {
  msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

Mode mode_from_wire(std::uint8_t code) {
  switch (code) {
    case msg::MODE_FORMATION: return Mode::kFormation;
    case msg::MODE_TAILGATING: return Mode::kTailgating;
    default: return Mode::kNone;
  }
}

std::uint8_t mode_to_wire(Mode mode) {
  switch (mode) {
    case Mode::kFormation: return msg::MODE_FORMATION;
    case Mode::kTailgating: return msg::MODE_TAILGATING;
    case Mode::kNone: break;
  }
  return msg::MODE_NONE;
}

msg::RobotState to_wire(const StateMessage& m) {
  msg::RobotState out = body_to_wire<msg::RobotState>(m.robot_id, m.header, m.body);
  out.mode(mode_to_wire(m.mode));
  out.kappa(m.kappa);
  out.leader(m.leader);
  out.controller(m.controller.substr(0, 16));
  out.odometry_step(static_cast<std::uint32_t>(m.odometry_step < 0 ? m.header.step : m.odometry_step));
  return out;
}

StateMessage from_wire(const msg::RobotState& m) {
  StateMessage out;
  out.robot_id = static_cast<int>(m.robot_id());
  out.header = header_from_wire(m.header());
  out.body = BodyState{from_wire(m.position()), from_wire(m.velocity())};
  out.mode = mode_from_wire(m.mode());
  out.kappa = m.kappa();
  out.leader = m.leader();
  out.controller = m.controller();
  out.odometry_step = m.odometry_step();
  return out;
}

msg::Sensors to_wire(const SensorsMessage& m) {
  msg::Sensors out = body_to_wire<msg::Sensors>(m.robot_id, m.header, m.body);
  // A scenario has at most 1000 robots, so the lists always fit the wire's 1024.
  if (m.in_range.size() > 1024 || m.nearby.size() > 1024) throw std::length_error("sensors: more than 1024 robots listed");
  out.in_range().reserve(m.in_range.size());
  for (int id : m.in_range) out.in_range().push_back(static_cast<std::uint32_t>(id));
  out.nearby().reserve(m.nearby.size());
  for (int id : m.nearby) out.nearby().push_back(static_cast<std::uint32_t>(id));
  out.range_m(std::isfinite(m.range_m) ? m.range_m : -1.0);
  out.points().reserve(m.points.size());
  for (const Vec3& p : m.points) out.points().push_back(to_wire(p));
  // The sequence's bound; nearest first, so a cut keeps the bodies that matter.
  constexpr std::size_t kMaxRobotPoints = 512;
  out.robot_points().reserve(std::min(m.robot_points.size(), kMaxRobotPoints));
  for (const Vec3& p : m.robot_points) {
    if (out.robot_points().size() >= kMaxRobotPoints) break;
    out.robot_points().push_back(to_wire(p));
  }
  out.command_step(static_cast<std::int32_t>(std::max<std::int64_t>(-1, m.command_step)));
  return out;
}

SensorsMessage from_wire(const msg::Sensors& m) {
  SensorsMessage out;
  out.robot_id = static_cast<int>(m.robot_id());
  out.header = header_from_wire(m.header());
  out.body = BodyState{from_wire(m.position()), from_wire(m.velocity())};
  for (auto id : m.in_range()) out.in_range.push_back(static_cast<int>(id));
  for (auto id : m.nearby()) out.nearby.push_back(static_cast<int>(id));
  out.range_m = m.range_m() < 0 ? std::numeric_limits<double>::infinity() : m.range_m();
  const auto finite_points = [](const std::vector<msg::Vector3>& wire, std::vector<Vec3>& points) {
    for (const msg::Vector3& p : wire) {
      const Vec3 v = from_wire(p);
      if (v.allFinite()) points.push_back(v);
    }
  };
  finite_points(m.points(), out.points);
  finite_points(m.robot_points(), out.robot_points);
  out.command_step = m.command_step();
  return out;
}

msg::Command to_wire(const CommandMessage& m) {
  msg::Command out;
  out.robot_id(static_cast<std::uint32_t>(m.robot_id));
  out.header(header_to_wire(m.header));
  out.acceleration(to_wire(m.acceleration));
  out.mode(mode_to_wire(m.mode));
  out.kappa(m.kappa);
  out.leader(m.leader);
  return out;
}

CommandMessage from_wire(const msg::Command& m) {
  return CommandMessage{static_cast<int>(m.robot_id()), header_from_wire(m.header()),
                        from_wire(m.acceleration()), mode_from_wire(m.mode()), m.kappa(), m.leader()};
}

msg::WorldStatus to_wire(const StatusMessage& m) {
  msg::WorldStatus out;
  out.header(header_to_wire(m.header));
  out.scenario(m.scenario.substr(0, 64));
  out.clock(m.realtime ? 1 : 0);
  out.sim_time_s(m.sim_time_s);
  out.step_s(m.step_s);
  out.phase(phase_to_wire(m.phase));
  out.outcome(static_cast<std::uint8_t>(m.outcome));
  out.robots_expected(static_cast<std::uint32_t>(m.robots_expected));
  out.robots_alive(static_cast<std::uint32_t>(m.robots_alive));
  out.min_robot_distance_m(m.min_robot_distance_m);
  out.min_obstacle_clearance_m(m.min_obstacle_clearance_m);
  out.run_min_robot_distance_m(m.run_min_robot_distance_m);
  out.run_min_obstacle_clearance_m(m.run_min_obstacle_clearance_m);
  out.order_polarization(m.order_polarization);
  out.order_pairwise(m.order_pairwise);
  out.run_order_polarization(m.run_order_polarization);
  out.run_order_pairwise(m.run_order_pairwise);
  for (const CollisionEvent& c : m.collisions) {
    if (out.collisions().size() >= 64) break;
    msg::Collision w;
    w.t_s(c.t_s);
    w.kind(c.kind == CollisionKind::kRobotRobot ? msg::COLLISION_ROBOT_ROBOT : msg::COLLISION_ROBOT_OBSTACLE);
    w.robot_a(static_cast<std::uint32_t>(c.robot));
    w.other(c.other);
    w.distance_m(c.distance_m);
    out.collisions().push_back(w);
  }
  for (int id : m.lost_robots) {
    if (out.lost_robots().size() >= 64) break;
    out.lost_robots().push_back(static_cast<std::uint32_t>(id));
  }
  return out;
}

StatusMessage from_wire(const msg::WorldStatus& m) {
  StatusMessage out;
  out.header = header_from_wire(m.header());
  out.scenario = m.scenario();
  out.realtime = m.clock() == 1;
  out.sim_time_s = m.sim_time_s();
  out.step_s = m.step_s();
  out.phase = phase_from_wire(m.phase());
  out.outcome = outcome_from_wire(m.outcome());
  out.robots_expected = static_cast<int>(m.robots_expected());
  out.robots_alive = static_cast<int>(m.robots_alive());
  out.min_robot_distance_m = m.min_robot_distance_m();
  out.min_obstacle_clearance_m = m.min_obstacle_clearance_m();
  out.run_min_robot_distance_m = m.run_min_robot_distance_m();
  out.run_min_obstacle_clearance_m = m.run_min_obstacle_clearance_m();
  out.order_polarization = m.order_polarization();
  out.order_pairwise = m.order_pairwise();
  out.run_order_polarization = m.run_order_polarization();
  out.run_order_pairwise = m.run_order_pairwise();
  for (const msg::Collision& c : m.collisions()) {
    CollisionEvent e;
    e.t_s = c.t_s();
    e.kind = c.kind() == msg::COLLISION_ROBOT_ROBOT ? CollisionKind::kRobotRobot : CollisionKind::kRobotObstacle;
    e.robot = static_cast<int>(c.robot_a());
    e.other = c.other();
    e.distance_m = c.distance_m();
    out.collisions.push_back(e);
  }
  for (auto id : m.lost_robots()) out.lost_robots.push_back(static_cast<int>(id));
  return out;
}

bool finite(const BodyState& body) { return body.position.allFinite() && body.velocity.allFinite(); }

msg::LinkReport to_wire(const LinkReportMessage& m) {
  msg::LinkReport out;
  out.receiver(m.receiver);
  out.header(header_to_wire(m.header));
  out.final_report(m.final);
  for (const LinkEntry& e : m.entries) {
    if (out.links().size() == 256) break;
    msg::LinkCount c;
    c.from_id(e.from);
    c.sent(e.counts.sent);
    c.delivered(e.counts.delivered);
    c.dropped(e.counts.dropped);
    c.delayed(e.counts.delayed);
    c.duplicated(e.counts.duplicated);
    c.partitioned(e.counts.partitioned);
    c.overtaken(e.counts.overtaken);
    c.age_s(e.age_s);
    out.links().push_back(c);
  }
  return out;
}

LinkReportMessage from_wire(const msg::LinkReport& m) {
  LinkReportMessage out;
  out.receiver = m.receiver();
  out.header = header_from_wire(m.header());
  out.final = m.final_report();
  for (const msg::LinkCount& c : m.links()) {
    LinkEntry e;
    e.from = c.from_id();
    e.counts.sent = c.sent();
    e.counts.delivered = c.delivered();
    e.counts.dropped = c.dropped();
    e.counts.delayed = c.delayed();
    e.counts.duplicated = c.duplicated();
    e.counts.partitioned = c.partitioned();
    e.counts.overtaken = c.overtaken();
    e.age_s = c.age_s();
    out.entries.push_back(e);
  }
  return out;
}

msg::RejectedReport to_wire(const RejectedReportMessage& m) {
  msg::RejectedReport out;
  out.receiver(m.receiver);
  out.header(header_to_wire(m.header));
  out.final_report(m.final);
  for (const RejectedCountEntry& e : m.entries) {
    if (out.counts().size() == 64) break;
    msg::RejectedCount c;
    c.sender(e.sender.substr(0, 64));
    c.reason(static_cast<std::uint8_t>(e.reason));
    c.count(e.count);
    out.counts().push_back(c);
  }
  return out;
}

RejectedReportMessage from_wire(const msg::RejectedReport& m) {
  RejectedReportMessage out;
  out.receiver = m.receiver();
  out.header = header_from_wire(m.header());
  out.final = m.final_report();
  for (const msg::RejectedCount& c : m.counts()) {
    if (c.reason() >= checks::kReasonCount) continue;
    RejectedCountEntry e;
    e.sender = c.sender();
    e.reason = static_cast<checks::Reason>(c.reason());
    e.count = c.count();
    out.entries.push_back(e);
  }
  return out;
}

msg::FaultControl to_wire(const FaultControlMessage& m) {
  msg::FaultControl out;
  out.header(header_to_wire(m.header));
  out.revision(m.revision);
  out.change(m.change.substr(0, 256));
  if (m.network_yaml.size() > 16384) {
    throw std::length_error("live faults: " + std::to_string(m.network_yaml.size()) +
                            " characters of network faults, at most 16384 fit a control message");
  }
  out.network_yaml(m.network_yaml);
  for (const LiveFaultLine& l : m.active) {
    if (out.active().size() == 64) break;
    msg::LiveFault f;
    f.what(l.what.substr(0, 200));
    f.at_s(l.at_s);
    f.until_s(l.until_s);
    out.active().push_back(f);
  }
  const std::size_t first = m.processes.size() > 16 ? m.processes.size() - 16 : 0;
  for (std::size_t i = first; i < m.processes.size(); ++i) {
    const LiveProcessCommand& c = m.processes[i];
    msg::ProcessCommand p;
    p.command_id(c.command_id);
    p.robot_id(c.target);
    p.incarnation(c.incarnation);
    p.action(c.action == ProcessAction::kKill    ? msg::PROCESS_KILL
             : c.action == ProcessAction::kPause ? msg::PROCESS_PAUSE
                                                 : msg::PROCESS_RESTART);
    p.for_s(c.for_s);
    out.processes().push_back(p);
  }
  return out;
}

FaultControlMessage from_wire(const msg::FaultControl& m) {
  FaultControlMessage out;
  out.header = header_from_wire(m.header());
  out.revision = m.revision();
  out.change = m.change().to_string();
  out.network_yaml = m.network_yaml();
  for (const msg::LiveFault& f : m.active()) out.active.push_back(LiveFaultLine{f.what().to_string(), f.at_s(), f.until_s()});
  for (const msg::ProcessCommand& p : m.processes()) {
    LiveProcessCommand c{p.command_id(), p.robot_id(), p.incarnation(), ProcessAction::kKill, p.for_s()};
    if (p.action() == msg::PROCESS_KILL) {
      c.action = ProcessAction::kKill;
    } else if (p.action() == msg::PROCESS_PAUSE) {
      c.action = ProcessAction::kPause;
    } else if (p.action() == msg::PROCESS_RESTART) {
      c.action = ProcessAction::kRestart;
    } else {
      continue;
    }
    out.processes.push_back(c);
  }
  return out;
}

}  // namespace erc::wire
