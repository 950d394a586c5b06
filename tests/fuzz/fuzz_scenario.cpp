// libFuzzer harness: any bytes as a scenario file. Loading either gives a scenario whose YAML
// loads back to the same scenario, or throws ScenarioError; nothing else (no crash, no other
// exception, no sanitizer report).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const erc::Scenario s = erc::load_scenario_text(text, "fuzz.yaml");
    if (!(erc::load_scenario_text(erc::to_yaml(s), "again.yaml") == s)) std::abort();  // to_yaml must round-trip
  } catch (const erc::ScenarioError&) {
  }
  return 0;
}
