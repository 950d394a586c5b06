// A controller's own parameters as keys of the scenario's controller section, described with the
// same machinery as every other key (common/scenario_keys.h): after controller.name, v_ref_mps
// and u_ref, which every controller has, come the keys of the table the scenario's controller
// registers. The built-in controllers register theirs in agent/controller_params.h, a controller
// of another program with agent::register_controller (agent/controller.h).
//
//   struct MyParams { double gain = 1.0; };
//   const auto table = controller_table<MyParams>(
//       {keys::number("gain", param(&MyParams::gain), yaml::kGain, "how hard it pulls")});
//
// A program that does not have the table of a scenario's controller (erc-world and erc-launch
// for a controller they do not run) keeps its keys as the file gives them, and writes them back
// so; the program that runs the controller reads them with its table.
#pragma once

#include <any>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/scenario_keys.h"

namespace erc {

struct ControllerTable {
  std::vector<keys::Key> keys;  // in file order; they reach the parameters through param()
  std::any defaults;            // the parameters before any key is read
};

// A member of the controller parameters P, for the key builders (keys::number, flag, choice).
template <class P, class T>
keys::Ref<T> param(T P::*member) {
  return [member](Scenario& s) -> T& { return s.controller.params_as<P>().*member; };
}

// P's keys; P{} gives the defaults.
template <class P>
std::shared_ptr<const ControllerTable> controller_table(std::vector<keys::Key> keys) {
  return std::make_shared<const ControllerTable>(ControllerTable{std::move(keys), P{}});
}

// The parameter tables of the controllers a program knows, by controller name ("erc",
// "external:NAME").
class ControllerCatalog {
 public:
  void add(const std::string& name, std::shared_ptr<const ControllerTable> table);
  std::shared_ptr<const ControllerTable> find(const std::string& name) const;  // null: not known
  // Each table once, in the order added.
  std::vector<std::shared_ptr<const ControllerTable>> tables() const;

 private:
  std::vector<std::pair<std::string, std::shared_ptr<const ControllerTable>>> tables_;
};

// The table of a controller this program does not know: the keys the controller section
// `section` gives (other than name, v_ref_mps and u_ref), each kept as given.
std::shared_ptr<const ControllerTable> table_as_given(const yaml::Node* section);

}  // namespace erc
