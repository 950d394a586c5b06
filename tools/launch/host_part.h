// erc-launch --host-part DIR: the launcher's part on an ssh host, started once per host over the
// launcher's one ssh connection to it (supervisor.h). It writes the run's files into DIR, checks
// the programs, starts the host's processes, forwards their output and reports their exits, all
// as messages on that connection (host_link.h). It becomes the subreaper, so an agent restarted
// by a process fault is its child too and is reported. Nothing of its host outlives the
// launcher: the end of its input (the launcher gone, Ctrl-C'd away, or the connection closed), a
// launcher silent for host_link::kSilenceS (a connection cut without either end noticing), or a
// signal to the part stop every process it started: SIGINT once a second, SIGKILL after 5 s.
// It ends once nothing of its own is left, after the launcher's last start or after stopping,
// and removes DIR if it made it.
#pragma once

#include <string>

namespace erc::launch {

// Writes `content` to `name`, a path inside the run's directory `dir`, with permission bits
// `mode` (octal text, e.g. "600"), through a temporary name, the folders on the way made private
// to this user (700). Returns "" or why not. (The part writes the files the launcher sends; the
// launcher writes its own host's copies with it too.)
std::string write_run_file(const std::string& dir, const std::string& name, const std::string& mode, const std::string& content);

// Returns the part's exit code: 0 after the launcher's last start, 1 when it had to stop its
// processes, 2 when it could not begin (DIR).
int run_host_part(const std::string& dir);

}  // namespace erc::launch
