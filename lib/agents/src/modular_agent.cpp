// The modular agent: the loop over the role modules (modular_agent.hpp), its preset params, and
// its registration as the agent module "modular".
#include <beyond/agents/modular_agent.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>

#include <cmath>

namespace beyond {

namespace {

const char* const kRoleKeys[] = {"perception",    "depth",      "localisation", "map",
                                 "goal_selector", "navigation", "recovery"};

/// The module each role gets when a preset does not name one.
json default_module(const std::string& key) {
  if (key == "map") return "semantic-occupancy";
  if (key == "goal_selector") return "nearest-target";
  if (key == "navigation") return "planner";
  if (key == "recovery") return "none";
  return "gt";
}

struct TemporalConfig {
  int period = 8;
};
const ParamTable<TemporalConfig>& temporal_table() {
  static const ParamTable<TemporalConfig> t = ParamTable<TemporalConfig>().integer(
      "period", &TemporalConfig::period, 1, 500, "steps", "the goal becomes the mean every period");
  return t;
}

const std::string& role_of(const std::string& key) {
  static const std::map<std::string, std::string> roles = {
      {"perception", SemanticPerception::kRole}, {"depth", DepthPerception::kRole},
      {"localisation", Localiser::kRole},        {"map", MapModule::kRole},
      {"goal_selector", GoalSelector::kRole},    {"navigation", Navigator::kRole},
      {"recovery", RecoveryModule::kRole}};
  return roles.at(key);
}

void check_keys(const json& params, const std::string& file) {
  if (!params.is_object()) throw InputError(file, "params", "must be an object");
  std::vector<std::string> known(std::begin(kRoleKeys), std::end(kRoleKeys));
  known.push_back("temporal_consistency");
  known.push_back("look_around");
  for (auto it = params.begin(); it != params.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end())
      params_detail::fail(file, "params." + it.key(), "unknown parameter of agent modular",
                          params_detail::one_of(known));
}

void read_loop_params(const json& params, const std::string& file, ModularParts& parts) {
  if (params.contains("temporal_consistency")) {
    const json& v = params["temporal_consistency"];
    if (v.is_boolean()) {
      parts.temporal_consistency = v.get<bool>();
    } else if (v.is_object()) {
      parts.temporal_consistency = true;
      parts.period = temporal_table().parse(v, file, "params.temporal_consistency.").period;
    } else {
      params_detail::fail(file, "params.temporal_consistency",
                          params_detail::shown(v) + " is not a rule",
                          "true, false or an object {period}");
    }
  }
  if (params.contains("look_around"))
    parts.look_around = params_detail::read_bool(params["look_around"], file, "params.look_around");
}

template <class Interface>
std::unique_ptr<Interface> make_role(const json& params, const std::string& key,
                                     const std::string& file) {
  const json v = params.contains(key) ? params[key] : default_module(key);
  return ModuleRegistry<Interface>::instance().make(v, file, "params." + key);
}

}  // namespace

ModularParts modular_parts(const json& params, const std::string& file) {
  check_keys(params, file);
  ModularParts p;
  p.perception = make_role<SemanticPerception>(params, "perception", file);
  p.depth = make_role<DepthPerception>(params, "depth", file);
  p.localisation = make_role<Localiser>(params, "localisation", file);
  p.map = make_role<MapModule>(params, "map", file);
  p.goal_selector = make_role<GoalSelector>(params, "goal_selector", file);
  p.navigation = make_role<Navigator>(params, "navigation", file);
  p.recovery = make_role<RecoveryModule>(params, "recovery", file);
  read_loop_params(params, file, p);
  if (!p.map->enabled())
    params_detail::fail(file, "params.goal_selector",
                        "goal selection and navigation need the map, but params.map is \"none\"",
                        "a map module other than \"none\"");
  return p;
}

ModularAgent::ModularAgent(ModularParts parts) : parts_(std::move(parts)) {
  goals_.temporal = parts_.temporal_consistency;
  goals_.rule = TemporalConsistency(parts_.period);
}

AgentNeeds ModularAgent::needs() const {
  AgentNeeds n;
  n.sensors = kSensorDepth | parts_.map->sensors();
  if (parts_.map->semantic() != nullptr) n.sensors = n.sensors | parts_.perception->sensors();
  n.privileged = parts_.navigation->needs_privileged();
  n.stateful = true;
  return n;
}

void ModularAgent::reset(const EpisodeInfo& info, uint64_t seed) {
  info_ = info;
  labels_ = info.semantic_labels != nullptr ? *info.semantic_labels : std::vector<std::string>{};
  info_.semantic_labels = &labels_;
  parts_.perception->reset(seed, static_cast<int>(labels_.size()));
  parts_.depth->reset(seed, info.sensor);
  parts_.localisation->reset(seed);
  parts_.map->reset(info_);
  parts_.goal_selector->reset(info_);
  parts_.navigation->reset(info_);
  parts_.recovery->reset(info_);
  goals_.reset();
  grid_.forget_path();
  pose_ = MapPose{};
  last_action_ = Action::Stop;
  turns_done_ = 0;
  idle_turns_ = 0;
  stop_reason_ = StopReason::kNone;
}

Action ModularAgent::act(const Observation& obs) {
  if (obs.privileged == nullptr) return act_with(obs, nullptr);
  const HandleNavigationOracle oracle(*obs.privileged);
  return act_with(obs, &oracle);
}

Action ModularAgent::remember(Action a) {
  last_action_ = a;
  return a;
}

Action ModularAgent::stop(StopReason r) {
  stop_reason_ = r;
  return remember(Action::Stop);
}

Action ModularAgent::act_with(const Observation& obs, const NavigationOracle* oracle) {
  parts_.goal_selector->check(obs);
  ++times_.steps;
  EpisodicPose est;
  {
    ScopedTimer t(times_.localisation);
    est = parts_.localisation->update(obs.gps_compass);
  }
  pose_ = MapPose{est.x, est.y, est.z, est.yaw, 0.0};
  const Frame* frame = obs.frame;
  if (frame != nullptr && (parts_.perception->modifies() || parts_.depth->modifies())) {
    ScopedTimer t(times_.perception);
    perceived_ = *frame;  // copies into the kept buffers (capacity reused)
    if (parts_.perception->modifies()) parts_.perception->apply(perceived_);
    if (parts_.depth->modifies()) parts_.depth->apply(perceived_);
    frame = &perceived_;
  }
  StepContext ctx;
  {
    ScopedTimer t(times_.mapping);
    ctx.forward = parts_.map->update(frame, pose_, last_action_);
  }
  const int n_turns = std::max(1, static_cast<int>(std::lround(360.0 / info_.actions.turn_angle)));
  if (parts_.look_around && turns_done_ < n_turns - 1) {
    ++turns_done_;
    return remember(Action::TurnLeft);
  }
  ScopedTimer t(times_.planning);
  if (!parts_.map->enabled()) return remember(Action::TurnLeft);
  ctx.obs = &obs;
  ctx.info = &info_;
  ctx.pose = pose_;
  ctx.map = parts_.map.get();
  ctx.oracle = oracle;
  ctx.grid_ = &grid_;
  ctx.inflation_ = parts_.navigation->inflation();
  ctx.clearance_ = parts_.goal_selector->clearance();
  return plan(ctx, n_turns);
}

Action ModularAgent::plan(StepContext& ctx, int n_turns) {
  const GoalChoice choice = parts_.goal_selector->select(ctx);
  if (choice.stop) return stop(*choice.stop);
  if (choice.point) {
    idle_turns_ = 0;
    const Vec2d pred = ctx.map->occupancy().geometry().center_of(*choice.point);
    goals_.goal = goals_.temporal ? goals_.rule.update(ctx.obs->step, pred, Vec2d(pose_.x, pose_.z),
                                                       info_.success_distance)
                                  : pred;
  }
  const auto d = parts_.navigation->navigate(ctx, choice, goals_, *parts_.recovery);
  // Nothing to aim at (no target, no frontier away from the agent): look around, and give up
  // after a full turn without a goal.
  if (!d) {
    if (++idle_turns_ >= n_turns) return stop(StopReason::kNothingToExplore);
    return remember(Action::TurnLeft);
  }
  if (d->action == Action::Stop) return stop(d->stop);
  return remember(d->action);
}

namespace {

std::vector<ParamInfo> describe_modular(const json& params, const std::string& file) {
  check_keys(params, file);
  std::vector<ParamInfo> out;
  for (const char* key : kRoleKeys) {
    const json v = params.contains(key) ? params[key] : default_module(key);
    const ModuleValue m = parse_module_value(v, file, std::string("params.") + key);
    const ModuleInfo* info = find_module(role_of(key), m.type);
    ParamInfo pi;
    pi.key = key;
    pi.type = "module";
    std::vector<std::string> names;
    for (const ModuleInfo* i : registered_modules())
      if (i->role == role_of(key)) names.push_back(i->name);
    pi.range = params_detail::one_of(names);
    pi.doc = info != nullptr ? info->description : "";
    json ps = json::array();
    if (info != nullptr)
      for (const ParamInfo& q : info->describe(m.params, file, std::string("params.") + key + "."))
        ps.push_back(to_json(q));
    pi.default_value = json{{"type", m.type}, {"params", ps}};
    out.push_back(pi);
  }
  ModularParts loop;
  read_loop_params(params, file, loop);
  out.push_back({"temporal_consistency", "bool or {period}", "false, true or {period: [1, 500]}",
                 "", "the thesis' temporal-consistency rule on point goals",
                 loop.temporal_consistency ? json{{"period", loop.period}} : json(false)});
  out.push_back({"look_around", "bool", "true or false", "",
                 "turn a full circle before anything else", json(loop.look_around)});
  return out;
}

bool register_modular() {
  ModuleInfo info;
  info.description =
      "a modular pipeline: one module per role (perception, depth, localisation, map, goal "
      "selection, navigation, recovery)";
  info.describe = [](const json& params, const std::string& file, const std::string&) {
    return describe_modular(params, file);
  };
  return ModuleRegistry<Agent>::instance().add(
      "modular",
      [](const json& params, const std::string& file, const std::string&) {
        return std::unique_ptr<Agent>(std::make_unique<ModularAgent>(modular_parts(params, file)));
      },
      std::move(info));
}

[[maybe_unused]] const bool kRegisteredModularAgent = register_modular();

}  // namespace

}  // namespace beyond
