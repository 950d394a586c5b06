// Process faults carried out on real processes: the process meant does it to itself, with real
// signals, at the moment its own clock says (a scheduled fault's simulated time, or a live
// command's arrival). So a fault needs no access to the host the process runs on, and it lands
// at the right simulated time whatever the start-up took.
#pragma once

#include <string>
#include <vector>

#include "common/scenario.h"

namespace erc {

// Carries out `action` on the calling process:
// - kill: SIGKILL, now.
// - pause: a small waker process is forked to send SIGCONT after `wall_s`, then SIGSTOP; returns
//   once continued (the waker reaped).
// - restart: a process is forked that, after `wall_s`, starts `restart_argv` (argv[0] a path)
//   in its place; then SIGKILL. The new process is a new incarnation with the same arguments.
// The forked processes close every inherited descriptor but stdin/stdout/stderr first, so that
// no socket or lock of the dying process outlives it. Returns only for pause.
void carry_out_on_self(ProcessAction action, double wall_s, const std::vector<std::string>& restart_argv);

// Runs `argv` (argv[0] looked up in PATH) to its end, its stdin from the file `input` (or
// nothing), its output discarded; returns its wait status, or -1 when it took longer than
// `timeout_s` (it is then killed).
int run_to_end(const std::vector<std::string>& argv, double timeout_s, const std::string& input = "");

}  // namespace erc
