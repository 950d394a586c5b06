#include "common/cli/command_line.h"

#include <string>
#include <vector>

namespace erc::cli {

CLI::Option* add_log_level_option(CLI::App& app, log::Level& level) {
  std::vector<std::string> names;
  for (log::Level l : log::kSettableLevels) names.emplace_back(log::level_name(l));
  return app
      .add_option_function<std::string>(
          "--log-level", [&level](const std::string& name) { level = log::parse_level(name); },
          "which diagnostics to show on stderr (default info)")
      ->check(CLI::IsMember(names));
}

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

std::optional<int> parse_command_line(CLI::App& app, int argc, const char* const* argv, std::string_view program,
                                      const log::Level& level) {
  if (const auto rc = parse_command_line(app, argc, argv)) return rc;
  log::setup(program, level);
  return std::nullopt;
}

}  // namespace erc::cli
