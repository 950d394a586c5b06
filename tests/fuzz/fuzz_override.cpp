// libFuzzer harness: any bytes as one --set override (each line one more) on a valid scenario.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "common/scenario.h"

namespace {
const char* const kBase =
    "robots: {starts: [[-18, 3], [-18, 4], [-18, 5]]}\n"
    "task: {shape: vshape, spacing_m: 1}\n"
    "map: {obstacles: [{name: wall, polygon: [[0, 0], [5, 3], [15, 3], [20, 0]]}]}\n"
    "faults: {network: [{loss: 0.1}], processes: [{robot: 1, action: pause, at_s: 2, for_s: 1}]}\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  erc::Overrides overrides;
  for (std::string line; std::getline(in, line) && overrides.size() < 8;) overrides.push_back(line);
  try {
    erc::load_scenario_text(kBase, "base.yaml", overrides);
  } catch (const erc::ScenarioError&) {
  }
  return 0;
}
