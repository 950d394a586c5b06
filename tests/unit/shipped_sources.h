// What the tests read the shipped scenarios with: the shipped presets, as the programs find them
// (erc::data_path("presets.yaml") is deploy/presets.yaml in the build tree).
#pragma once

#include <string>

#include "common/scenario.h"

namespace erc::test {

inline const ScenarioSources& shipped_sources() {
  static const ScenarioSources sources{presets_file(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml")};
  return sources;
}

}  // namespace erc::test
