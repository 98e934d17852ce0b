// Navigation "planner" (frontier): fast marching (or A*) on the agent's own inflated occupancy
// map to the goal set, a waypoint in line of sight, and the local step chooser.
#include <beyond/agents/registry.hpp>
#include <beyond/agents/roles.hpp>

namespace beyond {

namespace {

struct PlannerConfig {
  std::string planner = "fmm";  ///< "fmm" or "astar"
  double inflation = 0.18;      ///< m
};
const ParamTable<PlannerConfig>& planner_table() {
  static const ParamTable<PlannerConfig> t =
      ParamTable<PlannerConfig>()
          .choice("planner", &PlannerConfig::planner, {"fmm", "astar"},
                  "fast marching to the whole goal set, or A* to the predicted cell")
          .number("inflation", &PlannerConfig::inflation, 0, 1, "m",
                  "obstacle inflation of the planning grid");
  return t;
}

class MapPlanner : public Navigator {
 public:
  explicit MapPlanner(const PlannerConfig& c) : config_(c) {}
  void reset(const EpisodeInfo& info) override { info_ = &info; }
  double inflation() const override { return config_.inflation; }

  std::optional<Decision> navigate(StepContext& ctx, const GoalChoice& choice, GoalState& goals,
                                   RecoveryModule&) override {
    if (!choice.point) return std::nullopt;
    PlanningGrid& grid = ctx.grid();
    const GridGeometry& g = ctx.map->occupancy().geometry();
    const Cell ml = grid.local(g.cell_of(ctx.pose.x, ctx.pose.z));
    std::optional<std::vector<Cell>> path;
    if (goals.goal && goals.temporal) {
      path =
          astar_.plan(grid.inflated(), ml, grid.local(g.cell_of(goals.goal->x(), goals.goal->y())));
    } else if (config_.planner == "astar") {
      path = astar_.plan(grid.inflated(), ml, grid.local(*choice.point));
    } else if (const Cell pl = grid.local(*choice.point);
               grid.inflated().inside(pl) && grid.inflated()[pl] == 0) {
      // The goal selectors' point is the goal set's cell nearest on the agent's field: descend
      // that field from it (settled as far as the point, usually already by the selector).
      path = grid.path_from_agent(pl);
    } else {
      // A blocked point (a network's or a point goal's): a field from the goal set, whose front
      // leaves blocked goal cells into free ones.
      local_goals_.clear();
      for (const Cell& c : choice.cells) local_goals_.push_back(grid.local(c));
      // The field only as far as the agent's cell: cells are settled in (value, index) order, so
      // every cell below the agent's value is exact when it settles, and descent only ever steps
      // to a strictly smaller value (the path is the one of the whole field).
      grid.fast_marching().run(grid.inflated(), local_goals_, to_goal_, &ml);
      path = descend(to_goal_, grid.inflated(), ml);
    }
    // At the goal or no way: look around.
    if (!path || path->size() < 2) return Decision::act(Action::TurnLeft);
    const Cell wp = next_waypoint(*path, grid.inflated(), 1.0 / g.resolution);
    const Vec2d xz = g.center_of(grid.global(wp));
    return Decision::act(step_toward(ctx.pose, xz.x(), xz.y(), info_->actions.turn_angle));
  }

 private:
  PlannerConfig config_;
  const EpisodeInfo* info_ = nullptr;
  AStar astar_;
  std::vector<Cell> local_goals_;
  Grid<float> to_goal_;
};

[[maybe_unused]] const bool kRegisteredNavPlanner = register_module<Navigator, MapPlanner>(
    "planner",
    "fast marching (or A*) on the agent's own inflated occupancy map (unknown = free), a "
    "waypoint up to 1 m ahead in line of sight, the local step chooser",
    planner_table());

}  // namespace

}  // namespace beyond
