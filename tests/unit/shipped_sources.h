// What the tests read the shipped scenarios with, as the programs do: the shipped presets
// (erc::data_path("presets.yaml") is deploy/presets.yaml in the build tree) and this program's
// controller tables (the built-in ones, and any a test registers).
#pragma once

#include <string>

#include "agent/controller_params.h"
#include "common/scenario.h"

namespace erc::test {

// The built-in controllers' tables alone, for lists of keys that other tests' registered
// controllers must not lengthen.
inline const ControllerCatalog& builtin_catalog() {
  static const ControllerCatalog catalog = [] {
    ControllerCatalog c;
    for (const BuiltinController& b : kBuiltinControllers) c.add(std::string(b.name), agent::builtin_table());
    return c;
  }();
  return catalog;
}

inline const ScenarioSources& shipped_sources() {
  static const ScenarioSources sources = agent::scenario_sources(std::string(ERC_SOURCE_DIR) + "/deploy/presets.yaml");
  return sources;
}

}  // namespace erc::test
