#include "tools/launch/swarm_processes.h"

#include "common/participant_ids.h"
#include "common/security/security.h"
#include "common/yaml_reader.h"

namespace erc::launch {
namespace {

void append(std::vector<std::string>& to, const std::vector<std::string>& more) { to.insert(to.end(), more.begin(), more.end()); }

// What every world, agent and monitor gets: one profiles file for the whole swarm, also for an
// agent program built elsewhere (--agent-bin), which has no shipped data beside it.
std::vector<std::string> common_args(const SwarmSetup& setup, const RunFiles& files) {
  const ChildOptions& o = setup.options;
  std::vector<std::string> common = {"--domain", std::to_string(o.domain), "--dds-profiles", o.dds_profiles};
  // Passed on only when not the default, which every child has anyway.
  if (o.log_level != log::Level::info) append(common, {"--log-level", std::string(log::level_name(o.log_level))});
  if (setup.hosts) append(common, {"--hosts", files.hosts()});
  if (setup.server_count() > 0) append(common, {"--discovery", o.discovery});
  return common;
}

bool killed_by_plan(const Scenario& scenario, int robot_id) {
  for (const ProcessFault& f : scenario.faults.processes) {
    if (f.target == robot_id && f.action != ProcessAction::kPause) return true;
  }
  return false;
}

SwarmProcess server(const SwarmSetup& setup, const RunFiles& files, int index, const std::string& output) {
  const ChildOptions& o = setup.options;
  std::vector<std::string> argv = {setup.programs.discovery, "--domain", std::to_string(o.domain), "--index",
                                   std::to_string(index), "--discovery", o.discovery, "--dds-profiles", o.dds_profiles};
  if (setup.hosts) append(argv, {"--hosts", files.hosts()});
  const int host = setup.hosts ? server_host(*setup.hosts, index) : 0;
  return {"erc-discovery " + std::to_string(index), Role::kServer, {argv, host, ProcessGroup::kOwn, output, output}};
}

SwarmProcess world(const SwarmSetup& setup, const RunFiles& files, const std::vector<std::string>& common) {
  const ChildOptions& o = setup.options;
  std::vector<std::string> argv = {setup.programs.world, files.scenario()};
  append(argv, common);
  if (!o.summary_path.empty()) append(argv, {"--summary", o.summary_path});
  if (!o.record_dir.empty()) append(argv, {"--record", o.record_dir});
  if (o.quiet || o.monitor) argv.push_back("--quiet");
  const std::string out = o.monitor ? files.world_out() : "", err = o.monitor ? files.world_err() : "";
  return {"erc-world", Role::kWorld, {argv, setup.placement.world_host, ProcessGroup::kSwarm, out, err}};
}

SwarmProcess host_fault(const SwarmSetup& setup, const RunFiles& files, std::size_t k, const std::string& output) {
  const ChildOptions& o = setup.options;
  const HostFaultStep& step = setup.host_faults.steps[k];
  const int acting = setup.host_faults.acting_host;
  std::vector<std::string> argv = {setup.programs.fault, "--domain", std::to_string(o.domain), "--hosts", files.hosts(),
                                   "--host", setup.hosts->hosts[static_cast<std::size_t>(acting)].name,
                                   "--scenario", files.scenario(), "--timeout", "60", "--at-s", yaml::format_double(step.t_s),
                                   "--dds-profiles", o.dds_profiles};
  if (setup.server_count() > 0) append(argv, {"--discovery", o.discovery});
  const std::vector<std::string> command = host_fault_command(*setup.hosts, step);
  append(argv, command);
  SwarmProcess p{"erc-fault " + command[0] + " " + command[1] + " (faults.hosts[" + std::to_string(step.fault) + "])",
                 Role::kHostFault, {argv, acting, ProcessGroup::kSwarm, output, output}};
  p.step = k;
  return p;
}

}  // namespace

std::vector<std::string> members_on(const SwarmSetup& setup, int host) {
  if (!setup.hosts) return security::members(setup.scenario.robot_ids());
  std::vector<std::string> members;
  if (setup.placement.world_host == host) {
    members.push_back(security::kWorldMember);
    if (setup.options.monitor) members.push_back(security::kMonitorMember);
  }
  for (const int id : robots_on(setup.placement, setup.scenario, host)) members.push_back(security::robot_member(id));
  if (!setup.host_faults.steps.empty() && setup.host_faults.acting_host == host) members.push_back(security::kToolMember);
  return members;
}

int SwarmSetup::server_count() const { return ids::server_count(ids::parse_discovery(options.discovery)); }

std::vector<SwarmProcess> swarm_processes(const SwarmSetup& setup, const RunFiles& files) {
  const std::vector<std::string> common = common_args(setup, files);
  // With the dashboard on the terminal, the swarm's own output goes to files, shown afterwards.
  const std::string agents_err = setup.options.monitor ? files.agents_err() : "";
  std::vector<SwarmProcess> out;
  for (int i = 0; i < setup.server_count(); ++i) out.push_back(server(setup, files, i, agents_err));
  out.push_back(world(setup, files, common));
  for (std::size_t i = 0; i < setup.scenario.robots.size(); ++i) {
    const int id = setup.scenario.robots[i].id;
    std::vector<std::string> argv = {setup.programs.agent, files.scenario(), "--id", std::to_string(id)};
    append(argv, common);
    const int host = setup.hosts ? setup.placement.robot_host[i] : 0;
    SwarmProcess agent{"erc-agent " + std::to_string(id), Role::kAgent, {argv, host, ProcessGroup::kSwarm, agents_err, agents_err}};
    agent.killed_by_plan = killed_by_plan(setup.scenario, id);
    out.push_back(std::move(agent));
  }
  for (std::size_t k = 0; k < setup.host_faults.steps.size(); ++k) out.push_back(host_fault(setup, files, k, agents_err));
  const bool foxglove = !setup.options.foxglove.empty();
  if (setup.options.monitor || foxglove) {
    // The dashboard, and with --foxglove the live view for Foxglove (from the same monitor, or
    // alone from one without a terminal, which leaves a second after the run's end).
    std::vector<std::string> argv = {setup.programs.monitor, "--scenario", files.scenario(), "--exit-after-end",
                                     setup.options.monitor ? "3" : "1"};
    if (foxglove) append(argv, {"--foxglove", setup.options.foxglove});
    append(argv, common);
    // On several hosts, the monitor joins from the world's host.
    const int host = setup.placement.world_host;
    if (setup.hosts) append(argv, {"--host", setup.hosts->hosts[static_cast<std::size_t>(host)].name});
    const ProcessGroup group = setup.options.monitor ? ProcessGroup::kTerminal : ProcessGroup::kSwarm;
    out.push_back({"erc-monitor", Role::kMonitor, {argv, host, group, "", ""}});
  }
  return out;
}

}  // namespace erc::launch
