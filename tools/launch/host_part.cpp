#include "tools/launch/host_part.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "tools/launch/host_link.h"

namespace erc::launch {
namespace {

// `name` a path inside the run's directory: relative, without "." or "..".
bool inside(const std::string& name) {
  if (name.empty() || name.front() == '/') return false;
  for (const auto& part : std::filesystem::path(name)) {
    if (part == "." || part == ".." || part.empty()) return false;
  }
  return true;
}

}  // namespace

std::string write_run_file(const std::string& dir, const std::string& name, const std::string& mode, const std::string& content) {
  if (!inside(name)) return "not a path inside the run's directory";
  // Folders private to this user: a secure swarm's keys go there.
  std::filesystem::path at = dir;
  for (const auto& component : std::filesystem::path(name).parent_path()) {
    at /= component;
    mkdir(at.c_str(), 0700);
  }
  const std::string path = dir + "/" + name, part = path + ".part";
  const auto bits = static_cast<mode_t>(std::stoi(mode, nullptr, 8) & 0777);
  // Through a temporary name: a host that shares the launcher's file system (ssh to the same
  // machine) would otherwise truncate the file it reads.
  const int fd = open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, bits);
  if (fd < 0) return std::strerror(errno);
  fchmod(fd, bits);  // whatever the umask
  std::string why;
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  if (done != content.size()) why = std::strerror(errno);
  if (close(fd) != 0 && why.empty()) why = std::strerror(errno);
  if (why.empty() && rename(part.c_str(), path.c_str()) != 0) why = std::strerror(errno);
  return why;
}

namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What a launcher gone unnoticed may leave queued before the part takes it for gone.
constexpr std::size_t kMaxOutbox = 16u << 20;
// The stop sequence: SIGINT once a second, SIGKILL after this long.
constexpr double kKillAfterS = 5.0;

void set_nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

struct Child {
  pid_t pid = 0;  // 0 once ended
  bool own_group = false;
  int out = -1, err = -1;  // read ends of its output, -1 once at their end
};

class HostPart {
 public:
  explicit HostPart(std::string dir) : dir_(std::move(dir)) {}
  int run();

 private:
  void handle(const host_link::Message& m);
  void start(int n, bool own_group, const std::vector<std::string>& argv);
  void write_file(const std::string& name, const std::string& mode, const std::string& content);
  void read_input();
  // Forwards what child n's output holds now; closes `fd` (-1) at its end.
  void forward(int n, int& fd, const char* kind);
  void reap();
  void signal_everything(int sig);
  void flush(bool wait);
  void send(const host_link::Message& m) { outbox_ += host_link::encode(m); }

  std::string dir_;
  std::map<int, Child> children_;
  pid_t swarm_group_ = 0;
  std::string inbox_, outbox_;
  bool input_open_ = true, output_open_ = true, last_start_ = false, none_left_ = true;
  Clock::time_point last_heard_ = Clock::now();
  bool stopping_ = false;
  Clock::time_point stop_since_;
  double last_interrupt_s_ = -1.0;
  bool killed_ = false;
};

void HostPart::write_file(const std::string& name, const std::string& mode, const std::string& content) {
  send({"wrote", name, write_run_file(dir_, name, mode, content)});
}

void HostPart::start(int n, bool own_group, const std::vector<std::string>& argv) {
  int out[2], err[2];
  if (argv.empty() || pipe2(out, O_CLOEXEC) != 0) {
    send({"exit", std::to_string(n), std::to_string(127 << 8)});
    return;
  }
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]), close(out[1]);
    send({"exit", std::to_string(n), std::to_string(127 << 8)});
    return;
  }
  const pid_t pgid = own_group ? 0 : swarm_group_;
  const pid_t self = getpid();
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // This part killed: its processes end as on Ctrl-C.
    prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != self) _exit(1);
    setpgid(0, pgid);
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO), close(null);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) signal(sig, SIG_DFL);
    execvp(args[0], args.data());
    dprintf(STDERR_FILENO, "cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(out[1]), close(err[1]);
  if (pid < 0) {
    close(out[0]), close(err[0]);
    send({"exit", std::to_string(n), std::to_string(127 << 8)});
    return;
  }
  setpgid(pid, pgid == 0 ? pid : pgid);  // also from here: no race
  if (!own_group && swarm_group_ == 0) swarm_group_ = pid;
  set_nonblocking(out[0]);
  set_nonblocking(err[0]);
  children_[n] = Child{pid, own_group, out[0], err[0]};
  none_left_ = false;
}

void HostPart::handle(const host_link::Message& m) {
  if (m.empty()) return;
  const std::string& what = m[0];
  if (what == "file" && m.size() == 4) {
    write_file(m[1], m[2], m[3]);
  } else if (what == "check-exec" && m.size() == 2) {
    struct stat st {};
    std::string why;
    if (stat(m[1].c_str(), &st) != 0) why = std::strerror(errno);
    else if (!S_ISREG(st.st_mode) || access(m[1].c_str(), X_OK) != 0) why = "not an executable program";
    send({"checked", m[1], why});
  } else if (what == "start" && m.size() >= 4) {
    start(std::stoi(m[1]), m[2] == "own", std::vector<std::string>(m.begin() + 3, m.end()));
  } else if (what == "stop" && m.size() == 3) {
    const auto c = children_.find(std::stoi(m[1]));
    if (c != children_.end() && c->second.pid > 0) kill(c->second.own_group ? -c->second.pid : c->second.pid, std::stoi(m[2]));
  } else if (what == "signal-swarm" && m.size() == 2) {
    if (swarm_group_ > 0) kill(-swarm_group_, std::stoi(m[1]));
  } else if (what == "kill-all") {
    signal_everything(SIGKILL);
  } else if (what == "last-start") {
    last_start_ = true;
  }
  // "ping": only heard.
}

void HostPart::read_input() {
  char buf[65536];
  while (input_open_) {
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n > 0) {
      last_heard_ = Clock::now();
      inbox_.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) break;
    input_open_ = false;  // the end, or an error: the launcher is gone
  }
  try {
    for (const host_link::Message& m : host_link::take_messages(inbox_)) handle(m);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "erc-launch --host-part: %s\n", e.what());
    input_open_ = false;
  }
}

void HostPart::forward(int n, int& fd, const char* kind) {
  char buf[16384];
  while (fd >= 0) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got > 0) {
      send({kind, std::to_string(n), std::string(buf, static_cast<std::size_t>(got))});
      continue;
    }
    if (got < 0 && errno == EINTR) continue;
    if (got < 0 && errno == EAGAIN) return;
    close(fd);  // its end: every writer (a restarted agent too) has gone
    fd = -1;
  }
}

void HostPart::reap() {
  while (true) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) {
      none_left_ = true;  // ECHILD
      return;
    }
    none_left_ = false;
    if (pid == 0) return;
    bool known = false;
    for (auto& [n, c] : children_) {
      if (c.pid != pid) continue;
      known = true;
      c.pid = 0;
      // Its last words before its exit.
      forward(n, c.out, "out");
      forward(n, c.err, "err");
      send({"exit", std::to_string(n), std::to_string(status)});
      break;
    }
    if (!known) send({"adopted", std::to_string(pid), std::to_string(status)});
  }
}

void HostPart::signal_everything(int sig) {
  if (swarm_group_ > 0) kill(-swarm_group_, sig);
  for (const auto& [n, c] : children_) {
    if (c.pid > 0) kill(c.own_group ? -c.pid : c.pid, sig);
  }
}

void HostPart::flush(bool wait) {
  const auto begin = Clock::now();
  while (output_open_ && !outbox_.empty()) {
    const ssize_t n = ::write(STDOUT_FILENO, outbox_.data(), outbox_.size());
    if (n > 0) {
      outbox_.erase(0, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      if (!wait || seconds_since(begin) > 2.0) return;
      pollfd p{STDOUT_FILENO, POLLOUT, 0};
      poll(&p, 1, 50);
      continue;
    }
    output_open_ = false;  // the launcher's end is gone
    outbox_.clear();
  }
}

int HostPart::run() {
  // The run's directory, private to this user as the launcher's own (mkdtemp) is.
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(dir_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  const bool made_dir = mkdir(dir_.c_str(), 0700) == 0;
  if (!made_dir && errno != EEXIST) {
    std::fprintf(stderr, "erc-launch --host-part: %s: %s\n", dir_.c_str(), std::strerror(errno));
    return 2;
  }
  // Restarted agents are forked by their dying predecessors: as the subreaper, this part
  // becomes their parent and stops them with the others.
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a launcher gone is seen as an error on the output
  set_nonblocking(STDIN_FILENO);
  set_nonblocking(STDOUT_FILENO);
  send({"ready", std::to_string(getpid())});

  int code = 0;
  while (true) {
    std::vector<pollfd> fds;
    if (input_open_) fds.push_back({STDIN_FILENO, POLLIN, 0});
    if (output_open_ && !outbox_.empty()) fds.push_back({STDOUT_FILENO, POLLOUT, 0});
    for (const auto& [n, c] : children_) {
      if (c.out >= 0) fds.push_back({c.out, POLLIN, 0});
      if (c.err >= 0) fds.push_back({c.err, POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 20);
    read_input();
    for (auto& [n, c] : children_) {
      forward(n, c.out, "out");
      forward(n, c.err, "err");
    }
    reap();
    flush(false);

    const bool launcher_gone = !input_open_ || !output_open_ || g_signal != 0 ||
                               seconds_since(last_heard_) > host_link::kSilenceS || outbox_.size() > kMaxOutbox;
    if (launcher_gone && !stopping_) {
      stopping_ = true;
      stop_since_ = Clock::now();
      code = 1;
    }
    if (stopping_ && !none_left_) {
      const double since = seconds_since(stop_since_);
      if (since >= kKillAfterS && !killed_) {
        killed_ = true;
        signal_everything(SIGKILL);
      } else if (!killed_ && (last_interrupt_s_ < 0 || since - last_interrupt_s_ >= 1.0)) {
        last_interrupt_s_ = since;
        signal_everything(SIGINT);
      }
    }
    if (none_left_ && (last_start_ || stopping_)) break;
  }
  for (auto& [n, c] : children_) {
    forward(n, c.out, "out");
    forward(n, c.err, "err");
  }
  flush(true);
  if (made_dir) std::filesystem::remove_all(dir_, ec);
  return code;
}

}  // namespace

int run_host_part(const std::string& dir) {
  HostPart part(dir);
  return part.run();
}

}  // namespace erc::launch
