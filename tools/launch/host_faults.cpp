#include "tools/launch/host_faults.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/os/host_commands.h"
#include "common/yaml_reader.h"

namespace erc::launch {
namespace {

std::string where(std::size_t i) { return "faults.hosts[" + std::to_string(i) + "]"; }

}  // namespace

HostFaultPlan plan_host_faults(const HostsFile& hosts, const std::vector<HostFault>& faults) {
  HostFaultPlan plan;
  std::vector<bool> cut(hosts.hosts.size(), false);
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const HostFault& f = faults[i];
    int h = 0;
    try {
      h = host_index(hosts, f.host);
      cut_off_command(hosts.hosts[static_cast<std::size_t>(h)], f.loss);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where(i) + ".host: " + e.what());
    }
    for (std::size_t j = 0; j < i; ++j) {
      const HostFault& g = faults[j];
      if (g.host == f.host && f.window.at_s < g.window.until_s && g.window.at_s < f.window.until_s) {
        throw std::invalid_argument(where(i) + ": host " + f.host + " is cut off by " + where(j) + " meanwhile");
      }
    }
    cut[static_cast<std::size_t>(h)] = true;
    plan.steps.push_back({f.window.at_s, i, h, true, f.loss});
    if (std::isfinite(f.window.until_s)) plan.steps.push_back({f.window.until_s, i, h, false, f.loss});
  }
  if (plan.steps.size() > kMaxHostFaultSteps) {
    throw std::invalid_argument("faults.hosts: " + std::to_string(plan.steps.size()) + " cut-offs and heals, at most " +
                                std::to_string(kMaxHostFaultSteps) + " in one run (each waits with a participant of its own)");
  }
  std::stable_sort(plan.steps.begin(), plan.steps.end(),
                   [](const HostFaultStep& a, const HostFaultStep& b) { return a.t_s < b.t_s; });
  for (std::size_t k = 1; k < plan.steps.size(); ++k) {
    const HostFaultStep& a = plan.steps[k - 1];
    const HostFaultStep& b = plan.steps[k];
    if (b.t_s - a.t_s < kMinHostFaultGapS) {
      throw std::invalid_argument(where(b.fault) + ": at " + yaml::format_double(b.t_s) + " s, " +
                                  yaml::format_double(b.t_s - a.t_s) + " s after a step of " + where(a.fault) +
                                  "; host faults must be at least " + yaml::format_double(kMinHostFaultGapS) + " s apart");
    }
  }
  const auto free = std::find(cut.begin(), cut.end(), false);
  if (!faults.empty() && free == cut.end()) {
    throw std::invalid_argument("faults.hosts cuts every host of " + hosts.origin +
                                ": erc-fault needs one that stays connected to act from");
  }
  if (!faults.empty()) plan.acting_host = static_cast<int>(free - cut.begin());
  return plan;
}

std::vector<std::string> host_fault_command(const HostsFile& hosts, const HostFaultStep& step) {
  const std::string& name = hosts.hosts[static_cast<std::size_t>(step.host)].name;
  if (!step.cut) return {"heal-host", name};
  return {"cut-host", name, "--loss", yaml::format_double(step.loss)};
}

}  // namespace erc::launch
