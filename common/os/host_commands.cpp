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

std::vector<std::string> supervised_command_on(const Host& host, const std::vector<std::string>& argv) {
  if (host.run.kind != HostAccess::Kind::kSsh) return command_on(host, argv);
  // sh -c SCRIPT NAME ARGV...: a reader of the connection's input in the background (it holds
  // none of the connection's output, so the session ends with the program), then the program
  // in the shell's place: its pid, its exit code, SIGINT as on entry (an asynchronous command of
  // a shell would ignore it), SIGPIPE ignored (a connection gone before the program must not
  // kill it mid-shutdown). The reader signals its parent only while it is that parent's child,
  // and repeats SIGINT each second (one sent while the shell was replacing itself is lost); a
  // SIGINT before the program has started ends the shell with 130. sleep 0.1 where it can.
  static const std::string script =
      "trap 'exit 130' INT; trap '' PIPE; exec 3<&0 < /dev/null; "
      "{ while read -r _; do :; done; "
      "alive() { read -r _ _ _ parent _ < /proc/self/stat && [ \"$parent\" = $$ ]; }; i=0; "
      "while alive && [ $i -lt 50 ]; do [ $((i % 10)) -eq 0 ] && kill -INT $$; "
      "sleep 0.1 2> /dev/null || { sleep 1; i=$((i + 9)); }; i=$((i + 1)); done; alive && kill -KILL $$; "
      "} <&3 > /dev/null 2>&1 3<&- & exec \"$@\" 3<&-";
  std::vector<std::string> wrapped = {"sh", "-c", script, "erc-remote"};
  wrapped.insert(wrapped.end(), argv.begin(), argv.end());
  return command_on(host, wrapped);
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
