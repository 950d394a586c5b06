// libFuzzer harness: any bytes as a live faults document (what erc-fault sends and every
// participant reads), for a 5-robot scenario.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/fault_model.h"
#include "common/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const erc::Scenario scenario = erc::load_scenario_text("robots: {count: 5}\n", "five.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const erc::FaultSpec f = erc::read_faults_yaml(scenario, text, "faults.yaml");
    erc::faults::FaultModel model(f.network);  // and the model built from it
    model.schedule();
  } catch (const erc::ScenarioError&) {
  }
  return 0;
}
