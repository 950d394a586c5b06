#include "tools/launch/launch_args.h"

#include "common/yaml_reader.h"

namespace erc::launch {

std::vector<std::string> run_overrides(const RunFlags& flags) {
  std::vector<std::string> out;
  if (!flags.clock.empty()) out.push_back("run.clock=" + flags.clock);
  if (!flags.update.empty()) out.push_back("run.update=" + flags.update);
  if (flags.time_scale > 0.0) out.push_back("run.time_scale=" + yaml::format_double(flags.time_scale));
  if (flags.pace >= 0.0) out.push_back("run.lockstep_pace=" + yaml::format_double(flags.pace));
  return out;
}

namespace {

std::string quote_for_shell(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::vector<std::string> command_on(const Host& host, const std::vector<std::string>& argv) {
  switch (host.run.kind) {
    case HostAccess::Kind::kLocal:
      return argv;
    case HostAccess::Kind::kNetns: {
      std::vector<std::string> c = {"ip", "netns", "exec", host.run.target};
      c.insert(c.end(), argv.begin(), argv.end());
      return c;
    }
    case HostAccess::Kind::kSsh: {
      std::string remote = "exec";
      for (const std::string& w : argv) remote += " " + quote_for_shell(w);
      return {"ssh", "-o", "BatchMode=yes", "-o", "ConnectTimeout=5", host.run.target, "--", remote};
    }
  }
  return argv;
}

}  // namespace erc::launch
