// The processes of a swarm on its hosts (this one, network namespaces, ssh): started, their
// exits collected, stopped. Every local one gets SIGINT when this process dies (the
// parent-death signal). An ssh host is reached through one ssh connection, opened before its
// processes start, to the launcher's part there (erc-launch --host-part, host_part.h), which
// starts, watches and stops that host's processes and forwards their output and exits
// (host_link.h); the end of the connection's input, which only this process holds, stops them
// all, so also this process's death. Restarted agents, started by a process their dying
// predecessor forked, are adopted (this process, and every host part, is the subreaper) and
// reported too.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <string>
#include <vector>

#include "common/hosts.h"
#include "tools/launch/swarm_processes.h"

namespace erc::launch {

class Supervisor {
 public:
  // `hosts`: the swarm's hosts file, nullptr: every process on this host. One per process: it
  // opens the standard descriptors that are closed (on /dev/null), becomes the subreaper and
  // takes SIGINT, SIGTERM, SIGHUP and SIGPIPE (signal_received).
  explicit Supervisor(const HostsFile* hosts);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // What an ssh host needs before its processes start: the run's files written into the run's
  // directory there (its name there, its permission bits, its content), and the programs that
  // must be there. `label` names the host in messages ("host right (ssh robot@10.0.0.3)").
  struct RunFile {
    std::string name, mode, content;
  };
  struct HostNeeds {
    int host = 0;
    std::string label;
    std::vector<RunFile> files;
    std::vector<std::string> programs;
  };
  // Opens the connection to every host of `needs` (its part is `launcher` there, with `dir` as
  // the run's directory), at most kMaxAuthenticating not yet answering at once, and hands each
  // its files and checks. Throws std::runtime_error naming the first host that does not answer
  // within 20 s, cannot run `launcher`, cannot take a file or lacks a program. Once, before
  // the first start.
  static constexpr int kMaxAuthenticating = 8;
  void connect(const std::vector<HostNeeds>& needs, const std::string& launcher, const std::string& dir);

  // Starts `spec` on its host; returns its number (0, 1, ... in the order started). Throws
  // std::runtime_error when it cannot (fork, pipe; an ssh host not connected).
  int start(const ProcessSpec& spec);
  // Every process is started: each host part may end once nothing of its own is left.
  void started_all();

  struct Exit {
    enum class Kind {
      kNone,         // nothing ended (yet)
      kChild,        // child `child` ended
      kAdopted,      // an adopted process ended (child -1)
      kInterrupted,  // the wait was interrupted by a signal
      kNoneLeft,     // no process left, adopted ones included
    } kind = Kind::kNone;
    int child = -1;
    pid_t pid = 0;
    int status = 0;  // wait status
  };
  // One ended process, without waiting.
  Exit collect();

  // The last of those signals this process got; 0: none yet.
  static int signal_received();

  // `sig` to the swarm's process group on every host (not to the processes in groups of their
  // own: the discovery servers).
  void signal_swarm(int sig);
  // Child `child` (of a group of its own, or the terminal's) stopped: `sig` to its group, or to
  // it alone when it has none.
  void stop(int child, int sig);
  // After a failed start: SIGKILL to everything started, and waits until all have gone.
  void kill_all();

 private:
  struct Child {
    pid_t pid = 0;  // here: its pid, -1 once ended; on an ssh host: 0
    ProcessGroup group = ProcessGroup::kSwarm;
    int connection = -1;  // on an ssh host: its host's connection
    bool running = true;
    std::string out, err;  // on an ssh host: where its forwarded output goes (empty: ours)
    bool err_at_line_start = true;
  };
  struct Connection {
    int host = 0;
    std::string label;
    pid_t pid = 0;         // the local ssh, 0 once ended
    int end_status = 0;    // then its wait status
    int to = -1, from = -1;  // our ends of its input and output
    std::string outbox, inbox;
    bool ready = false;
    std::vector<std::vector<std::string>> replies;  // answers to files and checks
    std::chrono::steady_clock::time_point last_ping;
  };
  // Writes what is queued, reads what arrived and acts on it, for every connection.
  void pump();
  void send(Connection& c, const std::vector<std::string>& message);
  void handle(Connection& c, const std::vector<std::string>& message);
  void connection_ended(Connection& c, int status);
  Connection* connection_of(int host);

  const HostsFile* hosts_;
  std::vector<Child> children_;
  std::vector<Connection> connections_;
  std::deque<Exit> pending_;  // ends reported by the hosts, not yet collected
  pid_t swarm_group_ = 0;  // 0: none yet
};

// The run's temporary directory here (on an ssh host, its part makes and removes the same path).
class RunDirectory {
 public:
  // Creates it ($TMPDIR/erc-launch-XXXXXX, /tmp without TMPDIR); throws std::runtime_error when
  // it cannot.
  RunDirectory();
  const std::string& path() const { return path_; }
  void remove() const;

 private:
  std::string path_;
};

}  // namespace erc::launch
