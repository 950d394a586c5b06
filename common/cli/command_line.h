// What every program's command line has in common (CLI11): the --log-level option and the
// parse that turns a bad command line into exit code 2, as any other bad input.
#pragma once

#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>

#include "common/log.h"

namespace erc::cli {

// Adds "--log-level trace|debug|info|warn|error|off" (default info) to `app`, into `level`.
CLI::Option* add_log_level_option(CLI::App& app, log::Level& level);

// Parses the command line into `app`. Returns the exit code to leave with when the program
// must not go on: 0 after --help, 2 for a bad command line (CLI11's message on stderr), as
// for any other bad input; nullopt to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv);
// The same, and then, to go on, the log set up for `program` at `level` as parsed (log::setup):
// what every program does first.
std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv, std::string_view program,
                                      const log::Level& level);

}  // namespace erc::cli
