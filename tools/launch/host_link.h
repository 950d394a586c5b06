// What the launcher and its part on an ssh host (erc-launch --host-part, host_part.h) say to each
// other over the one ssh connection to that host: the launcher writes to the part's input, the
// part to its output. A message is a line of words; a word escapes what would end it (space,
// newline, backslash, and every other control byte) as \xHH, and the empty word is \-. Pure.
//
//   launcher -> part                         part -> launcher
//   file NAME MODE CONTENT  (into its dir)   ready PID
//   check-exec PATH                          checked PATH WHY        (WHY empty: executable)
//   start N own|swarm ARGV...                out N BYTES, err N BYTES (child N's output)
//   stop N SIGNAL                            exit N WAIT_STATUS
//   signal-swarm SIGNAL                      adopted PID WAIT_STATUS (a restarted agent ended)
//   kill-all
//   last-start   (the part ends once nothing of its own is left)
//   ping         (the part takes a launcher silent for kSilenceS for gone)
#pragma once

#include <string>
#include <vector>

namespace erc::launch::host_link {

// The part stops everything of its host when it has heard nothing for this long; the launcher
// pings every kPingS.
constexpr double kSilenceS = 10.0, kPingS = 1.0;

using Message = std::vector<std::string>;

// `message` as one line, with its newline.
std::string encode(const Message& message);
// The complete lines at the front of `buffer`, decoded and removed from it; a partial last line
// stays. Throws std::invalid_argument for a malformed escape (a peer that is not the launcher).
std::vector<Message> take_messages(std::string& buffer);

}  // namespace erc::launch::host_link
