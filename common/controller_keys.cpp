#include "common/controller_keys.h"

#include <algorithm>
#include <map>

namespace erc {
namespace {

// The values of a controller section's keys that no table describes, by key.
using GivenParams = std::map<std::string, yaml::Node>;

}  // namespace

void ControllerCatalog::add(const std::string& name, std::shared_ptr<const ControllerTable> table) {
  std::erase_if(tables_, [&](const auto& entry) { return entry.first == name; });
  tables_.emplace_back(name, std::move(table));
}

std::shared_ptr<const ControllerTable> ControllerCatalog::find(const std::string& name) const {
  for (const auto& [n, table] : tables_) {
    if (n == name) return table;
  }
  return nullptr;
}

std::vector<std::shared_ptr<const ControllerTable>> ControllerCatalog::tables() const {
  std::vector<std::shared_ptr<const ControllerTable>> out;
  for (const auto& entry : tables_) {
    if (std::find(out.begin(), out.end(), entry.second) == out.end()) out.push_back(entry.second);
  }
  return out;
}

std::shared_ptr<const ControllerTable> table_as_given(const yaml::Node* section) {
  auto table = std::make_shared<ControllerTable>();
  table->defaults = GivenParams{};
  if (section == nullptr) return table;
  for (const yaml::Entry& e : section->entries) {
    if (e.key == "name" || e.key == "v_ref_mps" || e.key == "u_ref") continue;
    const auto same = [&](const keys::Key& k) { return k.key == e.key; };
    if (std::any_of(table->keys.begin(), table->keys.end(), same)) continue;  // given twice: reading says so
    keys::Key k = keys::value(
        e.key, "as given", "",
        [key = e.key](const yaml::Node& n, const std::string&, Scenario& s) {
          s.controller.params_as<GivenParams>()[key] = n;
        },
        [key = e.key](const Scenario& s) {
          const GivenParams& given = s.controller.params_as<GivenParams>();
          const auto it = given.find(key);
          if (it == given.end() || it->second.kind == yaml::Node::Kind::kNull) return std::string();
          return yaml::flow_text(it->second);
        },
        "a key of a controller this program does not run, kept as given");
    k.has_default = false;
    table->keys.push_back(std::move(k));
  }
  return table;
}

}  // namespace erc
