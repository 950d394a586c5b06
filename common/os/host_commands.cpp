#include "common/os/host_commands.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace erc {
namespace {

constexpr const char* kCutTable = "inet erc_cut";

void check_can_cut(const Host& host) {
  if (host.run.kind != HostAccess::Kind::kNetns) {
    throw std::invalid_argument("host " + host.name + ": only a network-namespace host can be cut off (" +
                                (host.run.kind == HostAccess::Kind::kLocal ? "the rules would cut this machine off"
                                                                           : "the rules would cut the ssh connection that must heal it") +
                                ")");
  }
}

}  // namespace

std::string quote_for_shell(const std::string& word) {
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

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

std::vector<std::string> host_part_command(const Host& host, const std::vector<std::string>& argv) {
  std::vector<std::string> c = command_on(host, argv);
  if (host.run.kind != HostAccess::Kind::kSsh) return c;
  c.insert(c.begin() + 1, {"-o", "ServerAliveInterval=2", "-o", "ServerAliveCountMax=3"});
  return c;
}

std::vector<std::string> cut_off_command(const Host& host, double loss) {
  check_can_cut(host);
  if (!(loss > 0.0 && loss <= 1.0)) {
    throw std::invalid_argument("host " + host.name + ": loss " + yaml::format_double(loss) + " out of range: expected 0 < loss <= 1");
  }
  const long per_mille = std::lround(loss * 1000.0);
  // Every packet, or per_mille of each thousand at random.
  const std::string which = per_mille >= 1000 ? "" : " numgen random mod 1000 < " + std::to_string(std::max(1L, per_mille));
  const std::string t = kCutTable;
  return command_on(host, {"nft", "add table " + t + " ; add chain " + t +
                                      " input { type filter hook input priority 0 ; policy accept ; } ; add chain " + t +
                                      " output { type filter hook output priority 0 ; policy accept ; } ; add rule " + t +
                                      " input iifname != \"lo\"" + which + " drop ; add rule " + t + " output oifname != \"lo\"" +
                                      which + " drop"});
}

std::vector<std::string> heal_command(const Host& host) {
  check_can_cut(host);
  return command_on(host, {"nft", std::string("delete table ") + kCutTable});
}

}  // namespace erc
