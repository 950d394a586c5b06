#include "tools/experiment/experiment.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "common/formation.h"

namespace erc::experiment {
namespace {

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& key,
                       const std::string& expected, const std::string& found) {
  const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
  throw ScenarioError(file + ":" + std::to_string(line) + ": " + key + ": expected " + expected +
                      ", found " + found);
}

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

YAML::Node load_file(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path + ": cannot read");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": yaml: expected valid YAML, found " + e.msg);
  }
}

void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                const std::set<std::string>& allowed) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(file, kv.first, where.empty() ? k : where + "." + k, "one of " + list, k);
    }
  }
}

std::vector<std::string> strings(const std::string& file, const YAML::Node& n, const std::string& key) {
  std::vector<std::string> out;
  if (n.IsScalar()) return {n.Scalar()};
  if (!n.IsSequence()) fail(file, n, key, "a list of names", shown(n));
  for (const auto& item : n) {
    if (!item.IsScalar()) fail(file, item, key, "a name", shown(item));
    out.push_back(item.Scalar());
  }
  return out;
}

double number(const std::string& file, const YAML::Node& n, const std::string& key, double min_exclusive) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, n, key, "a number", shown(n));
  }
  if (!(v > min_exclusive)) fail(file, n, key, "a number > " + std::to_string(min_exclusive).substr(0, 3), shown(n));
  return v;
}

std::string lower_name(std::string s) {
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  }
  return s;
}

}  // namespace

std::map<std::string, Preset> load_presets(const std::string& path) {
  const YAML::Node root = load_file(path);
  std::map<std::string, Preset> out;
  if (!root.IsMap()) fail(path, root, "presets", "a mapping of preset names", shown(root));
  for (const auto& kv : root) {
    Preset p;
    p.name = kv.first.as<std::string>();
    check_keys(path, kv.second, p.name, {"description", "set"});
    if (kv.second["description"]) p.description = kv.second["description"].as<std::string>();
    if (kv.second["set"]) p.set = strings(path, kv.second["set"], p.name + ".set");
    out[p.name] = p;
  }
  return out;
}

Plan load_plan(const std::string& path) {
  const YAML::Node root = load_file(path);
  Plan plan;
  if (!root.IsMap()) fail(path, root, "plan", "a mapping", shown(root));
  check_keys(path, root, "", {"scenarios", "controllers", "presets", "trials", "seed", "start", "set"});
  if (!root["scenarios"]) fail(path, root, "scenarios", "a list of scenario files", "nothing");
  plan.scenarios = strings(path, root["scenarios"], "scenarios");
  // Scenario paths are relative to the plan file.
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  for (std::string& s : plan.scenarios) {
    if (!s.empty() && s[0] != '/') s = dir + "/" + s;
  }
  if (root["controllers"]) plan.controllers = strings(path, root["controllers"], "controllers");
  if (root["presets"]) plan.presets = strings(path, root["presets"], "presets");
  if (root["trials"]) plan.trials = static_cast<int>(number(path, root["trials"], "trials", 0));
  if (root["seed"]) plan.seed = static_cast<std::uint64_t>(number(path, root["seed"], "seed", -1));
  if (root["set"]) plan.set = strings(path, root["set"], "set");
  if (const YAML::Node s = root["start"]) {
    check_keys(path, s, "start", {"jitter_m", "random"});
    if (s["jitter_m"]) {
      plan.start.kind = StartPerturbation::Kind::kJitter;
      plan.start.jitter_m = number(path, s["jitter_m"], "start.jitter_m", 0);
    }
    if (const YAML::Node r = s["random"]) {
      check_keys(path, r, "start.random", {"x", "y", "min_separation_m"});
      plan.start.kind = StartPerturbation::Kind::kRandom;
      auto range = [&](const char* k, double& lo, double& hi) {
        const YAML::Node n = r[k];
        if (!n) return;
        if (!n.IsSequence() || n.size() != 2) fail(path, n, std::string("start.random.") + k, "[min, max]", shown(n));
        lo = n[0].as<double>();
        hi = n[1].as<double>();
        if (!(lo < hi)) fail(path, n, std::string("start.random.") + k, "min < max", "[" + n[0].Scalar() + ", " + n[1].Scalar() + "]");
      };
      range("x", plan.start.x_min, plan.start.x_max);
      range("y", plan.start.y_min, plan.start.y_max);
      if (r["min_separation_m"]) plan.start.min_separation_m = number(path, r["min_separation_m"], "start.random.min_separation_m", 0);
    }
  }
  return plan;
}

std::string Trial::id() const {
  char n[16];
  std::snprintf(n, sizeof n, "%03d", index);
  return lower_name(scenario_name) + "__" + lower_name(controller) + "__" + lower_name(preset) + "__" + n;
}

std::vector<Trial> expand(const Plan& plan) {
  std::vector<Trial> out;
  const std::vector<std::string> presets = plan.presets.empty() ? std::vector<std::string>{"paper"} : plan.presets;
  for (const std::string& file : plan.scenarios) {
    const Scenario base = load_scenario(file);
    const std::vector<std::string> controllers =
        plan.controllers.empty() ? std::vector<std::string>{base.controller.name} : plan.controllers;
    for (const std::string& c : controllers) {
      for (const std::string& p : presets) {
        for (int i = 0; i < plan.trials; ++i) {
          Trial t;
          t.scenario_file = file;
          t.scenario_name = base.name;
          t.controller = c;
          t.preset = p;
          t.index = i;
          // Trial i has the same seed in every group: the same starts for every controller.
          t.seed = plan.seed * 1000003ULL + static_cast<std::uint64_t>(i);
          out.push_back(t);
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

Scenario trial_scenario(const Plan& plan, const std::map<std::string, Preset>& presets, const Trial& t) {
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
  Scenario s = load_scenario(t.scenario_file, o);
  std::vector<Vec3> nominal;
  for (const RobotSpec& r : s.robots) nominal.push_back(r.start);
  StartPerturbation p = plan.start;
  p.contact_m = 2.0 * s.radius_m;
  const std::vector<Vec3> starts = perturbed_starts(nominal, p, t.seed);
  for (std::size_t i = 0; i < s.robots.size(); ++i) s.robots[i].start = starts[i];
  s.seed = t.seed;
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
    const std::string key = r.trial.scenario_name + "\x1f" + r.trial.controller + "\x1f" + r.trial.preset;
    if (!by_group.count(key)) order.push_back(key);
    by_group[key].push_back(&r);
  }
  for (const std::string& key : order) {
    const auto& rs = by_group[key];
    GroupStats g;
    g.scenario = rs[0]->trial.scenario_name;
    g.controller = rs[0]->trial.controller;
    g.preset = rs[0]->trial.preset;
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
  o << ",min_robot_distance_min,min_clearance_min,successes_outside_arena\n";
  for (const GroupStats& g : groups) {
    o << g.scenario << ',' << g.controller << ',' << g.preset << ',' << g.trials << ',' << g.successes << ','
      << g.collisions << ',' << g.robot_collisions << ',' << g.obstacle_collisions << ',' << g.timeouts << ','
      << g.agent_lost << ',' << g.errors << ',' << f(g.trials ? double(g.successes) / g.trials : 0, 4) << ','
      << f(g.ci.low, 4) << ',' << f(g.ci.high, 4);
    for (const std::string& m : kMetricNames) {
      o << ',' << f(g.metrics.at(m).first, 6) << ',' << f(g.metrics.at(m).second, 6);
    }
    o << ',' << f(g.min_robot_distance_min, 4) << ',' << f(g.min_clearance_min, 4) << ',' << g.successes_outside_arena
      << '\n';
  }
  return o.str();
}

std::string table_md(const std::vector<GroupStats>& groups, const Plan& plan) {
  std::ostringstream o;
  const char* start = plan.start.kind == StartPerturbation::Kind::kJitter ? "start jitter"
                      : plan.start.kind == StartPerturbation::Kind::kRandom ? "random starts"
                                                                            : "fixed starts";
  o << "| Configuration | Method | Preset | Success (95 % CI) | Order Φ | Mean speed (m/s) | Travel time (s) | Mean energy (m²/s³) | Failures | Outside arena |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|\n";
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
    o << "| " << g.scenario << " | " << g.controller << " | " << g.preset << " | " << g.successes << "/" << g.trials
      << " (" << f(100 * g.ci.low, 0) << "–" << f(100 * g.ci.high, 0) << " %) | " << pm(g.metrics.at("order"), 4)
      << " | " << pm(g.metrics.at("mean_speed_paper"), 4) << " | " << pm(g.metrics.at("travel_time"), 2) << " | "
      << pm(g.metrics.at("energy"), 1) << " | " << (failures.empty() ? "–" : failures) << " | "
      << (g.successes_outside_arena ? std::to_string(g.successes_outside_arena) : "–") << " |\n";
  }
  o << "\n" << plan.trials << " trials per row, " << start;
  if (plan.start.kind == StartPerturbation::Kind::kJitter) o << " ±" << f(plan.start.jitter_m, 2) << " m";
  for (std::size_t i = 0; i < plan.set.size(); ++i) o << (i ? ", " : ", with ") << plan.set[i];
  o << ", seed " << plan.seed << ". Metrics: mean ± sd over the successful trials. Outside arena: successful\n"
       "trials in which a robot was wholly outside the arena (the paper's success does not look at it).\n";
  return o.str();
}

}  // namespace erc::experiment
