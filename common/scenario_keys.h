// The machinery behind a scenario's keys (common/scenario.h): one description per key, from
// which reading with checks, to_yaml, comparison and the key table all come.
//
// The description itself is description() (common/scenario_description.cpp); the sections whose
// lists hold records of their own are with their subject: robots and task
// (scenario_robots.cpp), map (scenario_map.cpp), faults (scenario_faults.cpp); a controller's
// own keys are in the table it registers (common/controller_keys.h). Documents come from the
// located reader (common/yaml_reader.h): every error names its origin, line and dotted key path
// in one line.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/scenario.h"
#include "common/yaml_reader.h"

namespace erc::keys {

// The located reader's vocabulary, which every section's reader speaks (common/yaml_reader.h).
using yaml::as_bool;
using yaml::as_choice;
using yaml::as_int;
using yaml::as_interval;
using yaml::as_number;
using yaml::as_point2;
using yaml::as_point3;
using yaml::as_sequence;
using yaml::as_string;
using yaml::as_uint64;
using yaml::describe;
using yaml::Entry;
using yaml::fail;
using yaml::format_double;
using yaml::index_path;
using yaml::kNonNegative;
using yaml::Loc;
using yaml::MapView;
using yaml::Node;
using yaml::quote;
using yaml::Range;
using yaml::render;

// Bounds of a scenario's sizes: the in-process runner's memory grows with the square of the
// robot count (1000 robots took 0.6 GB here, 3000 5.5 GB), and every scan looks at every
// obstacle.
constexpr int kMaxRobotCount = 1000;
constexpr std::size_t kMaxObstacles = 10000;
constexpr std::size_t kMaxPolygonPoints = 1000;
constexpr int kMaxSteps = 100000000;  // of a run: well inside an int

// The keys of a record inside a list item, described once: the reader allows exactly these and
// the key table lists them.
struct ItemKey {
  std::string key, type, bounds, doc;
};
std::vector<std::string_view> key_names(const std::vector<ItemKey>& keys);

// A member reached from the scenario, for reading and (through get) writing.
template <class T>
using Ref = std::function<T&(Scenario&)>;

template <class T>
Ref<T> at(T Scenario::*member) {
  return [member](Scenario& s) -> T& { return s.*member; };
}
template <class S, class T>
Ref<T> at(S Scenario::*section, T S::*member) {
  return [section, member](Scenario& s) -> T& { return (s.*section).*member; };
}
// Writers only look: the reference is never written through.
template <class T>
const T& get(const Ref<T>& ref, const Scenario& s) {
  return ref(const_cast<Scenario&>(s));
}

using ReadFn = std::function<void(const yaml::Node&, const std::string& path, Scenario&)>;
using WriteFn = std::function<std::string(const Scenario&)>;

// One key of the file. A key with `keys` is a section of further keys.
struct Key {
  std::string key;
  std::string type, bounds, doc;
  bool has_default = true;  // false: the key table shows none (required, or derived)
  // Reads the value at `path`. Empty: the section's `finish` reads it with its neighbours.
  ReadFn read;
  // The value as to_yaml writes it: its first line follows "key: ", further lines (a block
  // list) go below the key, indented. Two scenarios are equal when every key writes alike.
  WriteFn write;
  // Left out of to_yaml (still compared).
  std::function<bool(const Scenario&)> omit;
  // A section:
  std::vector<Key> keys;
  // A section whose keys depend on the scenario (the controller's: its table's follow `keys`):
  // they are keys_of(s).
  std::function<std::vector<Key>(const Scenario&)> keys_of;
  bool flow = false;  // written on one line, {a: 1, b: 2}
  // After the section's keys: the section (nullptr when absent) and the enclosing mapping's
  // location, for checks that involve several keys.
  std::function<void(const yaml::MapView*, const yaml::Loc&, Scenario&)> finish;
  bool early = false;  // top level: read before the other sections
  // List items' own keys, for the key table: path suffix ("[]", "[].box") and keys.
  std::vector<std::pair<std::string, const std::vector<ItemKey>*>> items;
};
std::vector<std::string_view> key_names(const std::vector<Key>& keys);

Key value(std::string key, std::string type, std::string bounds, ReadFn read, WriteFn write, std::string doc);
Key number(std::string key, Ref<double> ref, yaml::Range range, std::string doc);
Key flag(std::string key, Ref<bool> ref, std::string doc);
// One of the enum's values, by the names to_string gives them.
template <class E>
Key choice(std::string key, Ref<E> ref, std::vector<E> values, std::string doc) {
  std::vector<std::string_view> names;
  std::string type;
  for (const E v : values) {
    names.push_back(to_string(v));
    type += (type.empty() ? "" : " | ") + std::string(to_string(v));
  }
  return value(
      std::move(key), type, "",
      [ref, values, names](const yaml::Node& n, const std::string& path, Scenario& s) {
        ref(s) = values[yaml::as_choice(n, path, names)];
      },
      [ref](const Scenario& s) { return std::string(to_string(get(ref, s))); }, std::move(doc));
}
Key section(std::string key, std::vector<Key> keys);

// A block list: one "- item" line per element, "[]" when empty.
template <class T, class F>
std::string block_list(const std::vector<T>& items, F item_text) {
  if (items.empty()) return "[]";
  std::string out;
  for (const T& item : items) out += "\n- " + item_text(item);
  return out;
}

std::string point_text(const Vec2& p);  // [x, y]
std::string yaml_point(const Vec3& p);  // [x, y, z]

// Walking the description.
// Reads `k` from the mapping `parent` (absent keys keep their defaults).
void read_key(const Key& k, const yaml::MapView& parent, Scenario& s);
// Writes `keys` as to_yaml does, each line starting with `indent`.
void write_keys(const std::vector<Key>& keys, const Scenario& s, const std::string& indent, std::string& out);
// One "PATH: A vs B" line per key that writes differently.
void differences(const std::vector<Key>& keys, const std::string& parent, const Scenario& a, const Scenario& b,
                 std::vector<std::string>& out);
// Every key under `parent`, with its default as `defaults` writes it; a section whose keys depend
// on the scenario lists those of `defaults` and then those of each of `variants` (once each).
void list_keys(const std::vector<Key>& keys, const std::string& parent, const Scenario& defaults,
               const std::vector<Scenario>& variants, std::vector<ScenarioKey>& out);

// The description: every key of a scenario file, in file order.
const std::vector<Key>& description();

// The sections with records of their own, each described with its subject.
Key robots_section();  // robots: radius, count, starts, list
Key task_section();    // task: shape and offsets, resolved for the robots
Key map_section();     // map: arena and obstacles
Key faults_section();  // faults: network, partitions, processes, hosts

}  // namespace erc::keys
