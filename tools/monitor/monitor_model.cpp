#include "tools/monitor/monitor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/metrics.h"

namespace erc::monitor {

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kUnknown: return "unknown";
    case Phase::kWaiting: return "waiting";
    case Phase::kRunning: return "running";
    case Phase::kEnded: return "ended";
  }
  return "?";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}
}  // namespace

MonitorModel::MonitorModel(MonitorConfig config) : config_(std::move(config)) {
  run_min_distance_ = kInf;
  std::stable_sort(config_.fault_events.begin(), config_.fault_events.end(),
                   [](const faults::FaultEvent& a, const faults::FaultEvent& b) { return a.t_s < b.t_s; });
  for (int id : config_.expected_ids) {
    Robot r;
    r.view.id = id;
    robots_[id] = r;
  }
}

void MonitorModel::event(double now_s, std::string text) {
  event_at(now_s, status_ ? status_->sim_time_s : 0.0, std::move(text));
}

void MonitorModel::event_at(double now_s, double sim_s, std::string text) {
  events_.push_back(Event{now_s, sim_s, std::move(text), ++events_logged_});
  while (events_.size() > config_.event_log) events_.pop_front();
}

void MonitorModel::log_fault_events(double now_s) {
  if (!status_) return;  // sim time unknown
  while (fault_events_logged_ < config_.fault_events.size() &&
         config_.fault_events[fault_events_logged_].t_s <= status_->sim_time_s) {
    const faults::FaultEvent& e = config_.fault_events[fault_events_logged_++];
    event_at(now_s, e.t_s, e.what);
  }
}

void MonitorModel::on_state(const StateSample& s, double now_s) {
  if (!s.position.allFinite() || !s.velocity.allFinite()) return;
  if (!config_.expected_ids.empty() && !robots_.count(s.id)) return;  // not of this swarm
  Robot& r = robots_[s.id];
  RobotView& v = r.view;
  v.id = s.id;
  if (!r.seen || s.incarnation != r.incarnation) {
    if (r.seen) {
      ++v.restarts;
      event(now_s, "robot " + std::to_string(s.id) + " restarted (new incarnation)");
    } else {
      event(now_s, "robot " + std::to_string(s.id) + " joined");
    }
    r.incarnation = s.incarnation;
    r.first_seq = r.last_seq = s.seq;
    r.received = 1;
  } else {
    if (s.seq <= r.last_seq) return;  // duplicate or reordered
    r.last_seq = s.seq;
    ++r.received;
  }
  if (r.seen && !v.alive) {
    event(now_s, "robot " + std::to_string(s.id) + " is back");
  } else if (r.seen && v.stale) {
    event(now_s, "robot " + std::to_string(s.id) + " back");
  }
  v.stale = false;
  if (r.seen && v.mode != s.mode) {
    event(now_s, "robot " + std::to_string(s.id) + " " + erc::to_string(v.mode) + " -> " +
                     erc::to_string(s.mode));
  }
  r.seen = true;
  v.alive = true;
  v.mode = s.mode;
  v.kappa = s.kappa;
  v.leader = s.leader;
  v.position = s.position;
  v.speed_mps = s.velocity.norm();
  v.step = s.step;
  const Vec2 xy = s.position.head<2>();
  if (v.trail.empty() || (v.trail.back() - xy).norm() > 0.2) {
    v.trail.push_back(xy);
    while (v.trail.size() > config_.trail_points) v.trail.pop_front();
  }
  const std::uint64_t span = r.last_seq - r.first_seq + 1;
  v.loss = span > 0 ? 1.0 - static_cast<double>(r.received) / static_cast<double>(span) : 0.0;
  r.last_wall_s = now_s;
  r.arrivals.push_back(now_s);
  while (!r.arrivals.empty() && r.arrivals.front() < now_s - 2.0) r.arrivals.pop_front();

  newest_step_ = std::max(newest_step_, s.step);
  if (s.step > last_complete_step_) {
    pending_[s.step][s.id] = {s.position, s.velocity};
    complete_steps(now_s);
  }
}

// A step counts once the state of every robot that should report has been seen: the expected
// robots not known to be lost (one not seen yet is waited for), or without a scenario, the live ones.
void MonitorModel::complete_steps(double now_s) {
  int alive = 0;
  for (const auto& [id, r] : robots_) {
    const bool expected = !config_.expected_ids.empty() && !r.seen;
    alive += (r.view.alive || expected) ? 1 : 0;
  }
  while (!pending_.empty()) {
    auto it = pending_.begin();
    const bool complete = alive > 0 && static_cast<int>(it->second.size()) >= alive;
    const bool abandoned = it->first < newest_step_ - 50;
    if (!complete && !abandoned) break;
    if (complete) {
      std::vector<Vec3> velocities, positions;
      for (const auto& [id, pv] : it->second) {
        positions.push_back(pv.first);
        velocities.push_back(pv.second);
      }
      last_polarization_ = polarization(velocities);
      last_pairwise_ = pairwise_order(velocities);
      double dmin = kInf;
      for (std::size_t i = 0; i < positions.size(); ++i) {
        for (std::size_t j = i + 1; j < positions.size(); ++j) {
          dmin = std::min(dmin, (positions[i] - positions[j]).norm());
        }
      }
      last_min_distance_ = dmin;
      run_min_distance_ = std::min(run_min_distance_, dmin);
      if (it->first >= 1) {  // as the run's metrics: steps k >= 1
        polarization_sum_ += last_polarization_;
        pairwise_sum_ += last_pairwise_;
        ++steps_complete_;
      }
      history_.push_back({now_s, last_polarization_});
      last_complete_step_ = it->first;
    }
    pending_.erase(it);
  }
}

void MonitorModel::on_status(const StatusSample& s, double now_s) {
  const bool first = !status_.has_value();
  const Phase before = first ? Phase::kUnknown : status_->phase;
  status_ = s;
  if (first) event(now_s, "world: " + s.scenario + (s.realtime ? " (realtime)" : " (lockstep)"));
  for (std::size_t i = collisions_seen_; i < s.collisions.size(); ++i) {
    const CollisionEvent& c = s.collisions[i];
    event(now_s, "COLLISION t=" + fmt("%.2f", c.t_s) + " s robot " + std::to_string(c.robot) +
                     (c.kind == CollisionKind::kRobotRobot ? " and robot " : " and obstacle ") +
                     std::to_string(c.other) + " at " + fmt("%.3f", c.distance_m) + " m");
  }
  collisions_seen_ = std::max(collisions_seen_, s.collisions.size());
  if (s.phase != before && s.phase == Phase::kRunning) event(now_s, "run started");
  log_fault_events(now_s);
  if (s.phase != before && s.phase == Phase::kEnded) {
    event(now_s, std::string("end of run: ") + erc::to_string(s.outcome));
  }
}

void MonitorModel::on_links(const LinkReportSample& r, double /*now_s*/) {
  Links& l = links_[r.receiver];
  const bool fresh = l.newest.empty() && l.previous.empty() && l.seq == 0;
  if (fresh || r.incarnation != l.incarnation) {
    // A new reporter counts from zero: nothing of its predecessor's to compare with.
    l = Links{};
    l.incarnation = r.incarnation;
  } else {
    if (r.seq <= l.seq) return;  // older than what is known
    l.previous.clear();
    for (const auto& [from, sample] : l.newest) l.previous[from] = sample.counts;
  }
  l.seq = r.seq;
  l.newest.clear();
  for (const LinkSample& sample : r.links) l.newest[sample.from] = sample;
}

void MonitorModel::on_fault_control(const FaultControlSample& c, double now_s) {
  if (live_revision_ && c.revision <= *live_revision_) return;
  live_revision_ = c.revision;
  live_faults_ = c.active;
  live_partitions_ = c.partitions;
  if (!c.change.empty()) event(now_s, "erc-fault: " + c.change);
}

// The first refusal of a sender's samples is an event: someone is sending what the checks drop.
void MonitorModel::on_refused(const RefusedSample& r, double now_s) {
  RefusedSample& held = refused_[{r.receiver, r.incarnation}];
  if (held.seq != 0 && r.seq <= held.seq) return;  // older than what is known
  held = r;
  for (const RefusedCount& c : r.counts) {
    if (std::find(refused_senders_.begin(), refused_senders_.end(), c.sender) != refused_senders_.end()) continue;
    refused_senders_.push_back(c.sender);
    const std::string by = r.receiver == kThisMonitor ? "this monitor" : faults::endpoint_name(r.receiver);
    event(now_s, "samples from " + c.sender + " refused (" + by + ": " + c.reason + ")");
  }
}

void MonitorModel::tick(double now_s) {
  for (auto& [id, r] : robots_) {
    if (!r.seen) continue;
    while (!r.arrivals.empty() && r.arrivals.front() < now_s - 2.0) r.arrivals.pop_front();
    const double silent_s = now_s - r.last_wall_s;
    const bool alive = silent_s <= config_.lost_after_s;
    if (r.view.alive && !alive && !ended()) event(now_s, "robot " + std::to_string(id) + " LOST");
    r.view.alive = alive;
    // A run that ended stops its agents: silence then is no fault.
    const bool stale = alive && silent_s > config_.stale_after_s && !ended();
    if (stale && !r.view.stale) {
      event(now_s, "robot " + std::to_string(id) + " stale (no state for " + fmt("%.0f", silent_s * 1e3) + " ms)");
    }
    r.view.stale = stale;
  }
  log_fault_events(now_s);
  while (!history_.empty() && history_.front().first < now_s - config_.history_s) history_.pop_front();
  complete_steps(now_s);
}

Snapshot MonitorModel::snapshot(double now_s) const {
  Snapshot s;
  s.wall_s = now_s;
  s.status = status_;
  s.step = std::max<std::int64_t>(newest_step_, status_ ? status_->step : 0);
  s.sim_time_s = status_ ? status_->sim_time_s : 0.0;
  s.robots_expected = !config_.expected_ids.empty() ? static_cast<int>(config_.expected_ids.size())
                      : status_ ? status_->robots_expected
                                : static_cast<int>(robots_.size());
  s.order_polarization = last_polarization_;
  s.order_pairwise = last_pairwise_;
  s.steps_complete = steps_complete_;
  if (steps_complete_ > 0) {
    s.order_polarization_run = polarization_sum_ / steps_complete_;
    s.order_pairwise_run = pairwise_sum_ / steps_complete_;
  }
  s.min_robot_distance_m = last_min_distance_;
  s.run_min_robot_distance_m = run_min_distance_;
  // With a world, its ground truth replaces what the states give (a swarm without a simulator,
  // real robots, has only the states). The order history stays per complete step of states.
  if (status_) {
    s.order_polarization = status_->order_polarization;
    s.order_pairwise = status_->order_pairwise;
    s.order_polarization_run = status_->run_order_polarization;
    s.order_pairwise_run = status_->run_order_pairwise;
    s.min_robot_distance_m = status_->min_robot_distance_m;
    s.min_obstacle_clearance_m = status_->min_obstacle_clearance_m;
    s.run_min_obstacle_clearance_m = status_->run_min_obstacle_clearance_m;
    s.run_min_robot_distance_m = status_->run_min_robot_distance_m;
    s.collisions = static_cast<int>(status_->collisions.size());
  }
  double kappa_sum = 0.0;
  s.kappa_min = kInf;
  Vec3 centre = Vec3::Zero(), offset_centre = Vec3::Zero();
  int in_formation = 0;
  double kappa_formation = 0.0;
  for (const auto& [id, r] : robots_) {
    RobotView v = r.view;
    v.age_ms = r.seen ? (now_s - r.last_wall_s) * 1e3 : kInf;
    v.rate_hz = r.arrivals.size() > 1
                    ? (r.arrivals.size() - 1) / std::max(1e-3, r.arrivals.back() - r.arrivals.front())
                    : 0.0;
    if (v.alive) {
      ++s.robots_alive;
      ++s.modes[v.mode];
      kappa_sum += v.kappa;
      s.kappa_min = std::min(s.kappa_min, v.kappa);
      const auto off = config_.task_offsets.find(id);
      if (v.mode == Mode::kFormation && off != config_.task_offsets.end()) {
        ++in_formation;
        centre += v.position;
        offset_centre += off->second;
        kappa_formation += v.kappa;
      }
    }
    s.robots.push_back(std::move(v));
  }
  if (s.robots_alive > 0) s.kappa_mean = kappa_sum / s.robots_alive;
  else s.kappa_min = 0.0;
  if (in_formation > 0) {
    centre /= in_formation;
    offset_centre /= in_formation;
    const double kappa = kappa_formation / in_formation;
    double err = 0.0;
    for (const RobotView& v : s.robots) {
      const auto off = config_.task_offsets.find(v.id);
      if (!v.alive || v.mode != Mode::kFormation || off == config_.task_offsets.end()) continue;
      err += ((v.position - centre) - kappa * (off->second - offset_centre)).norm();
    }
    s.formation_error_m = err / in_formation;
  }
  for (const auto& h : history_) s.order_history.push_back(h.second);
  s.events.assign(events_.begin(), events_.end());
  for (const auto& [key, r] : refused_) {
    for (const RefusedCount& c : r.counts) {
      s.refused += c.count;
      s.refused_by_reason[c.reason] += c.count;
    }
  }
  s.refused_senders = refused_senders_;
  s.has_faults = !config_.fault_windows.empty() || !config_.fault_events.empty() || live_revision_.has_value();
  s.faults_active = faults_open_at(config_.fault_windows, live_faults_, s.sim_time_s);
  for (const auto& [to, l] : links_) {
    for (const auto& [from, sample] : l.newest) {
      const auto prev = l.previous.find(from);
      LinkView v = link_view(to, sample, prev == l.previous.end() ? nullptr : &prev->second);
      // A partition open now cuts its links at once: the measured counts show it only in the
      // receiver's next report (up to 0.5 s later).
      for (const auto* partitions : {&config_.partitions, &live_partitions_}) {
        for (const faults::Partition& p : *partitions) {
          if (p.window.active(s.sim_time_s) && p.separates(v.from, v.to)) v.cut = true;
        }
      }
      s.links.push_back(v);
    }
  }
  return s;
}

namespace {
std::string num(double x) { return json_number(x, 6); }

std::string json_text(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A link's end as summary.json names it: the robot id, or "world".
std::string json_endpoint(int id) { return id == faults::kWorld ? "\"world\"" : std::to_string(id); }
}  // namespace

std::string to_json_line(const Snapshot& s, std::uint64_t events_after) {
  std::ostringstream o;
  o << "{\"t\": " << num(s.sim_time_s) << ", \"step\": " << s.step
    << ", \"phase\": \"" << (s.status ? to_string(s.status->phase) : "unknown") << "\""
    << ", \"outcome\": \"" << (s.status ? erc::to_string(s.status->outcome) : "running") << "\""
    << ", \"robots_alive\": " << s.robots_alive << ", \"robots_expected\": " << s.robots_expected
    << ", \"order_polarization\": " << num(s.order_polarization)
    << ", \"order_pairwise\": " << num(s.order_pairwise)
    << ", \"order_polarization_run\": " << num(s.order_polarization_run)
    << ", \"order_pairwise_run\": " << num(s.order_pairwise_run)
    << ", \"steps_complete\": " << s.steps_complete
    << ", \"min_robot_distance_m\": " << num(s.min_robot_distance_m)
    << ", \"run_min_robot_distance_m\": " << num(s.run_min_robot_distance_m)
    << ", \"min_obstacle_clearance_m\": " << num(s.min_obstacle_clearance_m)
    << ", \"run_min_obstacle_clearance_m\": " << num(s.run_min_obstacle_clearance_m)
    << ", \"collisions\": " << s.collisions
    << ", \"formation_error_m\": " << num(s.formation_error_m)
    << ", \"kappa_min\": " << num(s.kappa_min) << ", \"kappa_mean\": " << num(s.kappa_mean)
    << ", \"modes\": {";
  bool first = true;
  for (Mode m : {Mode::kFormation, Mode::kTailgating, Mode::kNone}) {
    const auto it = s.modes.find(m);
    o << (first ? "" : ", ") << "\"" << erc::to_string(m) << "\": " << (it == s.modes.end() ? 0 : it->second);
    first = false;
  }
  o << "}, \"robots\": [";
  first = true;
  for (const RobotView& r : s.robots) {
    o << (first ? "" : ", ") << "{\"id\": " << r.id << ", \"alive\": " << (r.alive ? "true" : "false")
      << ", \"mode\": \"" << erc::to_string(r.mode) << "\", \"kappa\": " << num(r.kappa)
      << ", \"leader\": " << r.leader << ", \"speed\": " << num(r.speed_mps)
      << ", \"x\": " << num(r.position.x()) << ", \"y\": " << num(r.position.y())
      << ", \"age_ms\": " << num(r.age_ms) << ", \"rate_hz\": " << num(r.rate_hz)
      << ", \"loss\": " << num(r.loss) << ", \"restarts\": " << r.restarts
      << ", \"stale\": " << (r.stale ? "true" : "false") << "}";
    first = false;
  }
  o << "], \"faults_active\": [";
  first = true;
  for (const std::string& f : s.faults_active) {
    o << (first ? "" : ", ") << json_text(f);
    first = false;
  }
  o << "], \"links\": [";
  first = true;
  for (const LinkView& l : s.links) {
    o << (first ? "" : ", ") << "{\"from\": " << json_endpoint(l.from) << ", \"to\": " << json_endpoint(l.to)
      << ", \"sent\": " << l.sent << ", \"delivered\": " << l.delivered << ", \"dropped\": " << l.dropped
      << ", \"overtaken\": " << l.overtaken
      << ", \"loss_recent\": " << num(l.loss_recent) << ", \"age_s\": " << num(l.age_s >= 0 ? l.age_s : kNaN)
      << ", \"cut\": " << (l.cut ? "true" : "false") << "}";
    first = false;
  }
  o << "], \"refused\": " << s.refused << ", \"refused_by_reason\": {";
  first = true;
  for (const auto& [reason, count] : s.refused_by_reason) {
    o << (first ? "" : ", ") << json_text(reason) << ": " << count;
    first = false;
  }
  o << "}, \"events\": [";
  first = true;
  for (const Event& e : s.events) {
    if (e.number <= events_after) continue;
    o << (first ? "" : ", ") << "{\"n\": " << e.number << ", \"t\": " << num(e.sim_s)
      << ", \"text\": " << json_text(e.text) << "}";
    first = false;
  }
  o << "]}";
  return o.str();
}

std::string csv_header() {
  return "t,step,phase,robot,alive,mode,kappa,leader,speed,px,py,age_ms,rate_hz,loss,restarts,"
         "order_polarization,order_pairwise,min_robot_distance_m,min_obstacle_clearance_m,collisions\n";
}

std::string to_csv_rows(const Snapshot& s) {
  std::ostringstream o;
  const char* phase = s.status ? to_string(s.status->phase) : "unknown";
  for (const RobotView& r : s.robots) {
    o << num(s.sim_time_s) << ',' << s.step << ',' << phase << ',' << r.id << ',' << (r.alive ? 1 : 0)
      << ',' << erc::to_string(r.mode) << ',' << num(r.kappa) << ',' << r.leader << ','
      << num(r.speed_mps) << ',' << num(r.position.x()) << ',' << num(r.position.y()) << ','
      << num(r.age_ms) << ',' << num(r.rate_hz) << ',' << num(r.loss) << ',' << r.restarts << ','
      << num(s.order_polarization) << ',' << num(s.order_pairwise) << ','
      << num(s.min_robot_distance_m) << ',' << num(s.min_obstacle_clearance_m) << ','
      << s.collisions << '\n';
  }
  return o.str();
}

}  // namespace erc::monitor
