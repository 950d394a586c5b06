// The commands that reach a host of the swarm's hosts file (common/hosts.h): a program run there
// (as is, in its network namespace, or over ssh), and the nftables rules that cut it off. They
// only build argument vectors; the launcher and erc-fault run them.
#pragma once

#include <string>
#include <vector>

#include "common/hosts.h"

namespace erc {

// `word` as one word of a shell command line (single-quoted).
std::string quote_for_shell(const std::string& word);

// The command that runs `argv` on `host`: as is when local, under `ip netns exec NAME`, or
// through ssh (batch mode, every word quoted for the remote shell).
std::vector<std::string> command_on(const Host& host, const std::vector<std::string>& argv);

// The ssh connection to the launcher's part on an ssh host (erc-launch --host-part), which
// starts and watches everything of that host: command_on, with ssh asking the server every 2 s
// whether it is still there, so that a cut connection ends ssh within about 8 s (without it, a
// connection cut silently stays open). Local and network namespace hosts: command_on.
std::vector<std::string> host_part_command(const Host& host, const std::vector<std::string>& argv);

// Cutting a host off the others: nftables rules in the host's own network namespace that drop
// every packet in and out but on loopback (its processes still talk among themselves), or with
// `loss` < 1 that share of them, each packet on its own (nftables' numgen random, in steps of
// 0.001), and their removal. Only for network-namespace hosts: on a local host the rules would
// cut this machine off, on an ssh host the very connection that must heal it. Throws
// std::invalid_argument naming why not, and for a loss outside (0, 1].
std::vector<std::string> cut_off_command(const Host& host, double loss = 1.0);
std::vector<std::string> heal_command(const Host& host);

}  // namespace erc
