// The commands that run a program on a host of the hosts file, and cut it off.
#include "common/os/host_commands.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>

#include "common/os/process_signals.h"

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

// What the remote shell of an ssh host runs for a supervised program, run here by sh with its
// input from a pipe that ends after 0.5 s: the end interrupts the program with SIGINT, and its
// exit code comes back; one that ignores SIGINT is killed 5 s later.
int remote_shell_status(const std::vector<std::string>& program, const std::string& input_for = "0.5") {
  const HostsFile f = read_hosts(kThree, "h.yaml");
  EXPECT_EQ(supervised_command_on(f.hosts[0], program), program);
  EXPECT_EQ(supervised_command_on(f.hosts[1], program), command_on(f.hosts[1], program));
  const std::vector<std::string> ssh = supervised_command_on(f.hosts[2], program);
  const std::vector<std::string> plain = command_on(f.hosts[2], program);
  EXPECT_EQ(std::vector<std::string>(ssh.begin(), ssh.end() - 1), std::vector<std::string>(plain.begin(), plain.end() - 1));
  return run_to_end({"sh", "-c", "sleep " + input_for + " | " + ssh.back()}, 20.0);
}

TEST(HostCommands, ASupervisedSshProgramEndsWithItsInput) {
  const auto start = std::chrono::steady_clock::now();
  const int status = remote_shell_status({"sh", "-c", "trap 'exit 7' INT; while :; do sleep 0.1; done"});
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(4));
}

TEST(HostCommands, ASupervisedSshProgramThatIgnoresSigintIsKilled) {
  const int status = remote_shell_status({"sh", "-c", "trap '' INT; exec sleep 30"});
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGKILL);  // sh's code for a command killed (ssh says 255)
}

// A program that ends by itself while its input is still open: its own exit code, and the
// reader, no longer its parent's child when the input ends, signals nobody.
TEST(HostCommands, ASupervisedSshProgramThatEndsKeepsItsExitCode) {
  const int status = remote_shell_status({"sh", "-c", "exit 3"}, "1");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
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
