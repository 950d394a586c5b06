#include "common/run_record.h"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace erc {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning: return "running";
    case Outcome::kSuccess: return "success";
    case Outcome::kCollision: return "collision";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kAgentLost: return "agent_lost";
    case Outcome::kInterrupted: return "interrupted";
  }
  return "?";
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kFormation: return "formation";
    case Mode::kTailgating: return "tailgating";
    case Mode::kNone: return "none";
  }
  return "?";
}

std::string json_number(double x, int significant) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", significant, x);
  return buf;
}

namespace {

std::string num(double x) { return json_number(x); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

void write_csv_header(std::ostream& out) {
  out << "robot,step,t,px,py,pz,vx,vy,vz,ux,uy,uz,mode,kappa,leader\n";
}

void write_csv_row(std::ostream& out, const StepRow& r) {
  out << r.robot << ',' << r.step << ',' << num(r.t_s);
  for (const Vec3* v : {&r.p, &r.v, &r.u}) {
    out << ',' << num(v->x()) << ',' << num(v->y()) << ',' << num(v->z());
  }
  out << ',' << to_string(r.mode) << ',' << num(r.kappa) << ',' << r.leader << '\n';
}

std::string to_json(const RunSummary& s) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"outcome\": " << quoted(to_string(s.outcome)) << ",\n";
  o << "  \"reason\": " << quoted(s.reason) << ",\n";
  o << "  \"steps\": " << s.steps << ",\n";
  o << "  \"travel_time_s\": " << num(s.travel_time_s) << ",\n";
  o << "  \"order_polarization\": " << num(s.order_polarization) << ",\n";
  o << "  \"order_pairwise\": " << num(s.order_pairwise) << ",\n";
  o << "  \"mean_speed_paper\": " << num(s.mean_speed_paper) << ",\n";
  o << "  \"mean_speed\": " << num(s.mean_speed) << ",\n";
  o << "  \"energy_paper\": " << num(s.energy_paper) << ",\n";
  o << "  \"min_robot_distance_m\": " << num(s.min_robot_distance_m) << ",\n";
  o << "  \"min_obstacle_clearance_m\": " << num(s.min_obstacle_clearance_m) << ",\n";
  o << "  \"collisions\": [";
  for (std::size_t i = 0; i < s.collisions.size(); ++i) {
    const CollisionEvent& c = s.collisions[i];
    o << (i ? ",\n    " : "\n    ") << "{\"t_s\": " << num(c.t_s) << ", \"step\": " << c.step
      << ", \"kind\": "
      << quoted(c.kind == CollisionKind::kRobotRobot ? "robot_robot" : "robot_obstacle")
      << ", \"robots\": [" << c.robot;
    if (c.kind == CollisionKind::kRobotRobot) o << ", " << c.other;
    o << "]";
    if (c.kind == CollisionKind::kRobotObstacle) {
      o << ", \"obstacle\": " << c.other << ", \"obstacle_name\": " << quoted(c.other_name);
    }
    o << ", \"distance_m\": " << num(c.distance_m) << "}";
  }
  o << (s.collisions.empty() ? "],\n" : "\n  ],\n");
  o << "  \"lost_robots\": [";
  for (std::size_t i = 0; i < s.lost_robots.size(); ++i) o << (i ? ", " : "") << s.lost_robots[i];
  o << "],\n";
  o << "  \"left_arena\": [";
  for (std::size_t i = 0; i < s.left_arena.size(); ++i) o << (i ? ", " : "") << s.left_arena[i];
  o << "],\n";
  o << "  \"controller\": " << quoted(s.controller) << ",\n";
  o << "  \"scenario\": " << quoted(s.scenario) << ",\n";
  o << "  \"seed\": " << s.seed << ",\n";
  o << "  \"clock\": " << quoted(s.clock) << ",\n";
  o << "  \"update\": " << quoted(s.update) << ",\n";
  o << "  \"wall_time_s\": " << num(s.wall_time_s) << ",\n";
  o << "  \"startup_wall_s\": " << num(s.startup_wall_s) << "\n";
  o << "}\n";
  return o.str();
}

std::string format_result_table(const RunSummary& s) {
  std::ostringstream o;
  char line[160];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-28s %s\n", name, value.c_str());
    o << line;
  };
  auto fixed = [](double x, int digits) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
    return std::string(buf);
  };
  o << "Result: " << s.scenario << " (" << s.controller << ", " << s.clock << ", " << s.update
    << ")\n";
  row("outcome", std::string(to_string(s.outcome)) + (s.reason.empty() ? "" : "  (" + s.reason + ")"));
  row("steps", std::to_string(s.steps));
  row("travel time", fixed(s.travel_time_s, 2) + " s");
  row("order (polarization)", fixed(s.order_polarization, 4));
  row("order (pairwise, paper eq.)", fixed(s.order_pairwise, 4));
  row("mean speed (paper)", fixed(s.mean_speed_paper, 4) + " m/s");
  row("mean speed (arithmetic)", fixed(s.mean_speed, 4) + " m/s");
  row("energy (paper)", fixed(s.energy_paper, 1) + " m^2/s^3");
  row("min robot-robot distance", fixed(s.min_robot_distance_m, 3) + " m");
  row("min obstacle clearance", fixed(s.min_obstacle_clearance_m, 3) + " m");
  std::string left;
  for (int id : s.left_arena) left += (left.empty() ? "" : ", ") + std::to_string(id);
  row("left the arena", left.empty() ? "no" : (s.left_arena.size() > 1 ? "robots " : "robot ") + left);
  row("collisions", std::to_string(s.collisions.size()));
  for (const CollisionEvent& c : s.collisions) {
    std::string what = c.kind == CollisionKind::kRobotRobot
                           ? "robots " + std::to_string(c.robot) + " and " + std::to_string(c.other)
                           : "robot " + std::to_string(c.robot) + " and obstacle " +
                                 (c.other_name.empty() ? std::to_string(c.other) : c.other_name);
    row("", "t=" + fixed(c.t_s, 2) + " s  " + what + " at " + fixed(c.distance_m, 3) + " m");
  }
  row("wall time", fixed(s.wall_time_s, 2) + " s" +
                       (s.startup_wall_s > 0 ? " (" + fixed(s.startup_wall_s, 2) + " s start-up)" : ""));
  return o.str();
}

}  // namespace erc

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace erc {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    out << text;
    if (!out.flush()) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  }
  std::filesystem::rename(tmp, path);
}

RunRecorder::RunRecorder(const std::string& dir, const std::string& resolved_scenario_yaml)
    : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
  write_file_atomically(dir + "/scenario.yaml", resolved_scenario_yaml);
  csv_ = std::make_unique<std::ofstream>(dir + "/steps.csv", std::ios::trunc);
  if (!*csv_) throw std::runtime_error(dir + "/steps.csv: cannot write: " + std::strerror(errno));
  write_csv_header(*csv_);
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::add(const std::vector<StepRow>& rows) {
  for (const StepRow& row : rows) write_csv_row(*csv_, row);
}

void RunRecorder::finish(const RunSummary& summary) {
  csv_->flush();
  write_file_atomically(dir_ + "/summary.json", to_json(summary));
}

}  // namespace erc
