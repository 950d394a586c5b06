// erc-fake-swarm: publishes the states of N simulated robots at R Hz, and a world status, for
// load tests of observers such as erc-monitor. The robots circle; nothing is simulated.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>

#include "common/dds/dds_node.h"
#include "common/wire/wire.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"erc-fake-swarm: N robots' states at R Hz on a DDS domain, for load tests."};
  erc::cli::SwarmFlags swarm;
  int robots = 20;
  double rate_hz = 20.0, duration_s = 10.0;
  erc::log::Level log_level = erc::log::Level::info;
  erc::cli::add_swarm_options(app, swarm, 0);
  app.add_option("--robots", robots, "number of robots")->check(CLI::Range(1, 1000));
  app.add_option("--rate", rate_hz, "states per robot per second")->check(CLI::Range(0.1, 1000.0));
  app.add_option("--duration", duration_s, "seconds to run")->check(CLI::PositiveNumber);
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv, "erc-fake-swarm", log_level)) return *rc;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    erc::dds::Participant p(swarm.domain, swarm.dds_profiles, "erc-fake-swarm",
                            erc::ids::tool_place(erc::dds::free_tool_slot(swarm.domain)));
    erc::dds::Writer<erc::msg::RobotState, erc::msg::RobotStatePubSubType> states(p, erc::dds::kStateTopic, "realtime_writer");
    erc::dds::Writer<erc::msg::WorldStatus, erc::msg::WorldStatusPubSubType> status(p, erc::dds::kWorldStatusTopic, "realtime_writer");
    erc::dds::HeaderStamper stamper(erc::dds::new_incarnation());
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (std::int64_t step = 0; !g_stop; ++step) {
      const double t = step / rate_hz;
      if (t >= duration_s) break;
      for (int i = 0; i < robots; ++i) {
        const double a = 0.2 * t + 2.0 * M_PI * i / robots;
        const erc::BodyState body{erc::Vec3(10 * std::cos(a), 10 * std::sin(a), 0),
                                  erc::Vec3(-2 * std::sin(a), 2 * std::cos(a), 0)};
        erc::msg::RobotState m = erc::wire::to_wire(erc::wire::StateMessage{
            i, stamper.next(step), body, i % 3 == 0 ? erc::Mode::kTailgating : erc::Mode::kFormation, 1.0, -1, "fake"});
        states.write(m);
      }
      if (step % std::max(1, static_cast<int>(rate_hz / 10)) == 0) {
        erc::wire::StatusMessage s;
        s.header = stamper.next(step);
        s.scenario = "fake-swarm";
        s.realtime = true;
        s.sim_time_s = t;
        s.step_s = 1.0 / rate_hz;
        s.phase = erc::wire::WorldPhase::kRunning;
        s.robots_expected = s.robots_alive = robots;
        s.min_robot_distance_m = s.min_obstacle_clearance_m = 1.0;
        s.run_min_robot_distance_m = s.run_min_obstacle_clearance_m = 1.0;
        erc::msg::WorldStatus w = erc::wire::to_wire(s);
        status.write(w);
      }
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}
