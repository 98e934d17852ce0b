#pragma once
/// @file The module registry: per role (agent, perception, depth, localisation, map,
/// goal_selector, navigation, recovery), module name -> factory + parameter table. A library
/// adds its modules with one registration in the .cpp that defines them:
///
///   [[maybe_unused]] const bool kRegistered = register_module<Navigator, MyNav, MyNavConfig>(
///       "my-nav", "one line: what it does", my_nav_table());
///
/// where MyNav has a constructor MyNav(const MyNavConfig&) and my_nav_table() returns a
/// `const ParamTable<MyNavConfig>&`. The module libraries are linked whole (CMake
/// WHOLE_ARCHIVE, see lib/agents/CMakeLists.txt), so static linking keeps their registrations.
///
/// A preset names a module either by its name ("gt") or by an object {"type": "gt", <params>}.
#include <beyond/core/params.hpp>

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace beyond {

/// A module value of a preset split into its type and its parameters.
struct ModuleValue {
  std::string type;
  json params = json::object();  ///< the object without "type" (empty for the string form)
};
/// "name" or {"type": "name", ...}; InputError(file, field, ...) otherwise.
ModuleValue parse_module_value(const json& v, const std::string& file, const std::string& field);

/// One registered module, as --describe lists it.
struct ModuleInfo {
  std::string role, name, description;
  /// Its parameters; with `params` (a preset's, "type" stripped) their effective values.
  std::function<std::vector<ParamInfo>(const json& params, const std::string& file,
                                       const std::string& prefix)>
      describe;
};
/// Every registered module of every role, sorted by role then name.
std::vector<const ModuleInfo*> registered_modules();
/// One module's info; nullptr when not registered.
const ModuleInfo* find_module(const std::string& role, const std::string& name);
/// Registers the info (the typed registries below call it).
void add_module_info(ModuleInfo info);

/// The registry of one role's interface.
template <class Interface>
class ModuleRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Interface>(
      const json& params, const std::string& file, const std::string& prefix)>;

  static ModuleRegistry& instance() {
    static ModuleRegistry r;
    return r;
  }
  bool add(const std::string& name, Factory make, ModuleInfo info) {
    factories_[name] = std::move(make);
    info.role = Interface::kRole;
    info.name = name;
    add_module_info(std::move(info));
    return true;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, f] : factories_) out.push_back(name);
    return out;
  }
  bool has(const std::string& name) const { return factories_.count(name) != 0; }
  /// A new module from a preset value ("name" or {"type": ...}); `field` is its preset path
  /// (e.g. "params.navigation"), named in every error.
  std::unique_ptr<Interface> make(const json& value, const std::string& file,
                                  const std::string& field) const {
    const ModuleValue m = parse_module_value(value, file, field);
    return make(m.type, m.params, file, field);
  }
  std::unique_ptr<Interface> make(const std::string& type, const json& params,
                                  const std::string& file, const std::string& field) const {
    auto it = factories_.find(type);
    if (it == factories_.end())
      params_detail::fail(file, field,
                          "unknown " + std::string(Interface::kRole) + " module \"" + type + "\"",
                          params_detail::one_of(names()));
    return it->second(params, file, field + ".");
  }

 private:
  std::map<std::string, Factory> factories_;
};

/// The config of a module without parameters, and its (empty) table.
struct NoParams {};
const ParamTable<NoParams>& no_params();

/// Registers module `Impl` (constructed from a `Config` parsed by `table`, starting from
/// `defaults`) under `name` in the registry of `Interface`.
template <class Interface, class Impl, class Config>
bool register_module(const std::string& name, const std::string& description,
                     const ParamTable<Config>& table, Config defaults = Config{}) {
  ModuleInfo info;
  info.description = description;
  info.describe = [&table, defaults](const json& params, const std::string& file,
                                     const std::string& prefix) {
    return table.describe(table.parse(params, file, prefix, defaults));
  };
  return ModuleRegistry<Interface>::instance().add(
      name,
      [&table, defaults](const json& params, const std::string& file, const std::string& prefix) {
        return std::unique_ptr<Interface>(
            std::make_unique<Impl>(table.parse(params, file, prefix, defaults)));
      },
      std::move(info));
}

}  // namespace beyond
