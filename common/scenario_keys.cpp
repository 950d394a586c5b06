// The key machinery (common/scenario_keys.h): building keys, and walking the description to
// read, write, compare and list them; from it to_yaml, scenario_differences and the key table.
#include "common/scenario_keys.h"

#include <algorithm>

#include "common/controller_keys.h"

namespace erc::keys {
namespace {

const char* yaml_bool(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string point_text(const Vec2& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + "]";
}

std::string yaml_point(const Vec3& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) + "]";
}

std::vector<std::string_view> key_names(const std::vector<ItemKey>& keys) {
  std::vector<std::string_view> out;
  for (const ItemKey& k : keys) out.push_back(k.key);
  return out;
}

Key value(std::string key, std::string type, std::string bounds, ReadFn read, WriteFn write, std::string doc) {
  Key k;
  k.key = std::move(key);
  k.type = std::move(type);
  k.bounds = std::move(bounds);
  k.read = std::move(read);
  k.write = std::move(write);
  k.doc = std::move(doc);
  return k;
}

Key number(std::string key, Ref<double> ref, Range range, std::string doc) {
  return value(std::move(key), "number", range.text(),
               [ref, range](const Node& n, const std::string& path, Scenario& s) { ref(s) = as_number(n, path, range); },
               [ref](const Scenario& s) { return format_double(get(ref, s)); }, std::move(doc));
}

Key flag(std::string key, Ref<bool> ref, std::string doc) {
  return value(std::move(key), "true | false", "",
               [ref](const Node& n, const std::string& path, Scenario& s) { ref(s) = as_bool(n, path); },
               [ref](const Scenario& s) { return std::string(yaml_bool(get(ref, s))); }, std::move(doc));
}

Key section(std::string key, std::vector<Key> keys) {
  Key k;
  k.key = std::move(key);
  k.keys = std::move(keys);
  return k;
}

std::vector<std::string_view> key_names(const std::vector<Key>& keys) {
  std::vector<std::string_view> out;
  for (const Key& k : keys) out.push_back(k.key);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Walking the description

namespace {

bool is_section(const Key& k) { return !k.keys.empty() || k.keys_of; }

std::vector<Key> children(const Key& k, const Scenario& s) { return k.keys_of ? k.keys_of(s) : k.keys; }

}  // namespace

void read_key(const Key& k, const MapView& parent, Scenario& s) {
  const Node* n = parent.find(k.key);
  if (!is_section(k)) {
    if (n && k.read) k.read(*n, parent.key_path(k.key), s);
    return;
  }
  if (!n) {
    if (k.finish) k.finish(nullptr, parent.node().loc, s);
    return;
  }
  const std::vector<Key> keys = children(k, s);
  const MapView m(*n, parent.key_path(k.key), key_names(keys));
  for (const Key& child : keys) read_key(child, m, s);
  if (k.finish) k.finish(&m, parent.node().loc, s);
}

namespace {

std::string value_text(const Key& k, const Scenario& s) {
  if (!is_section(k)) return k.write(s);
  std::string out = "{";
  for (const Key& child : children(k, s)) {
    if (child.omit && child.omit(s)) continue;
    if (out.size() > 1) out += ", ";
    out += child.key + ": " + value_text(child, s);
  }
  return out + "}";
}

std::string one_line(std::string text) {
  if (text.starts_with('\n')) text = "[" + text.substr(3) + "]";  // a block list, as a flow list
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 3, "\n- ") == 0) {
      out += ", ";
      i += 2;
    } else {
      out += text[i];
    }
  }
  return out;
}

}  // namespace

void write_keys(const std::vector<Key>& keys, const Scenario& s, const std::string& indent, std::string& out) {
  for (const Key& k : keys) {
    if (k.omit && k.omit(s)) continue;
    if (is_section(k) && !k.flow) {
      out += indent + k.key + ":\n";
      write_keys(children(k, s), s, indent + "  ", out);
      continue;
    }
    const std::string text = value_text(k, s);
    std::size_t end = text.find('\n');
    const std::string first = text.substr(0, end);
    out += indent + k.key + ":" + (first.empty() ? "" : " " + first) + "\n";
    while (end != std::string::npos) {
      const std::size_t next = text.find('\n', end + 1);
      out += indent + "  " + text.substr(end + 1, next == std::string::npos ? next : next - end - 1) + "\n";
      end = next;
    }
  }
}

void differences(const std::vector<Key>& keys, const std::string& parent, const Scenario& a, const Scenario& b,
                 std::vector<std::string>& out) {
  for (const Key& k : keys) {
    const std::string path = yaml::child_path(parent, k.key);
    if (!k.keys_of && !k.keys.empty()) {
      differences(k.keys, path, a, b, out);
      continue;
    }
    if (k.keys_of) {
      // Each scenario's own keys (two controllers' tables may differ): a key one of them does
      // not have differs as "none".
      const std::vector<Key> ka = k.keys_of(a), kb = k.keys_of(b);
      const auto text = [](const std::vector<Key>& ks, const std::string& key, const Scenario& s) {
        for (const Key& c : ks) {
          if (c.key == key) return c.write(s);
        }
        return std::string("none");
      };
      std::vector<std::string> names;
      for (const std::vector<Key>* ks : {&ka, &kb}) {
        for (const Key& c : *ks) {
          if (std::find(names.begin(), names.end(), c.key) == names.end()) names.push_back(c.key);
        }
      }
      for (const std::string& name : names) {
        const std::string ta = text(ka, name, a), tb = text(kb, name, b);
        if (ta != tb) out.push_back(yaml::child_path(path, name) + ": " + one_line(ta) + " vs " + one_line(tb));
      }
      continue;
    }
    const std::string ta = k.write(a), tb = k.write(b);
    if (ta != tb) out.push_back(path + ": " + one_line(ta) + " vs " + one_line(tb));
  }
}

void list_keys(const std::vector<Key>& keys, const std::string& parent, const Scenario& defaults,
               const std::vector<Scenario>& variants, std::vector<ScenarioKey>& out) {
  for (const Key& k : keys) {
    const std::string path = yaml::child_path(parent, k.key);
    if (k.keys_of) {
      std::vector<const Scenario*> each = {&defaults};
      for (const Scenario& v : variants) each.push_back(&v);
      for (const Scenario* d : each) {
        std::vector<ScenarioKey> listed;
        list_keys(k.keys_of(*d), path, *d, variants, listed);
        for (ScenarioKey& sk : listed) {
          const bool seen = std::any_of(out.begin(), out.end(), [&](const ScenarioKey& o) { return o.path == sk.path; });
          if (!seen) out.push_back(std::move(sk));
        }
      }
      continue;
    }
    if (!k.keys.empty()) {
      list_keys(k.keys, path, defaults, variants, out);
      continue;
    }
    out.push_back({path, k.type, k.has_default ? one_line(k.write(defaults)) : "", k.bounds, k.doc});
    for (const auto& [suffix, item_keys] : k.items) {
      for (const ItemKey& ik : *item_keys) {
        out.push_back({path + suffix + "." + ik.key, ik.type, "", ik.bounds, ik.doc});
      }
    }
  }
}

}  // namespace erc::keys

namespace erc {

std::vector<std::string> scenario_differences(const Scenario& a, const Scenario& b) {
  std::vector<std::string> out;
  keys::differences(keys::description(), "", a, b, out);
  return out;
}

std::vector<ScenarioKey> scenario_keys(const ControllerCatalog* controllers) {
  // One scenario with each table's defaults, for the controller section's keys.
  std::vector<Scenario> variants;
  for (const auto& table : controllers ? controllers->tables() : std::vector<std::shared_ptr<const ControllerTable>>{}) {
    Scenario& v = variants.emplace_back();
    v.controller.table = table;
    v.controller.params = table->defaults;
  }
  std::vector<ScenarioKey> out;
  keys::list_keys(keys::description(), "", Scenario{}, variants, out);
  return out;
}

std::string scenario_keys_markdown(const ControllerCatalog* controllers) {
  std::string out = "| key | type | default | bounds | doc |\n|---|---|---|---|---|\n";
  const auto cell = [](const std::string& text) {
    std::string escaped;
    for (const char ch : text) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return escaped;
  };
  const auto code = [&cell](const std::string& text) { return text.empty() ? std::string() : "`" + cell(text) + "`"; };
  for (const ScenarioKey& k : scenario_keys(controllers)) {
    out += "| " + code(k.path) + " | " + cell(k.type) + " | " + code(k.default_value) + " | " + cell(k.bounds) + " | " +
           cell(k.doc) + " |\n";
  }
  return out;
}

std::string to_yaml(const Scenario& s) {
  std::string out;
  keys::write_keys(keys::description(), s, "", out);
  return out;
}

}  // namespace erc
