// erc-experiment: runs a plan of scenarios x controllers x presets x trials, in parallel, as
// real multi-process lockstep runs (or in-process with --inprocess), resumably, and writes
// Table 1 of the paper for it: table.csv, table.md and one summary per trial.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/cli/command_line.h"
#include "common/log.h"
#include "common/os/paths.h"
#include "common/run_record.h"
#include "tools/research/experiment/experiment.h"
#include "tools/sim/inprocess_runner.h"

namespace fs = std::filesystem;
namespace ex = erc::experiment;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

std::string launcher_path() { return erc::program_path("erc-launch"); }

// Which build runs the trials: size and modification time of every program they run (this one,
// whose in-process runner links the controllers and the world; with real processes also the
// launcher, the world and the agent). A trial is taken over only from the same build: a
// rebuilt controller must not pass the earlier build's results for its own.
std::string build_stamp(bool inprocess) {
  std::error_code self_ec;
  std::vector<std::string> programs = {fs::read_symlink("/proc/self/exe", self_ec).string()};
  if (!inprocess) programs.insert(programs.end(), {launcher_path(), erc::program_path("erc-world"), erc::program_path("erc-agent")});
  std::string stamp;
  for (const std::string& path : programs) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    const auto time = fs::last_write_time(path, ec);
    stamp += path + " " + (ec ? std::string("missing") : std::to_string(size) + " " +
                                                         std::to_string(time.time_since_epoch().count())) + "\n";
  }
  return stamp;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return in ? text.str() : std::string();
}

// Runs erc-launch for one trial; returns its exit status (-1 if it could not start).
int run_launcher(const std::string& scenario, const std::string& summary, const std::string& record,
                 int domain, erc::log::Level log_level) {
  std::vector<std::string> args = {launcher_path(), scenario, "--domain", std::to_string(domain),
                                   "--summary", summary, "--quiet"};
  if (!record.empty()) args.insert(args.end(), {"--record", record});
  if (log_level != erc::log::Level::info) args.insert(args.end(), {"--log-level", std::string(erc::log::level_name(log_level))});
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDOUT_FILENO);  // the table is in the summary; keep errors visible
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string eta(double seconds) {
  char b[32];
  const long s = static_cast<long>(seconds);
  std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "erc-experiment: runs scenarios x controllers x presets x trials and writes the paper's\n"
      "Table 1 for them (table.md, table.csv, one summary per trial). Trials run in parallel as real\n"
      "multi-process lockstep runs on distinct DDS domains, or in one process with --inprocess.\n"
      "An interrupted experiment resumes where it stopped when run again with the same --out\n"
      "(trials the same build ran with the same scenario are taken over).\n"
      "Exit code: 0 every trial ran, 1 interrupted or some trial could not run, 2 bad input."};
  std::string plan_file, out_dir, presets_file = erc::data_path("presets.yaml");
  std::vector<std::string> scenarios, controllers, presets, overrides;
  int trials = 0, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), domain_base = 100;
  double jitter = -1.0;
  bool random_starts = false, inprocess = false, record = false, quiet = false;
  std::uint64_t seed = 0;
  erc::log::Level log_level = erc::log::Level::info;
  app.add_option("plan", plan_file, "plan file (YAML: scenarios, controllers, presets, trials, seed, start, set)");
  app.add_option("--scenario", scenarios, "scenario file(s)");
  app.add_option("--controller", controllers, "controller name(s): erc, apf, iapf (default: the scenario's)");
  app.add_option("--preset", presets, "preset name(s) from the presets file (default: paper)");
  app.add_option("--presets-file", presets_file, "presets file");
  app.add_option("--trials", trials, "trials per scenario x controller x preset")->check(CLI::Range(1, 100000));
  app.add_option("--jitter", jitter, "start jitter: uniform +-METRES in x and y around the nominal starts")->check(CLI::NonNegativeNumber);
  app.add_flag("--random-starts", random_starts, "random starts in x [-19.5,-16.5], y [0.8,5.7], 1 m apart");
  app.add_option("--seed", seed, "experiment seed (trial i's seed derives from it)");
  app.add_option("--set", overrides, "scenario override for every trial, e.g. --set run.update=sequential");
  std::vector<std::string> sweeps;
  app.add_option("--sweep", sweeps,
                 "run every group once per value of a key, e.g. --sweep faults.network[0].loss=0,0.2,0.5 "
                 "(repeatable: every combination; the table gets one row per cell)");
  app.add_option("--jobs", jobs, "trials run at once")->check(CLI::Range(1, 64));
  app.add_flag("--inprocess", inprocess, "run trials with the in-process runner (no DDS, much faster)");
  app.add_flag("--record", record, "keep each trial's steps.csv (for plots)");
  app.add_option("--domain-base", domain_base, "first DDS domain id; job k uses base + k")->check(CLI::Range(0, 200));
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_flag("--quiet", quiet, "no progress bar");
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-experiment", log_level);

  ex::Plan plan;
  erc::Presets preset_table;
  std::vector<ex::Trial> all;
  try {
    if (!plan_file.empty()) plan = ex::load_plan(plan_file);
    if (!scenarios.empty()) plan.scenarios = scenarios;
    if (!controllers.empty()) plan.controllers = controllers;
    if (!presets.empty()) plan.presets = presets;
    if (trials > 0) plan.trials = trials;
    if (app.count("--seed")) plan.seed = seed;
    if (jitter >= 0) plan.start = {ex::StartPerturbation::Kind::kJitter, jitter};
    if (random_starts) plan.start.kind = ex::StartPerturbation::Kind::kRandom;
    plan.set.insert(plan.set.end(), overrides.begin(), overrides.end());
    for (const std::string& sw : sweeps) plan.sweeps.push_back(ex::parse_sweep(sw));
    if (plan.scenarios.empty()) throw erc::ScenarioError("no scenario: give a plan file or --scenario FILE");
    if (domain_base + jobs > 231) throw erc::ScenarioError("--domain-base + --jobs must stay <= 231");
    preset_table = erc::load_presets(presets_file);
    all = ex::expand(plan, preset_table);
    // Validate every trial's scenario before anything runs.
    for (const ex::Trial& t : all) ex::trial_scenario(plan, preset_table, t);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  fs::create_directories(fs::path(out_dir) / "trials");

  std::vector<ex::TrialResult> results(all.size());
  std::vector<std::size_t> todo;
  const std::string stamp = build_stamp(inprocess);
  for (std::size_t i = 0; i < all.size(); ++i) {
    results[i].trial = all[i];
    const fs::path dir = fs::path(out_dir) / "trials" / all[i].id();
    const auto done = ex::read_summary_json((dir / "summary.json").string());
    // A trial is only taken over if this build ran exactly the scenario this plan gives it now.
    const bool same = read_text(dir / "build.txt") == stamp &&
                      read_text(dir / "scenario.yaml") == erc::to_yaml(ex::trial_scenario(plan, preset_table, all[i]));
    if (same && done && done->outcome != erc::Outcome::kInterrupted && done->outcome != erc::Outcome::kRunning) {
      results[i].summary = *done;
      results[i].ok = true;
    } else {
      todo.push_back(i);
    }
  }
  const std::size_t resumed = all.size() - todo.size();
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<int> failed{0};
  const auto t0 = std::chrono::steady_clock::now();

  auto worker = [&](int slot) {
    while (!g_stop) {
      const std::size_t k = next++;
      if (k >= todo.size()) return;
      ex::TrialResult& r = results[todo[k]];
      const fs::path dir = fs::path(out_dir) / "trials" / r.trial.id();
      try {
        fs::create_directories(dir);
        const erc::Scenario s = ex::trial_scenario(plan, preset_table, r.trial);
        const std::string summary = (dir / "summary.json").string();
        fs::remove(summary);
        erc::write_file_atomically((dir / "build.txt").string(), stamp);
        if (inprocess) {
          erc::runner::InprocessOptions o;
          if (record) o.record_dir = dir.string();
          o.on_step = [](long, long) { return !g_stop.load(); };
          erc::write_file_atomically((dir / "scenario.yaml").string(), erc::to_yaml(s));
          const erc::RunSummary rs = erc::runner::run_inprocess(s, o);
          if (rs.outcome != erc::Outcome::kInterrupted) erc::write_file_atomically(summary, erc::to_json(rs));
        } else {
          const std::string scenario = (dir / "scenario.yaml").string();
          erc::write_file_atomically(scenario, erc::to_yaml(s));
          const int code = run_launcher(scenario, summary, record ? (dir / "run").string() : "", domain_base + slot, log_level);
          if (code == 2 || code < 0) throw std::runtime_error("erc-launch failed to start (exit " + std::to_string(code) + ")");
        }
        const auto got = ex::read_summary_json(summary);
        if (got && got->outcome != erc::Outcome::kInterrupted) {
          r.summary = *got;
          r.ok = true;
        } else if (!g_stop) {
          throw std::runtime_error("no summary written");
        }
      } catch (const std::exception& e) {
        r.error = e.what();
        ++failed;
        if (!quiet && isatty(STDERR_FILENO)) std::fputc('\n', stderr);  // off the progress bar's line
        spdlog::error("trial {}: {}", r.trial.id(), e.what());
      }
      ++finished;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(todo.size())); ++j) pool.emplace_back(worker, j);

  const bool tty = isatty(STDERR_FILENO) != 0;
  auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
  while (finished < todo.size() && !(g_stop && finished >= std::min(next.load(), todo.size()))) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (quiet) continue;
    const auto now = std::chrono::steady_clock::now();
    if (!tty && now - last_line < std::chrono::seconds(10)) continue;
    last_line = now;
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    const std::size_t done = finished;
    const double rate = done > 0 ? done / elapsed : 0;
    const int width = 30, filled = todo.empty() ? width : static_cast<int>(width * done / todo.size());
    std::fprintf(stderr, "%s[%s%s] %zu/%zu trials  %.1f/min  ETA %s%s", tty ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done + resumed,
                 all.size(), 60 * rate, rate > 0 ? eta((todo.size() - done) / rate).c_str() : "?",
                 tty ? "  " : "\n");
  }
  for (std::thread& t : pool) t.join();
  if (!quiet) std::fprintf(stderr, "%s[%s] %zu/%zu trials\n", tty ? "\r" : "", std::string(30, '#').c_str(),
                           finished + resumed, all.size());
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<ex::TrialResult> ran;
  for (const ex::TrialResult& r : results) {
    if (r.ok || !r.error.empty()) ran.push_back(r);
  }
  const auto groups = ex::aggregate(ran);
  erc::write_file_atomically((fs::path(out_dir) / "table.csv").string(), ex::table_csv(groups));
  const std::string md = ex::table_md(groups, plan);
  erc::write_file_atomically((fs::path(out_dir) / "table.md").string(), md);
  std::cout << md;
  spdlog::info("{} trials run in {:.1f} s ({:.1f}/min, {}, {} jobs), {} resumed; {}", todo.size(), elapsed,
               elapsed > 0 ? 60.0 * todo.size() / elapsed : 0.0, inprocess ? "in-process" : "multi-process", jobs,
               resumed, (fs::path(out_dir) / "table.md").string());
  if (g_stop) {
    spdlog::warn("interrupted; run the same command again to resume");
    return 1;
  }
  return failed > 0 ? 1 : 0;
}
