// Goal selector "potential" (potential_net.hpp, PRESETS.md): as "nearest-target" (its STOP rule,
// the approach to a seen target), but it explores the frontier cell with the least estimated
// path length through it to the target, distance_weight * d_agent + cutoff * (1 - potential),
// the potentials predicted by the potential head from the agent's map.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {

struct PotentialSelectorConfig : NearestTargetConfig {
  PotentialSelectorConfig() : NearestTargetConfig(NearestTargetConfig{}) {}
  std::string model = "potential";
  int every = 8;
  double distance_weight = 1.0;
  bool ablate = false;
};

const ParamTable<PotentialSelectorConfig>& potential_selector_table() {
  using C = PotentialSelectorConfig;
  static ParamTable<C> t = [] {
    ParamTable<C> r;
    r.text("model", &C::model,
           "model directory (a path, or a name under $BEYOND_MODELS or models/)")
        .integer("every", &C::every, 1, 1000, "steps",
                 "predict the potentials every this many steps; the frontier goal is kept "
                 "between predictions while it stays a valid frontier cell")
        .number("distance_weight", &C::distance_weight, 0, 10, "",
                "weight of the agent's distance to the frontier cell in the estimated path "
                "length (1: the length itself; 0: PONI's highest potential alone)")
        .boolean("ablate", &C::ablate,
                 "ablation: a constant potential instead of the model's (the model is not run): "
                 "the same selector exploring the nearest frontier");
    add_target_rows(r);
    return r;
  }();
  return t;
}

bool cell_before(const Cell& a, const Cell& b) {
  return a.row != b.row ? a.row < b.row : a.col < b.col;
}

class PotentialSelector : public NearestTargetSelector {
 public:
  explicit PotentialSelector(const PotentialSelectorConfig& c)
      : NearestTargetSelector(c),
        pc_(c),
        net_(PotentialNet::load(resolve_model_dir(c.model, "goal selector potential", "model"))) {}

  void reset(const EpisodeInfo& info) override {
    NearestTargetSelector::reset(info);
    class_ = net_.class_index(info.target_category);
    predicted_at_.reset();
    potential_.clear();
  }

 protected:
  void frontier(StepContext& ctx, GoalChoice& out) override {
    PlanningGrid& grid = ctx.grid();
    OccupancyMap& occ = ctx.map->occupancy();
    const GridGeometry& g = occ.geometry();
    const Cell me = g.cell_of(ctx.pose.x, ctx.pose.z);
    const int t = ctx.obs->step;
    const auto clusters = occ.frontier_clusters(config_.min_frontier_size);
    auto eligible_cell = [&](const Cell& c) { return eligible_frontier_cell(grid, g, me, c); };
    const bool predict_now = !predicted_at_ || t - *predicted_at_ >= pc_.every;
    if (predict_now) predict(ctx);
    // Between predictions, the kept goal while it is an eligible frontier cell on a valid path.
    const auto kept = config_.keep_plan && !predict_now ? grid.kept_goal() : std::nullopt;
    if (kept && eligible_cell(*kept)) {
      for (const auto& cl : clusters)
        if (std::binary_search(cl.cells.begin(), cl.cells.end(), *kept, cell_before)) {
          append_eligible(grid, g, me, cl.cells, out.cells);
          out.point = kept;
          return;
        }
    }
    grid.finish_agent_field();
    const PotentialNetConfig& nc = net_.config();
    const int f = nc.map_size / nc.output_size();
    double best = std::numeric_limits<double>::infinity();
    const std::vector<Cell>* best_cluster = nullptr;
    for (const auto& cl : clusters)
      for (const Cell& c : cl.cells) {
        if (!eligible_cell(c)) continue;
        const float d = grid.from_agent()[grid.local(c)];
        if (!std::isfinite(d) || d >= kUnreachable) continue;
        const double p =
            potential_.empty()
                ? 0.0
                : potential_[static_cast<size_t>((c.row / f) * nc.output_size() + c.col / f)];
        const double cost = pc_.distance_weight * d * g.resolution + nc.cutoff * (1.0 - p);
        if (cost < best) {
          best = cost;
          out.point = c;
          best_cluster = &cl.cells;
        }
      }
    if (!out.point) return;
    append_eligible(grid, g, me, *best_cluster, out.cells);
    if (config_.keep_plan) grid.path_from_agent(grid.local(*out.point));
  }

 private:
  void predict(StepContext& ctx) {
    predicted_at_ = ctx.obs->step;
    // A class the model does not know, or the ablation: no potentials, the nearest frontier.
    if (class_ < 0 || pc_.ablate) return;
    const SemanticMap* sem = ctx.map->semantic();
    if (sem == nullptr)
      throw UsageError(
          "goal selector \"potential\" needs the semantic map (map \"semantic-occupancy\" "
          "with channels \"fixed\")");
    const PotentialNetConfig& nc = net_.config();
    if (sem->size() != nc.map_size ||
        std::abs(sem->geometry().resolution - nc.map_resolution) > 1e-9)
      throw UsageError("goal selector \"potential\": model " + pc_.model + " takes a " +
                       std::to_string(nc.map_size) + "-cell map at " +
                       std::to_string(nc.map_resolution) + " m, the pipeline's map has " +
                       std::to_string(sem->size()) + " cells at " +
                       std::to_string(sem->geometry().resolution) + " m");
    potential_input(*sem, ctx.map->occupancy(), nc, input_);
    net_.predict(input_, all_);
    const size_t plane = static_cast<size_t>(nc.output_size()) * nc.output_size();
    potential_.assign(all_.begin() + static_cast<long>(plane * static_cast<size_t>(class_)),
                      all_.begin() + static_cast<long>(plane * static_cast<size_t>(class_ + 1)));
  }

  PotentialSelectorConfig pc_;
  PotentialNet net_;
  int class_ = -1;
  std::optional<int> predicted_at_;
  MapInput input_;
  std::vector<float> all_, potential_;
};

[[maybe_unused]] const bool kRegisteredGoalSelectorPotential =
    register_module<GoalSelector, PotentialSelector>(
        "potential",
        "PONI-style learned exploration (lib/learn): the seen target's approach cell as "
        "nearest-target, else the frontier cell of least estimated path length through it, "
        "d_agent + cutoff * (1 - potential), from the potential head on the agent's map",
        potential_selector_table());

}  // namespace

}  // namespace beyond
