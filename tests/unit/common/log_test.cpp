#include "common/log.h"

#include <gtest/gtest.h>

#include <regex>

namespace erc::log {
namespace {

// What the default logger writes to stderr while `f` runs.
template <typename F>
std::string stderr_of(F f) {
  ::testing::internal::CaptureStderr();
  f();
  return ::testing::internal::GetCapturedStderr();
}

TEST(Log, OneFormatNamingTheProgramAndAnyLevelButInfo) {
  setup("erc-test", Level::info);
  const std::string out = stderr_of([] {
    spdlog::info("plain {}", 1);
    spdlog::warn("careful");
    spdlog::error("bad.yaml:4: key: expected x, found y");
    spdlog::debug("hidden at info");
  });
  EXPECT_EQ(out,
            "erc-test: plain 1\n"
            "erc-test: warning: careful\n"
            "erc-test: error: bad.yaml:4: key: expected x, found y\n");
}

TEST(Log, DebugLinesCarryTheTimeOfDay) {
  setup("erc-test", Level::trace);
  const std::string out = stderr_of([] {
    spdlog::trace("t");
    spdlog::debug("d");
    spdlog::info("i");
  });
  const std::regex want(
      "[0-2][0-9]:[0-5][0-9]:[0-6][0-9]\\.[0-9]{3} erc-test: trace: t\n"
      "[0-2][0-9]:[0-5][0-9]:[0-6][0-9]\\.[0-9]{3} erc-test: debug: d\n"
      "erc-test: i\n");
  EXPECT_TRUE(std::regex_match(out, want)) << out;
  setup("erc-test", Level::info);
}

TEST(Log, LevelFiltersAndOffSilences) {
  setup("erc-test", Level::err);
  EXPECT_EQ(stderr_of([] {
              spdlog::warn("w");
              spdlog::error("e");
            }),
            "erc-test: error: e\n");
  setup("erc-test", Level::off);
  EXPECT_EQ(stderr_of([] { spdlog::critical("c"); }), "");
  setup("erc-test", Level::info);
}

TEST(Log, HeldLinesComeOutInOrderOnRelease) {
  setup("erc-test", Level::info);
  std::string during, after;
  during = stderr_of([] {
    hold();
    spdlog::info("one");
    spdlog::error("two");
  });
  after = stderr_of([] {
    release();
    spdlog::info("three");
  });
  EXPECT_EQ(during, "");
  EXPECT_EQ(after, "erc-test: one\nerc-test: error: two\nerc-test: three\n");
}

TEST(Log, LevelNamesRoundTrip) {
  for (const char* name : {"trace", "debug", "info", "warn", "error", "off"}) {
    EXPECT_EQ(level_name(parse_level(name)), name);
  }
  EXPECT_THROW(parse_level("loud"), std::invalid_argument);
  EXPECT_THROW(parse_level("warning"), std::invalid_argument);
}

}  // namespace
}  // namespace erc::log
