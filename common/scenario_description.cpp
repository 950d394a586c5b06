// The description of a scenario file: every key in file order (common/scenario_keys.h). The
// sections with records of their own come from their subject's file, a controller's own keys
// from its table (common/controller_keys.h); the rest is here.
#include <cmath>
#include <limits>
#include <optional>

#include "common/controller_keys.h"
#include "common/scenario_keys.h"

namespace erc::keys {
namespace {

Key controller_name_key() {
  std::string type;
  for (const BuiltinController& c : kBuiltinControllers) type += std::string(c.name) + " | ";
  return value(
      "name", type + "external:NAME", "",
      [](const Node& n, const std::string& path, Scenario& s) {
        const std::optional<ControllerName> name =
            n.kind == Node::Kind::kScalar ? ControllerName::parse(n.text) : std::nullopt;
        if (name) {
          s.controller.name = *name;
        } else if (n.kind == Node::Kind::kScalar && n.text.starts_with("external:")) {
          fail(n.loc, path, "external:NAME with NAME of a-z, 0-9, _ and -", describe(n));
        } else {
          fail(n.loc, path, "one of " + builtin_controller_names(), describe(n));
        }
      },
      [](const Scenario& s) { return s.controller.name.text(); },
      "the controller: ERC, the APF or IAPF baseline, or one an agent program registers");
}

Key u_ref_key() {
  return value(
      "u_ref", "[x, y, z]", "non-zero in x or y",
      [](const Node& n, const std::string& path, Scenario& s) {
        Vec3 u = as_point3(n, path, "a direction");
        const double norm = u.norm();
        if (norm == 0.0) fail(n.loc, path, "a non-zero direction", render(n));
        if (u.x() == 0.0 && u.y() == 0.0) {
          fail(n.loc, path, "a direction with a non-zero x or y component", render(n));
        }
        // Already unit (to rounding) stays bit-for-bit, so to_yaml output loads back unchanged.
        if (std::abs(norm - 1.0) > 4.0 * std::numeric_limits<double>::epsilon()) u /= norm;
        s.controller.u_ref = u;
      },
      [](const Scenario& s) { return yaml_point(s.controller.u_ref); },
      "migration direction, made unit on loading; the goal is along x");
}

// run.security: a directory's path, written only when set (a plain run's scenario.yaml stays as
// it was).
Key security_key() {
  Key k = value(
      "security", "path", "a directory",
      [](const Node& n, const std::string& path, Scenario& s) {
        s.run.security = as_string(n, path);
        if (s.run.security.empty()) fail(n.loc, path, "a directory's path", describe(n));
      },
      [](const Scenario& s) { return quote(s.run.security); },
      "a secure swarm's directory (deploy/security/make-certs.sh): authenticated, access-controlled, encrypted; "
      "default: none, a plain swarm");
  k.has_default = false;
  k.omit = [](const Scenario& s) { return s.run.security.empty(); };
  return k;
}

// The run section, checked against time.step_s (read before it): a realtime command arrives once
// a step, so a watchdog timeout of a step or less would brake every robot between two commands.
Key run_section(std::vector<Key> keys) {
  Key k = section("run", std::move(keys));
  k.finish = [](const MapView* m, const Loc& top, Scenario& s) {
    if (s.run.command_timeout_s > s.step_s) return;
    const std::string expected = "a number > time.step_s (" + format_double(s.step_s) + ")";
    const Node* given = m ? m->find("command_timeout_s") : nullptr;
    if (given) fail(given->loc, "run.command_timeout_s", expected, given->text);
    fail(m ? m->node().loc : top, "run.command_timeout_s", expected, "the default " + format_double(s.run.command_timeout_s));
  };
  return k;
}

}  // namespace

const std::vector<Key>& description() {
  static const std::vector<Key> keys = [] {
    const auto c = [](auto member) { return at(&Scenario::controller, member); };
    const auto run = [](auto member) { return at(&Scenario::run, member); };

    // Applied before the keys are read (scenario.cpp), and never written: a resolved scenario
    // holds the preset's settings.
    Key preset = value(
        "preset", "a preset's name", "a preset of presets.yaml", nullptr, [](const Scenario&) { return std::string(); },
        "the settings of a preset of presets.yaml, under the file's own: the file's keys, then --set, replace them; "
        "written out as the settings");
    preset.has_default = false;
    preset.omit = [](const Scenario&) { return true; };
    Key name = value(
        "name", "string", "non-empty",
        [](const Node& n, const std::string& path, Scenario& s) {
          s.name = as_string(n, path);
          if (s.name.empty()) fail(n.loc, path, "a non-empty name", describe(n));
        },
        [](const Scenario& s) { return quote(s.name); }, "the run's name in records and tables; default: the file name");
    name.has_default = false;
    name.early = true;
    Key seed = value(
        "seed", "integer", ">= 0",
        [](const Node& n, const std::string& path, Scenario& s) { s.seed = as_uint64(n, path); },
        [](const Scenario& s) { return std::to_string(s.seed); }, "seeds the baselines' random terms");
    seed.early = true;

    Key comm_range = number("comm_range_m", at(&Scenario::comm_range_m), yaml::within(0.0, 1e4),
                            "the radio: a robot receives the states of the peers within this distance (true positions, "
                            "each step) and its controller uses those whose newest state is within it; 0: every peer");
    comm_range.omit = [](const Scenario& s) { return s.comm_range_m == 0.0; };
    Key comm_margin = number("comm_margin_m", at(&Scenario::comm_margin_m), yaml::within(0.0, 1e4),
                             "with comm_range_m: an agent also subscribes to the states of the peers up to this much "
                             "farther, so that one coming into range is already matched (DDS only; no effect on what "
                             "a robot hears)");
    comm_margin.omit = [](const Scenario& s) { return s.comm_margin_m == Scenario{}.comm_margin_m; };
    Key detect_robots = flag("detect_robots", at(&Scenario::detect_robots),
                             "the sensor also returns the nearest point of every other robot's body within "
                             "range_m, apart from the obstacle points");
    detect_robots.omit = [](const Scenario& s) { return !s.detect_robots; };

    // Every controller's keys, then those of the table of the scenario's controller.
    Key controller = section(
        "controller",
        {controller_name_key(),
         number("v_ref_mps", c(&ControllerSettings::v_ref_mps), yaml::above_at_most(0.0, 1e3), "migration speed v_ref"),
         u_ref_key()});
    controller.keys_of = [common = controller.keys](const Scenario& s) {
      std::vector<Key> keys = common;
      if (s.controller.table) keys.insert(keys.end(), s.controller.table->keys.begin(), s.controller.table->keys.end());
      return keys;
    };

    return std::vector<Key>{
        preset,
        name,
        seed,
        robots_section(),
        task_section(),
        controller,
        section("sensing", {number("range_m", at(&Scenario::sensing_range_m), yaml::kLength, "range of every robot's sensor"),
                            detect_robots, comm_range, comm_margin}),
        section("limits", {number("v_max_mps", at(&Scenario::v_max_mps), yaml::above_at_most(0.0, 1e3), "speed limit"),
                           number("u_max_mps2", at(&Scenario::u_max_mps2), yaml::above_at_most(0.0, 1e4), "acceleration limit")}),
        map_section(),
        section("goal", {number("x", at(&Scenario::goal_x_m), yaml::kCoordinate, "success: every robot past this x")}),
        section("time", {number("step_s", at(&Scenario::step_s), yaml::above_at_most(0.0, 10.0), "tau, the control period"),
                         number("limit_s", at(&Scenario::time_limit_s), yaml::kDuration, "timeout")}),
        run_section(
                {choice<ClockMode>("clock", run(&RunSpec::clock), {ClockMode::kLockstep, ClockMode::kRealtime},
                                   "lockstep: deterministic steps; realtime: a wall-clock timer"),
                 choice<UpdateOrder>("update", run(&RunSpec::update),
                                     {UpdateOrder::kSimultaneous, UpdateOrder::kSequential},
                                     "sequential: robot i sees robots j < i at step k+1 (published)"),
                 number("time_scale", run(&RunSpec::time_scale), yaml::above_at_most(0.0, 1e6), "realtime: sim seconds per wall second"),
                 number("command_timeout_s", run(&RunSpec::command_timeout_s), yaml::kDuration,
                        "sim seconds: a robot whose newest command is older brakes to rest (its watchdog); above time.step_s"),
                 choice<StaleCommand>("stale_command", run(&RunSpec::stale_command),
                                      {StaleCommand::kHold, StaleCommand::kBrake},
                                      "a command older than the step's own, until command_timeout_s: hold it, or brake at u_max once it is two steps old"),
                 number("agent_timeout_s", run(&RunSpec::agent_timeout_s), yaml::kDuration,
                        "wall seconds without a command: the robot is lost (braked, an obstacle); all lost: agent_lost"),
                 number("startup_timeout_s", run(&RunSpec::startup_timeout_s), yaml::kDuration,
                        "all agents must join within this"),
                 number("start_delay_s", run(&RunSpec::start_delay_s), yaml::within(0.0, 1e7),
                        "lockstep: wall seconds before the start, for monitors to attach"),
                 number("lockstep_pace", run(&RunSpec::lockstep_pace), yaml::within(0.0, 1e9),
                        "lockstep: at most this many sim seconds per wall second; 0: unpaced"),
                 security_key()}),
        faults_section(),
    };
  }();
  return keys;
}


}  // namespace erc::keys
