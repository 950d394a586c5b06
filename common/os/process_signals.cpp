#include "common/os/process_signals.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace erc {
namespace {

// After fork() in a threaded process only async-signal-safe calls are allowed: these are.
void close_inherited_descriptors() {
  if (close_range(3, ~0U, 0) == 0) return;
  const long max_fd = sysconf(_SC_OPEN_MAX);
  for (long fd = 3; fd < (max_fd > 0 ? max_fd : 1024); ++fd) close(static_cast<int>(fd));
}

void sleep_wall(double wall_s) {
  if (!(wall_s > 0)) return;
  timespec t{static_cast<time_t>(wall_s), static_cast<long>((wall_s - std::floor(wall_s)) * 1e9)};
  while (nanosleep(&t, &t) != 0 && errno == EINTR) {}
}

}  // namespace

void carry_out_on_self(ProcessAction action, double wall_s, const std::vector<std::string>& restart_argv) {
  switch (action) {
    case ProcessAction::kKill:
      raise(SIGKILL);
      break;
    case ProcessAction::kPause: {
      const pid_t self = getpid();
      const pid_t waker = fork();
      if (waker < 0) throw std::runtime_error(std::string("pause: fork: ") + std::strerror(errno));
      if (waker == 0) {
        close_inherited_descriptors();
        sleep_wall(wall_s);
        kill(self, SIGCONT);
        _exit(0);
      }
      raise(SIGSTOP);
      while (waitpid(waker, nullptr, 0) < 0 && errno == EINTR) {}
      return;
    }
    case ProcessAction::kRestart: {
      if (restart_argv.empty()) throw std::invalid_argument("restart: no command to start again");
      // Built before fork: the child may not allocate.
      std::vector<char*> args;
      for (const std::string& a : restart_argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      // Taken before fork: read in the child, it would be the reaper's pid when the
      // predecessor's SIGKILL came first, and the wait below would never end.
      const pid_t predecessor = getpid();
      const pid_t next = fork();
      if (next < 0) throw std::runtime_error(std::string("restart: fork: ") + std::strerror(errno));
      if (next == 0) {
        close_inherited_descriptors();
        sleep_wall(wall_s);
        // Once its predecessor is gone, its parent is the launcher (a subreaper): the launcher's
        // end, even by kill -9, ends this agent too, as every other process of the swarm.
        while (getppid() == predecessor) sleep_wall(0.001);
        prctl(PR_SET_PDEATHSIG, SIGINT);
        execv(args[0], args.data());
        _exit(127);
      }
      raise(SIGKILL);
      break;
    }
  }
}

int run_to_end(const std::vector<std::string>& argv, double timeout_s, const std::string& input) {
  // Everything the child needs is made before the fork: a DDS program has other threads, and
  // between fork and exec the child may only make async-signal-safe calls (no allocation).
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const char* in_path = input.empty() ? "/dev/null" : input.c_str();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int in = open(in_path, O_RDONLY);
    const int null = open("/dev/null", O_WRONLY);
    if (in >= 0) dup2(in, STDIN_FILENO);
    if (null >= 0) dup2(null, STDOUT_FILENO), dup2(null, STDERR_FILENO);
    execvp(args[0], args.data());
    _exit(127);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

}  // namespace erc
