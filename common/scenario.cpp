// Scenario loading: a document read through the description of every key
// (common/scenario_keys.h), with the checks that span sections; and the scenario's own helpers.
#include "common/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/controller_keys.h"
#include "common/scenario_keys.h"

namespace erc {
namespace {

using keys::Key;
using yaml::describe;
using yaml::fail;
using yaml::MapView;
using yaml::Node;

Scenario build(const Node& root, const std::string& default_name, std::shared_ptr<const ControllerTable> table) {
  Scenario s;
  s.name = default_name;
  s.controller.params = table->defaults;
  s.controller.table = std::move(table);
  const MapView top(root, "", keys::key_names(keys::description()));
  for (const bool early : {true, false}) {
    for (const Key& k : keys::description()) {
      if (k.early == early) keys::read_key(k, top, s);
    }
  }
  // Steps are counted in an int: a longer run is an error, not a count that wraps.
  constexpr int kMaxSteps = keys::kMaxSteps;
  if (s.time_limit_s / s.step_s > kMaxSteps) {
    const Node* time = top.find("time");
    fail(time ? time->loc : root.loc, "time.limit_s",
         "at most " + std::to_string(kMaxSteps) + " steps of time.step_s = " + yaml::format_double(s.step_s) + " s",
         [&] {
           char steps[64];
           std::snprintf(steps, sizeof steps, " s (%.3g steps)", s.time_limit_s / s.step_s);
           return yaml::format_double(s.time_limit_s) + steps;
         }());
  }
  return s;
}

std::string default_name(const std::string& origin) {
  const std::filesystem::path p(origin);
  const std::string ext = p.extension().string();
  std::string name = (ext == ".yaml" || ext == ".yml") ? p.stem().string() : p.filename().string();
  return name.empty() ? "scenario" : name;
}

// The settings of the preset the document names, below it: where the file or an override gives
// a key, that value stays.
void apply_preset(Node& root, const ScenarioSources& sources) {
  const auto entry = std::find_if(root.entries.begin(), root.entries.end(),
                                  [](const yaml::Entry& e) { return e.key == "preset"; });
  if (entry == root.entries.end()) return;
  const Node name = entry->value;  // a copy: the settings add entries to the root
  if (name.kind != Node::Kind::kScalar || name.text.empty()) fail(name.loc, "preset", "a preset's name", describe(name));
  if (!sources.presets) fail(name.loc, "preset", "no preset (this program reads no presets)", describe(name));
  const Presets& presets = sources.presets();
  const auto preset = presets.find(name.text);
  if (preset == presets.end()) {
    std::vector<std::string_view> names;
    for (const auto& [n, p] : presets) names.push_back(n);
    fail(name.loc, "preset", "one of " + yaml::join(names), describe(name));
  }
  for (std::size_t i = 0; i < preset->second.set.size(); ++i) {
    yaml::apply_default(root, preset->second.set[i], preset->second.set_locs[i]);
  }
}

const Node* entry_value(const Node& map, std::string_view key) {
  if (map.kind != Node::Kind::kMap) return nullptr;
  for (const yaml::Entry& e : map.entries) {
    if (e.key == key) return &e.value;
  }
  return nullptr;
}

// The table of the controller the document names, read before its keys: the program's, or,
// for a controller it does not know, its keys as given. (A bad name is reported when it is read.)
std::shared_ptr<const ControllerTable> controller_table_of(const Node& root, const ScenarioSources& sources) {
  const Node* section = entry_value(root, "controller");
  std::optional<ControllerName> name = ControllerName{};
  if (const Node* n = section ? entry_value(*section, "name") : nullptr) {
    name = n->kind == Node::Kind::kScalar ? ControllerName::parse(n->text) : std::nullopt;
  }
  if (sources.controllers && name) {
    if (auto table = sources.controllers->find(name->text())) return table;
  }
  return table_as_given(section && section->kind == Node::Kind::kMap ? section : nullptr);
}

Scenario load_document(Node root, const std::string& origin, const Overrides& overrides,
                       const ScenarioSources& sources) {
  if (root.kind != Node::Kind::kMap) {
    fail(root.loc, "(top level)", "a mapping of name, seed, robots, task, ...", describe(root));
  }
  for (const std::string& o : overrides) yaml::apply_override(root, o);
  apply_preset(root, sources);
  Scenario s = build(root, default_name(origin), controller_table_of(root, sources));
  s.source_path = origin;
  return s;
}

}  // namespace

std::string builtin_controller_names() {
  std::string out;
  for (const BuiltinController& c : kBuiltinControllers) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

std::optional<ControllerName> ControllerName::parse(std::string_view text) {
  for (const BuiltinController& c : kBuiltinControllers) {
    if (text == c.name) return ControllerName{c.kind, ""};
  }
  constexpr std::string_view kPrefix = "external:";
  if (!text.starts_with(kPrefix) || text.size() == kPrefix.size()) return std::nullopt;
  const std::string_view name = text.substr(kPrefix.size());
  const bool ok = std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
  });
  if (!ok) return std::nullopt;
  return ControllerName{ControllerKind::kExternal, std::string(name)};
}

std::string ControllerName::text() const {
  if (kind == ControllerKind::kExternal) return "external:" + external;
  for (const BuiltinController& c : kBuiltinControllers) {
    if (c.kind == kind) return std::string(c.name);
  }
  return "?";
}

int Scenario::index_of(int id) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> Scenario::robot_ids() const {
  std::vector<int> ids;
  for (const RobotSpec& r : robots) ids.push_back(r.id);
  return ids;
}

int Scenario::steps_limit() const { return static_cast<int>(std::lround(time_limit_s / step_s)); }

bool Scenario::operator==(const Scenario& other) const { return scenario_differences(*this, other).empty(); }

Scenario load_scenario_text(const std::string& yaml_text, const std::string& origin, const Overrides& overrides,
                            const ScenarioSources& sources) {
  return load_document(yaml::parse_document(yaml_text, origin), origin, overrides, sources);
}

Scenario load_scenario(const std::string& path, const Overrides& overrides, const ScenarioSources& sources) {
  return load_document(yaml::parse_file(path), path, overrides, sources);
}

const char* to_string(ClockMode mode) {
  switch (mode) {
    case ClockMode::kLockstep:
      return "lockstep";
    case ClockMode::kRealtime:
      return "realtime";
  }
  return "?";
}

const char* to_string(UpdateOrder order) {
  switch (order) {
    case UpdateOrder::kSimultaneous:
      return "simultaneous";
    case UpdateOrder::kSequential:
      return "sequential";
  }
  return "?";
}

const char* to_string(StaleCommand policy) {
  switch (policy) {
    case StaleCommand::kHold:
      return "hold";
    case StaleCommand::kBrake:
      return "brake";
  }
  return "?";
}

const char* to_string(TaskShape shape) {
  switch (shape) {
    case TaskShape::kPolygon:
      return "polygon";
    case TaskShape::kVshape:
      return "vshape";
    case TaskShape::kLine:
      return "line";
    case TaskShape::kOffsets:
      return "offsets";
  }
  return "?";
}

const char* to_string(ProcessAction action) {
  switch (action) {
    case ProcessAction::kKill:
      return "kill";
    case ProcessAction::kPause:
      return "pause";
    case ProcessAction::kRestart:
      return "restart";
  }
  return "?";
}

}  // namespace erc
