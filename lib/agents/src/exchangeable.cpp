// The `exchangeable` pipeline: point-goal navigation on the agent's own occupancy map with A*,
// a local approach search, the step chooser and the thesis' recovery behaviours (exchangeable.hpp).
#include <beyond/agents/exchangeable.hpp>
#include <beyond/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace beyond {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Reads the params of one preset, naming "params.<key>" in every error.
class ParamReader {
 public:
  explicit ParamReader(const PipelinePreset& p) : p_(p) {
    if (!p.params.is_object()) throw InputError(p.source, "params", "must be an object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw InputError(p_.source, "params." + key, msg);
  }
  bool has(const std::string& key) const { return p_.params.contains(key); }
  /// A number in [lo, hi] ((lo, hi] when lo_open).
  void number(const std::string& key, double lo, double hi, bool lo_open, double& out) const {
    if (!has(key)) return;
    const json& v = p_.params[key];
    if (!v.is_number()) fail(key, "must be a number");
    const double x = v.get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && x <= hi;
    if (!ok)
      fail(key,
           std::string("must be in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]");
    out = x;
  }
  void integer(const std::string& key, int lo, int hi, int& out) const {
    if (!has(key)) return;
    const json& v = p_.params[key];
    if (!v.is_number_integer()) fail(key, "must be an integer");
    const long long x = v.get<long long>();
    if (x < lo || x > hi)
      fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<int>(x);
  }
  void boolean(const std::string& key, bool& out) const {
    if (!has(key)) return;
    const json& v = p_.params[key];
    if (!v.is_boolean()) fail(key, "must be true or false");
    out = v.get<bool>();
  }

 private:
  static std::string fmt(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  const PipelinePreset& p_;
};

const std::set<std::string>& known_keys() {
  static const std::set<std::string> k = {
      "map_size",           "map_resolution",    "agent_radius",      "agent_height",
      "inflation",          "unknown_free",      "waypoint_distance", "stop_distance",
      "approach_distance",  "approach_depth",    "max_collisions",    "patience_steps",
      "clear_far_distance", "clear_near_radius", "progress_distance", "planning_margin"};
  return k;
}

double dist3(const MapPose& p, const Vec3d& g) {
  return std::sqrt((g.x() - p.x) * (g.x() - p.x) + (g.y() - p.y) * (g.y() - p.y) +
                   (g.z() - p.z) * (g.z() - p.z));
}

}  // namespace

ExchangeableConfig exchangeable_config_from_preset(const PipelinePreset& preset) {
  const ParamReader r(preset);
  for (auto it = preset.params.begin(); it != preset.params.end(); ++it)
    if (!known_keys().count(it.key())) r.fail(it.key(), "unknown parameter of agent exchangeable");
  ExchangeableConfig c;
  r.integer("map_size", 64, 4096, c.map_size);
  r.number("map_resolution", 0.02, 0.5, false, c.map_resolution);
  r.number("agent_radius", 0.05, 1.0, false, c.agent_radius);
  r.number("agent_height", 0.2, 3.0, false, c.agent_height);
  r.number("inflation", 0.0, 1.0, false, c.inflation);
  r.boolean("unknown_free", c.unknown_free);
  r.number("waypoint_distance", 0.1, 10.0, false, c.waypoint_distance);
  if (r.has("stop_distance") && !preset.params["stop_distance"].is_null()) {
    double s = 0;
    r.number("stop_distance", 0.0, 2.0, true, s);
    c.stop_distance = s;
  }
  r.number("approach_distance", 0.0, 5.0, false, c.approach_distance);
  r.integer("approach_depth", 1, 7, c.approach_depth);
  r.integer("max_collisions", 1, 100, c.max_collisions);
  r.integer("patience_steps", 10, 10000, c.patience_steps);
  r.number("clear_far_distance", 0.5, 50.0, false, c.clear_far_distance);
  r.number("clear_near_radius", 0.1, 10.0, false, c.clear_near_radius);
  r.number("progress_distance", 0.1, 20.0, false, c.progress_distance);
  r.integer("planning_margin", 2, 1000, c.planning_margin);
  return c;
}

json to_json(const ExchangeableConfig& c) {
  return {{"map_size", c.map_size},
          {"map_resolution", c.map_resolution},
          {"agent_radius", c.agent_radius},
          {"agent_height", c.agent_height},
          {"inflation", c.inflation},
          {"unknown_free", c.unknown_free},
          {"waypoint_distance", c.waypoint_distance},
          {"stop_distance", c.stop_distance ? json(*c.stop_distance) : json(nullptr)},
          {"approach_distance", c.approach_distance},
          {"approach_depth", c.approach_depth},
          {"max_collisions", c.max_collisions},
          {"patience_steps", c.patience_steps},
          {"clear_far_distance", c.clear_far_distance},
          {"clear_near_radius", c.clear_near_radius},
          {"progress_distance", c.progress_distance},
          {"planning_margin", c.planning_margin}};
}

const std::vector<RecoveryBehaviours::Kind>& RecoveryBehaviours::sequence() {
  static const std::vector<Kind> s = {Kind::ClearFar, Kind::Rotate, Kind::ClearSurroundings,
                                      Kind::Rotate, Kind::Abort};
  return s;
}

const char* RecoveryBehaviours::name(Kind k) {
  switch (k) {
    case Kind::ClearFar:
      return "clear-far";
    case Kind::Rotate:
      return "rotate";
    case Kind::ClearSurroundings:
      return "clear-surroundings";
    case Kind::Abort:
      return "abort";
  }
  return "?";
}

RecoveryBehaviours::Kind RecoveryBehaviours::next() {
  const auto& s = sequence();
  const Kind k = s[std::min(static_cast<size_t>(level_), s.size() - 1)];
  ++level_;
  return k;
}

namespace {
OccupancyConfig occupancy_config(const ExchangeableConfig& c) {
  OccupancyConfig o;
  o.grid = GridGeometry{c.map_size, c.map_resolution};
  o.agent_radius = c.agent_radius;
  o.agent_height = c.agent_height;
  o.collision_half_width = c.agent_radius;
  return o;
}
}  // namespace

ExchangeableAgent::ExchangeableAgent(ExchangeableConfig config)
    : config_(config), occupancy_(occupancy_config(config)) {}

void ExchangeableAgent::reset(const EpisodeInfo& info, uint64_t) {
  info_ = info;
  occupancy_.reset();
  if (!projector_ || projector_->spec() != info.sensor)
    projector_ = std::make_unique<DepthProjector>(info.sensor);
  has_last_ = false;
  last_action_ = Action::Stop;
  consecutive_collisions_ = 0;
  rotate_left_ = 0;
  recovery_.reset();
  recovery_log_.clear();
  stop_reason_.clear();
  best_distance_ = std::numeric_limits<double>::infinity();
  best_step_ = 0;
  step_ = 0;
  const double sd = info.success_distance;
  stop_distance_ = config_.stop_distance ? *config_.stop_distance : sd - std::min(0.05, 0.25 * sd);
}

Action ExchangeableAgent::stop(const char* reason) {
  stop_reason_ = reason;
  last_action_ = Action::Stop;
  return Action::Stop;
}

Action ExchangeableAgent::act(const Observation& obs) {
  if (!obs.point_goal)
    throw UsageError("exchangeable: the observation has no point goal (it runs PointNav episodes)");
  step_ = obs.step;
  pose_ = to_map_pose(obs.gps_compass);
  // Collision marking: a forward step that did not move the agent.
  if (has_last_ && last_action_ == Action::MoveForward) {
    const double moved = std::hypot(pose_.x - last_pose_.x, pose_.z - last_pose_.z);
    if (moved < 0.2 * info_.actions.forward_step_size) {
      occupancy_.mark_collision(pose_);
      ++consecutive_collisions_;
    } else {
      consecutive_collisions_ = 0;
    }
  }
  if (obs.frame && !obs.frame->depth.empty()) {
    projector_->project(*obs.frame, pose_, cloud_);
    occupancy_.update(cloud_);
  } else {
    occupancy_.mark_footprint(pose_);
  }
  has_last_ = true;
  last_pose_ = pose_;

  const Action a = [&]() -> Action {
    const Vec3d& goal = *obs.point_goal;
    const Vec2d goal_xz(goal.x(), goal.z());
    const double d = dist3(pose_, goal);
    if (d < stop_distance_) return stop("arrived");
    if (recovery_.level() > 0 &&
        std::hypot(pose_.x - recovery_anchor_.x(), pose_.z - recovery_anchor_.y()) >=
            config_.progress_distance)
      recovery_.reset();
    if (d < best_distance_ - 0.1) {
      best_distance_ = d;
      best_step_ = step_;
    }
    if (rotate_left_ > 0) {
      --rotate_left_;
      return Action::TurnLeft;
    }
    if (consecutive_collisions_ >= config_.max_collisions ||
        step_ - best_step_ > config_.patience_steps) {
      consecutive_collisions_ = 0;
      best_step_ = step_;
      return recover(goal_xz);
    }
    if (d <= config_.approach_distance) {
      if (const auto near = approach(goal, d)) return *near;
      if (d < info_.success_distance) return stop("closest");
    }
    bool no_path = false;
    const Action planned = plan_step(goal_xz, &no_path);
    if (no_path) return recover(goal_xz);
    return planned;
  }();
  last_action_ = a;
  return a;
}

std::optional<Action> ExchangeableAgent::approach(const Vec3d& goal, double distance) {
  struct State {
    double x, z, yaw;
  };
  struct Best {
    bool reached = false;
    int length = 1 << 30;
    double distance = 1e300;
    Action first = Action::Stop;
  } best;
  const double step = info_.actions.forward_step_size;
  const double turn = info_.actions.turn_angle * kPi / 180.0;
  const GridGeometry& g = occupancy_.geometry();
  const double dy = goal.y() - pose_.y;
  auto blocked = [&](double x, double z) {
    return occupancy_.state(g.cell_of(x, z)) == CellState::Obstacle;
  };
  // Depth-first over {forward, left, right} sequences.
  auto search = [&](auto&& self, const State& s, int depth, int length, Action first) -> void {
    for (Action a : {Action::MoveForward, Action::TurnLeft, Action::TurnRight}) {
      State n = s;
      if (a == Action::MoveForward) {
        n.x -= std::sin(s.yaw) * step;
        n.z -= std::cos(s.yaw) * step;
        if (blocked(n.x, n.z) || blocked(0.5 * (n.x + s.x), 0.5 * (n.z + s.z))) continue;
      } else {
        n.yaw += a == Action::TurnLeft ? turn : -turn;
      }
      const Action f = length == 0 ? a : first;
      if (a == Action::MoveForward) {
        const double dd = std::sqrt((goal.x() - n.x) * (goal.x() - n.x) + dy * dy +
                                    (goal.z() - n.z) * (goal.z() - n.z));
        if (dd < stop_distance_) {
          if (!best.reached || length + 1 < best.length) best = {true, length + 1, dd, f};
        } else if (!best.reached && dd < best.distance - 1e-9) {
          best = {false, length + 1, dd, f};
        }
      }
      if (depth > 1) self(self, n, depth - 1, length + 1, f);
    }
  };
  search(search, State{pose_.x, pose_.z, pose_.yaw}, config_.approach_depth, 0, Action::Stop);
  if (best.reached || best.distance < distance - 0.01) return best.first;
  return std::nullopt;
}

Action ExchangeableAgent::plan_step(const Vec2d& goal, bool* no_path) {
  *no_path = false;
  const GridGeometry& g = occupancy_.geometry();
  auto clamp_cell = [&](Cell c) {
    c.row = std::clamp(c.row, 0, g.size - 1);
    c.col = std::clamp(c.col, 0, g.size - 1);
    return c;
  };
  const Cell a = clamp_cell(g.cell_of(pose_.x, pose_.z));
  const Cell gc = clamp_cell(g.cell_of(goal.x(), goal.y()));
  int r0 = std::min(a.row, gc.row), r1 = std::max(a.row, gc.row);
  int c0 = std::min(a.col, gc.col), c1 = std::max(a.col, gc.col);
  if (occupancy_.row_min() <= occupancy_.row_max()) {
    r0 = std::min(r0, occupancy_.row_min());
    r1 = std::max(r1, occupancy_.row_max());
    c0 = std::min(c0, occupancy_.col_min());
    c1 = std::max(c1, occupancy_.col_max());
  }
  const int m = config_.planning_margin;
  r0 = std::max(0, r0 - m);
  c0 = std::max(0, c0 - m);
  r1 = std::min(g.size - 1, r1 + m);
  c1 = std::min(g.size - 1, c1 + m);
  crop_row_ = r0;
  crop_col_ = c0;
  blocked_.assign(r1 - r0 + 1, c1 - c0 + 1, 0);
  for (int r = 0; r < blocked_.rows; ++r)
    for (int c = 0; c < blocked_.cols; ++c) {
      const CellState s = occupancy_.state(r + r0, c + c0);
      blocked_(r, c) =
          s == CellState::Obstacle || (!config_.unknown_free && s == CellState::Unknown);
    }
  const double radius = config_.inflation / g.resolution;
  inflater_.run(blocked_, radius, inflated_);
  const Cell start{a.row - r0, a.col - c0};
  Cell target{gc.row - r0, gc.col - c0};
  if (inflated_[target]) {
    const auto free =
        nearest_free(inflated_, target, static_cast<int>(std::ceil(1.0 / g.resolution)));
    if (!free) {
      *no_path = true;
      return Action::Stop;
    }
    target = *free;
  }
  auto path = astar_.plan(inflated_, start, target);
  if (!path) {
    // Hugging a wall, the inflated obstacles may close in on the agent's own cell: free the
    // cells around it that are not obstacles themselves, and try once more.
    const int k = static_cast<int>(std::ceil(radius)) + 1;
    for (int dr = -k; dr <= k; ++dr)
      for (int dc = -k; dc <= k; ++dc) {
        const Cell c{start.row + dr, start.col + dc};
        if (inflated_.inside(c) && dr * dr + dc * dc <= k * k && !blocked_[c]) inflated_[c] = 0;
      }
    path = astar_.plan(inflated_, start, target);
  }
  if (!path && radius > 1.0) {
    // A narrow passage (or a collision mark in a doorway) closed by the full inflation: plan
    // once more with half of it, keeping the agent's cell free.
    inflater_.run(blocked_, 0.5 * radius, inflated_);
    if (inflated_[target]) {
      const auto free =
          nearest_free(inflated_, target, static_cast<int>(std::ceil(1.0 / g.resolution)));
      if (free) target = *free;
    }
    path = astar_.plan(inflated_, start, target);
  }
  if (!path) {
    *no_path = true;
    return Action::Stop;
  }
  Vec2d xz = goal;
  if (path->size() > 1) {
    const Cell wp = next_waypoint(*path, inflated_, config_.waypoint_distance / g.resolution);
    // The goal's own cell: aim at the goal point itself rather than the cell centre.
    if (!(wp == path->back() && wp == Cell{gc.row - r0, gc.col - c0}))
      xz = g.center_of(Cell{wp.row + r0, wp.col + c0});
  }
  return step_toward(pose_, xz.x(), xz.y(), info_.actions.turn_angle);
}

Action ExchangeableAgent::recover(const Vec2d& goal) {
  for (;;) {
    const RecoveryBehaviours::Kind k = recovery_.next();
    recovery_log_.push_back(RecoveryBehaviours::name(k));
    recovery_anchor_ = Vec2d(pose_.x, pose_.z);
    consecutive_collisions_ = 0;
    switch (k) {
      case RecoveryBehaviours::Kind::ClearFar:
      case RecoveryBehaviours::Kind::ClearSurroundings: {
        const bool far = k == RecoveryBehaviours::Kind::ClearFar;
        occupancy_.clear_obstacles(pose_.x, pose_.z,
                                   far ? config_.clear_far_distance : config_.clear_near_radius,
                                   /*inside=*/!far);
        bool no_path = false;
        const Action a = plan_step(goal, &no_path);
        if (!no_path) return a;
        break;  // still no way: the next behaviour
      }
      case RecoveryBehaviours::Kind::Rotate: {
        const int turns =
            std::max(1, static_cast<int>(std::lround(360.0 / info_.actions.turn_angle)));
        rotate_left_ = turns - 1;
        return Action::TurnLeft;
      }
      case RecoveryBehaviours::Kind::Abort:
        return stop("abort");
    }
  }
}

std::unique_ptr<ExchangeableAgent> make_exchangeable_agent(const PipelinePreset& preset) {
  return std::make_unique<ExchangeableAgent>(exchangeable_config_from_preset(preset));
}

}  // namespace beyond
