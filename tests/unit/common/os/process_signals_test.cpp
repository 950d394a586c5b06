#include "common/os/process_signals.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace erc {
namespace {

// Runs `body` in a child process and returns its wait status (WUNTRACED: a stop is reported).
template <typename F>
pid_t in_child(F body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  return pid;
}

TEST(CarryOutOnSelf, KillIsSigkill) {
  const pid_t pid = in_child([] { carry_out_on_self(ProcessAction::kKill, 0.0, {}); });
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
}

TEST(CarryOutOnSelf, PauseStopsThenGoesOnAfterTheDuration) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = in_child([] {
    carry_out_on_self(ProcessAction::kPause, 0.3, {});
    _exit(7);  // reached only once continued
  });
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(status));
  EXPECT_EQ(WSTOPSIG(status), SIGSTOP);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.3);
}

TEST(CarryOutOnSelf, RestartKillsThenStartsTheCommandAgainLater) {
  const std::string marker = testing::TempDir() + "/restart-" + std::to_string(getpid());
  std::filesystem::remove(marker);
  const pid_t pid = in_child([&] {
    carry_out_on_self(ProcessAction::kRestart, 0.2, {"/bin/sh", "-c", "echo again > '" + marker + "'"});
  });
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_FALSE(std::filesystem::exists(marker));  // not before its time
  for (int i = 0; i < 100 && !std::filesystem::exists(marker); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::ifstream in(marker);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "again");
  std::filesystem::remove(marker);
}

}  // namespace
}  // namespace erc
