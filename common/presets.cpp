#include "common/presets.h"

#include <algorithm>
#include <memory>
#include <optional>

namespace erc {
namespace {

using yaml::describe;
using yaml::Entry;
using yaml::fail;
using yaml::Loc;
using yaml::MapView;
using yaml::Node;

// One item of a list of texts, with where it is.
struct Item {
  std::string text, path;
  Loc loc;
};

// A scalar (a list of one) or a list of scalars, each with its path and line.
std::vector<Item> items_of(const Node& n, const std::string& path, const std::string& list, const std::string& item) {
  const std::vector<std::string> texts = yaml::as_string_list(n, path, list, item);
  std::vector<Item> out;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (n.kind == Node::Kind::kScalar) {
      out.push_back({texts[i], path, n.loc});
    } else {
      out.push_back({texts[i], yaml::index_path(path, i), n.items[i].loc});
    }
  }
  return out;
}

// A preset as the file gives it, its base not yet resolved.
struct Given {
  std::string description;
  const Node* base = nullptr;
  std::vector<Item> drop, set;
};

std::string names_of(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

}  // namespace

std::string setting_key(const std::string& setting) {
  std::string key = setting.substr(0, setting.find('='));
  key.erase(0, key.find_first_not_of(" \t"));
  key.erase(key.find_last_not_of(" \t") + 1);
  return key;
}

namespace {

Presets presets_of(const Node& root) {
  if (root.kind != Node::Kind::kMap) fail(root.loc, "(top level)", "a mapping of preset names", describe(root));
  std::map<std::string, Given> given;
  std::vector<std::string> order;  // the file's
  for (const Entry& e : root.entries) {
    if (given.count(e.key)) fail(e.key_loc, e.key, "each preset at most once", e.key + " again");
    const MapView m(e.value, e.key, {"description", "base", "drop", "set"});
    Given g;
    if (const Node* d = m.find("description")) g.description = yaml::as_string(*d, m.key_path("description"));
    if (const Node* b = m.find("base")) {
      if (b->kind != Node::Kind::kScalar || b->text.empty()) fail(b->loc, m.key_path("base"), "a preset's name", describe(*b));
      g.base = b;
    }
    if (const Entry* d = m.entry("drop")) {
      if (!g.base) fail(d->key_loc, m.key_path("drop"), "drop only with a base", "no base");
      g.drop = items_of(d->value, m.key_path("drop"), "a list of keys of the base's settings", "a key");
    }
    if (const Node* set = m.find("set")) {
      g.set = items_of(*set, m.key_path("set"), "a list of overrides", "an override key=value");
    }
    given.emplace(e.key, std::move(g));
    order.push_back(e.key);
  }

  // Every chain of bases ends, in a preset of the file.
  for (const std::string& name : order) {
    std::vector<std::string> chain = {name};
    for (const Given* g = &given.at(name); g->base;) {
      const std::string& next = g->base->text;
      if (!given.count(next)) {
        fail(g->base->loc, chain.back() + ".base", "a preset of this file (" + names_of(order, ", ") + ")", next);
      }
      const bool again = std::find(chain.begin(), chain.end(), next) != chain.end();
      chain.push_back(next);
      if (again) fail(given.at(name).base->loc, name + ".base", "a chain of bases that ends", names_of(chain, " -> "));
      g = &given.at(next);
    }
  }

  Presets out;
  // Bases first; the chains end, so this does.
  const auto resolve = [&](const std::string& name, const auto& self) -> const Preset& {
    if (const auto it = out.find(name); it != out.end()) return it->second;
    const Given& g = given.at(name);
    Preset p{name, g.description, {}, {}};
    const auto index_of = [&p](const std::string& key) {
      for (std::size_t i = 0; i < p.set.size(); ++i) {
        if (setting_key(p.set[i]) == key) return static_cast<std::ptrdiff_t>(i);
      }
      return std::ptrdiff_t{-1};
    };
    if (g.base) {
      const Preset& base = self(g.base->text, self);
      p.set = base.set;
      p.set_locs = base.set_locs;
      for (const Item& d : g.drop) {
        const std::ptrdiff_t i = index_of(setting_key(d.text));
        if (i < 0) fail(d.loc, d.path, "a key that " + base.name + " sets", d.text);
        p.set.erase(p.set.begin() + i);
        p.set_locs.erase(p.set_locs.begin() + i);
      }
    }
    for (const Item& s : g.set) {
      if (const std::ptrdiff_t i = index_of(setting_key(s.text)); i >= 0) {
        p.set[static_cast<std::size_t>(i)] = s.text;
        p.set_locs[static_cast<std::size_t>(i)] = s.loc;
      } else {
        p.set.push_back(s.text);
        p.set_locs.push_back(s.loc);
      }
    }
    return out.emplace(name, std::move(p)).first->second;
  };
  for (const std::string& name : order) resolve(name, resolve);
  return out;
}

}  // namespace

Presets read_presets(const std::string& yaml_text, const std::string& origin) {
  return presets_of(yaml::parse_document(yaml_text, origin));
}

Presets load_presets(const std::string& path) { return presets_of(yaml::parse_file(path)); }

PresetsSource presets_file(std::string path) {
  auto loaded = std::make_shared<std::optional<Presets>>();
  return [path = std::move(path), loaded]() -> const Presets& {
    if (!*loaded) *loaded = load_presets(path);
    return **loaded;
  };
}

}  // namespace erc
