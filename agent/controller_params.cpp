#include "agent/controller_params.h"

#include <stdexcept>

namespace erc::agent {
namespace {

using keys::choice;
using keys::flag;
using keys::Key;
using keys::number;

const BuiltinParams& own(const Scenario& s) { return s.controller.params_as<BuiltinParams>(); }

std::shared_ptr<const ControllerTable> make_builtin_table() {
  // Written only when on, so that the recordings of scenarios without it stay as they were.
  Key avoid_sensed = flag("avoid_sensed_robots", param(&BuiltinParams::avoid_sensed_robots),
                          "safety: ERC avoids the robot bodies its sensor returns (sensing.detect_robots), "
                          "taking one no peer state explains to approach at up to v_max");
  avoid_sensed.omit = [](const Scenario& s) { return !own(s).avoid_sensed_robots; };
  // Added later: written only when on, so that older runs' scenario.yaml stay as they were.
  Key own_prediction = flag("own_state_prediction", param(&BuiltinParams::own_state_prediction),
                            "faults: ERC steers and caps its speed from its own state as of when its command takes "
                            "effect (its odometry moved on by the commands the world still applies)");
  own_prediction.omit = [](const Scenario& s) { return !own(s).own_state_prediction; };
  Key latency_cap = flag("latency_cap", param(&BuiltinParams::latency_cap),
                         "safety: the speed cap takes the robot's own state as uncertain until its command takes "
                         "effect (its commands meanwhile at their worst), its scan and peers' states older by as much");
  latency_cap.omit = [](const Scenario& s) { return !own(s).latency_cap; };
  Key fit_trigger = flag("fit_trigger", param(&BuiltinParams::fit_trigger),
                         "liveness: tailgating also when w_e cannot hold the formation scaled down to the "
                         "smallest kappa that keeps its nearest two robots 2r + speed_cap_margin_m apart");
  fit_trigger.omit = [](const Scenario& s) { return !own(s).fit_trigger; };
  // The escape's keys are written when it is on, or when set to other than their default with the
  // escape off (left out then, they would read back as the default: to_yaml must round-trip).
  const auto escape_off = [](const Scenario& s) { return !own(s).stall_escape; };
  const auto escape_off_and_default = [](double BuiltinParams::*field) {
    return [field](const Scenario& s) { return !own(s).stall_escape && own(s).*field == BuiltinParams{}.*field; };
  };
  Key stall_escape = flag("stall_escape", param(&BuiltinParams::stall_escape),
                          "liveness: a robot that stops progressing along u_ref follows the boundary of the "
                          "obstacle in front of it until it is past where it stopped");
  Key stall_window = number("stall_window_s", param(&BuiltinParams::stall_window_s), yaml::above_at_most(0.0, 1e4),
                            "stall escape: the window progress is measured over");
  Key stall_progress = number("stall_progress_m", param(&BuiltinParams::stall_progress_m),
                              yaml::above_at_most(0.0, 1e4),
                              "stall escape: less progress along u_ref than this in the window is a stall "
                              "(and less motion across it while escaping, a dead end)");
  Key escape_exit = number("escape_exit_m", param(&BuiltinParams::escape_exit_m), yaml::above_at_most(0.0, 1e4),
                           "stall escape: ends this far past the furthest point reached before the stall");
  Key pocket_escape = flag("pocket_escape", param(&BuiltinParams::pocket_escape),
                           "liveness, with stall_escape: a robot whose escape met a dead end on both sides follows "
                           "the boundary on one hand out of the pocket, toward the peers ahead of it");
  pocket_escape.omit = [](const Scenario& s) { return !own(s).pocket_escape; };
  Key wait_past_narrow = flag("wait_past_narrow", param(&BuiltinParams::wait_past_narrow),
                              "liveness: once past a narrow space (tailgating, then formation), the formation "
                              "draws the robot back along u_ref no further than the formation is deep, and past "
                              "the goal it does not escape a stall: it waits for the others");
  wait_past_narrow.omit = [](const Scenario& s) { return !own(s).wait_past_narrow; };
  Key track_sensed = flag("track_sensed_robots", param(&BuiltinParams::track_sensed_robots),
                          "faults, with avoid_sensed_robots: the sensed bodies tracked from scan to scan; their caps "
                          "take the velocity measured so, and a peer surely within range is capped by its body only");
  track_sensed.omit = [](const Scenario& s) { return !own(s).track_sensed_robots; };
  stall_escape.omit = escape_off;
  stall_window.omit = escape_off_and_default(&BuiltinParams::stall_window_s);
  stall_progress.omit = escape_off_and_default(&BuiltinParams::stall_progress_m);
  escape_exit.omit = escape_off_and_default(&BuiltinParams::escape_exit_m);
  // In the order the shipped files and to_yaml give them; new keys go after these.
  return controller_table<BuiltinParams>({
      number("d_ref_m", param(&BuiltinParams::d_ref_m), yaml::kLength, "tailgating distance to the leader"),
      number("lambda", param(&BuiltinParams::lambda), yaml::above_at_most(2.0, 1e4),
             "tailgating when the estimated width w_e <= lambda * r"),
      number("alert_radius_m", param(&BuiltinParams::alert_radius_m), yaml::kLength, "r_a: avoidance acts within it"),
      number("k_f", param(&BuiltinParams::k_f), yaml::kGain, "formation gain"),
      number("k_t", param(&BuiltinParams::k_t), yaml::kGain, "tailgating gain"),
      number("k_o", param(&BuiltinParams::k_o), yaml::kGain, "obstacle avoidance gain"),
      number("k_i", param(&BuiltinParams::k_i), yaml::kGain, "inter-agent avoidance gain"),
      number("obstacle_term_scale", param(&BuiltinParams::obstacle_term_scale), yaml::kGain,
             "the published implementation's factor on v^o"),
      number("inter_agent_term_scale", param(&BuiltinParams::inter_agent_term_scale), yaml::kGain,
             "the published implementation's factor on v^i"),
      number("random_gain", param(&BuiltinParams::random_gain), yaml::kGain,
             "apf, iapf: random term gain * U[0,1)^2"),
      flag("apply_kappa", param(&BuiltinParams::apply_kappa), "paper; false: published implementation (note 1)"),
      choice<WidthRange>("width_range", param(&BuiltinParams::width_range),
                         {WidthRange::kSensing, WidthRange::kUnlimited},
                         "width estimate from points in sensing range (paper) or every obstacle (published, note 2)"),
      flag("inter_agent_peer_velocity", param(&BuiltinParams::inter_agent_peer_velocity),
           "the paper's \"+ v_j\" in eq. 10; false: published (note 5)"),
      flag("brake_aware_alert", param(&BuiltinParams::brake_aware_alert),
           "safety: each threat's alert radius grows with its closing speed"),
      flag("speed_cap", param(&BuiltinParams::speed_cap),
           "safety: braking-envelope caps on the velocity toward every obstacle point and peer"),
      number("speed_cap_margin_m", param(&BuiltinParams::speed_cap_margin_m), yaml::within(0.0, 1e4),
             "speed cap: kept on top of the contact distance (r, 2r)"),
      number("speed_cap_decel_fraction", param(&BuiltinParams::speed_cap_decel_fraction),
             yaml::above_at_most(0.0, 1.0), "speed cap: the deceleration planned with, as a fraction of u_max"),
      flag("peer_velocity_approach_only", param(&BuiltinParams::peer_velocity_approach_only),
           "safety: \"+ v_j\" keeps only the part of v_j pointing at the robot"),
      flag("slot_assignment", param(&BuiltinParams::slot_assignment),
           "agree at the start on who takes which slot (least squared distance)"),
      flag("remember_peers", param(&BuiltinParams::remember_peers),
           "safety: a peer no longer heard stays in view, its possible positions growing; "
           "false: left out after 10 periods"),
      flag("extrapolate_peers", param(&BuiltinParams::extrapolate_peers),
           "faults: behaviours use each peer's state moved on by velocity x age"),
      avoid_sensed, own_prediction, latency_cap, fit_trigger, stall_escape, stall_window, stall_progress, escape_exit,
      pocket_escape, wait_past_narrow, track_sensed});
}

ControllerCatalog& catalog() {
  static ControllerCatalog catalog = [] {
    ControllerCatalog c;
    for (const BuiltinController& b : kBuiltinControllers) c.add(std::string(b.name), builtin_table());
    return c;
  }();
  return catalog;
}

// A built-in controller's keys kept as given: read by a program that did not pass the catalog
// (scenario_sources), a mistake that defaults would hide.
void refuse_keys_as_given(const ControllerSettings& c) {
  if (c.name.kind != ControllerKind::kExternal && c.table && c.table != builtin_table() && !c.table->keys.empty()) {
    throw std::logic_error("controller " + c.name.text() + ": its keys were read without the built-in controllers' table");
  }
}

}  // namespace

const char* to_string(WidthRange range) {
  switch (range) {
    case WidthRange::kSensing:
      return "sensing";
    case WidthRange::kUnlimited:
      return "unlimited";
  }
  return "?";
}

const std::shared_ptr<const ControllerTable>& builtin_table() {
  static const std::shared_ptr<const ControllerTable> table = make_builtin_table();
  return table;
}

ControllerParams builtin_params(const Scenario& scenario) {
  const ControllerSettings& c = scenario.controller;
  refuse_keys_as_given(c);
  ControllerParams p;
  if (c.table == builtin_table()) static_cast<BuiltinParams&>(p) = c.params_as<BuiltinParams>();
  p.name = c.name;
  p.v_ref_mps = c.v_ref_mps;
  p.u_ref = c.u_ref;
  return p;
}

BuiltinParams& mutable_builtin_params(Scenario& scenario) {
  ControllerSettings& c = scenario.controller;
  if (c.table != builtin_table()) {
    refuse_keys_as_given(c);
    if (c.name.kind == ControllerKind::kExternal) {
      throw std::logic_error("controller " + c.name.text() + ": its parameters are its own, not the built-in ones");
    }
    c.table = builtin_table();
    c.params = builtin_table()->defaults;
  }
  return c.params_as<BuiltinParams>();
}

const ControllerCatalog& controller_catalog() { return catalog(); }

void add_controller_table(const std::string& name, std::shared_ptr<const ControllerTable> table) {
  catalog().add(name, std::move(table));
}

ScenarioSources scenario_sources(std::string presets_file) {
  return {erc::presets_file(std::move(presets_file)), &controller_catalog()};
}

}  // namespace erc::agent
