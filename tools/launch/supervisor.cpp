#include "tools/launch/supervisor.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "common/os/host_commands.h"
#include "tools/launch/host_link.h"
#include "tools/launch/run_watch.h"

namespace erc::launch {
namespace {

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

using Clock = std::chrono::steady_clock;

// Starts `argv` in process group `pgid` (0: a new group led by the child; -1: ours, for a child
// that needs the terminal). With `out`/`err`, its output goes to those files. With `io` (an ssh
// connection), its input and output are those sockets, it ignores SIGINT (a Ctrl-C on the
// terminal must not cut the connection) and does not die with this process: the end of its
// input, which follows, stops its host's processes. Returns its pid.
pid_t spawn(const std::vector<std::string>& argv, pid_t pgid, const std::string& out, const std::string& err,
            const int* io = nullptr) {
  const pid_t self = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // This launcher killed (kill -9): the swarm ends as on Ctrl-C.
    if (io == nullptr) prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != self) _exit(1);  // it died before the line above
    if (pgid >= 0) setpgid(0, pgid);
    if (io != nullptr) dup2(io[0], STDIN_FILENO), dup2(io[1], STDOUT_FILENO);  // both close on exec; 0 and 1 stay
    auto redirect = [](const std::string& path, int fd) {
      if (path.empty()) return;
      const int f = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (f >= 0) dup2(f, fd), close(f);
    };
    redirect(out, STDOUT_FILENO);
    redirect(err, STDERR_FILENO);
    signal(SIGINT, io != nullptr ? SIG_IGN : SIG_DFL);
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

// Appends `bytes` to the file `path`, or to descriptor `fd` when `path` is empty.
void write_out(const std::string& path, int fd, const std::string& bytes) {
  int f = fd;
  if (!path.empty()) f = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (f < 0) return;
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(f, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  if (f != fd) close(f);
}

int to_int(const std::string& word) {
  try {
    return std::stoi(word);
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace

Supervisor::Supervisor(const HostsFile* hosts) : hosts_(hosts) {
  // Standard input, output and error open (on /dev/null if this launcher got them closed): a
  // connection's socket must not become descriptor 0 or 1 here, where the child's dup2 would
  // keep its close-on-exec flag and ssh would start without input, an end that stops its host.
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
  // Ctrl-C. By default SIGPIPE ended this launcher alone, and the swarm ran on without it. (The
  // connections are sockets written with MSG_NOSIGNAL: a connection gone raises nothing.)
  sigaction(SIGPIPE, &sa, nullptr);
}

Supervisor::~Supervisor() {
  for (Connection& c : connections_) {
    if (c.to >= 0) close(c.to);
    if (c.from >= 0) close(c.from);
  }
}

Supervisor::Connection* Supervisor::connection_of(int host) {
  for (Connection& c : connections_) {
    if (c.host == host) return &c;
  }
  return nullptr;
}

void Supervisor::send(Connection& c, const std::vector<std::string>& message) {
  if (c.to >= 0) c.outbox += host_link::encode(message);
}

void Supervisor::connect(const std::vector<HostNeeds>& needs, const std::string& launcher, const std::string& dir) {
  constexpr double kAnswerS = 20.0;
  std::vector<Clock::time_point> opened(needs.size());
  std::vector<bool> handed(needs.size(), false);
  std::size_t next = 0;
  const auto fail = [&](std::size_t i, const std::string& why) { throw std::runtime_error(needs[i].label + ": " + why); };
  while (true) {
    // Open more while fewer than kMaxAuthenticating have not answered yet.
    int waiting = 0;
    for (std::size_t i = 0; i < next; ++i) waiting += connections_[i].ready ? 0 : 1;
    while (next < needs.size() && waiting < kMaxAuthenticating) {
      const Host& host = hosts_->hosts[static_cast<std::size_t>(needs[next].host)];
      int in[2], out[2];
      if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, in) != 0 || socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, out) != 0) {
        throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
      }
      const int io[2] = {in[0], out[1]};
      Connection c;
      c.host = needs[next].host;
      c.label = needs[next].label;
      c.pid = spawn(host_part_command(host, {launcher, "--host-part", dir}), 0, "", "", io);
      close(in[0]), close(out[1]);
      c.to = in[1], c.from = out[0];
      fcntl(c.to, F_SETFL, O_NONBLOCK);
      fcntl(c.from, F_SETFL, O_NONBLOCK);
      c.last_ping = Clock::now();
      connections_.push_back(std::move(c));
      opened[next] = Clock::now();
      ++next, ++waiting;
    }
    pump();
    bool all_done = next == needs.size();
    for (std::size_t i = 0; i < next; ++i) {
      Connection& c = connections_[i];
      if (c.pid == 0) {
        const int code = WIFEXITED(c.end_status) ? WEXITSTATUS(c.end_status) : -1;
        fail(i, code == 255   ? "no connection (ssh exited with code 255)"
                : code == 127 ? launcher + " is not a program there (it needs the project's programs at the same paths)"
                              : "its part (" + launcher + " --host-part) " + describe_exit(c.end_status));
      }
      if (c.ready && !handed[i]) {
        spdlog::debug("{}: its part answered {:.2f} s after its connection was opened", c.label,
                      std::chrono::duration<double>(Clock::now() - opened[i]).count());
        // Ready: its files and checks, then their answers.
        for (const RunFile& f : needs[i].files) send(c, {"file", f.name, f.mode, f.content});
        for (const std::string& p : needs[i].programs) send(c, {"check-exec", p});
        handed[i] = true;
      }
      for (const auto& r : c.replies) {
        if (r[0] == "wrote" && !r[2].empty()) fail(i, "cannot write " + dir + "/" + r[1] + " there: " + r[2]);
        if (r[0] == "checked" && !r[2].empty()) fail(i, r[1] + " is not an executable program there (" + r[2] + ")");
      }
      const bool done = handed[i] && c.replies.size() == needs[i].files.size() + needs[i].programs.size();
      if (!done && std::chrono::duration<double>(Clock::now() - opened[i]).count() > kAnswerS) {
        fail(i, c.ready ? "no answer to the preparation in 20 s" : "does not answer (20 s)");
      }
      all_done = all_done && done;
    }
    if (all_done) {
      spdlog::debug("{} ssh hosts connected and prepared in {:.2f} s", needs.size(),
                    std::chrono::duration<double>(Clock::now() - opened[0]).count());
      return;
    }
    // Reap an ssh that ended (connection refused, program missing): pump() saw its output.
    int status = 0;
    for (Connection& c : connections_) {
      if (c.pid > 0 && waitpid(c.pid, &status, WNOHANG) == c.pid) connection_ended(c, status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int Supervisor::start(const ProcessSpec& spec) {
  const Host* host = hosts_ ? &hosts_->hosts[static_cast<std::size_t>(spec.host)] : nullptr;
  const pid_t pgid = spec.group == ProcessGroup::kOwn ? 0 : spec.group == ProcessGroup::kSwarm ? swarm_group_ : -1;
  Child child{0, spec.group, -1, true, spec.out, spec.err, true};
  // A child that needs the terminal keeps it: through an ssh of its own, with the terminal.
  if (host != nullptr && host->run.kind == HostAccess::Kind::kSsh && spec.group != ProcessGroup::kTerminal) {
    Connection* c = connection_of(spec.host);
    if (c == nullptr || c->pid == 0) throw std::runtime_error("host " + host->name + ": not connected");
    child.connection = static_cast<int>(c - connections_.data());
    std::vector<std::string> message = {"start", std::to_string(children_.size()), spec.group == ProcessGroup::kOwn ? "own" : "swarm"};
    message.insert(message.end(), spec.argv.begin(), spec.argv.end());
    send(*c, message);
  } else {
    child.pid = spawn(host != nullptr ? command_on(*host, spec.argv) : spec.argv, pgid, spec.out, spec.err);
    if (spec.group == ProcessGroup::kSwarm && swarm_group_ == 0) swarm_group_ = child.pid;
  }
  children_.push_back(child);
  pump();
  return static_cast<int>(children_.size()) - 1;
}

void Supervisor::started_all() {
  for (Connection& c : connections_) send(c, {"last-start"});
  pump();
}

void Supervisor::handle(Connection& c, const std::vector<std::string>& m) {
  if (m.empty()) return;
  const std::string& what = m[0];
  const auto child_of = [&](const std::string& word) -> Child* {
    const int n = to_int(word);
    if (n < 0 || n >= static_cast<int>(children_.size())) return nullptr;
    Child& child = children_[static_cast<std::size_t>(n)];
    return child.connection == static_cast<int>(&c - connections_.data()) ? &child : nullptr;
  };
  if (what == "ready") {
    c.ready = true;
  } else if ((what == "wrote" || what == "checked") && m.size() == 3) {
    c.replies.push_back(m);
  } else if ((what == "out" || what == "err") && m.size() == 3) {
    if (Child* child = child_of(m[1])) {
      if (what == "out") {
        write_out(child->out, STDOUT_FILENO, m[2]);
      } else {
        // Each line of its log with its host's name: "[right] erc-agent 3: warning: ...".
        std::string text;
        for (const char ch : m[2]) {
          if (child->err_at_line_start) text += "[" + hosts_->hosts[static_cast<std::size_t>(c.host)].name + "] ";
          text += ch;
          child->err_at_line_start = ch == '\n';
        }
        write_out(child->err, STDERR_FILENO, text);
      }
    }
  } else if (what == "exit" && m.size() == 3) {
    if (Child* child = child_of(m[1]); child != nullptr && child->running) {
      child->running = false;
      pending_.push_back({Exit::Kind::kChild, to_int(m[1]), 0, to_int(m[2])});
    }
  } else if (what == "adopted" && m.size() == 3) {
    pending_.push_back({Exit::Kind::kAdopted, -1, to_int(m[1]), to_int(m[2])});
  }
}

void Supervisor::pump() {
  const auto now = Clock::now();
  for (Connection& c : connections_) {
    if (c.to >= 0 && now - c.last_ping > std::chrono::duration<double>(host_link::kPingS)) {
      send(c, {"ping"});
      c.last_ping = now;
    }
    while (c.to >= 0 && !c.outbox.empty()) {
      const ssize_t n = ::send(c.to, c.outbox.data(), c.outbox.size(), MSG_NOSIGNAL);
      if (n > 0) {
        c.outbox.erase(0, static_cast<std::size_t>(n));
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else {
        if (n < 0 && errno == EAGAIN) break;
        close(c.to);  // its ssh is gone: its end is reported by waitpid
        c.to = -1;
      }
    }
    char buf[65536];
    while (c.from >= 0) {
      const ssize_t n = ::read(c.from, buf, sizeof buf);
      if (n > 0) {
        c.inbox.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) break;
      close(c.from);
      c.from = -1;
    }
    try {
      for (const auto& m : host_link::take_messages(c.inbox)) handle(c, m);
    } catch (const std::exception& e) {
      spdlog::error("{}: {}", c.label, e.what());
      c.inbox.clear();
    }
  }
}

void Supervisor::connection_ended(Connection& c, int status) {
  c.pid = 0;
  c.end_status = status;
  // What it still had to say: its ssh has ended, so the output's end is near.
  if (c.from >= 0) {
    fcntl(c.from, F_SETFL, 0);
    char buf[65536];
    for (ssize_t n; (n = ::read(c.from, buf, sizeof buf)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) break;
      c.inbox.append(buf, static_cast<std::size_t>(n));
    }
    close(c.from);
    c.from = -1;
    pump();
  }
  if (c.to >= 0) close(c.to);
  c.to = -1;
  const int index = static_cast<int>(&c - connections_.data());
  bool lost = false;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& child = children_[i];
    if (child.connection != index || !child.running) continue;
    child.running = false;
    lost = true;
    pending_.push_back({Exit::Kind::kChild, static_cast<int>(i), 0, status});
  }
  if (lost) spdlog::error("{}: the connection ended ({}) with processes still running there", c.label, describe_exit(status));
}

Supervisor::Exit Supervisor::collect() {
  pump();
  Exit e;
  if (pending_.empty()) {
    e.pid = waitpid(-1, &e.status, WNOHANG);
    if (e.pid < 0) {
      e.kind = errno == ECHILD ? Exit::Kind::kNoneLeft : Exit::Kind::kInterrupted;
      return e;
    }
    if (e.pid == 0) return e;
    for (Connection& c : connections_) {
      if (c.pid != e.pid) continue;
      connection_ended(c, e.status);
      if (pending_.empty()) return Exit{};
      break;
    }
  }
  if (!pending_.empty()) {
    e = pending_.front();
    pending_.pop_front();
    return e;
  }
  e.kind = Exit::Kind::kAdopted;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (c.pid != e.pid || c.connection >= 0) continue;
    e.kind = Exit::Kind::kChild;
    e.child = static_cast<int>(i);
    c.pid = -1;  // gone: its pid may be another process's now
    c.running = false;
    break;
  }
  return e;
}

int Supervisor::signal_received() { return g_signal; }

void Supervisor::signal_swarm(int sig) {
  for (Connection& c : connections_) send(c, {"signal-swarm", std::to_string(sig)});
  pump();
  if (swarm_group_ > 0) kill(-swarm_group_, sig);
}

void Supervisor::stop(int child, int sig) {
  Child& c = children_[static_cast<std::size_t>(child)];
  if (!c.running) return;
  if (c.connection >= 0) {
    send(connections_[static_cast<std::size_t>(c.connection)], {"stop", std::to_string(child), std::to_string(sig)});
    pump();
  } else if (c.pid > 0) {
    kill(c.group == ProcessGroup::kOwn ? -c.pid : c.pid, sig);
  }
}

void Supervisor::kill_all() {
  for (Connection& c : connections_) send(c, {"kill-all"});
  pump();
  // The end of its input: the part stops what is left and ends.
  for (Connection& c : connections_) {
    if (c.to >= 0) close(c.to);
    c.to = -1;
  }
  if (swarm_group_ > 0) kill(-swarm_group_, SIGKILL);
  for (Child& c : children_) {
    if (c.group == ProcessGroup::kOwn && c.pid > 0) kill(-c.pid, SIGKILL);
  }
  while (true) {
    pump();  // the parts' last words, so that none waits on a full output
    const pid_t pid = waitpid(-1, nullptr, WNOHANG);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) break;
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

RunDirectory::RunDirectory() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/erc-launch-XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error("cannot create a temporary directory " + tmpl + ": " + std::strerror(errno));
  }
  path_ = tmpl;
}

void RunDirectory::remove() const { std::filesystem::remove_all(path_); }

}  // namespace erc::launch
