// The processes of a swarm on its hosts (this one, network namespaces, ssh): started, their
// exits collected, stopped. Every one gets SIGINT when this process dies (the parent-death
// signal), or on an ssh host the end of its input, a pipe whose write end only this process
// holds (erc::supervised_command_on): a signal to the local ssh would end ssh alone, not the
// program on the other host. Restarted agents, started by a process their dying predecessor
// forked, are adopted (this process is the subreaper) and reported too.
#pragma once

#include <sys/types.h>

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

  // Starts `spec` on its host; returns its number (0, 1, ... in the order started). Throws
  // std::runtime_error when it cannot (fork, pipe).
  int start(const ProcessSpec& spec);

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

  // `sig` to the swarm's process group, its ssh processes interrupted through their input first
  // (the signal then ends the local ssh, not the remote program's shutdown).
  void signal_swarm(int sig);
  // Child `child` (of a group of its own, or the terminal's) stopped: on an ssh host through its
  // input, else `sig` to its group, or to it alone when it has none.
  void stop(int child, int sig);
  // After a failed start: SIGKILL to everything started, and waits until all have gone.
  void kill_all();

 private:
  struct Child {
    pid_t pid = 0;
    ProcessGroup group = ProcessGroup::kSwarm;
    int input = -1;  // an ssh child: the write end of its input, -1 once closed
  };
  void interrupt_remote(Child& child);

  const HostsFile* hosts_;
  std::vector<Child> children_;
  pid_t swarm_group_ = 0;  // 0: none yet
};

// The run's temporary directory here, and its copy on every ssh host of `hosts`.
class RunDirectory {
 public:
  // Creates it (/tmp/erc-launch-XXXXXX); throws std::runtime_error when it cannot.
  explicit RunDirectory(const HostsFile* hosts);
  const std::string& path() const { return path_; }
  // Removes it here and on every ssh host.
  void remove() const;

 private:
  const HostsFile* hosts_;
  std::string path_;
};

}  // namespace erc::launch
