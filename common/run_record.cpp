#include "common/run_record.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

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

using Json = nlohmann::ordered_json;

std::string num(double x) { return json_number(x); }

// A CSV field: as it is, or quoted (quotes doubled) when it holds a separator, quote or newline.
std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

const char* to_string(CollisionKind kind) {
  return kind == CollisionKind::kRobotRobot ? "robot_robot" : "robot_obstacle";
}

// A link's end in summary.json: the robot id, or "world".
Json endpoint_value(int endpoint) { return endpoint == faults::kWorld ? Json("world") : Json(endpoint); }

Json to_value(const RunSummary& s) {
  Json j;
  j["outcome"] = to_string(s.outcome);
  j["reason"] = s.reason;
  j["steps"] = s.steps;
  j["travel_time_s"] = s.travel_time_s;
  j["order_polarization"] = s.order_polarization;
  j["order_pairwise"] = s.order_pairwise;
  j["mean_speed_paper"] = s.mean_speed_paper;
  j["mean_speed"] = s.mean_speed;
  j["energy_paper"] = s.energy_paper;
  j["min_robot_distance_m"] = s.min_robot_distance_m;
  j["min_obstacle_clearance_m"] = s.min_obstacle_clearance_m;
  j["collisions"] = Json::array();
  for (const CollisionEvent& c : s.collisions) {
    Json e;
    e["t_s"] = c.t_s;
    e["step"] = c.step;
    e["kind"] = to_string(c.kind);
    e["robots"] = Json::array({c.robot});
    if (c.kind == CollisionKind::kRobotRobot) {
      e["robots"].push_back(c.other);
    } else {
      e["obstacle"] = c.other;
      e["obstacle_name"] = c.other_name;
    }
    e["distance_m"] = c.distance_m;
    j["collisions"].push_back(e);
  }
  j["lost_robots"] = s.lost_robots;
  j["losses"] = Json::array();
  for (const LossEvent& l : s.losses) {
    Json e;
    e["robot"] = l.robot;
    e["step"] = l.step;
    e["t_s"] = l.t_s;
    e["rejoined"] = l.rejoined;
    if (l.rejoined) {
      e["rejoined_step"] = l.rejoined_step;
      e["rejoined_t_s"] = l.rejoined_t_s;
    }
    j["losses"].push_back(e);
  }
  j["left_arena"] = s.left_arena;
  j["controller"] = s.controller;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["clock"] = s.clock;
  j["update"] = s.update;
  j["wall_time_s"] = s.wall_time_s;
  j["startup_wall_s"] = s.startup_wall_s;
  // Only a run with faults has these: a run without keeps the summary it always had.
  if (!s.faults.empty()) j["faults"] = Json::array();
  for (const faults::FaultEvent& e : s.faults) {
    Json f;
    f["t_s"] = e.t_s;
    f["what"] = e.what;
    j["faults"].push_back(f);
  }
  if (!s.links.empty()) j["links"] = Json::array();
  for (const LinkSummary& l : s.links) {
    Json e;
    e["from"] = endpoint_value(l.from);
    e["to"] = endpoint_value(l.to);
    e["sent"] = l.counts.sent;
    e["delivered"] = l.counts.delivered;
    e["dropped"] = l.counts.dropped;
    e["delayed"] = l.counts.delayed;
    e["duplicated"] = l.counts.duplicated;
    e["partitioned"] = l.counts.partitioned;
    j["links"].push_back(e);
  }
  if (!s.rejected.empty()) j["rejected"] = Json::array();
  for (const RejectedSummary& r : s.rejected) {
    Json e;
    e["receiver"] = endpoint_value(r.receiver);
    e["sender"] = r.sender;
    e["reason"] = r.reason;
    e["count"] = r.count;
    j["rejected"].push_back(e);
  }
  return j;
}

// summary.json's layout: the top-level object one field a line, a list of objects one object a
// line, anything deeper inline; doubles through json_number (17 significant digits, null when
// not finite), which nlohmann's shortest-text dump would not give.
void append(std::string& out, const Json& v, int depth) {
  if (v.is_number_float()) {
    out += num(v.get<double>());
  } else if (v.is_object()) {
    const bool lines = depth == 0;
    out += lines ? "{\n  " : "{";
    bool first = true;
    for (const auto& [key, value] : v.items()) {
      if (!first) out += lines ? ",\n  " : ", ";
      first = false;
      out += Json(key).dump() + ": ";
      append(out, value, depth + 1);
    }
    out += lines ? "\n}\n" : "}";
  } else if (v.is_array()) {
    const bool lines = depth == 1 && !v.empty() && v.front().is_object();
    out += lines ? "[\n    " : "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out += lines ? ",\n    " : ", ";
      append(out, v[i], depth + 1);
    }
    out += lines ? "\n  ]" : "]";
  } else {
    out += v.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

// Typed access to one JSON object's fields; errors name the source and the key path.
class Fields {
 public:
  Fields(const nlohmann::json& object, std::string source, std::string path)
      : j_(object), source_(std::move(source)), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_.empty() ? "(top)" : path_, "a JSON object", j_);
  }

  const nlohmann::json& at(const std::string& key, const std::string& expected) const {
    const auto it = j_.find(key);
    if (it == j_.end()) throw SummaryError(source_ + ": " + key_path(key) + ": expected " + expected + ", found nothing");
    return *it;
  }
  std::string text(const std::string& key) const {
    const nlohmann::json& v = at(key, "a string");
    if (!v.is_string()) fail(key_path(key), "a string", v);
    return v.get<std::string>();
  }
  // A number, or null (what a non-finite double is written as): NaN.
  double number(const std::string& key) const {
    const nlohmann::json& v = at(key, "a number or null");
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) fail(key_path(key), "a number or null", v);
    return v.get<double>();
  }
  std::int64_t integer(const std::string& key) const { return integer_of(at(key, "an integer"), key_path(key)); }
  bool flag(const std::string& key) const {
    const nlohmann::json& v = at(key, "true or false");
    if (!v.is_boolean()) fail(key_path(key), "true or false", v);
    return v.get<bool>();
  }
  std::uint64_t unsigned_integer(const std::string& key) const {
    const nlohmann::json& v = at(key, "an integer >= 0");
    if (!v.is_number_unsigned()) fail(key_path(key), "an integer >= 0", v);
    return v.get<std::uint64_t>();
  }
  std::vector<int> ids(const std::string& key) const {
    const nlohmann::json& v = at(key, "a list of robot ids");
    if (!v.is_array()) fail(key_path(key), "a list of robot ids", v);
    std::vector<int> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(static_cast<int>(integer_of(v[i], key_path(key) + "[" + std::to_string(i) + "]")));
    }
    return out;
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  // A link's end: a robot id or "world".
  int endpoint(const std::string& key) const {
    const nlohmann::json& v = at(key, "a robot id or \"world\"");
    if (v.is_string() && v.get<std::string>() == "world") return faults::kWorld;
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > std::numeric_limits<int>::max()) {
      fail(key_path(key), "a robot id or \"world\"", v);
    }
    return static_cast<int>(v.get<std::int64_t>());
  }
  Fields object(const std::string& key, std::size_t index) const {
    return Fields(at(key, "a list")[index], source_, key_path(key) + "[" + std::to_string(index) + "]");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const nlohmann::json& found) const {
    std::string shown = found.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
    throw SummaryError(source_ + ": " + key + ": expected " + expected + ", found " + shown);
  }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  std::int64_t integer_of(const nlohmann::json& v, const std::string& key) const {
    if (!v.is_number_integer()) fail(key, "an integer", v);
    return v.get<std::int64_t>();
  }

  const nlohmann::json& j_;
  std::string source_;
  std::string path_;
};

Outcome outcome_of(const Fields& f) {
  const std::string name = f.text("outcome");
  for (Outcome o : {Outcome::kRunning, Outcome::kSuccess, Outcome::kCollision, Outcome::kTimeout,
                    Outcome::kAgentLost, Outcome::kInterrupted}) {
    if (name == to_string(o)) return o;
  }
  f.fail("outcome", "one of running, success, collision, timeout, agent_lost, interrupted", name);
}

CollisionEvent collision_of(const Fields& f) {
  CollisionEvent c;
  c.t_s = f.number("t_s");
  c.step = f.integer("step");
  const std::string kind = f.text("kind");
  if (kind != "robot_robot" && kind != "robot_obstacle") f.fail(f.key_path("kind"), "robot_robot or robot_obstacle", kind);
  c.kind = kind == "robot_robot" ? CollisionKind::kRobotRobot : CollisionKind::kRobotObstacle;
  const std::vector<int> robots = f.ids("robots");
  const std::size_t expected = c.kind == CollisionKind::kRobotRobot ? 2 : 1;
  if (robots.size() != expected) {
    f.fail(f.key_path("robots"), expected == 2 ? "two robot ids" : "one robot id", robots);
  }
  c.robot = robots[0];
  if (c.kind == CollisionKind::kRobotRobot) {
    c.other = robots[1];
  } else {
    c.other = static_cast<int>(f.integer("obstacle"));
    c.other_name = f.text("obstacle_name");
  }
  c.distance_m = f.number("distance_m");
  return c;
}

LossEvent loss_of(const Fields& f) {
  LossEvent l;
  l.robot = static_cast<int>(f.integer("robot"));
  l.step = f.integer("step");
  l.t_s = f.number("t_s");
  l.rejoined = f.flag("rejoined");
  if (l.rejoined) {
    l.rejoined_step = f.integer("rejoined_step");
    l.rejoined_t_s = f.number("rejoined_t_s");
  }
  return l;
}

}  // namespace

std::vector<LinkSummary> link_summaries(const std::map<std::pair<int, int>, faults::LinkCounts>& counts) {
  std::vector<LinkSummary> out;
  for (const auto& [link, c] : counts) out.push_back({link.first, link.second, c});
  return out;
}

void write_csv_header(std::ostream& out) {
  out << "robot,step,t,px,py,pz,vx,vy,vz,ux,uy,uz,mode,kappa,leader\n";
}

void write_csv_row(std::ostream& out, const StepRow& r) {
  out << r.robot << ',' << r.step << ',' << num(r.t_s);
  for (const Vec3* v : {&r.p, &r.v, &r.u}) {
    out << ',' << num(v->x()) << ',' << num(v->y()) << ',' << num(v->z());
  }
  out << ',' << (r.braking ? "braking" : to_string(r.mode)) << ',' << num(r.kappa) << ',' << r.leader << '\n';
}

void write_metrics_header(std::ostream& out) {
  out << "step,t_s,order_polarization,order_pairwise,min_robot_distance_m,closest_robot_a,"
         "closest_robot_b,min_obstacle_clearance_m,clearance_robot,nearest_obstacle,formation,"
         "tailgating,none,kappa_mean_formation\n";
}

void write_metrics_row(std::ostream& out, const StepMetrics& m) {
  out << m.step << ',' << num(m.t_s) << ',' << num(m.order_polarization) << ','
      << num(m.order_pairwise) << ',' << num(m.min_robot_distance_m) << ',' << m.closest_robot_a
      << ',' << m.closest_robot_b << ',' << num(m.min_obstacle_clearance_m) << ','
      << m.clearance_robot << ',' << csv_text(m.nearest_obstacle) << ',' << m.formation << ','
      << m.tailgating << ',' << m.none << ',' << num(m.kappa_mean_formation) << '\n';
}

std::string to_json(const RunSummary& s) {
  std::string out;
  append(out, to_value(s), 0);
  return out;
}

RunSummary from_json(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message: "[json.exception.parse_error.N] parse error at line L, column C: what".
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    const std::size_t at = std::min(e.byte, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at > 0 ? at - 1 : 0), '\n');
    throw SummaryError(source + ":" + std::to_string(line) + ": expected JSON, found " +
                       (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  const Fields f(j, source, "");
  RunSummary s;
  s.outcome = outcome_of(f);
  s.reason = f.text("reason");
  s.steps = f.integer("steps");
  s.travel_time_s = f.number("travel_time_s");
  s.order_polarization = f.number("order_polarization");
  s.order_pairwise = f.number("order_pairwise");
  s.mean_speed_paper = f.number("mean_speed_paper");
  s.mean_speed = f.number("mean_speed");
  s.energy_paper = f.number("energy_paper");
  s.min_robot_distance_m = f.number("min_robot_distance_m");
  s.min_obstacle_clearance_m = f.number("min_obstacle_clearance_m");
  const nlohmann::json& collisions = f.at("collisions", "a list of collisions");
  if (!collisions.is_array()) f.fail("collisions", "a list of collisions", collisions);
  for (std::size_t i = 0; i < collisions.size(); ++i) s.collisions.push_back(collision_of(f.object("collisions", i)));
  s.lost_robots = f.ids("lost_robots");
  const nlohmann::json& losses = f.at("losses", "a list of losses");
  if (!losses.is_array()) f.fail("losses", "a list of losses", losses);
  for (std::size_t i = 0; i < losses.size(); ++i) s.losses.push_back(loss_of(f.object("losses", i)));
  s.left_arena = f.ids("left_arena");
  s.controller = f.text("controller");
  s.scenario = f.text("scenario");
  s.seed = f.unsigned_integer("seed");
  s.clock = f.text("clock");
  s.update = f.text("update");
  s.wall_time_s = f.number("wall_time_s");
  s.startup_wall_s = f.number("startup_wall_s");
  // A run without faults (and every recording made before fault injection existed) has neither.
  if (f.has("faults")) {
    const nlohmann::json& events = f.at("faults", "a list of fault events");
    if (!events.is_array()) f.fail("faults", "a list of fault events", events);
    for (std::size_t i = 0; i < events.size(); ++i) {
      const Fields e = f.object("faults", i);
      s.faults.push_back({e.number("t_s"), e.text("what")});
    }
  }
  if (f.has("links")) {
    const nlohmann::json& links = f.at("links", "a list of links");
    if (!links.is_array()) f.fail("links", "a list of links", links);
    for (std::size_t i = 0; i < links.size(); ++i) {
      const Fields e = f.object("links", i);
      LinkSummary l;
      l.from = e.endpoint("from");
      l.to = e.endpoint("to");
      l.counts.sent = e.unsigned_integer("sent");
      l.counts.delivered = e.unsigned_integer("delivered");
      l.counts.dropped = e.unsigned_integer("dropped");
      l.counts.delayed = e.unsigned_integer("delayed");
      l.counts.duplicated = e.unsigned_integer("duplicated");
      l.counts.partitioned = e.unsigned_integer("partitioned");
      s.links.push_back(l);
    }
  }
  if (f.has("rejected")) {
    const nlohmann::json& rejected = f.at("rejected", "a list of refused samples");
    if (!rejected.is_array()) f.fail("rejected", "a list of refused samples", rejected);
    for (std::size_t i = 0; i < rejected.size(); ++i) {
      const Fields e = f.object("rejected", i);
      s.rejected.push_back({e.endpoint("receiver"), e.text("sender"), e.text("reason"), e.unsigned_integer("count")});
    }
  }
  return s;
}

RunSummary read_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SummaryError(path + ": cannot read: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return from_json(text.str(), path);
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
  if (!s.links.empty()) {
    faults::LinkCounts robots, world;  // robot-robot links; links to or from the world
    for (const LinkSummary& l : s.links) (l.from == faults::kWorld || l.to == faults::kWorld ? world : robots) += l.counts;
    const auto share = [&fixed](std::uint64_t part, std::uint64_t whole) {
      return whole == 0 ? std::string("-") : fixed(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) + " %";
    };
    const auto line = [&](const faults::LinkCounts& c) {
      return std::to_string(c.sent) + " sent, " + share(c.dropped, c.sent) + " dropped (" + share(c.partitioned, c.sent) +
             " by partitions), " + share(c.delayed, c.sent) + " delayed, " + share(c.duplicated, c.sent) + " duplicated";
    };
    if (robots.sent > 0) row("robot-robot messages", line(robots));
    if (world.sent > 0) row("world-robot messages", line(world));
  }
  if (!s.rejected.empty()) {
    std::uint64_t n = 0;
    std::map<std::string, std::uint64_t> by_reason;
    for (const RejectedSummary& r : s.rejected) {
      n += r.count;
      by_reason[r.reason] += r.count;
    }
    std::string reasons;
    for (const auto& [reason, count] : by_reason) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(count);
    row("refused samples", std::to_string(n) + " (" + reasons + ")");
  }
  if (!s.faults.empty()) row("fault events", std::to_string(s.faults.size()) + " (faults.csv)");
  row("collisions", std::to_string(s.collisions.size()));
  for (const CollisionEvent& c : s.collisions) {
    std::string what = c.kind == CollisionKind::kRobotRobot
                           ? "robots " + std::to_string(c.robot) + " and " + std::to_string(c.other)
                           : "robot " + std::to_string(c.robot) + " and obstacle " +
                                 (c.other_name.empty() ? std::to_string(c.other) : c.other_name);
    row("", "t=" + fixed(c.t_s, 2) + " s  " + what + " at " + fixed(c.distance_m, 3) + " m");
  }
  if (!s.losses.empty()) row("lost robots", std::to_string(s.lost_robots.size()));
  for (const LossEvent& l : s.losses) {
    row("", "t=" + fixed(l.t_s, 2) + " s  robot " + std::to_string(l.robot) +
                (l.rejoined ? ", rejoined at t=" + fixed(l.rejoined_t_s, 2) + " s" : ""));
  }
  row("wall time", fixed(s.wall_time_s, 2) + " s" +
                       (s.startup_wall_s > 0 ? " (" + fixed(s.startup_wall_s, 2) + " s start-up)" : ""));
  return o.str();
}

}  // namespace erc

#include <filesystem>

namespace erc {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const auto fail = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RecordError(path + ": cannot write: " + why);
  };
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) fail(std::strerror(errno));
    out << text;
    if (!out.flush()) fail(std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

RunRecorder::RunRecorder(const std::string& dir, const std::string& resolved_scenario_yaml)
    : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RecordError(dir + ": cannot create directory: " + ec.message());
  write_file_atomically(dir + "/scenario.yaml", resolved_scenario_yaml);
  csv_ = std::make_unique<std::ofstream>(dir + "/steps.csv", std::ios::trunc);
  if (!*csv_) throw RecordError(dir + "/steps.csv: cannot write: " + std::strerror(errno));
  write_csv_header(*csv_);
  metrics_ = std::make_unique<std::ofstream>(dir + "/metrics.csv", std::ios::trunc);
  if (!*metrics_) throw RecordError(dir + "/metrics.csv: cannot write: " + std::strerror(errno));
  write_metrics_header(*metrics_);
}

void RunRecorder::check(std::ofstream& out, const char* file) const {
  // A stream fails when its buffer cannot be written out: errno still says why.
  if (!out) throw RecordError(dir_ + "/" + file + ": cannot write: " + std::strerror(errno));
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::add(const std::vector<StepRow>& rows, const StepMetrics& metrics) {
  for (const StepRow& row : rows) write_csv_row(*csv_, row);
  check(*csv_, "steps.csv");
  write_metrics_row(*metrics_, metrics);
  check(*metrics_, "metrics.csv");
}

void RunRecorder::finish(const RunSummary& summary) {
  csv_->flush();
  check(*csv_, "steps.csv");
  metrics_->flush();
  check(*metrics_, "metrics.csv");
  if (!summary.faults.empty()) {
    std::string events = "t_s,what\n";
    for (const faults::FaultEvent& e : summary.faults) events += num(e.t_s) + "," + csv_text(e.what) + "\n";
    write_file_atomically(dir_ + "/faults.csv", events);
  }
  write_file_atomically(dir_ + "/summary.json", to_json(summary));
}

}  // namespace erc
