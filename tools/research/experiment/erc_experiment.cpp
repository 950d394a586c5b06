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

// erc-experiment's command line.
struct ExperimentOptions {
  std::string plan_file, out_dir, presets_file = erc::data_path("presets.yaml");
  ex::PlanFlags plan;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), domain_base = 100;
  bool inprocess = false, record = false, quiet = false;
  erc::log::Level log_level = erc::log::Level::info;
};

void declare(CLI::App& app, ExperimentOptions& o) {
  app.add_option("plan", o.plan_file, "plan file (YAML: scenarios, controllers, presets, trials, seed, start, set)");
  app.add_option("--scenario", o.plan.scenarios, "scenario file(s)");
  app.add_option("--controller", o.plan.controllers, "controller name(s): erc, apf, iapf (default: the scenario's)");
  app.add_option("--preset", o.plan.presets, "preset name(s) from the presets file (default: paper)");
  app.add_option("--presets-file", o.presets_file, "presets file");
  app.add_option("--trials", o.plan.trials, "trials per scenario x controller x preset")->check(CLI::Range(1, 100000));
  app.add_option("--jitter", o.plan.jitter_m, "start jitter: uniform +-METRES in x and y around the nominal starts")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--random-starts", o.plan.random_starts, "random starts in x [-19.5,-16.5], y [0.8,5.7], 1 m apart");
  app.add_option("--seed", o.plan.seed, "experiment seed (trial i's seed derives from it)");
  app.add_option("--set", o.plan.set, "scenario override for every trial, e.g. --set run.update=sequential");
  app.add_option("--sweep", o.plan.sweeps,
                 "run every group once per value of a key, e.g. --sweep faults.network[0].loss=0,0.2,0.5 "
                 "(repeatable: every combination; the table gets one row per cell)");
  app.add_option("--jobs", o.jobs, "trials run at once")->check(CLI::Range(1, 64));
  app.add_flag("--inprocess", o.inprocess, "run trials with the in-process runner (no DDS, much faster)");
  app.add_flag("--record", o.record, "keep each trial's recording (steps.csv for plots, run.mcap for Foxglove)");
  app.add_option("--domain-base", o.domain_base, "first DDS domain id; job k uses base + k")->check(CLI::Range(0, 200));
  app.add_option("--out", o.out_dir, "output directory")->required();
  app.add_flag("--quiet", o.quiet, "no progress bar");
  erc::cli::add_log_level_option(app, o.log_level);
}

// The plan with its presets and trials, every trial's scenario validated before anything runs.
struct Experiment {
  ex::Plan plan;
  erc::Presets presets;
  std::vector<ex::Trial> trials;
};

Experiment plan_experiment(const ExperimentOptions& o) {
  Experiment e;
  e.plan = ex::with_flags(o.plan_file.empty() ? ex::Plan{} : ex::load_plan(o.plan_file), o.plan);
  if (o.domain_base + o.jobs > 231) throw erc::ScenarioError("--domain-base + --jobs must stay <= 231");
  e.presets = erc::load_presets(o.presets_file);
  e.trials = ex::expand(e.plan, e.presets);
  for (const ex::Trial& t : e.trials) ex::trial_scenario(e.plan, e.presets, t);
  return e;
}

fs::path trial_dir(const ExperimentOptions& o, const ex::Trial& t) { return fs::path(o.out_dir) / "trials" / t.id(); }

// The results so far: trials this build ran with exactly the scenario the plan gives them now
// are taken over; returns the others, to run.
std::vector<std::size_t> resume(const ExperimentOptions& o, const Experiment& e, const std::string& stamp,
                                std::vector<ex::TrialResult>& results) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < e.trials.size(); ++i) {
    results[i].trial = e.trials[i];
    const fs::path dir = trial_dir(o, e.trials[i]);
    const auto done = ex::read_summary_json((dir / "summary.json").string());
    const bool same = read_text(dir / "build.txt") == stamp &&
                      read_text(dir / "scenario.yaml") == erc::to_yaml(ex::trial_scenario(e.plan, e.presets, e.trials[i]));
    if (same && done && done->outcome != erc::Outcome::kInterrupted && done->outcome != erc::Outcome::kRunning) {
      results[i].summary = *done;
      results[i].ok = true;
    } else {
      todo.push_back(i);
    }
  }
  return todo;
}

// One trial into its folder, in-process or with erc-launch on DDS domain `domain`; throws when
// it could not run.
void run_trial(const ExperimentOptions& o, const Experiment& e, const std::string& stamp, int domain, ex::TrialResult& r) {
  const fs::path dir = trial_dir(o, r.trial);
  fs::create_directories(dir);
  const erc::Scenario s = ex::trial_scenario(e.plan, e.presets, r.trial);
  const std::string summary = (dir / "summary.json").string();
  fs::remove(summary);
  erc::write_file_atomically((dir / "build.txt").string(), stamp);
  if (o.inprocess) {
    erc::runner::InprocessOptions io;
    if (o.record) io.record_dir = dir.string();
    io.on_step = [](long, long) { return !g_stop.load(); };
    erc::write_file_atomically((dir / "scenario.yaml").string(), erc::to_yaml(s));
    const erc::RunSummary rs = erc::runner::run_inprocess(s, io);
    if (rs.outcome != erc::Outcome::kInterrupted) erc::write_file_atomically(summary, erc::to_json(rs));
  } else {
    const std::string scenario = (dir / "scenario.yaml").string();
    erc::write_file_atomically(scenario, erc::to_yaml(s));
    const int code = run_launcher(scenario, summary, o.record ? (dir / "run").string() : "", domain, o.log_level);
    if (code == 2 || code < 0) throw std::runtime_error("erc-launch failed to start (exit " + std::to_string(code) + ")");
  }
  const auto got = ex::read_summary_json(summary);
  if (got && got->outcome != erc::Outcome::kInterrupted) {
    r.summary = *got;
    r.ok = true;
  } else if (!g_stop) {
    throw std::runtime_error("no summary written");
  }
}

// The trials of `todo`, --jobs at once, with the progress bar; the number that could not run.
int run_trials(const ExperimentOptions& o, const Experiment& e, const std::string& stamp, const std::vector<std::size_t>& todo,
               std::vector<ex::TrialResult>& results) {
  const std::size_t resumed = e.trials.size() - todo.size();
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<int> failed{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&](int slot) {
    while (!g_stop) {
      const std::size_t k = next++;
      if (k >= todo.size()) return;
      ex::TrialResult& r = results[todo[k]];
      try {
        run_trial(o, e, stamp, o.domain_base + slot, r);
      } catch (const std::exception& err) {
        r.error = err.what();
        ++failed;
        if (!o.quiet && isatty(STDERR_FILENO)) std::fputc('\n', stderr);  // off the progress bar's line
        spdlog::error("trial {}: {}", r.trial.id(), err.what());
      }
      ++finished;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(o.jobs, static_cast<int>(todo.size())); ++j) pool.emplace_back(worker, j);

  const bool tty = isatty(STDERR_FILENO) != 0;
  auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
  while (finished < todo.size() && !(g_stop && finished >= std::min(next.load(), todo.size()))) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (o.quiet) continue;
    const auto now = std::chrono::steady_clock::now();
    if (!tty && now - last_line < std::chrono::seconds(10)) continue;
    last_line = now;
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    std::fputs(ex::progress_line(finished, todo.size(), resumed, e.trials.size(), elapsed, tty).c_str(), stderr);
  }
  for (std::thread& t : pool) t.join();
  if (!o.quiet) std::fputs(ex::progress_end(finished + resumed, e.trials.size(), tty).c_str(), stderr);
  return failed;
}

// Table 1 of what ran: table.csv and table.md in --out, table.md on stdout.
void write_tables(const ExperimentOptions& o, const Experiment& e, const std::vector<ex::TrialResult>& results) {
  std::vector<ex::TrialResult> ran;
  for (const ex::TrialResult& r : results) {
    if (r.ok || !r.error.empty()) ran.push_back(r);
  }
  const auto groups = ex::aggregate(ran);
  erc::write_file_atomically((fs::path(o.out_dir) / "table.csv").string(), ex::table_csv(groups));
  const std::string md = ex::table_md(groups, e.plan);
  erc::write_file_atomically((fs::path(o.out_dir) / "table.md").string(), md);
  std::cout << md;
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
  ExperimentOptions o;
  declare(app, o);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-experiment", o.log_level)) return *rc;
  Experiment e;
  try {
    e = plan_experiment(o);
  } catch (const std::exception& err) {
    spdlog::error("{}", err.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  fs::create_directories(fs::path(o.out_dir) / "trials");
  std::vector<ex::TrialResult> results(e.trials.size());
  const std::string stamp = build_stamp(o.inprocess);
  const std::vector<std::size_t> todo = resume(o, e, stamp, results);
  const auto t0 = std::chrono::steady_clock::now();
  const int failed = run_trials(o, e, stamp, todo, results);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_tables(o, e, results);
  spdlog::info("{} trials run in {:.1f} s ({:.1f}/min, {}, {} jobs), {} resumed; {}", todo.size(), elapsed,
               elapsed > 0 ? 60.0 * todo.size() / elapsed : 0.0, o.inprocess ? "in-process" : "multi-process", o.jobs,
               e.trials.size() - todo.size(), (fs::path(o.out_dir) / "table.md").string());
  if (g_stop) {
    spdlog::warn("interrupted; run the same command again to resume");
    return 1;
  }
  return failed > 0 ? 1 : 0;
}
