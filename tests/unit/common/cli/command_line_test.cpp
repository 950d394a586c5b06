#include "common/cli/command_line.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace erc::cli {
namespace {

using log::Level;

// What `f` writes to stderr.
template <typename F>
std::string stderr_of(F f) {
  ::testing::internal::CaptureStderr();
  f();
  return ::testing::internal::GetCapturedStderr();
}

TEST(CommandLine, LevelOption) {
  auto parse = [](std::vector<std::string> args, Level& level) {
    CLI::App app{"t"};
    add_log_level_option(app, level);
    std::reverse(args.begin(), args.end());
    app.parse(args);
  };
  Level level = Level::info;
  parse({}, level);
  EXPECT_EQ(level, Level::info);
  parse({"--log-level", "debug"}, level);
  EXPECT_EQ(level, Level::debug);
  parse({"--log-level", "off"}, level);
  EXPECT_EQ(level, Level::off);
  EXPECT_THROW(parse({"--log-level", "loud"}, level), CLI::ValidationError);
}

TEST(CommandLine, BadCommandLineExitsTwoLikeAnyBadInput) {
  auto parse = [](std::vector<const char*> args) {
    CLI::App app{"t"};
    int domain = 0;
    app.add_option("--domain", domain)->check(CLI::Range(0, 231));
    args.insert(args.begin(), "prog");
    std::optional<int> rc;
    const std::string err = stderr_of([&] {
      ::testing::internal::CaptureStdout();
      rc = parse_command_line(app, static_cast<int>(args.size()), args.data());
      ::testing::internal::GetCapturedStdout();
    });
    return std::make_pair(rc, err);
  };
  EXPECT_EQ(parse({"--domain", "7"}).first, std::nullopt);
  const auto [bad, message] = parse({"--domain", "300"});
  EXPECT_EQ(bad, 2);
  EXPECT_NE(message.find("--domain"), std::string::npos) << message;
  EXPECT_EQ(parse({"--nonsense"}).first, 2);
  EXPECT_EQ(parse({"--help"}).first, 0);
}

// Parsed, a program's log is set up under its name at the level the command line gave.
TEST(CommandLine, ParsedProgramsLogUnderTheirNameAtTheParsedLevel) {
  CLI::App app{"t"};
  Level level = Level::info;
  add_log_level_option(app, level);
  std::vector<const char*> args = {"prog", "--log-level", "warn"};
  ASSERT_EQ(parse_command_line(app, static_cast<int>(args.size()), args.data(), "erc-test", level), std::nullopt);
  const std::string err = stderr_of([] {
    spdlog::info("not shown");
    spdlog::warn("shown");
  });
  EXPECT_EQ(err, "erc-test: warning: shown\n");
  log::setup("unit_tests");
}

}  // namespace
}  // namespace erc::cli
