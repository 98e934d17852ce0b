#include <beyond/agents/agent.hpp>
#include <beyond/agents/exchangeable.hpp>
#include <beyond/agents/pipelines.hpp>
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {
double deg_to_rad(double d) {
  return d * 3.14159265358979323846 / 180.0;
}
}  // namespace

Agent::~Agent() = default;

PrivilegedHandle::PrivilegedHandle(const NavTask& task) : task_(&task) {}

const AgentState& PrivilegedHandle::pose() const {
  return task_->state();
}

GeodesicResult PrivilegedHandle::distance_to_goal() const {
  return task_->distance_to_goal();
}

GeodesicResult PrivilegedHandle::distance_from(const Vec3f& p) const {
  return task_->distance_from(p);
}

double PrivilegedHandle::success_distance() const {
  return task_->success_distance();
}

std::optional<double> PrivilegedHandle::path_distance(const Vec3f& from, const Vec3f& to) const {
  const PathResult r = task_->simulator().query().path(from, to);
  if (r.status != PathResult::Status::kOk) return std::nullopt;
  return r.length;
}

std::vector<Vec3f> PrivilegedHandle::path(const Vec3f& from, const Vec3f& to) const {
  PathResult r = task_->simulator().query().path(from, to);
  if (r.status != PathResult::Status::kOk) return {};
  return std::move(r.points);
}

bool PrivilegedHandle::is_navigable(const Vec3f& p) const {
  return task_->simulator().query().is_navigable(p);
}

const AgentState& PrivilegedHandle::start() const {
  return task_->start_state();
}

const ActionSpec& PrivilegedHandle::actions() const {
  return task_->simulator().actions();
}

AgentState PrivilegedHandle::simulate(const AgentState& s, Action action) const {
  const ActionSpec& a = actions();
  AgentState out = s;
  switch (action) {
    case Action::MoveForward: {
      const Vec3f target = s.position + (a.forward_step_size * s.forward()).cast<float>();
      out.position = task_->simulator().query().try_step(s.position, target, a.allow_sliding);
      break;
    }
    case Action::TurnLeft:
      out.yaw = wrap_angle(s.yaw + deg_to_rad(a.turn_angle));
      break;
    case Action::TurnRight:
      out.yaw = wrap_angle(s.yaw - deg_to_rad(a.turn_angle));
      break;
    default:
      break;
  }
  return out;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dist_or_inf(const PrivilegedHandle& h, const Vec3f& p) {
  const GeodesicResult r = h.distance_from(p);
  return r.ok() ? r.distance : kInf;
}

/// Depth-first search over {F, L, R} sequences: the smallest distance reached by any prefix and
/// the first action of the earliest (shortest, then F < L < R) sequence that reaches it.
void search(const PrivilegedHandle& h, const AgentState& s, int depth, double& best, int& best_len,
            int len, Action first, Action& best_first) {
  static const Action kMoves[3] = {Action::MoveForward, Action::TurnLeft, Action::TurnRight};
  if (depth == 0) return;
  for (Action a : kMoves) {
    const AgentState n = h.simulate(s, a);
    const Action f = len == 0 ? a : first;
    if (a == Action::MoveForward) {
      const double d = dist_or_inf(h, n.position);
      if (d < best - 1e-9 || (d <= best + 1e-9 && d < kInf && len + 1 < best_len)) {
        best = std::min(best, d);
        best_len = len + 1;
        best_first = f;
      }
    }
    search(h, n, depth - 1, best, best_len, len + 1, f, best_first);
  }
}

}  // namespace

Action PrivilegedHandle::best_next_action(int depth) const {
  const GeodesicResult now = distance_to_goal();
  if (!now.ok()) return Action::Stop;
  const double current = now.distance;
  if (current < success_distance()) return Action::Stop;
  double best = current;
  int best_len = std::numeric_limits<int>::max();
  Action first = Action::Stop;
  search(*this, pose(), depth, best, best_len, 0, Action::Stop, first);
  if (best < current - 1e-9) return first;
  // Nothing within reach improves: look all around for a heading whose forward step does.
  const ActionSpec& a = actions();
  const int n_turns = std::max(1, static_cast<int>(std::lround(360.0 / a.turn_angle)));
  double best_turn = current;
  int best_k = 0;
  for (int k = 1; k < n_turns; ++k) {
    AgentState s = pose();
    const int left = k <= n_turns / 2 ? k : 0;
    const int right = left == 0 ? n_turns - k : 0;
    for (int i = 0; i < left; ++i) s = simulate(s, Action::TurnLeft);
    for (int i = 0; i < right; ++i) s = simulate(s, Action::TurnRight);
    const double d = dist_or_inf(*this, simulate(s, Action::MoveForward).position);
    if (d < best_turn - 1e-9) {
      best_turn = d;
      best_k = k;
    }
  }
  if (best_k == 0) {
    // Stuck (typically wedged in a corner after collisions, where every single forward step is
    // blocked or leads away): a deeper search, which may first step away and then round the
    // obstacle. Only here, so it costs nothing on the usual steps (3^kDeep simulated states).
    constexpr int kDeep = 6;
    if (depth < kDeep) {
      double deep_best = current;
      int deep_len = std::numeric_limits<int>::max();
      Action deep_first = Action::Stop;
      search(*this, pose(), kDeep, deep_best, deep_len, 0, Action::Stop, deep_first);
      if (deep_best < current - 1e-9) return deep_first;
    }
    return Action::Stop;  // cannot get closer than it is
  }
  return best_k <= n_turns / 2 ? Action::TurnLeft : Action::TurnRight;
}

namespace {

class RandomAgent : public Agent {
 public:
  void reset(const EpisodeInfo&, uint64_t seed) override { rng_ = Rng(seed); }
  Action act(const Observation&) override {
    return action_from_int(static_cast<int>(rng_.below(4)));
  }

 private:
  Rng rng_{0};
};

class ForwardOnlyAgent : public Agent {
 public:
  void reset(const EpisodeInfo&, uint64_t) override {}
  Action act(const Observation&) override { return Action::MoveForward; }
};

class OracleAgent : public Agent {
 public:
  explicit OracleAgent(int depth) : depth_(depth) {}
  void reset(const EpisodeInfo&, uint64_t) override {}
  Action act(const Observation& obs) override {
    if (obs.privileged == nullptr) throw UsageError("oracle: no privileged handle was granted");
    return obs.privileged->best_next_action(depth_);
  }
  bool needs_privileged() const override { return true; }

 private:
  int depth_;
};

void no_params(const PipelinePreset& p) {
  for (auto it = p.params.begin(); it != p.params.end(); ++it)
    throw InputError(p.source, "params." + it.key(), "unknown parameter of agent " + p.agent);
}

}  // namespace

json to_json(const PipelinePreset& p) {
  json j{{"agent", p.agent}, {"privileged", p.privileged}, {"params", p.params}};
  if (p.actuation.enabled())
    j["actuation"] = json{{"forward_sigma", p.actuation.forward_sigma},
                          {"drift_sigma_deg", p.actuation.drift_sigma_deg},
                          {"turn_sigma_deg", p.actuation.turn_sigma_deg}};
  return j;
}

namespace {
ActuationNoise actuation_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "actuation", "must be an object");
  ActuationNoise a;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string field = "actuation." + it.key();
    double* target = nullptr;
    double hi = 0.0;
    if (it.key() == "forward_sigma") {
      target = &a.forward_sigma;
      hi = 1.0;
    } else if (it.key() == "drift_sigma_deg") {
      target = &a.drift_sigma_deg;
      hi = 45.0;
    } else if (it.key() == "turn_sigma_deg") {
      target = &a.turn_sigma_deg;
      hi = 45.0;
    } else {
      throw InputError(source, field,
                       "unknown key (expected forward_sigma, drift_sigma_deg, turn_sigma_deg)");
    }
    if (!it->is_number()) throw InputError(source, field, "must be a number");
    const double v = it->get<double>();
    if (!(v >= 0.0 && v <= hi))
      throw InputError(source, field,
                       "must be in [0, " + std::to_string(static_cast<int>(hi)) + "]");
    *target = v;
  }
  return a;
}
}  // namespace

std::vector<std::string> agent_names() {
  return {"beyond-oracle", "exchangeable", "forward-only", "frontier", "oracle", "random"};
}

namespace {
std::string joined_names() {
  std::string out;
  for (const auto& n : agent_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

PipelinePreset pipeline_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "", "a pipeline preset must be a JSON object");
  PipelinePreset p;
  p.source = source;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "agent") {
      if (!it->is_string()) throw InputError(source, "agent", "must be a string");
      p.agent = it->get<std::string>();
    } else if (k == "privileged") {
      if (!it->is_boolean()) throw InputError(source, "privileged", "must be true or false");
      p.privileged = it->get<bool>();
    } else if (k == "params") {
      if (!it->is_object()) throw InputError(source, "params", "must be an object");
      p.params = *it;
    } else if (k == "actuation") {
      p.actuation = actuation_from_json(*it, source);
    } else {
      throw InputError(source, k, "unknown key (expected agent, privileged, params, actuation)");
    }
  }
  if (p.agent.empty()) throw InputError(source, "agent", "missing");
  const auto names = agent_names();
  if (std::find(names.begin(), names.end(), p.agent) == names.end())
    throw InputError(source, "agent",
                     "unknown agent \"" + p.agent + "\" (known: " + joined_names() + ")");
  return p;
}

PipelinePreset resolve_pipeline(const std::string& name_or_file) {
  const auto names = agent_names();
  if (std::find(names.begin(), names.end(), name_or_file) != names.end()) {
    PipelinePreset p;
    p.agent = name_or_file;
    p.privileged = name_or_file == "oracle" || name_or_file == "beyond-oracle";
    p.source = name_or_file;
    return p;
  }
  std::error_code ec;
  if (!fs::is_regular_file(name_or_file, ec))
    throw UsageError("unknown pipeline \"" + name_or_file + "\": not a preset name (" +
                     joined_names() + ") nor a preset file");
  return pipeline_from_json(read_json(name_or_file), name_or_file);
}

std::unique_ptr<Agent> make_agent(const PipelinePreset& p) {
  std::unique_ptr<Agent> agent;
  if (p.agent == "random") {
    no_params(p);
    agent = std::make_unique<RandomAgent>();
  } else if (p.agent == "forward-only") {
    no_params(p);
    agent = std::make_unique<ForwardOnlyAgent>();
  } else if (p.agent == "oracle") {
    int depth = 3;
    for (auto it = p.params.begin(); it != p.params.end(); ++it) {
      if (it.key() != "depth")
        throw InputError(p.source, "params." + it.key(), "unknown parameter of agent oracle");
      if (!it->is_number_integer() || it->get<int>() < 1 || it->get<int>() > 5)
        throw InputError(p.source, "params.depth", "must be an integer in [1, 5]");
      depth = it->get<int>();
    }
    agent = std::make_unique<OracleAgent>(depth);
  } else if (p.agent == "exchangeable") {
    agent = make_exchangeable_agent(p);
  } else if (is_modular_agent(p.agent)) {
    agent = make_modular_agent(p);
  } else {
    throw UsageError("unknown agent \"" + p.agent + "\"");
  }
  if (agent->needs_privileged() && !p.privileged)
    throw UsageError("pipeline " + p.source + ": agent " + p.agent +
                     " needs the privileged handle; set \"privileged\": true");
  return agent;
}

}  // namespace beyond
