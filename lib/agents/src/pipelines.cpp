#include <beyond/agents/pipelines.hpp>
#include <beyond/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace beyond {

NavigationOracle::~NavigationOracle() = default;

// ---------------------------------------------------------------------------------------------
// Configuration

ModularConfig ModularConfig::defaults(const std::string& pipeline) {
  ModularConfig c;
  c.pipeline = pipeline;
  // The thesis' band (+-0.25 m of the camera) misses low goal objects (beds, toilets, couch
  // seats at 0.88 m camera height); both presets keep points from 0.13 m to 1.38 m instead.
  c.band_below = 0.75;
  c.band_above = 0.5;
  if (pipeline == "beyond-oracle") {
    c.temporal_consistency = true;
    c.navigation = "oracle-follower";
    c.look_around = false;
    c.goal_clearance = 0.35;
  } else {
    c.temporal_consistency = false;
    c.navigation = "planner";
    c.look_around = true;
  }
  return c;
}

bool is_modular_agent(const std::string& name) {
  return name == "beyond-oracle" || name == "frontier";
}

namespace {

struct Parser {
  const std::string& source;

  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    throw InputError(source, "params." + field, msg);
  }
  /// The type of a module value: a string, or an object with "type"; checks it is known.
  std::string type(const json& v, const std::string& field,
                   const std::vector<std::string>& known) const {
    std::string t;
    if (v.is_string()) {
      t = v.get<std::string>();
    } else if (v.is_object()) {
      auto it = v.find("type");
      if (it == v.end() || !it->is_string()) fail(field + ".type", "missing (a string)");
      t = it->get<std::string>();
    } else {
      fail(field, "must be a module name or an object with \"type\"");
    }
    if (std::find(known.begin(), known.end(), t) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(field, "unknown module \"" + t + "\" (known: " + list + ")");
    }
    return t;
  }
  /// Checks that an object module value has only `allowed` keys (plus "type").
  void keys(const json& v, const std::string& field,
            const std::vector<std::string>& allowed) const {
    if (!v.is_object()) return;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key() == "type") continue;
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(field + "." + it.key(),
             "unknown parameter (expected " + (list.empty() ? std::string("none") : list) + ")");
      }
    }
  }
  void number(const json& v, const std::string& key, const std::string& field, double lo, double hi,
              bool lo_open, double& out) const {
    if (!v.is_object() || !v.contains(key)) return;
    const json& x = v[key];
    const std::string f = field.empty() ? key : field + "." + key;
    if (!x.is_number()) fail(f, "must be a number");
    const double d = x.get<double>();
    if (!(lo_open ? d > lo : d >= lo) || !(d <= hi) || !std::isfinite(d))
      fail(f, "must be in " + std::string(lo_open ? "(" : "[") + fmt_num(lo) + ", " + fmt_num(hi) +
                  "]");
    out = d;
  }
  void integer(const json& v, const std::string& key, const std::string& field, int lo, int hi,
               int& out) const {
    if (!v.is_object() || !v.contains(key)) return;
    const json& x = v[key];
    const std::string f = field.empty() ? key : field + "." + key;
    if (!x.is_number_integer() || x.get<long long>() < lo || x.get<long long>() > hi)
      fail(f, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = x.get<int>();
  }
  static std::string fmt_num(double d) {
    std::string s = std::to_string(d);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
};

}  // namespace

ModularConfig modular_config_from_preset(const PipelinePreset& preset) {
  if (!is_modular_agent(preset.agent))
    throw UsageError("agent \"" + preset.agent + "\" is not a modular pipeline");
  ModularConfig c = ModularConfig::defaults(preset.agent);
  const Parser p{preset.source};
  const json& params = preset.params;
  if (!params.is_object()) throw InputError(preset.source, "params", "must be an object");
  static const std::vector<std::string> kKeys = {
      "perception",           "depth",      "localisation",  "map",        "goal_selector",
      "temporal_consistency", "navigation", "stop_distance", "look_around"};
  for (auto it = params.begin(); it != params.end(); ++it)
    if (std::find(kKeys.begin(), kKeys.end(), it.key()) == kKeys.end())
      p.fail(it.key(), "unknown parameter of agent " + preset.agent +
                           " (expected perception, depth, localisation, map, goal_selector, "
                           "temporal_consistency, navigation, stop_distance, look_around)");

  if (params.contains("perception")) {
    const json& v = params["perception"];
    c.perception = p.type(v, "perception", {"gt", "noisy"});
    if (c.perception == "gt") {
      p.keys(v, "perception", {});
    } else {
      p.keys(v, "perception", {"miss_rate", "false_positive_rate", "confusion_rate"});
      p.number(v, "miss_rate", "perception", 0, 1, false, c.semantic_noise.miss_rate);
      p.number(v, "false_positive_rate", "perception", 0, 1, false,
               c.semantic_noise.false_positive_rate);
      p.number(v, "confusion_rate", "perception", 0, 1, false, c.semantic_noise.confusion_rate);
    }
  }
  if (params.contains("depth")) {
    const json& v = params["depth"];
    c.depth = p.type(v, "depth", {"gt", "kinect"});
    if (c.depth == "gt") {
      p.keys(v, "depth", {});
    } else {
      c.depth_noise.enabled = true;
      p.keys(v, "depth", {"sigma_coeff", "dropout"});
      p.number(v, "sigma_coeff", "depth", 0, 0.1, false, c.depth_noise.sigma_coeff);
      p.number(v, "dropout", "depth", 0, 1, false, c.depth_noise.dropout);
    }
  }
  if (params.contains("localisation")) {
    const json& v = params["localisation"];
    c.localisation = p.type(v, "localisation", {"gt", "odometry"});
    if (c.localisation == "gt") {
      p.keys(v, "localisation", {});
    } else {
      p.keys(v, "localisation", {"sigma_per_m", "sigma_per_rad"});
      p.number(v, "sigma_per_m", "localisation", 0, 1, false, c.odometry.sigma_per_m);
      p.number(v, "sigma_per_rad", "localisation", 0, 1, false, c.odometry.sigma_per_rad);
    }
  }
  if (params.contains("map")) {
    const json& v = params["map"];
    if (v.is_string()) {
      if (v.get<std::string>() != "none")
        p.fail("map", "must be \"none\" or an object {size, resolution, band_below, band_above}");
      c.map = false;
    } else if (v.is_object()) {
      p.keys(v, "map", {"size", "resolution", "band_below", "band_above"});
      p.integer(v, "size", "map", 16, 4096, c.map_size);
      p.number(v, "resolution", "map", 0.01, 1.0, false, c.map_resolution);
      p.number(v, "band_below", "map", 0, 5, false, c.band_below);
      p.number(v, "band_above", "map", 0, 5, false, c.band_above);
    } else {
      p.fail("map", "must be \"none\" or an object");
    }
  }
  if (params.contains("goal_selector")) {
    const json& v = params["goal_selector"];
    c.goal_selector = p.type(v, "goal_selector", {"nearest-target", "network"});
    if (c.goal_selector == "network")
      p.fail("goal_selector",
             "the learned goal network is not available yet (use \"nearest-target\")");
    p.keys(v, "goal_selector",
           {"frontier", "min_frontier_size", "approach_distance", "goal_clearance"});
    if (v.is_object() && v.contains("frontier")) {
      const json& f = v["frontier"];
      if (!f.is_string() || (f != "nearest" && f != "largest"))
        p.fail("goal_selector.frontier", "must be \"nearest\" or \"largest\"");
      c.frontier = f.get<std::string>();
    }
    p.integer(v, "min_frontier_size", "goal_selector", 1, 1000, c.min_frontier_size);
    p.number(v, "approach_distance", "goal_selector", 0.05, 1.5, false, c.approach_distance);
    p.number(v, "goal_clearance", "goal_selector", 0, 1, false, c.goal_clearance);
  }
  if (params.contains("temporal_consistency")) {
    const json& v = params["temporal_consistency"];
    if (v.is_boolean()) {
      c.temporal_consistency = v.get<bool>();
    } else if (v.is_object()) {
      p.keys(v, "temporal_consistency", {"period"});
      c.temporal_consistency = true;
      p.integer(v, "period", "temporal_consistency", 1, 500, c.period);
    } else {
      p.fail("temporal_consistency", "must be true, false or an object {period}");
    }
  }
  if (params.contains("navigation")) {
    const json& v = params["navigation"];
    c.navigation = p.type(v, "navigation", {"oracle-follower", "planner"});
    if (c.navigation == "oracle-follower") {
      p.keys(v, "navigation", {"depth"});
      p.integer(v, "depth", "navigation", 1, 5, c.follower_depth);
    } else {
      p.keys(v, "navigation", {"planner", "inflation"});
      if (v.is_object() && v.contains("planner")) {
        const json& f = v["planner"];
        if (!f.is_string() || (f != "fmm" && f != "astar"))
          p.fail("navigation.planner", "must be \"fmm\" or \"astar\"");
        c.planner = f.get<std::string>();
      }
      p.number(v, "inflation", "navigation", 0, 1, false, c.inflation);
    }
  }
  if (params.contains("stop_distance")) {
    p.number(params, "stop_distance", "", 0, 2, true, c.stop_distance);
  }
  if (params.contains("look_around")) {
    if (!params["look_around"].is_boolean()) p.fail("look_around", "must be true or false");
    c.look_around = params["look_around"].get<bool>();
  }
  // Compatibility.
  if (!c.map && c.goal_selector == "nearest-target")
    p.fail("goal_selector",
           "\"nearest-target\" needs the semantic and occupancy maps, but params.map is \"none\"");
  if (!c.map && c.navigation == "planner")
    p.fail("navigation", "\"planner\" plans on the agent's own map, but params.map is \"none\"");
  return c;
}

json to_json(const ModularConfig& c) {
  json j;
  j["pipeline"] = c.pipeline;
  j["perception"] = c.perception == "gt"
                        ? json("gt")
                        : json{{"type", "noisy"},
                               {"miss_rate", c.semantic_noise.miss_rate},
                               {"false_positive_rate", c.semantic_noise.false_positive_rate},
                               {"confusion_rate", c.semantic_noise.confusion_rate}};
  j["depth"] = c.depth == "gt" ? json("gt")
                               : json{{"type", "kinect"},
                                      {"sigma_coeff", c.depth_noise.sigma_coeff},
                                      {"dropout", c.depth_noise.dropout}};
  j["localisation"] = c.localisation == "gt" ? json("gt")
                                             : json{{"type", "odometry"},
                                                    {"sigma_per_m", c.odometry.sigma_per_m},
                                                    {"sigma_per_rad", c.odometry.sigma_per_rad}};
  j["map"] = c.map ? json{{"size", c.map_size},
                          {"resolution", c.map_resolution},
                          {"band_below", c.band_below},
                          {"band_above", c.band_above}}
                   : json("none");
  j["goal_selector"] = json{{"type", c.goal_selector},
                            {"frontier", c.frontier},
                            {"min_frontier_size", c.min_frontier_size},
                            {"approach_distance", c.approach_distance},
                            {"goal_clearance", c.goal_clearance}};
  j["temporal_consistency"] = c.temporal_consistency ? json{{"period", c.period}} : json(false);
  j["navigation"] =
      c.navigation == "oracle-follower"
          ? json{{"type", c.navigation}, {"depth", c.follower_depth}}
          : json{{"type", c.navigation}, {"planner", c.planner}, {"inflation", c.inflation}};
  j["stop_distance"] = c.stop_distance;
  j["look_around"] = c.look_around;
  return j;
}

// ---------------------------------------------------------------------------------------------
// Temporal consistency

void TemporalConsistency::reset() {
  sum_ = Vec2d::Zero();
  count_ = 0;
  goal_.reset();
  replaced_ = false;
}

void TemporalConsistency::force() {
  if (count_ == 0) return;
  goal_ = sum_ / static_cast<double>(count_);
  replaced_ = true;
}

Vec2d TemporalConsistency::update(int t, const Vec2d& p, const Vec2d& agent,
                                  double success_distance) {
  sum_ += p;
  ++count_;
  const bool periodic = period_ > 0 && t % period_ == 0;
  const bool near = goal_ && (agent - *goal_).norm() < success_distance;
  replaced_ = !goal_ || periodic || near;
  if (replaced_) goal_ = sum_ / static_cast<double>(count_);
  return *goal_;
}

// ---------------------------------------------------------------------------------------------
// The agent

ModularAgent::ModularAgent(ModularConfig config)
    : config_(std::move(config)),
      perception_(config_.perception == "noisy" ? config_.semantic_noise : SemanticNoise{},
                  config_.depth_noise),
      localisation_(config_.localisation == "odometry", config_.odometry),
      temporal_(config_.period) {
  if (config_.map) {
    SemanticMapConfig sc;
    sc.grid = GridGeometry{config_.map_size, config_.map_resolution};
    sc.band_below = config_.band_below;
    sc.band_above = config_.band_above;
    semantic_ = std::make_unique<SemanticMap>(sc);
    OccupancyConfig oc;
    oc.grid = sc.grid;
    occupancy_ = std::make_unique<OccupancyMap>(oc);
  }
}

void ModularAgent::reset(const EpisodeInfo& info, uint64_t seed) {
  info_ = info;
  labels_ = info.semantic_labels != nullptr ? *info.semantic_labels : std::vector<std::string>{};
  info_.semantic_labels = &labels_;
  const int n = static_cast<int>(labels_.size());
  std::vector<char> is_target(labels_.size(), 0);
  for (size_t i = 0; i < labels_.size(); ++i)
    is_target[i] = info.target_labels.size() == labels_.size() ? info.target_labels[i]
                                                               : labels_[i] == info.target_category;
  // Channels: labels in order; the target labels first when there are more labels than
  // semantic channels, so the target is always mapped.
  label_channels_.channel.assign(labels_.size(), -1);
  label_channels_.confidence.assign(labels_.size(), 1.f);
  target_channels_.clear();
  if (semantic_) {
    const int cap = semantic_->config().semantic_channels;
    int next = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (size_t i = 0; i < labels_.size(); ++i) {
        const bool first_pass = n > cap ? is_target[i] != 0 : true;
        if ((pass == 0) != first_pass || label_channels_.channel[i] >= 0 || next >= cap) continue;
        label_channels_.channel[i] = next++;
      }
    for (size_t i = 0; i < labels_.size(); ++i)
      if (is_target[i] && label_channels_.channel[i] >= 0)
        target_channels_.push_back(label_channels_.channel[i]);
    semantic_->reset();
    occupancy_->reset();
  }
  perception_.reset(seed, n, info.sensor);
  localisation_.reset(seed);
  if (!projector_ || projector_->spec() != info.sensor)
    projector_ = std::make_unique<DepthProjector>(info.sensor);
  pose_ = last_pose_ = MapPose{};
  last_action_ = Action::Stop;
  has_last_ = false;
  turns_done_ = 0;
  idle_turns_ = 0;
  temporal_.reset();
  goal_.reset();
  target_cells_.clear();
  stop_reason_.clear();
}

Action ModularAgent::act(const Observation& obs) {
  if (config_.navigation != "oracle-follower") return act_with(obs, nullptr);
  if (obs.privileged == nullptr)
    throw UsageError(config_.pipeline +
                     ": navigation \"oracle-follower\" needs the privileged "
                     "handle (\"privileged\": true)");
  const HandleNavigationOracle oracle(*obs.privileged);
  return act_with(obs, &oracle);
}

Action ModularAgent::stop(const char* reason) {
  stop_reason_ = reason;
  last_action_ = Action::Stop;
  return Action::Stop;
}

void ModularAgent::update_maps(const Observation& obs, const MapPose& pose, Action last) {
  if (!semantic_) return;
  const Frame* frame = obs.frame;
  {
    ScopedTimer t(times_.perception);
    frame = &perception_.perceive(*obs.frame);
  }
  ScopedTimer t(times_.mapping);
  // A forward step that did not move us: something is in front.
  if (has_last_ && last == Action::MoveForward) {
    const double moved = std::hypot(pose.x - last_pose_.x, pose.z - last_pose_.z);
    if (moved < 0.2 * info_.actions.forward_step_size) occupancy_->mark_collision(pose);
  }
  projector_->project(*frame, pose, cloud_);
  if (!frame->category.empty()) semantic_->update(cloud_, *frame, label_channels_);
  occupancy_->update(cloud_);
  semantic_->mark_visited(pose);
  target_cells_.clear();
  std::vector<Cell> cells;
  for (int ch : target_channels_) {
    semantic_->cells_at_least(ch, 0.5f, cells);
    target_cells_.insert(target_cells_.end(), cells.begin(), cells.end());
  }
}

void ModularAgent::prepare_planning_grid() {
  const GridGeometry& g = occupancy_->geometry();
  const Cell me = g.cell_of(pose_.x, pose_.z);
  const int margin = 12;
  int r0 = std::min({occupancy_->row_min(), semantic_->row_min(), me.row}) - margin;
  int r1 = std::max({occupancy_->row_max(), semantic_->row_max(), me.row}) + margin;
  int c0 = std::min({occupancy_->col_min(), semantic_->col_min(), me.col}) - margin;
  int c1 = std::max({occupancy_->col_max(), semantic_->col_max(), me.col}) + margin;
  r0 = std::max(0, r0);
  c0 = std::max(0, c0);
  r1 = std::min(g.size - 1, r1);
  c1 = std::min(g.size - 1, c1);
  crop_row_ = r0;
  crop_col_ = c0;
  const int rows = r1 - r0 + 1, cols = c1 - c0 + 1;
  blocked_.assign(rows, cols, 0);
  const auto& cells = occupancy_->cells();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      blocked_(r, c) =
          cells[g.index({r + r0, c + c0})] == static_cast<uint8_t>(CellState::Obstacle);
  inflater_.run(blocked_, config_.inflation / g.resolution, inflated_);
  if (config_.goal_clearance > config_.inflation)
    inflater_.run(blocked_, config_.goal_clearance / g.resolution, clear_);
  else
    clear_ = inflated_;
  // Let the agent leave an inflated zone it stands in: near it, only real obstacles block.
  const int rad = static_cast<int>(std::ceil(config_.inflation / g.resolution));
  const Cell ml{me.row - r0, me.col - c0};
  for (int dr = -rad; dr <= rad; ++dr)
    for (int dc = -rad; dc <= rad; ++dc) {
      const Cell q{ml.row + dr, ml.col + dc};
      if (inflated_.inside(q) && dr * dr + dc * dc <= rad * rad) inflated_[q] = blocked_[q];
    }
  if (inflated_.inside(ml)) inflated_[ml] = 0;
  fm_.run(inflated_, {ml}, from_agent_);
}

ModularAgent::Choice ModularAgent::select_goal() {
  const GridGeometry& g = occupancy_->geometry();
  const Cell me = g.cell_of(pose_.x, pose_.z);
  auto local = [&](const Cell& c) { return Cell{c.row - crop_row_, c.col - crop_col_}; };
  auto global = [&](const Cell& c) { return Cell{c.row + crop_row_, c.col + crop_col_}; };
  Choice out;
  if (!target_cells_.empty()) {
    // Approach cells: free, reachable cells within approach_distance of a target cell.
    const int rad = static_cast<int>(std::floor(config_.approach_distance / g.resolution));
    Grid<uint8_t>& mark = approach_mark_;
    mark.assign(inflated_.rows, inflated_.cols, 0);
    for (const Cell& t : target_cells_) {
      const Cell tl = local(t);
      for (int dr = -rad; dr <= rad; ++dr)
        for (int dc = -rad; dc <= rad; ++dc) {
          const Cell q{tl.row + dr, tl.col + dc};
          if (dr * dr + dc * dc > rad * rad || !mark.inside(q) || mark[q]) continue;
          if (clear_[q] || !std::isfinite(from_agent_[q])) continue;
          mark[q] = 1;
          out.cells.push_back(global(q));
        }
    }
    float best = kUnreachable;
    for (const Cell& c : out.cells) {
      const float d = from_agent_[local(c)];
      if (d < best) {
        best = d;
        out.point = c;
      }
    }
    if (out.point) {
      out.target = true;
      return out;
    }
    out.cells.clear();
  }
  // Frontiers, 0.8 m away at least (nearer ones are the edge of the agent's unseen footprint).
  const auto clusters = occupancy_->frontier_clusters(config_.min_frontier_size);
  const double min_cells = 0.8 / g.resolution;
  float best = kUnreachable;
  for (const auto& cl : clusters) {
    std::optional<Cell> nearest;
    float nd = kUnreachable;
    std::vector<Cell> eligible;
    for (const Cell& c : cl.cells) {
      const Cell l = local(c);
      if (!from_agent_.inside(l) || clear_[l]) continue;
      if (std::hypot(c.row - me.row, c.col - me.col) < min_cells) continue;
      eligible.push_back(c);
      const float d = from_agent_[l];
      if (d < nd) {
        nd = d;
        nearest = c;
      }
    }
    if (!nearest) continue;
    // Clusters come largest first: "largest" takes the first with a reachable cell.
    const bool better = config_.frontier == "largest" ? !out.point : nd < best;
    if (better) {
      best = nd;
      out.point = nearest;
      out.cells = std::move(eligible);
    }
  }
  return out;
}

Action ModularAgent::navigate_planner(const Choice& choice) {
  const GridGeometry& g = occupancy_->geometry();
  const Cell me = g.cell_of(pose_.x, pose_.z);
  const Cell ml{me.row - crop_row_, me.col - crop_col_};
  std::optional<std::vector<Cell>> path;
  if (goal_ && config_.temporal_consistency) {
    const Cell gc = g.cell_of(goal_->x(), goal_->y());
    path = astar_.plan(inflated_, ml, {gc.row - crop_row_, gc.col - crop_col_});
  } else if (config_.planner == "astar" && choice.point) {
    path =
        astar_.plan(inflated_, ml, {choice.point->row - crop_row_, choice.point->col - crop_col_});
  } else {
    std::vector<Cell> goals;
    goals.reserve(choice.cells.size());
    for (const Cell& c : choice.cells) goals.push_back({c.row - crop_row_, c.col - crop_col_});
    fm_.run(inflated_, goals, to_goal_);
    path = descend(to_goal_, inflated_, ml);
  }
  if (!path || path->size() < 2) return Action::TurnLeft;  // at the goal or no way: look around
  const Cell wp = next_waypoint(*path, inflated_, 1.0 / g.resolution);
  const Vec2d xz = g.center_of({wp.row + crop_row_, wp.col + crop_col_});
  return step_toward(pose_, xz.x(), xz.y(), info_.actions.turn_angle);
}

Action ModularAgent::follow_oracle(const NavigationOracle& oracle, const Vec2d& goal) {
  const AgentState& start = oracle.start();
  AgentState s;
  s.position = from_start_frame(start, Vec3d(pose_.x, pose_.y, pose_.z)).cast<float>();
  s.yaw = wrap_angle(start.yaw + pose_.yaw);
  const Vec3f goal_w = from_start_frame(start, Vec3d(goal.x(), pose_.y, goal.y())).cast<float>();
  if (!oracle.is_navigable(goal_w)) return stop("non-navigable-goal");
  const auto d0 = oracle.path_distance(s.position, goal_w);
  if (!d0) return stop("unreachable-goal");
  if (*d0 < info_.success_distance) return stop("arrived");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double current = *d0;
  double best = current;
  int best_len = std::numeric_limits<int>::max();
  Action best_first = Action::Stop;
  // Depth-first over {F, L, R}^depth: the earliest sequence reaching the smallest distance.
  static const Action kMoves[3] = {Action::MoveForward, Action::TurnLeft, Action::TurnRight};
  std::function<void(const AgentState&, int, Action)> search = [&](const AgentState& st, int len,
                                                                   Action first) {
    if (len == config_.follower_depth) return;
    for (Action a : kMoves) {
      const AgentState n = oracle.simulate(st, a);
      const Action f = len == 0 ? a : first;
      if (a == Action::MoveForward) {
        const auto d = oracle.path_distance(n.position, goal_w);
        const double dv = d ? *d : kInf;
        if (dv < best - 1e-9 || (dv <= best + 1e-9 && dv < kInf && len + 1 < best_len)) {
          best = std::min(best, dv);
          best_len = len + 1;
          best_first = f;
        }
      }
      search(n, len + 1, f);
    }
  };
  search(s, 0, Action::Stop);
  if (best < current - 1e-9) return best_first;
  // Nothing within reach improves: a heading whose forward step does?
  const int n_turns = std::max(1, static_cast<int>(std::lround(360.0 / info_.actions.turn_angle)));
  double best_turn = current;
  int best_k = 0;
  for (int k = 1; k < n_turns; ++k) {
    AgentState t = s;
    const bool left = k <= n_turns / 2;
    for (int i = 0; i < (left ? k : n_turns - k); ++i)
      t = oracle.simulate(t, left ? Action::TurnLeft : Action::TurnRight);
    const auto d = oracle.path_distance(oracle.simulate(t, Action::MoveForward).position, goal_w);
    if (d && *d < best_turn - 1e-9) {
      best_turn = *d;
      best_k = k;
    }
  }
  if (best_k == 0) return stop("arrived");
  return best_k <= n_turns / 2 ? Action::TurnLeft : Action::TurnRight;
}

Action ModularAgent::act_with(const Observation& obs, const NavigationOracle* oracle) {
  if (obs.frame == nullptr || obs.frame->depth.empty())
    throw UsageError(config_.pipeline + ": the observation has no depth image");
  ++times_.steps;
  EpisodicPose est;
  {
    ScopedTimer t(times_.localisation);
    est = localisation_.update(obs.gps_compass);
  }
  pose_ = MapPose{est.x, est.y, est.z, est.yaw, 0.0};
  update_maps(obs, pose_, last_action_);
  has_last_ = true;
  last_pose_ = pose_;

  const int n_turns = std::max(1, static_cast<int>(std::lround(360.0 / info_.actions.turn_angle)));
  if (config_.look_around && turns_done_ < n_turns - 1) {
    ++turns_done_;
    last_action_ = Action::TurnLeft;
    return last_action_;
  }

  ScopedTimer t(times_.planning);
  Action a = Action::TurnLeft;
  if (!config_.map) {
    last_action_ = a;
    return a;
  }
  prepare_planning_grid();
  const GridGeometry& g = occupancy_->geometry();
  // Planner pipelines stop by their own estimate of the success criterion.
  if (config_.navigation == "planner" && !target_cells_.empty()) {
    double dmin = std::numeric_limits<double>::infinity();
    for (const Cell& c : target_cells_) {
      const Vec2d xz = g.center_of(c);
      dmin = std::min(dmin, std::hypot(xz.x() - pose_.x, xz.y() - pose_.z));
    }
    if (dmin <= config_.stop_distance) return stop("target-reached");
  }
  const Choice choice = select_goal();
  const Vec2d me(pose_.x, pose_.z);
  // Nothing to aim at (no target, no frontier away from the agent): look around, and give up
  // after a full turn without a prediction.
  if (!choice.point && (config_.navigation == "planner" || !goal_)) {
    if (++idle_turns_ >= n_turns) return stop("nothing-to-explore");
    last_action_ = Action::TurnLeft;
    return last_action_;
  }
  if (choice.point) idle_turns_ = 0;
  if (choice.point) {
    const Vec2d pred = g.center_of(*choice.point);
    goal_ = config_.temporal_consistency
                ? temporal_.update(obs.step, pred, me, info_.success_distance)
                : pred;
  }
  if (config_.navigation == "oracle-follower") {
    if (oracle == nullptr)
      throw UsageError(config_.pipeline + ": navigation \"oracle-follower\" got no oracle");
    a = follow_oracle(*oracle, *goal_);
    // The follower's arrival stands for "within the success distance": the rule replaces the goal.
    if (a == Action::Stop && stop_reason_ == "arrived" && config_.temporal_consistency &&
        !temporal_.replaced()) {
      temporal_.force();
      goal_ = *temporal_.goal();
      stop_reason_.clear();
      a = follow_oracle(*oracle, *goal_);
    }
    // Arrived at an exploration goal (the target not seen yet): not an ObjectNav STOP; head for
    // the latest prediction instead.
    if (a == Action::Stop && stop_reason_ == "arrived" && !choice.target && choice.point) {
      stop_reason_.clear();
      goal_ = g.center_of(*choice.point);
      a = follow_oracle(*oracle, *goal_);
      if (a == Action::Stop) {
        stop_reason_.clear();
        a = Action::TurnLeft;
      }
    }
  } else {
    a = navigate_planner(choice);
  }
  last_action_ = a;
  return a;
}

std::unique_ptr<ModularAgent> make_modular_agent(const PipelinePreset& preset) {
  return std::make_unique<ModularAgent>(modular_config_from_preset(preset));
}

}  // namespace beyond
