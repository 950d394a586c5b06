#include "tools/monitor/replay.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "common/process_faults.h"

namespace erc::monitor {
namespace {

// The header lines the recorder writes (common/run_record.cpp).
std::string header_of(void (*write)(std::ostream&)) {
  std::ostringstream o;
  write(o);
  std::string h = o.str();
  while (!h.empty() && (h.back() == '\n' || h.back() == '\r')) h.pop_back();
  return h;
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back() += c;
  }
  return out;
}

// A CSV file read line by line: fields of one line, with the line number for errors.
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source, std::string header)
      : in_(in), source_(std::move(source)), names_(split_fields(header)) {
    std::string line;
    if (!next_line(line)) {
      line_ = 1;
      fail("expected the header \"" + header + "\", found an empty file");
    }
    if (line != header) fail("expected the header \"" + header + "\", found \"" + line + "\"");
  }

  // The next data line's fields; false at the end.
  bool next(std::vector<std::string>& fields) {
    std::string line;
    do {
      if (!next_line(line)) return false;
    } while (line.empty());
    fields = split(line);
    if (fields.size() != names_.size()) {
      fail("expected " + std::to_string(names_.size()) + " columns, found " + std::to_string(fields.size()));
    }
    return true;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ReplayError(source_ + ":" + std::to_string(line_) + ": " + what);
  }
  [[noreturn]] void bad(const std::vector<std::string>& f, std::size_t column, const char* expected) const {
    fail(names_[column] + ": expected " + expected + ", found \"" + f[column] + "\"");
  }

  // null: not finite (the recorder writes non-finite numbers so).
  double number(const std::vector<std::string>& f, std::size_t column) const {
    const std::string& s = f[column];
    if (s == "null") return std::numeric_limits<double>::quiet_NaN();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x)) bad(f, column, "a number");
    return x;
  }
  std::int64_t integer(const std::vector<std::string>& f, std::size_t column) const {
    const std::string& s = f[column];
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) bad(f, column, "an integer");
    return x;
  }

 private:
  bool next_line(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }

  // Fields, "..." ones holding commas and doubled quotes.
  std::vector<std::string> split(const std::string& line) const {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c != '"') out.back() += c;
        else if (i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
        else quoted = false;
      } else if (c == '"' && out.back().empty()) {
        quoted = true;
      } else if (c == ',') {
        out.emplace_back();
      } else {
        out.back() += c;
      }
    }
    if (quoted) fail("expected a closing quote, found the end of the line");
    return out;
  }

  std::istream& in_;
  std::string source_;
  std::vector<std::string> names_;
  long line_ = 0;
};

}  // namespace

std::vector<StepRow> read_steps_csv(std::istream& in, const std::string& source) {
  CsvReader csv(in, source, header_of(write_csv_header));
  std::vector<StepRow> rows;
  std::vector<std::string> f;
  while (csv.next(f)) {
    StepRow r;
    r.robot = static_cast<int>(csv.integer(f, 0));
    r.step = csv.integer(f, 1);
    r.t_s = csv.number(f, 2);
    r.p = Vec3(csv.number(f, 3), csv.number(f, 4), csv.number(f, 5));
    r.v = Vec3(csv.number(f, 6), csv.number(f, 7), csv.number(f, 8));
    r.u = Vec3(csv.number(f, 9), csv.number(f, 10), csv.number(f, 11));
    const std::string& mode = f[12];
    if (mode == "formation") r.mode = Mode::kFormation;
    else if (mode == "tailgating") r.mode = Mode::kTailgating;
    else if (mode == "none") r.mode = Mode::kNone;
    else if (mode == "braking") r.mode = Mode::kNone, r.braking = true;
    else csv.bad(f, 12, "formation, tailgating, none or braking");
    r.kappa = csv.number(f, 13);
    r.leader = static_cast<int>(csv.integer(f, 14));
    if (!rows.empty() && r.step < rows.back().step) csv.bad(f, 1, ("a step >= " + std::to_string(rows.back().step)).c_str());
    if (!std::isfinite(r.t_s)) csv.bad(f, 2, "a number");
    rows.push_back(r);
  }
  if (rows.empty()) throw ReplayError(source + ": expected rows after the header, found none");
  return rows;
}

std::vector<StepMetrics> read_metrics_csv(std::istream& in, const std::string& source) {
  CsvReader csv(in, source, header_of(write_metrics_header));
  std::vector<StepMetrics> rows;
  std::vector<std::string> f;
  while (csv.next(f)) {
    StepMetrics m;
    m.step = csv.integer(f, 0);
    m.t_s = csv.number(f, 1);
    m.order_polarization = csv.number(f, 2);
    m.order_pairwise = csv.number(f, 3);
    m.min_robot_distance_m = csv.number(f, 4);
    m.closest_robot_a = static_cast<int>(csv.integer(f, 5));
    m.closest_robot_b = static_cast<int>(csv.integer(f, 6));
    m.min_obstacle_clearance_m = csv.number(f, 7);
    m.clearance_robot = static_cast<int>(csv.integer(f, 8));
    m.nearest_obstacle = f[9];
    m.formation = static_cast<int>(csv.integer(f, 10));
    m.tailgating = static_cast<int>(csv.integer(f, 11));
    m.none = static_cast<int>(csv.integer(f, 12));
    m.kappa_mean_formation = csv.number(f, 13);
    if (!rows.empty() && m.step <= rows.back().step) {
      csv.bad(f, 0, ("a step > " + std::to_string(rows.back().step)).c_str());
    }
    rows.push_back(m);
  }
  return rows;
}

std::vector<faults::FaultEvent> read_faults_csv(std::istream& in, const std::string& source) {
  CsvReader csv(in, source, "t_s,what");
  std::vector<faults::FaultEvent> events;
  std::vector<std::string> f;
  while (csv.next(f)) {
    const double t = csv.number(f, 0);
    if (!std::isfinite(t)) csv.bad(f, 0, "a number");
    if (f[1].empty()) csv.bad(f, 1, "a description");
    events.push_back({t, f[1]});
  }
  return events;
}

std::vector<ReplayStep> replay_steps(const Scenario& scenario, const RunSummary& summary,
                                     const std::vector<StepRow>& rows,
                                     const std::vector<StepMetrics>& metrics) {
  std::map<std::int64_t, const StepMetrics*> by_step;
  for (const StepMetrics& m : metrics) by_step[m.step] = &m;
  std::vector<ReplayStep> out;
  double run_min_distance = std::numeric_limits<double>::quiet_NaN();
  double run_min_clearance = run_min_distance;
  double polarization_sum = 0.0, pairwise_sum = 0.0;
  long counted = 0;
  for (std::size_t i = 0; i < rows.size();) {
    ReplayStep s;
    s.step = rows[i].step;
    s.t_s = rows[i].t_s;
    for (; i < rows.size() && rows[i].step == s.step; ++i) {
      const StepRow& r = rows[i];
      if (r.braking) continue;
      // Each restart the scenario's process faults made by now is a new agent; a step without a
      // state is a gap in the sequence.
      const auto incarnation = 1 + static_cast<std::uint64_t>(agent_status(scenario.faults.processes, r.robot, r.t_s).restarts);
      s.states.push_back({r.robot, incarnation, static_cast<std::uint64_t>(r.step) + 1, r.step, r.p, r.v, r.mode, r.kappa, r.leader});
    }
    const auto m = by_step.find(s.step);
    if (m == by_step.end()) {
      throw ReplayError("metrics.csv: expected a row for step " + std::to_string(s.step) +
                        " (steps.csv has one), found none");
    }
    const StepMetrics& mt = *m->second;
    StatusSample& st = s.status;
    st.scenario = summary.scenario.empty() ? scenario.name : summary.scenario;
    st.realtime = summary.clock == "realtime";
    st.step = s.step;
    st.sim_time_s = s.t_s;
    st.step_s = scenario.step_s;
    st.phase = Phase::kRunning;
    st.robots_expected = scenario.robot_count();
    st.min_robot_distance_m = mt.min_robot_distance_m;
    st.min_obstacle_clearance_m = mt.min_obstacle_clearance_m;
    run_min_distance = std::fmin(run_min_distance, mt.min_robot_distance_m);
    run_min_clearance = std::fmin(run_min_clearance, mt.min_obstacle_clearance_m);
    st.run_min_robot_distance_m = run_min_distance;
    st.run_min_obstacle_clearance_m = run_min_clearance;
    st.order_polarization = mt.order_polarization;
    st.order_pairwise = mt.order_pairwise;
    if (s.step >= 1) {  // the run's means are over steps k >= 1
      polarization_sum += mt.order_polarization;
      pairwise_sum += mt.order_pairwise;
      ++counted;
    }
    if (counted > 0) {
      st.run_order_polarization = polarization_sum / counted;
      st.run_order_pairwise = pairwise_sum / counted;
    }
    for (const CollisionEvent& c : summary.collisions) {
      if (c.step <= s.step) st.collisions.push_back(c);
    }
    for (const LossEvent& l : summary.losses) {
      const bool lost = l.step <= s.step && !(l.rejoined && l.rejoined_step <= s.step);
      if (lost && std::find(st.lost_robots.begin(), st.lost_robots.end(), l.robot) == st.lost_robots.end()) {
        st.lost_robots.push_back(l.robot);
      }
    }
    st.robots_alive = st.robots_expected - static_cast<int>(st.lost_robots.size());
    out.push_back(std::move(s));
  }
  out.back().status.phase = Phase::kEnded;
  out.back().status.outcome = summary.outcome;
  std::map<int, LinkReportSample> reports;
  for (const LinkSummary& l : summary.links) {
    LinkReportSample& r = reports[l.to];
    r.receiver = l.to;
    r.links.push_back({l.from, l.counts, -1.0});
  }
  for (auto& [to, r] : reports) out.back().link_reports.push_back(std::move(r));
  return out;
}

Recording read_recording(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw ReplayError(dir + ": expected a run directory (written with --record), found " +
                      (fs::exists(dir, ec) ? "something else" : "nothing"));
  }
  const auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  const auto open = [&](const std::string& p) {
    std::ifstream in(p);
    if (!in) throw ReplayError(p + ": expected a file of the recording, found none (or unreadable)");
    return in;
  };
  Recording rec;
  try {
    rec.scenario = load_scenario(path("scenario.yaml"));
  } catch (const std::exception& e) {
    throw ReplayError(e.what());
  }
  try {
    rec.summary = read_summary(path("summary.json"));
  } catch (const SummaryError& e) {
    throw ReplayError(e.what());
  }
  std::ifstream steps = open(path("steps.csv"));
  const std::vector<StepRow> rows = read_steps_csv(steps, path("steps.csv"));
  std::ifstream metrics = open(path("metrics.csv"));
  const std::vector<StepMetrics> metric_rows = read_metrics_csv(metrics, path("metrics.csv"));
  if (fs::exists(path("faults.csv"), ec)) {
    std::ifstream faults_in = open(path("faults.csv"));
    rec.fault_events = read_faults_csv(faults_in, path("faults.csv"));
  }
  rec.steps = replay_steps(rec.scenario, rec.summary, rows, metric_rows);
  return rec;
}

ReplayCursor::ReplayCursor(const Recording& recording, double speed)
    : recording_(recording), speed_(speed), position_s_(recording.steps.front().t_s), model_now_s_(position_s_) {}

double ReplayCursor::advance(double wall_s, bool paused, MonitorModel& model) {
  if (!paused) position_s_ += wall_s * speed_;
  for (; next_ < recording_.steps.size() && recording_.steps[next_].t_s <= position_s_; ++next_) {
    const ReplayStep& step = recording_.steps[next_];
    // The world's status first, so that events of the step carry its sim time.
    model.tick(step.t_s);
    model.on_status(step.status, step.t_s);
    for (const StateSample& st : step.states) model.on_state(st, step.t_s);
    for (const LinkReportSample& r : step.link_reports) model.on_links(r, step.t_s);
    model_now_s_ = step.t_s;
  }
  return model_now_s_;
}

}  // namespace erc::monitor
