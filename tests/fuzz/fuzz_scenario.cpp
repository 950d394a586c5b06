// libFuzzer harness: any bytes as a scenario file. Loading either gives a scenario whose YAML
// loads back to the same scenario, or throws ScenarioError; nothing else (no crash, no other
// exception, no sanitizer report).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "agent/controller_params.h"
#include "common/scenario.h"

namespace {

// The shipped scenarios among the seeds name `safe`; a preset with a base and a list setting.
// The built-in controllers' keys are read with their table, an external one's as given.
const erc::Presets& presets() {
  static const erc::Presets p = erc::read_presets(
      "base: {set: [controller.v_ref_mps=1.3, sensing.detect_robots=true, faults.network[0].loss=0.1]}\n"
      "safe: {base: base, drop: [faults.network[0].loss], set: [controller.speed_cap=true]}\n",
      "presets.yaml");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const erc::ScenarioSources sources{[]() -> const erc::Presets& { return presets(); },
                                       &erc::agent::controller_catalog()};
    const erc::Scenario s = erc::load_scenario_text(text, "fuzz.yaml", {}, sources);
    // to_yaml must round-trip (a controller's keys without its table too, kept as given)
    if (!(erc::load_scenario_text(erc::to_yaml(s), "again.yaml", {}, sources) == s)) std::abort();
  } catch (const erc::ScenarioError&) {
  }
  return 0;
}
