// Navigation "point-planner" (the thesis' EXchangeable in discrete form): A* on the agent's own
// occupancy map to a metric point goal, a discrete local approach near it, the step chooser,
// and the recovery module when there is no path or the agent is stuck.
//
//  - Local approach (the stand-in for the thesis' DWA local planner): within approach_distance
//    of the goal, a search over every sequence of up to approach_depth actions (ideal motion,
//    forward moves into a mapped obstacle refused) picks the shortest one that ends within the
//    goal's STOP distance, else the one ending nearest the goal; its first action is taken when
//    it gets closer. When nothing gets closer and the goal is within the success distance: STOP
//    ("closest").
//  - Global planner: A* (8-connected) from the agent's cell to the goal cell on the planning
//    grid cropped to the known region plus planning_margin, obstacles inflated by `inflation`,
//    unknown cells free when unknown_free. A goal cell inside an inflated obstacle moves to the
//    nearest free cell within 1 m. When no path exists, A* runs again with the cells around the
//    agent freed (hugging a wall), then with half the inflation (a narrow door, or a collision
//    mark in it), before it counts as "no path". The step chooser turns toward the farthest
//    waypoint in line of sight up to waypoint_distance along the path, forward when aligned.
#include <beyond/agents/registry.hpp>
#include <beyond/agents/roles.hpp>
#include <beyond/core/constants.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

namespace {

struct PointPlannerConfig {
  double inflation = 0.18;
  bool unknown_free = true;
  double waypoint_distance = 1.0;
  double approach_distance = 1.0;
  int approach_depth = 5;
  int planning_margin = 20;
};
const ParamTable<PointPlannerConfig>& point_planner_table() {
  using C = PointPlannerConfig;
  static const ParamTable<C> t =
      ParamTable<C>()
          .number("inflation", &C::inflation, 0, 1, "m", "obstacle inflation of the planning grid")
          .boolean("unknown_free", &C::unknown_free, "plan through unknown cells")
          .number("waypoint_distance", &C::waypoint_distance, 0.1, 10, "m",
                  "farthest waypoint in line of sight along the path")
          .number("approach_distance", &C::approach_distance, 0, 5, "m",
                  "the local approach search runs within this of the goal")
          .integer("approach_depth", &C::approach_depth, 1, 7, "actions",
                   "actions of the local approach search")
          .integer("planning_margin", &C::planning_margin, 2, 1000, "cells",
                   "cells around the known region A* may use");
  return t;
}

double dist3(const MapPose& p, const Vec3d& g) {
  return std::sqrt((g.x() - p.x) * (g.x() - p.x) + (g.y() - p.y) * (g.y() - p.y) +
                   (g.z() - p.z) * (g.z() - p.z));
}

class PointPlanner : public Navigator {
 public:
  explicit PointPlanner(const PointPlannerConfig& c) : config_(c) {}
  void reset(const EpisodeInfo& info) override { info_ = &info; }
  double inflation() const override { return config_.inflation; }

  std::optional<Decision> navigate(StepContext& ctx, const GoalChoice& choice, GoalState&,
                                   RecoveryModule& recovery) override {
    if (!choice.point_goal) return std::nullopt;
    const Vec3d goal = *choice.point_goal;
    const Vec2d goal_xz(goal.x(), goal.z());
    const double d = dist3(ctx.pose, goal);
    const auto replan = [&]() { return plan_step(ctx, goal_xz); };
    if (auto r = recovery.before_planning(ctx, d, replan)) return r;
    if (d <= config_.approach_distance) {
      if (const auto near = approach(ctx, goal, d, choice.stop_distance))
        return Decision::act(*near);
      if (d < info_->success_distance) return Decision::halt(StopReason::kClosest);
    }
    if (const auto a = replan()) return Decision::act(*a);
    return recovery.no_path(ctx, replan);
  }

 private:
  std::optional<Action> approach(StepContext& ctx, const Vec3d& goal, double distance,
                                 double stop_distance) const;
  std::optional<Action> plan_step(StepContext& ctx, const Vec2d& goal);
  std::optional<std::vector<Cell>> plan_path(const Cell& start, Cell& target, double radius,
                                             int free_radius);

  PointPlannerConfig config_;
  const EpisodeInfo* info_ = nullptr;
  PlanningGrid grid_;
  AStar astar_;
};

std::optional<Action> PointPlanner::approach(StepContext& ctx, const Vec3d& goal, double distance,
                                             double stop_distance) const {
  struct State {
    double x, z, yaw;
  };
  struct Best {
    bool reached = false;
    int length = 1 << 30;
    double distance = 1e300;
    Action first = Action::Stop;
  } best;
  const double step = info_->actions.forward_step_size;
  const double turn = info_->actions.turn_angle * kPi / 180.0;
  const OccupancyMap& occ = ctx.map->occupancy();
  const GridGeometry& g = occ.geometry();
  const double dy = goal.y() - ctx.pose.y;
  auto blocked = [&](double x, double z) {
    return occ.state(g.cell_of(x, z)) == CellState::Obstacle;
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
        if (dd < stop_distance) {
          if (!best.reached || length + 1 < best.length) best = {true, length + 1, dd, f};
        } else if (!best.reached && dd < best.distance - 1e-9) {
          best = {false, length + 1, dd, f};
        }
      }
      if (depth > 1) self(self, n, depth - 1, length + 1, f);
    }
  };
  search(search, State{ctx.pose.x, ctx.pose.z, ctx.pose.yaw}, config_.approach_depth, 0,
         Action::Stop);
  if (best.reached || best.distance < distance - 0.01) return best.first;
  return std::nullopt;
}

std::optional<std::vector<Cell>> PointPlanner::plan_path(const Cell& start, Cell& target,
                                                         double radius, int free_radius) {
  const int max_move = free_radius;
  auto free_target = [&]() {
    if (!grid_.inflated()[target]) return true;
    const auto free = nearest_free(grid_.inflated(), target, max_move);
    if (free) target = *free;
    return free.has_value();
  };
  if (!free_target()) return std::nullopt;
  auto path = astar_.plan(grid_.inflated(), start, target);
  if (!path) {
    // Hugging a wall, the inflated obstacles may close in on the agent's own cell: free the
    // cells around it that are not obstacles themselves, and try once more.
    grid_.free_disc(start, static_cast<int>(std::ceil(radius)) + 1);
    path = astar_.plan(grid_.inflated(), start, target);
  }
  if (!path && radius > 1.0) {
    // A narrow passage (or a collision mark in a doorway) closed by the full inflation: plan
    // once more with half of it, keeping the agent's cell free.
    grid_.inflate(0.5 * radius);
    free_target();
    path = astar_.plan(grid_.inflated(), start, target);
  }
  return path;
}

std::optional<Action> PointPlanner::plan_step(StepContext& ctx, const Vec2d& goal) {
  const OccupancyMap& occ = ctx.map->occupancy();
  const GridGeometry& g = occ.geometry();
  auto clamp_cell = [&](Cell c) {
    c.row = std::clamp(c.row, 0, g.size - 1);
    c.col = std::clamp(c.col, 0, g.size - 1);
    return c;
  };
  const Cell a = clamp_cell(g.cell_of(ctx.pose.x, ctx.pose.z));
  const Cell gc = clamp_cell(g.cell_of(goal.x(), goal.y()));
  grid_.crop(occ, nullptr, {a, gc}, config_.planning_margin, config_.unknown_free);
  const double radius = config_.inflation / g.resolution;
  grid_.inflate(radius);
  const Cell start = grid_.local(a);
  Cell target = grid_.local(gc);
  const auto path =
      plan_path(start, target, radius, static_cast<int>(std::ceil(1.0 / g.resolution)));
  if (!path) return std::nullopt;
  Vec2d xz = goal;
  if (path->size() > 1) {
    const Cell wp =
        next_waypoint(*path, grid_.inflated(), config_.waypoint_distance / g.resolution);
    // The goal's own cell: aim at the goal point itself rather than the cell centre.
    if (!(wp == path->back() && wp == grid_.local(gc))) xz = g.center_of(grid_.global(wp));
  }
  return step_toward(ctx.pose, xz.x(), xz.y(), info_->actions.turn_angle);
}

[[maybe_unused]] const bool kRegisteredNavPointPlanner = register_module<Navigator, PointPlanner>(
    "point-planner",
    "the thesis' EXchangeable: A* to the point goal on the agent's own map, a local approach "
    "search, recovery when stuck",
    point_planner_table());

}  // namespace

}  // namespace beyond
