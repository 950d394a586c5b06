// The located YAML reader: yaml-cpp's document copied into a tree that remembers lines, and the
// typed reads that turn its nodes into values or one-line errors.
#include "common/yaml_reader.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <system_error>

namespace erc::yaml {

void fail(const Loc& loc, const std::string& key, const std::string& expected, const std::string& found) {
  std::string where = loc.line > 0 ? loc.origin + ":" + std::to_string(loc.line) : loc.origin;
  throw ScenarioError(printable(where + ": " + key + ": expected " + expected + ", found " + found));
}

// One line a terminal shows as it is, whatever the inputs held: line breaks become spaces; other
// control bytes (an escape sequence could move the cursor or retitle the window), bytes that are
// no UTF-8 and the C1 controls become \xNN.
std::string printable(std::string_view text) {
  std::string out;
  char hex[8];
  const auto escape_byte = [&](unsigned char c) {
    std::snprintf(hex, sizeof hex, "\\x%02x", c);
    out += hex;
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\r') {
      out += ' ';
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      escape_byte(c);
      ++i;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
    } else {
      // A UTF-8 sequence: its length from the lead byte, continuation bytes 10xxxxxx.
      const std::size_t n = c >= 0xf0 && c < 0xf5 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
      bool ok = n > 0 && i + n <= text.size() && c < 0xf5;
      for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
      if (ok && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0) ok = false;  // U+0080..U+009F
      if (ok) {
        out.append(text.substr(i, n));
        i += n;
      } else {
        escape_byte(c);
        ++i;
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Text helpers

std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string quote(std::string_view text) { return "\"" + escape(text) + "\""; }

std::string join(const std::vector<std::string_view>& words) {
  std::string out;
  for (const std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

std::string join(const std::vector<int>& numbers) {
  std::string out;
  for (const int n : numbers) out += (out.empty() ? "" : ", ") + std::to_string(n);
  return out;
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

namespace {

void render(const Node& n, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  switch (n.kind) {
    case Node::Kind::kNull:
      out += "null";
      break;
    case Node::Kind::kScalar:
      out += n.plain ? escape(n.text) : quote(n.text);
      break;
    case Node::Kind::kSequence:
      out += '[';
      for (std::size_t i = 0; i < n.items.size() && out.size() <= limit; ++i) {
        if (i > 0) out += ", ";
        render(n.items[i], out, limit);
      }
      out += ']';
      break;
    case Node::Kind::kMap:
      out += '{';
      for (std::size_t i = 0; i < n.entries.size() && out.size() <= limit; ++i) {
        if (i > 0) out += ", ";
        out += escape(n.entries[i].key);
        out += ": ";
        render(n.entries[i].value, out, limit);
      }
      out += '}';
      break;
  }
}

}  // namespace

std::string render(const Node& n) {
  constexpr std::size_t kLimit = 60;
  std::string out;
  render(n, out, kLimit);
  if (out.size() > kLimit) out = out.substr(0, kLimit - 3) + "...";
  return out;
}

std::string flow_text(const Node& n) {
  // Letters, digits and . _ + - / with inner spaces: words and numbers, which a flow keeps.
  const auto safe = [](const std::string& t) {
    if (t.empty() || t.front() == ' ' || t.back() == ' ' || (t.front() == '-' && t.size() > 1 && t[1] == ' ')) {
      return false;
    }
    return std::all_of(t.begin(), t.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-' || c == '/' ||
             c == ' ';
    });
  };
  switch (n.kind) {
    case Node::Kind::kNull:
      return "null";
    case Node::Kind::kScalar:
      return n.plain && safe(n.text) ? n.text : quote(n.text);
    case Node::Kind::kSequence: {
      std::string out;
      for (const Node& item : n.items) out += (out.empty() ? "" : ", ") + flow_text(item);
      return "[" + out + "]";
    }
    case Node::Kind::kMap: {
      std::string out;
      for (const Entry& e : n.entries) {
        out += (out.empty() ? "" : ", ") + (safe(e.key) ? e.key : quote(e.key)) + ": " + flow_text(e.value);
      }
      return "{" + out + "}";
    }
  }
  return "";
}

std::string describe(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull:
      return "null";
    case Node::Kind::kScalar:
      return quote(n.text);
    case Node::Kind::kSequence:
      return n.items.empty() ? "an empty sequence" : "a sequence " + render(n);
    case Node::Kind::kMap:
      return n.entries.empty() ? "an empty mapping" : "a mapping " + render(n);
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Parsing

namespace {

// At most this many values in one document, aliases expanded: a few kilobytes of nested aliases
// expand to gigabytes (a "billion laughs" document), and no input of this project comes near.
constexpr std::size_t kMaxNodes = 1000000;
// At most this deep, aliases expanded: an alias inside the node it names makes yaml-cpp build a
// cycle (found by fuzz_faults), which the copy below would follow until the stack overflows,
// long before the values run out; this project's documents are a few levels deep.
constexpr int kMaxDepth = 64;

// Copies a yaml-cpp node. With `lines` false every node gets line 0 (override values). `budget`
// counts down the values still allowed; `depth` is the node's own.
Node convert(const YAML::Node& y, const std::string& origin, bool lines, int fallback_line,
             const std::string& path, std::size_t& budget, int depth = 0) {
  Node n;
  const auto here = [&] { return Loc{origin, lines && !y.Mark().is_null() ? y.Mark().line + 1 : 0}; };
  if (budget == 0) {
    fail(here(), path.empty() ? "yaml" : path,
         "at most " + std::to_string(kMaxNodes) + " values in a document (aliases expanded)", "more");
  }
  if (depth > kMaxDepth) {
    fail(here(), path.empty() ? "yaml" : path,
         "at most " + std::to_string(kMaxDepth) + " levels of nesting (aliases expanded)", "more");
  }
  --budget;
  n.loc.origin = origin;
  if (lines) {
    const YAML::Mark mark = y.Mark();
    n.loc.line = mark.is_null() || mark.line < 0 ? fallback_line : mark.line + 1;
  }
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = Node::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::kScalar;
      n.text = y.Scalar();
      n.plain = y.Tag() == "?";
      break;
    case YAML::NodeType::Sequence: {
      n.kind = Node::Kind::kSequence;
      std::size_t i = 0;
      for (const YAML::Node& item : y) {
        n.items.push_back(convert(item, origin, lines, n.loc.line, index_path(path, i), budget, depth + 1));
        ++i;
      }
      break;
    }
    case YAML::NodeType::Map:
      n.kind = Node::Kind::kMap;
      for (auto it = y.begin(); it != y.end(); ++it) {
        Node key = convert(it->first, origin, lines, n.loc.line, path, budget, depth + 1);
        if (key.kind != Node::Kind::kScalar) {
          fail(key.loc, path.empty() ? "(top level)" : path, "a key name", describe(key));
        }
        Entry e;
        e.key = key.text;
        e.key_loc = key.loc;
        e.value = convert(it->second, origin, lines, key.loc.line, child_path(path, e.key), budget, depth + 1);
        // yaml-cpp marks an empty value at the next token, often on the next line: an empty
        // value belongs to its key's line.
        if (e.value.kind == Node::Kind::kNull && lines) e.value.loc.line = key.loc.line;
        n.entries.push_back(std::move(e));
      }
      break;
  }
  return n;
}

// Drops one leading '+' (YAML allows it, from_chars does not); "+-1" stays invalid.
std::string_view strip_plus(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '+' && text[1] != '-') {
    text.remove_prefix(1);
  }
  return text;
}

template <typename Int>
bool parse_integer(std::string_view text, Int& out) {
  text = strip_plus(text);
  if (text.empty()) return false;
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(text.data(), last, out, 10);
  return res.ec == std::errc() && res.ptr == last;
}

// Counts the documents of a text and marks where the second starts. yaml-cpp 0.7's LoadAll never
// returns on some inputs (",atlufs": every HandleNextDocument reports one more document without
// reading on, each a new node; found by fuzz_scenario), so the count stops at kMaxDocuments.
constexpr int kMaxDocuments = 16;
class DocumentCounter : public YAML::EventHandler {
 public:
  int count = 0;
  YAML::Mark second = YAML::Mark::null_mark();  // the second document's first node
  void OnDocumentStart(const YAML::Mark&) override { ++count; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { at(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { at(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { at(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    at(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override { at(m); }
  void OnMapEnd() override {}

 private:
  void at(const YAML::Mark& m) {
    if (count == 2 && second.is_null()) second = m;
  }
};

}  // namespace

Node parse_document(const std::string& text, const std::string& origin) {
  std::vector<YAML::Node> docs;
  DocumentCounter counter;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (counter.count < kMaxDocuments && parser.HandleNextDocument(counter)) {
    }
    if (counter.count == 1) docs.push_back(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    Loc loc{origin, e.mark.is_null() || e.mark.line < 0 ? 0 : e.mark.line + 1};
    fail(loc, "yaml", "valid YAML",
         "a syntax error (" + e.msg +
             (e.mark.is_null() ? std::string() : ", column " + std::to_string(e.mark.column + 1)) +
             ")");
  }
  if (counter.count > 1) {
    const YAML::Mark mark = counter.second;
    fail(Loc{origin, mark.is_null() ? 0 : mark.line + 1}, "yaml", "one YAML document",
         counter.count < kMaxDocuments ? std::to_string(counter.count) + " documents"
                                       : "at least " + std::to_string(kMaxDocuments) + " documents");
  }
  Node root;
  if (docs.empty()) {
    root.loc = Loc{origin, 1};
  } else {
    std::size_t budget = kMaxNodes;
    root = convert(docs[0], origin, true, 1, "", budget);
  }
  if (root.kind == Node::Kind::kNull) {
    root.kind = Node::Kind::kMap;
    root.loc.line = std::max(root.loc.line, 1);
  }
  return root;
}

// No input of this project comes near: a larger file is a mistake (or an attack), not a map.
constexpr std::size_t kMaxFileBytes = 16u * 1024 * 1024;

Node parse_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ScenarioError(path + ": cannot read: " + std::strerror(errno));
  std::string text;
  char buf[65536];
  while (true) {
    const std::size_t got = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, got);
    if (got < sizeof buf) break;
    if (text.size() > kMaxFileBytes) {
      std::fclose(f);
      throw ScenarioError(path + ": expected a file of at most " + std::to_string(kMaxFileBytes / (1024 * 1024)) +
                          " MiB, found a larger one");
    }
  }
  const bool bad = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (bad) throw ScenarioError(path + ": cannot read: " + std::strerror(err));
  return parse_document(text, path);
}

// ---------------------------------------------------------------------------------------------
// Overrides

namespace {

struct PathPart {
  std::string key;
  std::vector<std::size_t> indices;  // "starts[0]" -> key starts, indices {0}
};

bool key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

bool parse_key_path(std::string_view text, std::vector<PathPart>& parts) {
  std::size_t i = 0;
  while (true) {
    PathPart part;
    while (i < text.size() && key_char(text[i])) part.key += text[i++];
    if (part.key.empty()) return false;
    while (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string_view::npos) return false;
      std::size_t index = 0;
      const std::string_view digits = text.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.front() == '+' || !parse_integer(digits, index)) return false;
      part.indices.push_back(index);
      i = close + 1;
    }
    parts.push_back(std::move(part));
    if (i == text.size()) return true;
    if (text[i] != '.') return false;
    ++i;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Every node of `n` located at `loc`.
void locate(Node& n, const Loc& loc) {
  n.loc = loc;
  for (Node& item : n.items) locate(item, loc);
  for (Entry& e : n.entries) {
    e.key_loc = loc;
    locate(e.value, loc);
  }
}

// apply_override and apply_default: `replace` false keeps whatever the document gives on the
// way (a value at the path, a list the path goes through, a value that is no mapping).
void apply_setting(Node& root, const std::string& text, const Loc& loc, bool replace) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) fail(loc, text, "key=value", "no \"=\"");
  const std::string key(trim(std::string_view(text).substr(0, eq)));
  const std::string value = text.substr(eq + 1);
  std::vector<PathPart> parts;
  if (!parse_key_path(key, parts)) {
    fail(loc, key.empty() ? "(key)" : key, "a key path such as controller.lambda or map.obstacles[0].z",
         quote(key));
  }

  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    fail(loc, key, "a YAML value", "a syntax error (" + e.msg + ")");
  }
  std::size_t budget = kMaxNodes;
  Node replacement = convert(parsed, loc.origin, false, 0, key, budget);
  if (loc.line > 0) locate(replacement, loc);

  Node* cur = &root;
  std::string path;
  for (const PathPart& part : parts) {
    if (cur->kind == Node::Kind::kNull) {
      cur->kind = Node::Kind::kMap;
      cur->loc = loc;
    }
    if (cur->kind != Node::Kind::kMap) {
      if (!replace) return;
      fail(loc, path.empty() ? "(top level)" : path, "a mapping", describe(*cur));
    }
    path = child_path(path, part.key);
    Node* next = nullptr;
    for (Entry& e : cur->entries) {
      if (e.key == part.key) {
        next = &e.value;
        break;
      }
    }
    // Given, or a list given: the document's.
    if (next && !replace && (&part == &parts.back() || !part.indices.empty())) return;
    if (!next) {
      Entry e;
      e.key = part.key;
      e.key_loc = loc;
      e.value.loc = loc;
      cur->entries.push_back(std::move(e));
      next = &cur->entries.back().value;
    }
    cur = next;
    for (const std::size_t index : part.indices) {
      // A missing list starts empty, and the index just past its end adds an item: a fault
      // rule can be given on the command line alone (--set faults.network[0].loss=0.2).
      if (cur->kind == Node::Kind::kNull) {
        cur->kind = Node::Kind::kSequence;
        cur->loc = loc;
      }
      if (cur->kind != Node::Kind::kSequence) fail(loc, path, "a sequence", describe(*cur));
      if (index > cur->items.size()) {
        fail(loc, index_path(path, index),
             "an index up to " + std::to_string(cur->items.size()) + " (" + std::to_string(cur->items.size()) +
                 " adds an item)",
             std::to_string(index));
      }
      if (index == cur->items.size()) {
        Node added;
        added.loc = loc;
        cur->items.push_back(std::move(added));
      }
      path = index_path(path, index);
      cur = &cur->items[index];
    }
  }
  *cur = std::move(replacement);
}

}  // namespace

void apply_override(Node& root, const std::string& text) { apply_setting(root, text, Loc{"--set " + text, 0}, true); }

void apply_default(Node& root, const std::string& text, const Loc& loc) { apply_setting(root, text, loc, false); }

// ---------------------------------------------------------------------------------------------
// Mappings

MapView::MapView(const Node& node, std::string path, std::vector<std::string_view> allowed)
    : node_(node), path_(std::move(path)) {
  if (node.kind != Node::Kind::kMap && node.kind != Node::Kind::kNull) {
    fail(node.loc, path_.empty() ? "(top level)" : path_, "a mapping of " + join(allowed), describe(node));
  }
  for (std::size_t i = 0; i < node.entries.size(); ++i) {
    const Entry& e = node.entries[i];
    if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
      fail(e.key_loc, key_path(e.key), "one of " + join(allowed), e.key);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (node.entries[j].key == e.key) {
        const Loc& first = node.entries[j].key_loc;
        fail(e.key_loc, key_path(e.key), "each key at most once",
             e.key + " again (first " +
                 (first.line > 0 ? "on line " + std::to_string(first.line) : "in " + first.origin) + ")");
      }
    }
  }
}

const Entry* MapView::entry(std::string_view key) const {
  for (const Entry& e : node_.entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const Node* MapView::find(std::string_view key) const {
  const Entry* e = entry(key);
  return e ? &e->value : nullptr;
}

const Node& MapView::need(std::string_view key, const std::string& expected) const {
  const Node* n = find(key);
  if (!n) fail(node_.loc, key_path(key), expected, "nothing");
  return *n;
}

// ---------------------------------------------------------------------------------------------
// Values

bool Range::admits(double v) const {
  switch (kind) {
    case Kind::kAny:
      return true;
    case Kind::kGreater:
      return v > bound;
    case Kind::kAtLeast:
      return v >= bound;
    case Kind::kAboveAtMost:
      return v > bound && v <= upper;
    case Kind::kWithin:
      return v >= bound && v <= upper;
  }
  return false;
}

std::string Range::text() const {
  // Whole bounds as integers ("10000000", not "1e+07"), as a reader writes them.
  const auto format_double = [](double v) {
    char buf[32];
    if (v == std::floor(v) && std::abs(v) < 1e15) {
      std::snprintf(buf, sizeof buf, "%.0f", v);
      return std::string(buf);
    }
    return yaml::format_double(v);
  };
  switch (kind) {
    case Kind::kAny:
      return "";
    case Kind::kGreater:
      return "> " + format_double(bound);
    case Kind::kAtLeast:
      return ">= " + format_double(bound);
    case Kind::kAboveAtMost:
      return "(" + format_double(bound) + ", " + format_double(upper) + "]";
    case Kind::kWithin:
      return "[" + format_double(bound) + ", " + format_double(upper) + "]";
  }
  return "";
}

std::string Range::expected() const {
  switch (kind) {
    case Kind::kAny:
      return "a number";
    case Kind::kAboveAtMost:
    case Kind::kWithin:
      return "a number in " + text();
    default:
      return "a number " + text();
  }
}

bool parse_double(std::string_view text, double& out) {
  text = strip_plus(text);
  if (text.empty()) return false;
  const char* last = text.data() + text.size();
  const auto res = std::from_chars(text.data(), last, out, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == last && std::isfinite(out);
}

std::string found_value(const Node& n) {
  double v = 0.0;
  return n.kind == Node::Kind::kScalar && n.plain && parse_double(n.text, v) ? n.text : describe(n);
}

double as_number(const Node& n, const std::string& path, const Range& range) {
  double v = 0.0;
  if (n.kind != Node::Kind::kScalar || !n.plain || !parse_double(n.text, v)) {
    fail(n.loc, path, "a number", describe(n));
  }
  if (!range.admits(v)) fail(n.loc, path, range.expected(), n.text);
  return v;
}

bool as_bool(const Node& n, const std::string& path) {
  if (n.kind == Node::Kind::kScalar && n.plain) {
    if (n.text == "true" || n.text == "True" || n.text == "TRUE") return true;
    if (n.text == "false" || n.text == "False" || n.text == "FALSE") return false;
  }
  fail(n.loc, path, "true or false", describe(n));
}

std::string as_string(const Node& n, const std::string& path) {
  if (n.kind != Node::Kind::kScalar) fail(n.loc, path, "a string", describe(n));
  return n.text;
}

std::size_t as_choice(const Node& n, const std::string& path, const std::vector<std::string_view>& choices) {
  if (n.kind == Node::Kind::kScalar) {
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (n.text == choices[i]) return i;
    }
  }
  fail(n.loc, path, "one of " + join(choices), describe(n));
}

long long as_int(const Node& n, const std::string& path, long long min, long long max,
                 const std::string& expected) {
  long long v = 0;
  if (n.kind != Node::Kind::kScalar || !n.plain || !parse_integer(n.text, v)) {
    fail(n.loc, path, expected, found_value(n));
  }
  if (v < min || v > max) fail(n.loc, path, expected, n.text);
  return v;
}

std::uint64_t as_uint64(const Node& n, const std::string& path) {
  std::uint64_t v = 0;
  if (n.kind == Node::Kind::kScalar && n.plain && parse_integer(n.text, v)) return v;
  fail(n.loc, path, "a non-negative integer", found_value(n));
}

const std::vector<Node>& as_sequence(const Node& n, const std::string& path, const std::string& expected) {
  if (n.kind != Node::Kind::kSequence) fail(n.loc, path, expected, describe(n));
  return n.items;
}

std::vector<std::string> as_string_list(const Node& n, const std::string& path, const std::string& list,
                                        const std::string& item) {
  if (n.kind == Node::Kind::kScalar) return {n.text};
  std::vector<std::string> out;
  const auto& items = as_sequence(n, path, list);
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].kind != Node::Kind::kScalar) fail(items[i].loc, index_path(path, i), item, describe(items[i]));
    out.push_back(items[i].text);
  }
  return out;
}

Vec3 as_point3(const Node& n, const std::string& path, const std::string& what) {
  const std::string expected = what + " [x, y] or [x, y, z]";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2 && items.size() != 3) fail(n.loc, path, expected, describe(n));
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < items.size(); ++i) p[static_cast<int>(i)] = as_number(items[i], index_path(path, i), kCoordinate);
  return p;
}

Vec2 as_point2(const Node& n, const std::string& path) {
  const std::string expected = "a point [x, y]";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2) fail(n.loc, path, expected, describe(n));
  return Vec2(as_number(items[0], index_path(path, 0), kCoordinate), as_number(items[1], index_path(path, 1), kCoordinate));
}

std::pair<double, double> as_interval(const Node& n, const std::string& path) {
  const std::string expected = "[min, max] with min < max";
  const auto& items = as_sequence(n, path, expected);
  if (items.size() != 2) fail(n.loc, path, expected, describe(n));
  const double lo = as_number(items[0], index_path(path, 0), kCoordinate);
  const double hi = as_number(items[1], index_path(path, 1), kCoordinate);
  if (!(lo < hi)) fail(n.loc, path, expected, render(n));
  return {lo, hi};
}

}  // namespace erc::yaml
