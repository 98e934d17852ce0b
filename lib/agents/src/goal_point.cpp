// Goal selector "point-goal": the PointNav goal of the observation (Habitat's
// PointGoal-with-GPS-Compass), with the STOP rule of a point goal.
#include <beyond/agents/registry.hpp>
#include <beyond/agents/roles.hpp>
#include <beyond/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

namespace {

struct PointGoalConfig {
  std::optional<double> stop_distance;
};
const ParamTable<PointGoalConfig>& point_goal_table() {
  static const ParamTable<PointGoalConfig> t = ParamTable<PointGoalConfig>().optional_number(
      "stop_distance", &PointGoalConfig::stop_distance, 0, 2, "m",
      "STOP within this 3-D distance of the goal (null: the success distance minus min(0.05, a "
      "quarter of it), so a STOP counts despite the last centimetres' slack)",
      /*lo_open=*/true);
  return t;
}

class PointGoalSelector : public GoalSelector {
 public:
  explicit PointGoalSelector(const PointGoalConfig& c) : config_(c) {}
  void reset(const EpisodeInfo& info) override {
    const double sd = info.success_distance;
    stop_distance_ =
        config_.stop_distance ? *config_.stop_distance : sd - std::min(0.05, 0.25 * sd);
  }
  void check(const Observation& obs) const override {
    if (!obs.point_goal)
      throw UsageError("point-goal: the observation has no point goal (it runs PointNav episodes)");
  }
  GoalChoice select(StepContext& ctx) override {
    GoalChoice out;
    const Vec3d& goal = *ctx.obs->point_goal;
    const MapPose& p = ctx.pose;
    const double d =
        std::sqrt((goal.x() - p.x) * (goal.x() - p.x) + (goal.y() - p.y) * (goal.y() - p.y) +
                  (goal.z() - p.z) * (goal.z() - p.z));
    if (d < stop_distance_) {
      out.stop = StopReason::kArrived;
      return out;
    }
    out.target = true;
    out.point_goal = goal;
    out.stop_distance = stop_distance_;
    out.point = ctx.map->occupancy().geometry().cell_of(goal.x(), goal.z());
    out.cells = {*out.point};
    return out;
  }

 private:
  PointGoalConfig config_;
  double stop_distance_ = 0.15;
};

[[maybe_unused]] const bool kRegisteredGoalPoint = register_module<GoalSelector, PointGoalSelector>(
    "point-goal", "the observation's PointNav goal (GPS+Compass frame)", point_goal_table());

}  // namespace

}  // namespace beyond
