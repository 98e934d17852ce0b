// Goal selector "network" (BEyond's learned goal prediction, goal_net.hpp): every step (or every
// `every` steps) the goal network predicts the goal from the agent's semantic map (and, for the
// heatmap head, its occupancy map), the target class and the heading. See lib/learn/README.md.
#include <beyond/agents/registry.hpp>
#include <beyond/agents/roles.hpp>
#include <beyond/core/error.hpp>
#include <beyond/learn/goal_net.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#ifndef BEYOND_MODELS_DIR
#define BEYOND_MODELS_DIR "models"
#endif

namespace beyond {

fs::path resolve_model_dir(const std::string& name_or_path, const std::string& source,
                           const std::string& field) {
  std::vector<fs::path> tried = {fs::path(name_or_path)};
  if (const char* env = std::getenv("BEYOND_MODELS"); env != nullptr && *env != '\0')
    tried.push_back(fs::path(env) / name_or_path);
  tried.push_back(fs::path(BEYOND_MODELS_DIR) / name_or_path);
  for (const fs::path& p : tried)
    if (fs::is_directory(p)) return p;
  std::string list;
  for (const fs::path& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw InputError(source, field,
                   "no model directory \"" + name_or_path + "\" (tried " + list +
                       "; `make models` makes the shipped ones)");
}

namespace {

struct NetworkConfig {
  std::string model = "goalnet-small";
  int every = 1;
  bool snap = false;
  std::string output = "cell";
  std::optional<double> stop_distance = 0.2;
  int period = 8;
};

const ParamTable<NetworkConfig>& network_table() {
  using C = NetworkConfig;
  static const ParamTable<C> t =
      ParamTable<C>()
          .text("model", &C::model,
                "model directory (a path, or a name under $BEYOND_MODELS or models/)")
          .integer("every", &C::every, 1, 1000, "steps",
                   "predict every this many steps (the held prediction is returned between)")
          .boolean("snap", &C::snap,
                   "ours: move the predicted cell to the nearest free, reachable cell of the "
                   "agent's map (the thesis stops early on a non-navigable goal instead)")
          .choice("output", &C::output, {"cell", "point-goal"},
                  "cell: the loop's temporal rule and a cell navigator (oracle follower); "
                  "point-goal: its own temporal rule and a metric goal (point-planner)")
          .optional_number("stop_distance", &C::stop_distance, 0, 2, "m",
                           "point-goal output: the goal's STOP distance", /*lo_open=*/true)
          .integer("period", &C::period, 1, 500, "steps",
                   "point-goal output: the temporal rule's period");
  return t;
}

class NetworkSelector : public GoalSelector {
 public:
  explicit NetworkSelector(const NetworkConfig& c)
      : config_(c),
        net_(GoalNet::load(resolve_model_dir(c.model, "goal selector network", "model"))),
        rule_(c.period) {}

  void reset(const EpisodeInfo& info) override {
    class_ = net_.class_index(info.target_category);
    info_ = &info;
    last_.reset();
    rule_.reset();
  }

  GoalChoice select(StepContext& ctx) override {
    const SemanticMap* map = ctx.map->semantic();
    const GoalNetConfig& nc = net_.config();
    if (map == nullptr)
      throw UsageError(
          "goal selector \"network\" needs the semantic map (map "
          "\"semantic-occupancy\" with channels \"fixed\")");
    const int want_channels = nc.input == "semantic" ? nc.channels : 32;
    if (map->size() != nc.map_size ||
        std::abs(map->geometry().resolution - nc.map_resolution) > 1e-9 ||
        map->channels() != want_channels)
      throw UsageError(
          "goal selector \"network\": model " + config_.model + " takes a " +
          std::to_string(nc.map_size) + "-cell map at " + std::to_string(nc.map_resolution) +
          " m with " + std::to_string(want_channels) + " channels, the pipeline's map has " +
          std::to_string(map->size()) + " cells at " + std::to_string(map->geometry().resolution) +
          " m with " + std::to_string(map->channels()));
    GoalChoice out;
    out.target = true;
    const int t = ctx.obs->step;
    if (!last_ || t % config_.every == 0) {
      Cell c = uv_cell(net_.predict(*map, ctx.map->occupancy(), class_, ctx.pose.yaw), map->size());
      if (config_.snap) c = snap(ctx, c);
      last_ = c;
    }
    out.point = *last_;
    out.cells = {*last_};
    if (config_.output == "point-goal") {
      const GridGeometry& g = ctx.map->occupancy().geometry();
      const Vec2d goal = rule_.update(t, g.center_of(*last_), Vec2d(ctx.pose.x, ctx.pose.z),
                                      info_->success_distance);
      out.point_goal = Vec3d(goal.x(), ctx.pose.y, goal.y());
      out.stop_distance = config_.stop_distance.value_or(0.0);
    }
    return out;
  }

 private:
  /// The cell nearest to `c` that the agent's map has seen free, that keeps the goal clearance
  /// and that is reachable from the agent on the planning grid (c itself when none is). Unknown
  /// cells never qualify: the planning grid counts them free, the world may not.
  Cell snap(StepContext& ctx, const Cell& c) {
    PlanningGrid& grid = ctx.grid();
    grid.finish_agent_field();
    const Cell l = grid.local(c);
    const auto& clear = grid.clear();
    const auto& field = grid.from_agent();
    long best = std::numeric_limits<long>::max();
    Cell out = c;
    for (int r = 0; r < clear.rows; ++r)
      for (int k = 0; k < clear.cols; ++k) {
        const Cell q{r, k};
        if (clear[q] || !std::isfinite(field[q])) continue;
        if (ctx.map->occupancy().state(grid.global(q)) != CellState::Free) continue;
        const long d =
            static_cast<long>(r - l.row) * (r - l.row) + static_cast<long>(k - l.col) * (k - l.col);
        if (d < best) {
          best = d;
          out = grid.global(q);
        }
      }
    return out;
  }

  NetworkConfig config_;
  GoalNet net_;
  TemporalConsistency rule_;
  const EpisodeInfo* info_ = nullptr;
  int class_ = 0;
  std::optional<Cell> last_;
};

[[maybe_unused]] const bool kRegisteredGoalSelectorNetwork = register_module<GoalSelector,
                                                                             NetworkSelector>(
    "network",
    "BEyond's learned goal prediction: the goal network (lib/learn) on the agent's semantic map",
    network_table());

}  // namespace

}  // namespace beyond
