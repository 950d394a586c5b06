// One log format for every program, on spdlog's default logger:
//   "erc-world: message"              info, the normal case: no level word
//   "erc-world: warning: message"     warn, error and critical name their level
//   "12:03:04.512 erc-world: debug: message"   debug and trace add the wall time of day
// Info and above carry no time stamp: those lines are read by people and matched by scripts,
// and a run's recording has the times; at debug the time orders events across processes.
#pragma once

#include <spdlog/spdlog.h>

#include <optional>
#include <string>
#include <string_view>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace erc::log {

using Level = spdlog::level::level_enum;

// Makes spdlog's default logger write lines of the format above to stderr for
// `program_name` at `level` and above. Call once, first thing in main; calling it again
// replaces the name and level.
void setup(std::string_view program_name, Level level = Level::info);

// "trace", "debug", "info", "warn", "error", "off": the --log-level spelling.
std::string_view level_name(Level level);
// The inverse of level_name; throws std::invalid_argument naming the accepted words.
Level parse_level(std::string_view name);

// Adds "--log-level trace|debug|info|warn|error|off" (default info) to `app`, into `level`.
CLI::Option* add_level_option(CLI::App& app, Level& level);

// Parses the command line into `app`. Returns the exit code to leave with when the program
// must not go on: 0 after --help, 2 for a bad command line (CLI11's message on stderr), as
// for any other bad input; nullopt to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv);

// While a full-screen view owns the terminal: keep every line in memory instead of writing it.
void hold();
// Writes what was held, in order, and writes directly again.
void release();

}  // namespace erc::log
