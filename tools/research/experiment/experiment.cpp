#include "tools/research/experiment/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <sstream>

#include "agent/controller_params.h"
#include "common/formation.h"
#include "common/yaml_reader.h"

namespace erc::experiment {
namespace {

// The plan's scenarios read the same presets as its --preset.
ScenarioSources sources_of(const Presets& presets) {
  return {[&presets]() -> const Presets& { return presets; }, &agent::controller_catalog()};
}

std::string lower_name(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  }
  return s;
}

}  // namespace

Plan load_plan(const std::string& path) {
  const yaml::Node root = yaml::parse_file(path);
  if (root.kind != yaml::Node::Kind::kMap) {
    yaml::fail(root.loc, "(top level)", "a mapping of scenarios, controllers, ...", yaml::describe(root));
  }
  const yaml::MapView top(root, "", {"scenarios", "controllers", "presets", "trials", "seed", "start", "set"});
  Plan plan;
  plan.scenarios = yaml::as_string_list(top.need("scenarios", "a list of scenario files"), "scenarios",
                                          "a list of scenario files", "a scenario file");
  // Scenario paths are relative to the plan file.
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  for (std::string& s : plan.scenarios) {
    if (!s.empty() && s[0] != '/') s = dir + "/" + s;
  }
  if (const yaml::Node* n = top.find("controllers")) {
    plan.controllers = yaml::as_string_list(*n, "controllers", "a list of controller names", "a controller name");
  }
  if (const yaml::Node* n = top.find("presets")) {
    plan.presets = yaml::as_string_list(*n, "presets", "a list of preset names", "a preset name");
  }
  if (const yaml::Node* n = top.find("trials")) {
    plan.trials = static_cast<int>(yaml::as_int(*n, "trials", 1, 1000000, "a trial count from 1 to 1000000"));
  }
  if (const yaml::Node* n = top.find("seed")) plan.seed = yaml::as_uint64(*n, "seed");
  if (const yaml::Node* n = top.find("set")) {
    plan.set = yaml::as_string_list(*n, "set", "a list of overrides", "an override key=value");
  }
  if (const yaml::Node* n = top.find("start")) {
    const yaml::MapView start(*n, "start", {"jitter_m", "random"});
    const yaml::Node* jitter = start.find("jitter_m");
    const yaml::Entry* random = start.entry("random");
    if (jitter && random) yaml::fail(random->key_loc, "start.random", "start.jitter_m or start.random", "both");
    if (jitter) {
      plan.start.kind = StartPerturbation::Kind::kJitter;
      plan.start.jitter_m = yaml::as_number(*jitter, "start.jitter_m", yaml::kPositive);
    }
    if (random) {
      plan.start.kind = StartPerturbation::Kind::kRandom;
      const yaml::MapView r(random->value, "start.random", {"x", "y", "min_separation_m"});
      if (const yaml::Node* x = r.find("x")) {
        std::tie(plan.start.x_min, plan.start.x_max) = yaml::as_interval(*x, "start.random.x");
      }
      if (const yaml::Node* y = r.find("y")) {
        std::tie(plan.start.y_min, plan.start.y_max) = yaml::as_interval(*y, "start.random.y");
      }
      if (const yaml::Node* m = r.find("min_separation_m")) {
        plan.start.min_separation_m = yaml::as_number(*m, "start.random.min_separation_m", yaml::kPositive);
      }
    }
  }
  return plan;
}

std::string Trial::id() const {
  char n[16];
  std::snprintf(n, sizeof n, "%03d", index);
  const std::string cell_part = cell_index < 0 ? "" : "__c" + std::to_string(cell_index);
  return lower_name(scenario_name) + "__" + lower_name(controller) + "__" + lower_name(preset) + cell_part + "__" + n;
}

std::string Trial::cell_label() const {
  // The key's last part is enough to tell the cells apart: "loss=0.2, delay_ms=100".
  std::string out;
  for (const std::string& o : cell) {
    const std::size_t eq = o.find('=');
    const std::size_t dot = o.rfind('.', eq);
    out += (out.empty() ? "" : ", ") + (dot == std::string::npos ? o : o.substr(dot + 1));
  }
  return out;
}

Sweep parse_sweep(const std::string& text) {
  const std::string origin = "--sweep " + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(origin + ": expected KEY=V1,V2,..., found " + (eq == 0 ? "no key" : "no \"=\""));
  }
  Sweep sweep{text.substr(0, eq), {}};
  std::string value;
  int depth = 0;  // inside [...] or {...}: a comma belongs to the value
  for (const char ch : text.substr(eq + 1) + ",") {
    if (ch == ',' && depth == 0) {
      if (value.empty()) throw ScenarioError(origin + ": " + sweep.key + ": expected a value between every two commas, found an empty one");
      sweep.values.push_back(value);
      value.clear();
      continue;
    }
    if (ch == '[' || ch == '{') ++depth;
    if (ch == ']' || ch == '}') --depth;
    value += ch;
  }
  return sweep;
}

std::vector<Overrides> sweep_cells(const std::vector<Sweep>& sweeps) {
  std::vector<Overrides> cells{{}};
  for (const Sweep& sweep : sweeps) {
    std::vector<Overrides> next;
    for (const Overrides& cell : cells) {
      for (const std::string& v : sweep.values) {
        Overrides c = cell;
        c.push_back(sweep.key + "=" + v);
        next.push_back(std::move(c));
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::vector<Trial> expand(const Plan& plan, const Presets& preset_table) {
  std::vector<Trial> out;
  const std::vector<std::string> presets = plan.presets.empty() ? std::vector<std::string>{"paper"} : plan.presets;
  for (const std::string& file : plan.scenarios) {
    const Scenario base = load_scenario(file, {}, sources_of(preset_table));
    const std::vector<std::string> controllers =
        plan.controllers.empty() ? std::vector<std::string>{base.controller.name.text()} : plan.controllers;
    for (const std::string& c : controllers) {
      for (const std::string& p : presets) {
        const std::vector<Overrides> cells = sweep_cells(plan.sweeps);
        for (std::size_t cell = 0; cell < cells.size(); ++cell) {
          for (int i = 0; i < plan.trials; ++i) {
            Trial t;
            t.scenario_file = file;
            t.scenario_name = base.name;
            t.controller = c;
            t.preset = p;
            t.index = i;
            t.cell = cells[cell];
            t.cell_index = plan.sweeps.empty() ? -1 : static_cast<int>(cell);
            // Trial i has the same seed in every group: the same starts for every controller.
            t.seed = plan.seed * 1000003ULL + static_cast<std::uint64_t>(i);
            out.push_back(t);
          }
        }
      }
    }
  }
  return out;
}

std::vector<Vec3> perturbed_starts(const std::vector<Vec3>& nominal, const StartPerturbation& p,
                                   std::uint64_t seed) {
  std::mt19937_64 gen(seed ^ 0x5DEECE66DULL);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen() >> 11) * 0x1.0p-53);
  };
  std::vector<Vec3> out = nominal;
  if (p.kind == StartPerturbation::Kind::kJitter) {
    // A draw that puts two robots closer than the contact distance is drawn again: a start in
    // contact is no trial of the controller.
    for (int attempt = 0; attempt < 10000; ++attempt) {
      out = nominal;
      for (Vec3& s : out) {
        s.x() += uniform(-p.jitter_m, p.jitter_m);
        s.y() += uniform(-p.jitter_m, p.jitter_m);
      }
      double gap = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < out.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) gap = std::min(gap, (out[i] - out[j]).norm());
      }
      if (gap >= p.contact_m) return out;
    }
    throw std::runtime_error("cannot jitter the starts without putting robots in contact");
  } else if (p.kind == StartPerturbation::Kind::kRandom) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      bool placed = false;
      for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
        const Vec3 c(uniform(p.x_min, p.x_max), uniform(p.y_min, p.y_max), nominal[i].z());
        placed = true;
        for (std::size_t j = 0; j < i; ++j) placed = placed && (c - out[j]).norm() >= p.min_separation_m;
        if (placed) out[i] = c;
      }
      if (!placed) {
        throw std::runtime_error("cannot place " + std::to_string(out.size()) + " robots " +
                                 std::to_string(p.min_separation_m) + " m apart in the start region");
      }
    }
  }
  return out;
}

Scenario trial_scenario(const Plan& plan, const Presets& presets, const Trial& t) {
  Overrides o;
  const auto preset = presets.find(t.preset);
  if (preset == presets.end()) {
    std::string known;
    for (const auto& kv : presets) known += (known.empty() ? "" : ", ") + kv.first;
    throw ScenarioError("--preset " + t.preset + ": expected one of " + known + ", found " + t.preset);
  }
  o = preset->second.set;
  o.push_back("controller.name=" + t.controller);
  o.insert(o.end(), plan.set.begin(), plan.set.end());
  o.insert(o.end(), t.cell.begin(), t.cell.end());
  Scenario s = load_scenario(t.scenario_file, o, sources_of(presets));
  std::vector<Vec3> nominal;
  for (const RobotSpec& r : s.robots) nominal.push_back(r.start);
  StartPerturbation p = plan.start;
  p.contact_m = 2.0 * s.radius_m;
  const std::vector<Vec3> starts = perturbed_starts(nominal, p, t.seed);
  for (std::size_t i = 0; i < s.robots.size(); ++i) s.robots[i].start = starts[i];
  s.seed = t.seed;
  // Every trial draws its own network faults, reproducibly from the scenario's fault seed.
  s.faults.network.seed = s.faults.network.seed * 1000003ULL + t.seed;
  return s;
}

std::optional<RunSummary> read_summary_json(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  // A summary that cannot be read (half written, or from a build that lacked a field of today's)
  // is no error here: its trial is simply run again.
  try {
    return read_summary(path);
  } catch (const SummaryError&) {
    return std::nullopt;
  }
}

Interval wilson95(int k, int n) {
  if (n == 0) return {0, 0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n;
  const double denom = 1 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {
const std::vector<std::string> kMetricNames = {"order", "order_pairwise", "mean_speed_paper", "mean_speed",
                                               "travel_time", "energy", "min_robot_distance", "min_clearance"};
std::vector<double> metric_values(const RunSummary& s) {
  return {s.order_polarization, s.order_pairwise, s.mean_speed_paper, s.mean_speed,
          s.travel_time_s,      s.energy_paper,   s.min_robot_distance_m, s.min_obstacle_clearance_m};
}
std::string f(double x, int digits) {
  if (!std::isfinite(x)) return "";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}
}  // namespace

std::vector<GroupStats> aggregate(const std::vector<TrialResult>& results) {
  std::vector<GroupStats> groups;
  std::map<std::string, std::vector<const TrialResult*>> by_group;
  std::vector<std::string> order;
  for (const TrialResult& r : results) {
    const std::string key =
        r.trial.scenario_name + "\x1f" + r.trial.controller + "\x1f" + r.trial.preset + "\x1f" + r.trial.cell_label();
    if (!by_group.count(key)) order.push_back(key);
    by_group[key].push_back(&r);
  }
  for (const std::string& key : order) {
    const auto& rs = by_group[key];
    GroupStats g;
    g.scenario = rs[0]->trial.scenario_name;
    g.controller = rs[0]->trial.controller;
    g.preset = rs[0]->trial.preset;
    g.cell = rs[0]->trial.cell_label();
    std::vector<std::vector<double>> values(kMetricNames.size());
    g.min_robot_distance_min = g.min_clearance_min = std::numeric_limits<double>::infinity();
    for (const TrialResult* r : rs) {
      ++g.trials;
      if (!r->ok) {
        ++g.errors;
        continue;
      }
      const RunSummary& s = r->summary;
      g.min_robot_distance_min = std::min(g.min_robot_distance_min, s.min_robot_distance_m);
      g.min_clearance_min = std::min(g.min_clearance_min, s.min_obstacle_clearance_m);
      switch (s.outcome) {
        case Outcome::kSuccess: {
          ++g.successes;
          if (!s.left_arena.empty()) ++g.successes_outside_arena;
          const std::vector<double> v = metric_values(s);
          for (std::size_t i = 0; i < v.size(); ++i) values[i].push_back(v[i]);
          break;
        }
        case Outcome::kCollision:
          ++g.collisions;
          if (!s.collisions.empty() && s.collisions[0].kind == CollisionKind::kRobotRobot) ++g.robot_collisions;
          else ++g.obstacle_collisions;
          break;
        case Outcome::kTimeout: ++g.timeouts; break;
        case Outcome::kAgentLost: ++g.agent_lost; break;
        default: ++g.errors; break;
      }
    }
    g.ci = wilson95(g.successes, g.trials);
    for (std::size_t i = 0; i < kMetricNames.size(); ++i) {
      const auto& v = values[i];
      double mean = std::numeric_limits<double>::quiet_NaN(), sd = mean;
      if (!v.empty()) {
        mean = 0;
        for (double x : v) mean += x;
        mean /= v.size();
        double ss = 0;
        for (double x : v) ss += (x - mean) * (x - mean);
        sd = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
      }
      g.metrics[kMetricNames[i]] = {mean, sd};
    }
    groups.push_back(g);
  }
  return groups;
}

std::string table_csv(const std::vector<GroupStats>& groups) {
  std::ostringstream o;
  o << "scenario,controller,preset,trials,successes,collisions,robot_collisions,obstacle_collisions,"
       "timeouts,agent_lost,errors,success_rate,ci_low,ci_high";
  for (const std::string& m : kMetricNames) o << ',' << m << "_mean," << m << "_sd";
  // A swept experiment's rows end with their cell.
  const bool swept = std::any_of(groups.begin(), groups.end(), [](const GroupStats& g) { return !g.cell.empty(); });
  o << ",min_robot_distance_min,min_clearance_min,successes_outside_arena" << (swept ? ",cell" : "") << "\n";
  for (const GroupStats& g : groups) {
    o << g.scenario << ',' << g.controller << ',' << g.preset << ',' << g.trials << ',' << g.successes << ','
      << g.collisions << ',' << g.robot_collisions << ',' << g.obstacle_collisions << ',' << g.timeouts << ','
      << g.agent_lost << ',' << g.errors << ',' << f(g.trials ? double(g.successes) / g.trials : 0, 4) << ','
      << f(g.ci.low, 4) << ',' << f(g.ci.high, 4);
    for (const std::string& m : kMetricNames) {
      o << ',' << f(g.metrics.at(m).first, 6) << ',' << f(g.metrics.at(m).second, 6);
    }
    o << ',' << f(g.min_robot_distance_min, 4) << ',' << f(g.min_clearance_min, 4) << ',' << g.successes_outside_arena
      << (swept ? ",\"" + g.cell + "\"" : "") << '\n';  // a cell's label holds commas (and never a quote)
  }
  return o.str();
}

std::string table_md(const std::vector<GroupStats>& groups, const Plan& plan) {
  std::ostringstream o;
  const char* start = plan.start.kind == StartPerturbation::Kind::kJitter ? "start jitter"
                      : plan.start.kind == StartPerturbation::Kind::kRandom ? "random starts"
                                                                            : "fixed starts";
  // A sweep adds its cell and the smallest robot-robot distance of any trial to every row.
  const bool swept = !plan.sweeps.empty();
  o << "| Configuration | Method | Preset |" << (swept ? " Cell |" : "")
    << " Success (95 % CI) | Order Φ | Mean speed (m/s) | Travel time (s) | Mean energy (m²/s³) | Failures | Outside arena |"
    << (swept ? " Min robot distance (m) |" : "") << "\n";
  o << "|---|---|---|" << (swept ? "---|" : "") << "---|---|---|---|---|---|---|" << (swept ? "---|" : "") << "\n";
  auto pm = [](const std::pair<double, double>& v, int digits) {
    return std::isfinite(v.first) ? f(v.first, digits) + " ± " + f(v.second, digits) : std::string("–");
  };
  for (const GroupStats& g : groups) {
    std::string failures;
    auto add = [&](int n, const char* what) {
      if (n > 0) failures += (failures.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    };
    add(g.robot_collisions, "robot-robot");
    add(g.obstacle_collisions, "robot-obstacle");
    add(g.timeouts, "timeout");
    add(g.agent_lost, "agent lost");
    add(g.errors, "error");
    o << "| " << g.scenario << " | " << g.controller << " | " << g.preset << " | " << (swept ? g.cell + " | " : "")
      << g.successes << "/" << g.trials
      << " (" << f(100 * g.ci.low, 0) << "–" << f(100 * g.ci.high, 0) << " %) | " << pm(g.metrics.at("order"), 4)
      << " | " << pm(g.metrics.at("mean_speed_paper"), 4) << " | " << pm(g.metrics.at("travel_time"), 2) << " | "
      << pm(g.metrics.at("energy"), 1) << " | " << (failures.empty() ? "–" : failures) << " | "
      << (g.successes_outside_arena ? std::to_string(g.successes_outside_arena) : "–") << " |"
      << (swept ? " " + f(g.min_robot_distance_min, 3) + " |" : "") << "\n";
  }
  o << "\n" << plan.trials << " trials per row, " << start;
  if (plan.start.kind == StartPerturbation::Kind::kJitter) o << " ±" << f(plan.start.jitter_m, 2) << " m";
  for (std::size_t i = 0; i < plan.set.size(); ++i) o << (i ? ", " : ", with ") << plan.set[i];
  for (const Sweep& sw : plan.sweeps) {
    o << ", " << sw.key << " swept over ";
    for (std::size_t i = 0; i < sw.values.size(); ++i) o << (i ? ", " : "") << sw.values[i];
  }
  o << ", seed " << plan.seed << ". Metrics: mean ± sd over the successful trials. Outside arena: successful\n"
       "trials in which a robot was wholly outside the arena (the paper's success does not look at it).\n";
  return o.str();
}

Plan with_flags(Plan plan, const PlanFlags& flags) {
  if (!flags.scenarios.empty()) plan.scenarios = flags.scenarios;
  if (!flags.controllers.empty()) plan.controllers = flags.controllers;
  if (!flags.presets.empty()) plan.presets = flags.presets;
  if (flags.trials > 0) plan.trials = flags.trials;
  if (flags.seed) plan.seed = *flags.seed;
  if (flags.jitter_m >= 0) plan.start = {StartPerturbation::Kind::kJitter, flags.jitter_m};
  if (flags.random_starts) plan.start.kind = StartPerturbation::Kind::kRandom;
  plan.set.insert(plan.set.end(), flags.set.begin(), flags.set.end());
  for (const std::string& sw : flags.sweeps) plan.sweeps.push_back(parse_sweep(sw));
  if (plan.scenarios.empty()) throw ScenarioError("no scenario: give a plan file or --scenario FILE");
  return plan;
}

namespace {

std::string eta(double seconds) {
  char b[32];
  const long s = static_cast<long>(seconds);
  std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

}  // namespace

std::string progress_line(std::size_t done, std::size_t todo, std::size_t resumed, std::size_t total, double elapsed_s,
                          bool tty) {
  const double rate = done > 0 ? done / elapsed_s : 0;
  const int width = 30, filled = todo == 0 ? width : static_cast<int>(width * done / todo);
  char line[256];
  std::snprintf(line, sizeof line, "%s[%s%s] %zu/%zu trials  %.1f/min  ETA %s%s", tty ? "\r" : "",
                std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done + resumed, total, 60 * rate,
                rate > 0 ? eta((todo - done) / rate).c_str() : "?", tty ? "  " : "\n");
  return line;
}

std::string progress_end(std::size_t done, std::size_t total, bool tty) {
  char line[128];
  std::snprintf(line, sizeof line, "%s[%s] %zu/%zu trials\n", tty ? "\r" : "", std::string(30, '#').c_str(), done, total);
  return line;
}

}  // namespace erc::experiment
