#include "tools/launch/supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "common/os/host_commands.h"
#include "common/os/process_signals.h"

namespace erc::launch {
namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

// Starts `argv` in process group `pgid` (0: a new group led by the child; -1: ours, for a child
// that needs the terminal). With `out`/`err`, its output goes to those files. With `input` (an
// ssh child, erc::supervised_command_on), its input is the read end of that pipe and it ignores
// SIGINT. Returns its pid.
pid_t spawn(const std::vector<std::string>& argv, pid_t pgid, const std::string& out, const std::string& err,
            const int* input) {
  const pid_t self = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // This launcher killed (kill -9): the swarm ends as on Ctrl-C. (An ssh child needs no signal:
    // the end of its input, whose other end only this launcher holds, interrupts its program.)
    if (input == nullptr) prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != self) _exit(1);  // it died before the line above
    if (pgid >= 0) setpgid(0, pgid);
    if (input != nullptr) dup2(input[0], STDIN_FILENO);  // both ends close on exec; 0 stays
    auto redirect = [](const std::string& path, int fd) {
      if (path.empty()) return;
      const int f = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (f >= 0) dup2(f, fd), close(f);
    };
    redirect(out, STDOUT_FILENO);
    redirect(err, STDERR_FILENO);
    signal(SIGINT, input != nullptr ? SIG_IGN : SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());  // "ip" and "ssh" (a host's command) from PATH
    spdlog::error("cannot start {}: {}", args[0], std::strerror(errno));
    _exit(127);
  }
  if (pgid >= 0) setpgid(pid, pgid == 0 ? pid : pgid);  // also from the parent: no race
  return pid;
}

}  // namespace

Supervisor::Supervisor(const HostsFile* hosts) : hosts_(hosts) {
  // Standard input, output and error open (on /dev/null if this launcher got them closed): an ssh
  // child's input pipe must not become descriptor 0 here, where the child's dup2 would keep its
  // close-on-exec flag and ssh would start without input, an end that interrupts its program.
  for (int fd = STDIN_FILENO; fd <= STDERR_FILENO; ++fd) {
    if (fcntl(fd, F_GETFD) < 0 && errno == EBADF && open("/dev/null", O_RDWR) != fd) break;
  }

  // A restarted agent (a process fault) is started by a process its dying predecessor forked:
  // as the subreaper, this launcher becomes its parent, waits for it and stops it at the end.
  prctl(PR_SET_CHILD_SUBREAPER, 1);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
  // Output into a pipe whose reader has gone (`erc-launch ... | head`): stop the swarm as on
  // Ctrl-C. By default SIGPIPE ended this launcher alone, and the swarm ran on without it.
  sigaction(SIGPIPE, &sa, nullptr);
}

Supervisor::~Supervisor() {
  for (Child& c : children_) interrupt_remote(c);
}

int Supervisor::start(const ProcessSpec& spec) {
  const Host* host = hosts_ ? &hosts_->hosts[static_cast<std::size_t>(spec.host)] : nullptr;
  const pid_t pgid = spec.group == ProcessGroup::kOwn ? 0 : spec.group == ProcessGroup::kSwarm ? swarm_group_ : -1;
  Child child{0, spec.group, -1};
  // An ssh child's input is a pipe whose write end only this launcher holds: closing it (or this
  // launcher's death) interrupts the remote program, which a signal to the local ssh cannot. A
  // child that needs the terminal keeps the terminal's input.
  if (host != nullptr && host->run.kind == HostAccess::Kind::kSsh && spec.group != ProcessGroup::kTerminal) {
    int input[2];
    if (pipe2(input, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    child.pid = spawn(supervised_command_on(*host, spec.argv), pgid, spec.out, spec.err, input);
    close(input[0]);
    child.input = input[1];
  } else {
    child.pid = spawn(host != nullptr ? command_on(*host, spec.argv) : spec.argv, pgid, spec.out, spec.err, nullptr);
  }
  if (spec.group == ProcessGroup::kSwarm && swarm_group_ == 0) swarm_group_ = child.pid;
  children_.push_back(child);
  return static_cast<int>(children_.size()) - 1;
}

Supervisor::Exit Supervisor::collect() {
  Exit e;
  e.pid = waitpid(-1, &e.status, WNOHANG);
  if (e.pid < 0) {
    e.kind = errno == ECHILD ? Exit::Kind::kNoneLeft : Exit::Kind::kInterrupted;
    return e;
  }
  if (e.pid == 0) return e;
  e.kind = Exit::Kind::kAdopted;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (c.pid != e.pid) continue;
    e.kind = Exit::Kind::kChild;
    e.child = static_cast<int>(i);
    c.pid = -1;           // gone: its pid may be another process's now
    interrupt_remote(c);  // (only its pipe is left)
    break;
  }
  return e;
}

int Supervisor::signal_received() { return g_signal; }

void Supervisor::signal_swarm(int sig) {
  // The servers, in groups of their own, go last (stop).
  for (Child& c : children_) {
    if (c.group != ProcessGroup::kOwn) interrupt_remote(c);
  }
  if (swarm_group_ > 0) kill(-swarm_group_, sig);
}

void Supervisor::stop(int child, int sig) {
  Child& c = children_[static_cast<std::size_t>(child)];
  if (c.pid <= 0) return;
  if (c.input >= 0) {
    interrupt_remote(c);
  } else {
    kill(c.group == ProcessGroup::kOwn ? -c.pid : c.pid, sig);
  }
}

void Supervisor::kill_all() {
  signal_swarm(SIGKILL);
  for (Child& c : children_) {
    if (c.group != ProcessGroup::kOwn || c.pid <= 0) continue;
    interrupt_remote(c);
    kill(-c.pid, SIGKILL);
  }
  while (waitpid(-1, nullptr, 0) > 0) {
  }
}

void Supervisor::interrupt_remote(Child& child) {
  if (child.input < 0) return;
  close(child.input);
  child.input = -1;
}

RunDirectory::RunDirectory(const HostsFile* hosts) : hosts_(hosts) {
  char tmpl[] = "/tmp/erc-launch-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) throw std::runtime_error(std::string("cannot create a temporary directory: ") + std::strerror(errno));
  path_ = tmpl;
}

void RunDirectory::remove() const {
  std::filesystem::remove_all(path_);
  for (std::size_t h = 0; hosts_ && h < hosts_->hosts.size(); ++h) {
    if (hosts_->hosts[h].run.kind == HostAccess::Kind::kSsh) run_to_end(command_on(hosts_->hosts[h], {"rm", "-rf", path_}), 20.0);
  }
}

}  // namespace erc::launch
