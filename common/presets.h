// Presets (deploy/presets.yaml): named sets of scenario settings, for erc-experiment's --preset
// and a scenario's `preset:` key (common/scenario.h).
//
// A preset lists its settings ("key=value", as --set takes them), or names a `base:` preset and
// says how it differs from it: `drop:` leaves out settings of the base by their keys, and its
// own `set:` changes the base's setting of the same key in place or adds one after the base's.
// So each setting is written once, and an ablation says only what it drops or changes.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/yaml_reader.h"

namespace erc {

struct Preset {
  std::string name, description;
  // The settings, through its bases, in order: the overrides a run of the preset applies.
  std::vector<std::string> set;
  std::vector<yaml::Loc> set_locs;  // where the presets file gives each of them
};

// By name.
using Presets = std::map<std::string, Preset>;

// Throws ScenarioError naming the file, line and key: a bad preset, a base that is not in the
// file or that leads back to the preset, a dropped key the base does not set.
Presets read_presets(const std::string& yaml_text, const std::string& origin);
Presets load_presets(const std::string& path);

// A setting's key: "controller.lambda" of "controller.lambda=8".
std::string setting_key(const std::string& setting);

// Where a reader of scenarios gets the presets from, when a scenario names one.
using PresetsSource = std::function<const Presets&()>;
// The presets file at `path`, read the first time they are asked for: a program whose scenarios
// name no preset never reads it (and needs none).
PresetsSource presets_file(std::string path);

}  // namespace erc
