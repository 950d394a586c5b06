#include "common/log.h"

#include <spdlog/sinks/base_sink.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace erc::log {
namespace {

constexpr std::array<std::string_view, 7> kLevelNames = {"trace", "debug", "info", "warn",
                                                         "error", "critical", "off"};

// The word a line shows for its level; none for info.
std::string_view line_word(Level level) {
  switch (level) {
    case Level::info: return "";
    case Level::warn: return "warning";
    default: return level_name(level);
  }
}

class ProgramSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit ProgramSink(std::string program) : program_(std::move(program)) {}

  void set_held(bool held) {
    std::lock_guard<std::mutex> lock(mutex_);
    held_ = held;
    if (!held_) {
      std::fwrite(held_text_.data(), 1, held_text_.size(), stderr);
      std::fflush(stderr);
      held_text_.clear();
    }
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    std::string line;
    if (msg.level <= Level::debug) line += time_of_day(msg.time);
    line += program_;
    line += ": ";
    if (const std::string_view word = line_word(msg.level); !word.empty()) {
      line += word;
      line += ": ";
    }
    line.append(msg.payload.data(), msg.payload.size());
    line += '\n';
    if (held_) {
      held_text_ += line;
    } else {
      std::fwrite(line.data(), 1, line.size(), stderr);
    }
  }
  void flush_() override { std::fflush(stderr); }

 private:
  static std::string time_of_day(spdlog::log_clock::time_point t) {
    const std::time_t seconds = spdlog::log_clock::to_time_t(t);
    std::tm local{};
    localtime_r(&seconds, &local);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%02d:%02d:%02d.%03d ", local.tm_hour, local.tm_min, local.tm_sec,
                  static_cast<int>(ms));
    return buf;
  }

  std::string program_;
  bool held_ = false;
  std::string held_text_;
};

std::shared_ptr<ProgramSink>& current_sink() {
  static std::shared_ptr<ProgramSink> sink;
  return sink;
}

}  // namespace

void setup(std::string_view program_name, Level level) {
  auto sink = std::make_shared<ProgramSink>(std::string(program_name));
  auto logger = std::make_shared<spdlog::logger>(std::string(program_name), sink);
  logger->set_level(level);
  logger->flush_on(Level::trace);  // every line reaches stderr at once, as fprintf's did
  spdlog::set_default_logger(logger);
  current_sink() = sink;
}

std::string_view level_name(Level level) {
  const auto i = static_cast<std::size_t>(level);
  return i < kLevelNames.size() ? kLevelNames[i] : "off";
}

Level parse_level(std::string_view name) {
  for (Level l : kSettableLevels) {
    if (name == level_name(l)) return l;
  }
  throw std::invalid_argument("log level '" + std::string(name) +
                              "': expected one of trace, debug, info, warn, error, off");
}

void hold() {
  if (current_sink()) current_sink()->set_held(true);
}

void release() {
  if (current_sink()) current_sink()->set_held(false);
}

}  // namespace erc::log
