#include <beyond/agents/registry.hpp>

#include <tuple>

namespace beyond {

namespace {
std::vector<ModuleInfo>& infos() {
  static std::vector<ModuleInfo> v;
  return v;
}
}  // namespace

ModuleValue parse_module_value(const json& v, const std::string& file, const std::string& field) {
  ModuleValue m;
  if (v.is_string()) {
    m.type = v.get<std::string>();
    return m;
  }
  if (!v.is_object())
    params_detail::fail(file, field, params_detail::shown(v) + " is not a module",
                        "a module name or an object with \"type\"");
  auto it = v.find("type");
  if (it == v.end() || !it->is_string())
    params_detail::fail(file, field + ".type", "missing", "a module name (a string)");
  m.type = it->get<std::string>();
  for (auto p = v.begin(); p != v.end(); ++p)
    if (p.key() != "type") m.params[p.key()] = *p;
  return m;
}

const ParamTable<NoParams>& no_params() {
  static const ParamTable<NoParams> t;
  return t;
}

void add_module_info(ModuleInfo info) {
  for (auto& i : infos())
    if (i.role == info.role && i.name == info.name) {
      i = std::move(info);
      return;
    }
  infos().push_back(std::move(info));
}

std::vector<const ModuleInfo*> registered_modules() {
  std::vector<const ModuleInfo*> out;
  for (const auto& i : infos()) out.push_back(&i);
  std::sort(out.begin(), out.end(), [](const ModuleInfo* a, const ModuleInfo* b) {
    return std::tie(a->role, a->name) < std::tie(b->role, b->name);
  });
  return out;
}

const ModuleInfo* find_module(const std::string& role, const std::string& name) {
  for (const auto& i : infos())
    if (i.role == role && i.name == name) return &i;
  return nullptr;
}

}  // namespace beyond
