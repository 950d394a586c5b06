// The commands that run a program on a host of the hosts file, and cut it off.
#include "common/os/host_commands.h"

#include <gtest/gtest.h>

namespace erc {
namespace {

const char* kThree = R"(hosts:
  - {name: base, address: 10.0.0.1, run: local}
  - {name: left, address: 10.0.0.2, run: {netns: erc-left}}
  - {name: right, address: 10.0.0.3, run: {ssh: robot@10.0.0.3}}
world: base
robots: {spread: [left, right]}
)";

TEST(HostCommands, CommandsOnAHost) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const std::vector<std::string> argv = {"/opt/erc/bin/erc-agent", "--scenario", "it's.yaml"};
  EXPECT_EQ(command_on(f.hosts[0], argv), argv);
  EXPECT_EQ(command_on(f.hosts[1], argv),
            (std::vector<std::string>{"ip", "netns", "exec", "erc-left", "/opt/erc/bin/erc-agent", "--scenario", "it's.yaml"}));
  const std::vector<std::string> ssh = command_on(f.hosts[2], argv);
  ASSERT_FALSE(ssh.empty());
  EXPECT_EQ(ssh.front(), "ssh");
  EXPECT_EQ(ssh[ssh.size() - 2], "--");
  EXPECT_EQ(ssh.back(), "exec '/opt/erc/bin/erc-agent' '--scenario' 'it'\\''s.yaml'");
}

// The connection to an ssh host's part: ssh's own command, asking for the server's sign of
// life; the other hosts as any command.
TEST(HostCommands, TheConnectionToAHostPart) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const std::vector<std::string> part = {"/opt/erc/bin/erc-launch", "--host-part", "/tmp/erc-launch-x"};
  EXPECT_EQ(host_part_command(f.hosts[0], part), part);
  EXPECT_EQ(host_part_command(f.hosts[1], part), command_on(f.hosts[1], part));
  const std::vector<std::string> ssh = host_part_command(f.hosts[2], part);
  const std::vector<std::string> plain = command_on(f.hosts[2], part);
  ASSERT_EQ(ssh.size(), plain.size() + 4);
  EXPECT_EQ(ssh.front(), "ssh");
  EXPECT_EQ((std::vector<std::string>(ssh.begin() + 1, ssh.begin() + 5)),
            (std::vector<std::string>{"-o", "ServerAliveInterval=2", "-o", "ServerAliveCountMax=3"}));
  EXPECT_EQ((std::vector<std::string>(ssh.begin() + 5, ssh.end())), (std::vector<std::string>(plain.begin() + 1, plain.end())));
  EXPECT_EQ(ssh.back(), "exec '/opt/erc/bin/erc-launch' '--host-part' '/tmp/erc-launch-x'");
}

TEST(HostCommands, CutOffCommands) {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  const Host& left = f.hosts[1];  // a network namespace
  const std::vector<std::string> cut = cut_off_command(left);
  ASSERT_EQ(cut.size(), 6u);
  EXPECT_EQ((std::vector<std::string>(cut.begin(), cut.begin() + 5)),
            (std::vector<std::string>{"ip", "netns", "exec", "erc-left", "nft"}));
  EXPECT_NE(cut[5].find("input iifname != \"lo\" drop"), std::string::npos) << cut[5];
  EXPECT_NE(cut[5].find("output oifname != \"lo\" drop"), std::string::npos) << cut[5];
  // A share of the packets, each on its own, both ways.
  const std::string lossy = cut_off_command(left, 0.3)[5];
  EXPECT_NE(lossy.find("input iifname != \"lo\" numgen random mod 1000 < 300 drop"), std::string::npos) << lossy;
  EXPECT_NE(lossy.find("output oifname != \"lo\" numgen random mod 1000 < 300 drop"), std::string::npos) << lossy;
  EXPECT_EQ(cut_off_command(left, 1.0), cut);
  EXPECT_THROW(cut_off_command(left, 0.0), std::invalid_argument);
  EXPECT_THROW(cut_off_command(left, 1.5), std::invalid_argument);
  EXPECT_THROW(cut_off_command(f.hosts[0]), std::invalid_argument);  // local: this machine
  EXPECT_THROW(cut_off_command(f.hosts[2]), std::invalid_argument);  // ssh: the connection
  EXPECT_EQ(heal_command(left).back(), "delete table inet erc_cut");
}

}  // namespace
}  // namespace erc
