// One log format for every program, on spdlog's default logger:
//   "erc-world: message"              info, the normal case: no level word
//   "erc-world: warning: message"     warn, error and critical name their level
//   "12:03:04.512 erc-world: debug: message"   debug and trace add the wall time of day
// Info and above carry no time stamp: those lines are read by people and matched by scripts,
// and a run's recording has the times; at debug the time orders events across processes.
#pragma once

#include <spdlog/spdlog.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace erc::log {

using Level = spdlog::level::level_enum;

// Makes spdlog's default logger write lines of the format above to stderr for
// `program_name` at `level` and above. Call once, first thing in main; calling it again
// replaces the name and level.
void setup(std::string_view program_name, Level level = Level::info);

// The levels --log-level offers (critical is error's alias only).
inline constexpr std::array<Level, 6> kSettableLevels = {Level::trace, Level::debug, Level::info,
                                                         Level::warn,  Level::err,   Level::off};

// "trace", "debug", "info", "warn", "error", "off": the --log-level spelling.
std::string_view level_name(Level level);
// The inverse of level_name; throws std::invalid_argument naming the accepted words.
Level parse_level(std::string_view name);

// While a full-screen view owns the terminal: keep every line in memory instead of writing it.
void hold();
// Writes what was held, in order, and writes directly again.
void release();

}  // namespace erc::log
