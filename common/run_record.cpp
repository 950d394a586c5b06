#include "common/run_record.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <ostream>
#include <sstream>
#include <type_traits>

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

void append_number(std::string& out, double x, int significant) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  // printf's %.*g text (std::to_chars with a precision is defined as printf's), in a quarter of
  // snprintf's time: a recording writes a dozen numbers per robot and step.
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, significant);
  out.append(buf, r.ptr);
}

std::string json_number(double x, int significant) {
  std::string out;
  append_number(out, x, significant);
  return out;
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

// One key of a summary record, described once: how it is written to summary.json and read back
// with the reader's checks. A record's keys are a list of these in file order, which is the
// order they are written in (ordered_json) and checked in when read.
template <class R>
struct Field {
  std::function<void(const R&, Json&)> write;
  std::function<void(const Fields&, R&)> read;
};

template <class T>
T read_as(const Fields& f, const std::string& key) {
  if constexpr (std::is_same_v<T, double>) {
    return f.number(key);
  } else if constexpr (std::is_same_v<T, std::int64_t>) {
    return f.integer(key);
  } else if constexpr (std::is_same_v<T, int>) {
    return static_cast<int>(f.integer(key));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return f.unsigned_integer(key);
  } else if constexpr (std::is_same_v<T, bool>) {
    return f.flag(key);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return f.text(key);
  } else {
    static_assert(std::is_same_v<T, std::vector<int>>);
    return f.ids(key);
  }
}

// A key holding one member as it is.
template <class R, class T>
Field<R> plain(std::string key, T R::*member) {
  return {[=](const R& r, Json& j) { j[key] = r.*member; },
          [=](const Fields& f, R& r) { r.*member = read_as<T>(f, key); }};
}

// A count written only when it is not 0, and 0 when absent: a key added later leaves the
// summaries of runs that never count it as they were, and older summaries readable.
template <class R>
Field<R> count_if_any(std::string key, std::uint64_t R::*member) {
  return {[=](const R& r, Json& j) {
            if (r.*member != 0) j[key] = r.*member;
          },
          [=](const Fields& f, R& r) { r.*member = f.has(key) ? f.unsigned_integer(key) : 0; }};
}

// A link's end: a robot id, or "world".
template <class R>
Field<R> endpoint(std::string key, int R::*member) {
  return {[=](const R& r, Json& j) { j[key] = endpoint_value(r.*member); },
          [=](const Fields& f, R& r) { r.*member = f.endpoint(key); }};
}

// The keys of a member record, in the same object as the record's own.
template <class R, class M>
std::vector<Field<R>> within(M R::*member, const std::vector<Field<M>>& fields) {
  std::vector<Field<R>> out;
  for (const Field<M>& field : fields) {
    out.push_back({[=](const R& r, Json& j) { field.write(r.*member, j); },
                   [=](const Fields& f, R& r) { field.read(f, r.*member); }});
  }
  return out;
}

// A list of records, one object each; `what` names it in errors. An optional list is written
// only when it has items (a summary without faults keeps the keys it always had).
template <class R, class Item>
Field<R> list(std::string key, std::vector<Item> R::*member, const std::vector<Field<Item>>& item_fields, std::string what,
              bool optional = false) {
  return {[=](const R& r, Json& j) {
            if (optional && (r.*member).empty()) return;
            j[key] = Json::array();
            for (const Item& item : r.*member) {
              Json e;
              for (const Field<Item>& field : item_fields) field.write(item, e);
              j[key].push_back(e);
            }
          },
          [=](const Fields& f, R& r) {
            if (optional && !f.has(key)) return;
            const nlohmann::json& items = f.at(key, what);
            if (!items.is_array()) f.fail(key, what, items);
            for (std::size_t i = 0; i < items.size(); ++i) {
              const Fields e = f.object(key, i);
              Item item;
              for (const Field<Item>& field : item_fields) field.read(e, item);
              (r.*member).push_back(std::move(item));
            }
          }};
}

const std::vector<Field<CollisionEvent>>& collision_fields() {
  static const std::vector<Field<CollisionEvent>> fields = {
      plain("t_s", &CollisionEvent::t_s),
      plain("step", &CollisionEvent::step),
      {[](const CollisionEvent& c, Json& j) { j["kind"] = to_string(c.kind); },
       [](const Fields& f, CollisionEvent& c) {
         const std::string kind = f.text("kind");
         if (kind != "robot_robot" && kind != "robot_obstacle") f.fail(f.key_path("kind"), "robot_robot or robot_obstacle", kind);
         c.kind = kind == "robot_robot" ? CollisionKind::kRobotRobot : CollisionKind::kRobotObstacle;
       }},
      // The robots touching: both of a robot-robot contact; else the robot, with the obstacle
      // under keys of its own.
      {[](const CollisionEvent& c, Json& j) {
         j["robots"] = Json::array({c.robot});
         if (c.kind == CollisionKind::kRobotRobot) {
           j["robots"].push_back(c.other);
         } else {
           j["obstacle"] = c.other;
           j["obstacle_name"] = c.other_name;
         }
       },
       [](const Fields& f, CollisionEvent& c) {
         const std::vector<int> robots = f.ids("robots");
         const std::size_t expected = c.kind == CollisionKind::kRobotRobot ? 2 : 1;
         if (robots.size() != expected) f.fail(f.key_path("robots"), expected == 2 ? "two robot ids" : "one robot id", robots);
         c.robot = robots[0];
         if (c.kind == CollisionKind::kRobotRobot) {
           c.other = robots[1];
         } else {
           c.other = static_cast<int>(f.integer("obstacle"));
           c.other_name = f.text("obstacle_name");
         }
       }},
      plain("distance_m", &CollisionEvent::distance_m),
  };
  return fields;
}

const std::vector<Field<LossEvent>>& loss_fields() {
  static const std::vector<Field<LossEvent>> fields = {
      plain("robot", &LossEvent::robot),
      plain("step", &LossEvent::step),
      plain("t_s", &LossEvent::t_s),
      // When it came back, only if it did.
      {[](const LossEvent& l, Json& j) {
         j["rejoined"] = l.rejoined;
         if (!l.rejoined) return;
         j["rejoined_step"] = l.rejoined_step;
         j["rejoined_t_s"] = l.rejoined_t_s;
       },
       [](const Fields& f, LossEvent& l) {
         l.rejoined = f.flag("rejoined");
         if (!l.rejoined) return;
         l.rejoined_step = f.integer("rejoined_step");
         l.rejoined_t_s = f.number("rejoined_t_s");
       }},
  };
  return fields;
}

const std::vector<Field<faults::LinkCounts>>& link_count_fields() {
  using C = faults::LinkCounts;
  static const std::vector<Field<C>> fields = {
      plain("sent", &C::sent),           plain("delivered", &C::delivered),   plain("dropped", &C::dropped),
      plain("delayed", &C::delayed),     plain("duplicated", &C::duplicated), plain("partitioned", &C::partitioned),
      // Only in runs whose links reordered (jitter): summaries from before it was counted have none.
      count_if_any("overtaken", &C::overtaken),
  };
  return fields;
}

const std::vector<Field<LinkSummary>>& link_fields() {
  static const std::vector<Field<LinkSummary>> fields = [] {
    std::vector<Field<LinkSummary>> f = {endpoint("from", &LinkSummary::from), endpoint("to", &LinkSummary::to)};
    for (Field<LinkSummary>& c : within(&LinkSummary::counts, link_count_fields())) f.push_back(std::move(c));
    return f;
  }();
  return fields;
}

const std::vector<Field<RunSummary>>& summary_fields() {
  using S = RunSummary;
  using faults::FaultEvent;
  static const std::vector<Field<FaultEvent>> fault_fields = {plain("t_s", &FaultEvent::t_s), plain("what", &FaultEvent::what)};
  static const std::vector<Field<RejectedSummary>> rejected_fields = {
      endpoint("receiver", &RejectedSummary::receiver), plain("sender", &RejectedSummary::sender),
      plain("reason", &RejectedSummary::reason), plain("count", &RejectedSummary::count)};
  static const std::vector<Field<S>> fields = {
      {[](const S& s, Json& j) { j["outcome"] = to_string(s.outcome); },
       [](const Fields& f, S& s) {
         const std::string name = f.text("outcome");
         for (Outcome o : {Outcome::kRunning, Outcome::kSuccess, Outcome::kCollision, Outcome::kTimeout,
                           Outcome::kAgentLost, Outcome::kInterrupted}) {
           if (name == to_string(o)) {
             s.outcome = o;
             return;
           }
         }
         f.fail("outcome", "one of running, success, collision, timeout, agent_lost, interrupted", name);
       }},
      plain("reason", &S::reason),
      plain("steps", &S::steps),
      plain("travel_time_s", &S::travel_time_s),
      plain("order_polarization", &S::order_polarization),
      plain("order_pairwise", &S::order_pairwise),
      plain("mean_speed_paper", &S::mean_speed_paper),
      plain("mean_speed", &S::mean_speed),
      plain("energy_paper", &S::energy_paper),
      plain("min_robot_distance_m", &S::min_robot_distance_m),
      plain("min_obstacle_clearance_m", &S::min_obstacle_clearance_m),
      list("collisions", &S::collisions, collision_fields(), "a list of collisions"),
      plain("lost_robots", &S::lost_robots),
      list("losses", &S::losses, loss_fields(), "a list of losses"),
      plain("left_arena", &S::left_arena),
      plain("controller", &S::controller),
      plain("scenario", &S::scenario),
      plain("seed", &S::seed),
      plain("clock", &S::clock),
      plain("update", &S::update),
      plain("wall_time_s", &S::wall_time_s),
      plain("startup_wall_s", &S::startup_wall_s),
      // A run without faults (and every recording made before fault injection existed) has
      // none of these.
      list("faults", &S::faults, fault_fields, "a list of fault events", true),
      list("links", &S::links, link_fields(), "a list of links", true),
      list("rejected", &S::rejected, rejected_fields, "a list of refused samples", true),
  };
  return fields;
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
  // The row as one string, written at once: a stream insertion per field was most of its cost.
  std::string row = std::to_string(r.robot) + ',' + std::to_string(r.step) + ',';
  append_number(row, r.t_s);
  for (const Vec3* v : {&r.p, &r.v, &r.u}) {
    for (int axis = 0; axis < 3; ++axis) {
      row += ',';
      append_number(row, (*v)[axis]);
    }
  }
  row += ',';
  row += r.braking ? "braking" : to_string(r.mode);
  row += ',';
  append_number(row, r.kappa);
  row += ',' + std::to_string(r.leader) + '\n';
  out.write(row.data(), static_cast<std::streamsize>(row.size()));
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
  Json j;
  for (const Field<RunSummary>& field : summary_fields()) field.write(s, j);
  std::string out;
  append(out, j, 0);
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
  for (const Field<RunSummary>& field : summary_fields()) field.read(f, s);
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
             " by partitions), " + share(c.overtaken, c.sent) + " overtaken, " + share(c.delayed, c.sent) + " delayed, " +
             share(c.duplicated, c.sent) + " duplicated";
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
