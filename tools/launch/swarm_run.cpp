#include "tools/launch/swarm_run.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>

#include "common/os/host_commands.h"
#include "common/os/process_signals.h"
#include "common/run_record.h"
#include "tools/launch/preflight.h"
#include "tools/launch/run_watch.h"
#include "tools/launch/supervisor.h"

namespace erc::launch {
namespace {

void log_note(const Note& note) { spdlog::log(note.level, "{}", note.text); }

// Children read the resolved scenario, so all of them run exactly what was validated here. On
// several hosts every process reads the run's own copies, at the same paths on every host (the
// hosts file, the DDS profiles, a secure swarm's files), so a host needs only the programs.
SwarmSetup stage(const SwarmSetup& setup, Supervisor& supervisor, const RunFiles& files) {
  SwarmSetup staged = setup;
  if (setup.hosts) {
    staged.options.dds_profiles = files.dds_profiles();
    if (!setup.scenario.run.security.empty()) staged.scenario.run.security = files.security();
  }
  write_file_atomically(files.scenario(), to_yaml(staged.scenario));
  if (!setup.hosts) return staged;
  std::filesystem::copy_file(setup.hosts_path, files.hosts());
  std::filesystem::copy_file(setup.options.dds_profiles, files.dds_profiles());
  prepare_hosts(staged, setup.scenario.run.security, supervisor, files.dir, {"scenario.yaml", "hosts.yaml", "dds_profiles.xml"});
  return staged;
}

// Until no process is left, restarted ones included.
void supervise(Supervisor& supervisor, RunWatch& watch) {
  const auto epoch = std::chrono::steady_clock::now();
  const auto now_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch).count(); };
  while (true) {
    if (Supervisor::signal_received() != 0 && watch.interrupted()) supervisor.signal_swarm(SIGINT);
    for (const int server : watch.servers_to_stop()) supervisor.stop(server, SIGTERM);
    const Supervisor::Exit exit = supervisor.collect();
    if (exit.kind == Supervisor::Exit::Kind::kNoneLeft) return;
    if (exit.kind == Supervisor::Exit::Kind::kInterrupted) continue;  // by a signal: handled above
    if (exit.kind == Supervisor::Exit::Kind::kAdopted) {
      if (const auto note = watch.adopted_exited(exit.pid, exit.status)) log_note(*note);
      continue;
    }
    if (exit.kind == Supervisor::Exit::Kind::kChild) {
      const RunWatch::Verdict verdict = watch.exited(exit.child, exit.status, now_s());
      if (verdict.monitor_closed) log::release();
      if (verdict.note) log_note(*verdict.note);
      if (verdict.fail_start) supervisor.signal_swarm(SIGTERM);
      continue;
    }
    const RunWatch::Due due = watch.due(now_s());
    if (due.swarm_signal != 0) supervisor.signal_swarm(due.swarm_signal);
    if (due.stop_child >= 0) supervisor.stop(due.stop_child, SIGTERM);
    std::this_thread::sleep_for(std::chrono::milliseconds(watch.poll_ms()));
  }
}

// No host stays cut off after the run: a cut-off without a heal, or one whose heal failed.
void heal_hosts(const SwarmSetup& setup, const std::set<int>& maybe_cut) {
  for (const int h : maybe_cut) {
    const Host& host = setup.hosts->hosts[static_cast<std::size_t>(h)];
    if (run_to_end(heal_command(host), 10.0) == 0) {
      spdlog::info("host {}: its cut-off (faults.hosts) removed at the end of the run", host.name);
    }
  }
}

// What the swarm said while the dashboard had the terminal.
void show_swarm_output(const RunFiles& files) {
  for (const std::string& f : {files.agents_err(), files.world_err(), files.world_out()}) {
    std::ifstream in(f);
    // (Streaming an empty file's rdbuf would set failbit on std::cout.)
    if (in && in.peek() != std::ifstream::traits_type::eof()) std::cout << in.rdbuf();
  }
  std::cout << std::flush;
}

}  // namespace

int run_swarm(const SwarmSetup& setup) {
  const HostsFile* hosts = setup.hosts ? &*setup.hosts : nullptr;
  std::optional<RunDirectory> dir;
  try {
    dir.emplace();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const RunFiles files{dir->path()};
  Supervisor supervisor(hosts);
  SwarmSetup staged;
  try {
    staged = stage(setup, supervisor, files);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    supervisor.kill_all();  // the hosts connected so far: their parts end
    dir->remove();
    return 2;
  }

  std::vector<SwarmProcess> processes;
  try {
    processes = swarm_processes(staged, files);
    for (const SwarmProcess& p : processes) supervisor.start(p.spec);
    supervisor.started_all();
    if (setup.options.monitor) log::hold();  // the dashboard owns the terminal until it closes
  } catch (const std::exception& e) {
    log::release();
    spdlog::error("{}", e.what());
    supervisor.kill_all();
    dir->remove();
    return 2;
  }
  RunWatch watch(processes, setup.host_faults);
  supervise(supervisor, watch);
  log::release();
  heal_hosts(setup, watch.hosts_maybe_cut());
  if (setup.options.monitor) show_swarm_output(files);
  dir->remove();
  return watch.exit_code();
}

}  // namespace erc::launch
