// The located YAML reader every input file goes through (scenarios, presets, experiment plans).
//
// yaml-cpp only parses. A document is copied into a small tree whose nodes remember where they
// came from (file and line, or the --set override that made them), so every error can name its
// origin, line and dotted key path in one line: "FILE:LINE: KEY: expected X, found Y".
#pragma once

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/geometry.h"

namespace erc {

// Bad input. The message is one line: "FILE:LINE: KEY: expected EXPECTED, found FOUND".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace yaml {

struct Loc {
  std::string origin;  // the file (or text origin), or "--set key=value"
  int line = 0;        // 1-based; 0 when the origin has no lines (overrides)
};

// Throws ScenarioError "ORIGIN:LINE: KEY: expected EXPECTED, found FOUND", on one line.
[[noreturn]] void fail(const Loc& loc, const std::string& key, const std::string& expected,
                       const std::string& found);

struct Entry;

struct Node {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  std::string text;            // kScalar
  bool plain = true;           // kScalar: neither quoted nor tagged
  std::vector<Node> items;     // kSequence
  std::vector<Entry> entries;  // kMap, in document order (duplicates kept, reported later)
  Loc loc;
};

struct Entry {
  std::string key;
  Loc key_loc;
  Node value;
};

// One YAML document from text. An empty document is an empty mapping on line 1. Throws on a
// syntax error or more than one document ("ORIGIN:LINE: yaml: expected ...").
Node parse_document(const std::string& text, const std::string& origin);
// The same from a file; "PATH: cannot read: REASON" when it cannot be read.
Node parse_file(const std::string& path);
// Applies one "key.sub[2].x=value" override to a document: the value replaces (or creates) the
// node at that path, located at "--set key=value". An index one past a list's end (or 0 of a
// list that is not there) adds an item.
void apply_override(Node& root, const std::string& text);
// The same setting as a default below the document (a preset's, located at its line of the
// presets file): set only where the document gives nothing. A value at the path, a list on the
// way or a value on the way that is no mapping is the document's, and stays.
void apply_default(Node& root, const std::string& text, const Loc& loc);

// Text helpers for messages and for writing YAML.
// `text` on one line, safe to print to a terminal: line breaks as spaces, control bytes, C1
// controls and bytes that are no UTF-8 as \xNN (every error message goes through it).
std::string printable(std::string_view text);
std::string format_double(double v);  // shortest text that reads back to the same double
std::string escape(std::string_view text);
std::string quote(std::string_view text);  // a double-quoted YAML string
std::string join(const std::vector<std::string_view>& words);  // "a, b, c"
std::string join(const std::vector<int>& numbers);              // "0, 1, 2"
std::string child_path(const std::string& parent, std::string_view key);
std::string index_path(const std::string& parent, std::size_t i);
// Compact flow rendering, cut short past 60 characters: [1, 2], {a: 1}.
std::string render(const Node& n);
// The whole node as YAML on one line that reads back to the same node: [1, 2], {a: x}, null;
// a scalar quoted unless it was plain and holds nothing a flow would read otherwise.
std::string flow_text(const Node& n);
// What a node is, for "found ...": "abc" for a scalar, "a sequence [1, 2]", "a mapping {...}".
std::string describe(const Node& n);
// A number out of range shows as written; anything else as describe() shows it.
std::string found_value(const Node& n);

// A mapping with a fixed set of keys: a key not in `allowed` or given twice is an error naming
// the allowed ones. A null node (a key with an empty value) reads as an empty mapping, so a
// section whose keys are all commented out means "all defaults".
class MapView {
 public:
  MapView(const Node& node, std::string path, std::vector<std::string_view> allowed);
  MapView(const Node& node, std::string path, std::initializer_list<std::string_view> allowed)
      : MapView(node, std::move(path), std::vector<std::string_view>(allowed)) {}

  const Entry* entry(std::string_view key) const;
  const Node* find(std::string_view key) const;
  // The value of a key that must be there; a missing one is reported at the mapping.
  const Node& need(std::string_view key, const std::string& expected) const;
  std::string key_path(std::string_view key) const { return child_path(path_, key); }
  const Node& node() const { return node_; }

 private:
  const Node& node_;
  std::string path_;
};

// Which values a number may take.
struct Range {
  enum class Kind { kAny, kGreater, kAtLeast, kAboveAtMost, kWithin };
  Kind kind = Kind::kAny;
  double bound = 0.0;
  double upper = 0.0;  // kAboveAtMost: (bound, upper]; kWithin: [bound, upper]

  bool admits(double v) const;
  std::string expected() const;  // "a number > 0", "a number in (0, 1]"
  std::string text() const;      // the bounds alone, for tables: "> 0", "(0, 1]", "" for any
};

constexpr Range kAny{};
constexpr Range kPositive{Range::Kind::kGreater, 0.0};
constexpr Range kNonNegative{Range::Kind::kAtLeast, 0.0};
constexpr Range greater(double b) { return Range{Range::Kind::kGreater, b}; }
constexpr Range at_least(double b) { return Range{Range::Kind::kAtLeast, b}; }
constexpr Range above_at_most(double lo, double hi) { return Range{Range::Kind::kAboveAtMost, lo, hi}; }
constexpr Range within(double lo, double hi) { return Range{Range::Kind::kWithin, lo, hi}; }

// The physical envelope of every quantity an input file can give: far beyond any arena, robot or
// run, near enough that no arithmetic on them overflows and no loop runs for ever.
constexpr Range kCoordinate = within(-1e6, 1e6);    // m: points, arena edges, the goal
constexpr Range kLength = above_at_most(0.0, 1e4);  // m: radii, sizes, distances, ranges
constexpr Range kGain = within(0.0, 1e6);           // controller gains and scales
constexpr Range kDuration = above_at_most(0.0, 1e7);  // s: time limits, timeouts

bool parse_double(std::string_view text, double& out);

double as_number(const Node& n, const std::string& path, const Range& range = kAny);
bool as_bool(const Node& n, const std::string& path);
std::string as_string(const Node& n, const std::string& path);
// One of a fixed set of words; returns its index.
std::size_t as_choice(const Node& n, const std::string& path, const std::vector<std::string_view>& choices);
// An integer in [min, max]; `expected` names the range in the message.
long long as_int(const Node& n, const std::string& path, long long min, long long max,
                 const std::string& expected);
std::uint64_t as_uint64(const Node& n, const std::string& path);
const std::vector<Node>& as_sequence(const Node& n, const std::string& path, const std::string& expected);
// A scalar (a list of one) or a sequence of scalars, as strings; `list` and `item` name what is
// expected of the whole and of each item.
std::vector<std::string> as_string_list(const Node& n, const std::string& path, const std::string& list,
                                        const std::string& item);
// [x, y] or [x, y, z] (z = 0 when left out).
Vec3 as_point3(const Node& n, const std::string& path, const std::string& what = "a point");
Vec2 as_point2(const Node& n, const std::string& path);
// [min, max] with min < max.
std::pair<double, double> as_interval(const Node& n, const std::string& path);

}  // namespace yaml
}  // namespace erc
