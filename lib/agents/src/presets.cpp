// Pipeline presets: parsing (one parser for built-in and user files), extension of a built-in
// preset, agent construction through the registry, and the --describe listing.
#include <beyond/agents/agent.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>

#include <algorithm>
#include <utility>

namespace beyond {

/// The built-in presets (lib/agents/presets/*.json), compiled in: (name, JSON text), sorted.
const std::vector<std::pair<std::string, std::string>>& builtin_preset_sources();

namespace {

std::vector<std::pair<std::string, std::string>>& added_presets() {
  static std::vector<std::pair<std::string, std::string>> v;
  return v;
}

/// The embedded presets and those other libraries added, sorted by name.
std::vector<std::pair<std::string, std::string>> all_preset_sources() {
  auto all = builtin_preset_sources();
  all.insert(all.end(), added_presets().begin(), added_presets().end());
  std::sort(all.begin(), all.end());
  return all;
}

const ParamTable<ActuationNoise>& actuation_table() {
  return actuation_noise_params();
}

const std::string* builtin_source(const std::string& name) {
  for (const auto& [n, text] : builtin_preset_sources())
    if (n == name) return &text;
  for (const auto& [n, text] : added_presets())
    if (n == name) return &text;
  return nullptr;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

bool is_module_value(const json& v) {
  return v.is_string() || (v.is_object() && v.contains("type") && v["type"].is_string());
}

/// A key of the base preset's params overridden by the extending preset: a module value of the
/// same type (or an object without "type") keeps the base's parameters it does not set; anything
/// else replaces the base's value.
json merge_param(const json& base, const json& over) {
  if (!is_module_value(base) || !(over.is_object() || over.is_string())) return over;
  const std::string base_type =
      base.is_string() ? base.get<std::string>() : base["type"].get<std::string>();
  const bool typed = is_module_value(over);
  const std::string over_type =
      !typed ? base_type
             : (over.is_string() ? over.get<std::string>() : over["type"].get<std::string>());
  if (over_type != base_type) return over;
  json merged = base.is_object() ? base : json{{"type", base_type}};
  if (over.is_object())
    for (auto it = over.begin(); it != over.end(); ++it) merged[it.key()] = *it;
  return merged;
}

json extend_params(const json& base, json over, const std::string& source) {
  if (!over.is_object()) throw InputError(source, "params", "must be an object");
  // Presets written before the goal selector owned the STOP rule set it at the top level.
  if (over.contains("stop_distance") && base.contains("goal_selector")) {
    json gs = over.contains("goal_selector") ? over["goal_selector"] : json::object();
    if (gs.is_string()) gs = json{{"type", gs}};
    if (gs.is_object()) gs["stop_distance"] = over["stop_distance"];
    over["goal_selector"] = gs;
    over.erase("stop_distance");
  }
  json out = base;
  for (auto it = over.begin(); it != over.end(); ++it)
    out[it.key()] = out.contains(it.key()) ? merge_param(out[it.key()], *it) : *it;
  return out;
}

}  // namespace

json to_json(const PipelinePreset& p) {
  json j{{"agent", p.agent}, {"privileged", p.privileged}, {"params", p.params}};
  if (p.actuation.enabled()) j["actuation"] = actuation_table().to_json(p.actuation);
  return j;
}

std::vector<std::string> builtin_pipelines() {
  std::vector<std::string> out;
  for (const auto& [name, text] : all_preset_sources()) out.push_back(name);
  return out;
}

bool add_builtin_preset(const std::string& name, const std::string& json_text) {
  added_presets().emplace_back(name, json_text);
  return true;
}

std::vector<std::string> agent_names() {
  return ModuleRegistry<Agent>::instance().names();
}

PipelinePreset pipeline_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "", "a pipeline preset must be a JSON object");
  PipelinePreset p;
  p.source = source;
  bool has_actuation = false, has_params = false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "agent") {
      if (!it->is_string()) throw InputError(source, "agent", "must be a string");
      p.agent = it->get<std::string>();
    } else if (k == "privileged") {
      p.privileged = params_detail::read_bool(*it, source, "privileged");
    } else if (k == "params") {
      if (!it->is_object()) throw InputError(source, "params", "must be an object");
      p.params = *it;
      has_params = true;
    } else if (k == "actuation") {
      p.actuation = actuation_table().parse(*it, source, "actuation.");
      has_actuation = true;
    } else if (k == "description") {
      if (!it->is_string()) throw InputError(source, "description", "must be a string");
      p.description = it->get<std::string>();
    } else {
      params_detail::fail(source, k, "unknown key",
                          "one of: agent, privileged, params, actuation, description");
    }
  }
  if (p.agent.empty()) throw InputError(source, "agent", "missing");
  if (ModuleRegistry<Agent>::instance().has(p.agent)) return p;
  const std::string* base_text = builtin_source(p.agent);
  if (base_text == nullptr)
    throw InputError(source, "agent",
                     "unknown agent \"" + p.agent +
                         "\" (expected an agent module: " + joined(agent_names()) +
                         "; or a built-in preset to extend: " + joined(builtin_pipelines()) + ")");
  // Extends a built-in preset.
  const PipelinePreset base = resolve_pipeline(p.agent);
  p.agent = base.agent;
  p.params = has_params ? extend_params(base.params, p.params, source) : base.params;
  if (!has_actuation) p.actuation = base.actuation;
  if (p.description.empty()) p.description = base.description;
  return p;
}

PipelinePreset resolve_pipeline(const std::string& name_or_file) {
  if (const std::string* text = builtin_source(name_or_file))
    return pipeline_from_json(json::parse(*text), name_or_file);
  std::error_code ec;
  if (!fs::is_regular_file(name_or_file, ec))
    throw UsageError("unknown pipeline \"" + name_or_file + "\": not a built-in preset (" +
                     joined(builtin_pipelines()) + ") nor a preset file");
  return pipeline_from_json(read_json(name_or_file), name_or_file);
}

std::unique_ptr<Agent> make_agent(const PipelinePreset& p) {
  std::unique_ptr<Agent> agent =
      ModuleRegistry<Agent>::instance().make(p.agent, p.params, p.source, "params");
  if (agent->needs().privileged && !p.privileged)
    throw UsageError("pipeline " + p.source + ": agent " + p.agent +
                     " needs the privileged handle; set \"privileged\": true");
  return agent;
}

ordered_json describe_pipeline(const PipelinePreset& p) {
  const std::unique_ptr<Agent> agent =
      ModuleRegistry<Agent>::instance().make(p.agent, p.params, p.source, "params");
  const ModuleInfo* info = find_module(Agent::kRole, p.agent);
  ordered_json j;
  j["pipeline"] = p.source;
  j["description"] = p.description;
  j["agent"] = p.agent;
  j["agent_description"] = info != nullptr ? info->description : "";
  j["privileged"] = p.privileged;
  j["actuation"] = actuation_table().to_json(p.actuation);
  const AgentNeeds needs = agent->needs();
  ordered_json sensors = ordered_json::array();
  if (needs.sensors & kSensorDepth) sensors.push_back("depth");
  if (needs.sensors & kSensorSemantic) sensors.push_back("semantic");
  if (needs.sensors & kSensorRgb) sensors.push_back("rgb");
  j["needs"] = {
      {"sensors", sensors}, {"privileged", needs.privileged}, {"stateful", needs.stateful}};
  ordered_json params = ordered_json::array();
  if (info != nullptr)
    for (const ParamInfo& pi : info->describe(p.params, p.source, "params."))
      params.push_back(ordered_json::parse(to_json(pi).dump()));
  j["params"] = params;
  return j;
}

}  // namespace beyond
