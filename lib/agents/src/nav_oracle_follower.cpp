// Navigation "oracle-follower" (BEyond with Oracle): the greedy follower to the point goal on the
// true navmesh, through the navigation part of the privileged handle only (NavigationOracle).
#include <beyond/agents/greedy_follower.hpp>
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace beyond {

const ParamTable<FollowerConfig>& follower_table() {
  static const ParamTable<FollowerConfig> t =
      ParamTable<FollowerConfig>()
          .integer("depth", &FollowerConfig::depth, 1, 5, "actions", "actions searched ahead")
          .number("inflation", &FollowerConfig::inflation, 0, 1, "m",
                  "obstacle inflation of the agent's map, where the goal selector picks goals")
          .choice("non_navigable", &FollowerConfig::non_navigable, {"stop", "nearest-navigable"},
                  "a non-navigable or unreachable goal: stop (the thesis' early STOP) or "
                  "nearest-navigable (ours: the navigable, reachable point nearest to it within "
                  "1 m; none: turn)");
  return t;
}

namespace {

class OracleFollower : public Navigator {
 public:
  explicit OracleFollower(const FollowerConfig& c) : config_(c) {}
  void reset(const EpisodeInfo& info) override { info_ = &info; }
  double inflation() const override { return config_.inflation; }
  bool needs_privileged() const override { return true; }

  std::optional<Decision> navigate(StepContext& ctx, const GoalChoice& choice, GoalState& goals,
                                   RecoveryModule&) override {
    if (!choice.point && !goals.goal) return std::nullopt;
    if (ctx.oracle == nullptr)
      throw UsageError(
          "navigation \"oracle-follower\" needs the privileged handle "
          "(\"privileged\": true)");
    const NavigationOracle& oracle = *ctx.oracle;
    Decision d = follow(ctx, oracle, *goals.goal);
    if (config_.non_navigable == "nearest-navigable" &&
        (d.stop == StopReason::kNonNavigableGoal || d.stop == StopReason::kUnreachableGoal)) {
      const auto near = nearest_navigable(ctx, oracle, *goals.goal);
      if (!near) return Decision::act(Action::TurnLeft);
      goals.goal = *near;
      d = follow(ctx, oracle, *goals.goal);
    }
    // The follower's arrival stands for "within the success distance": the rule replaces the goal.
    if (arrived(d) && goals.temporal && !goals.rule.replaced()) {
      goals.rule.force();
      goals.goal = *goals.rule.goal();
      d = follow(ctx, oracle, *goals.goal);
    }
    // Arrived at an exploration goal (the target not seen yet): not an ObjectNav STOP; head for
    // the latest prediction instead.
    if (arrived(d) && !choice.target && choice.point) {
      goals.goal = ctx.map->occupancy().geometry().center_of(*choice.point);
      d = follow(ctx, oracle, *goals.goal);
      if (d.action == Action::Stop) d = Decision::act(Action::TurnLeft);
    }
    return d;
  }

 private:
  static bool arrived(const Decision& d) {
    return d.action == Action::Stop && d.stop == StopReason::kArrived;
  }

  /// The map point nearest to `goal` (cell centres within 1 m, nearest first) that is navigable
  /// and reachable from the agent on the true navmesh.
  std::optional<Vec2d> nearest_navigable(const StepContext& ctx, const NavigationOracle& oracle,
                                         const Vec2d& goal) const {
    const GridGeometry& g = ctx.map->occupancy().geometry();
    const Cell c = g.cell_of(goal.x(), goal.y());
    const int rad = static_cast<int>(std::ceil(1.0 / g.resolution));
    std::vector<std::pair<int, Cell>> ring;
    for (int dr = -rad; dr <= rad; ++dr)
      for (int dc = -rad; dc <= rad; ++dc)
        if (dr * dr + dc * dc <= rad * rad)
          ring.push_back({dr * dr + dc * dc, Cell{c.row + dr, c.col + dc}});
    std::stable_sort(ring.begin(), ring.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    const AgentState& start = oracle.start();
    const Vec3f me =
        from_start_frame(start, Vec3d(ctx.pose.x, ctx.pose.y, ctx.pose.z)).cast<float>();
    for (const auto& [d2, q] : ring) {
      const Vec2d xz = g.center_of(q);
      const Vec3f w = from_start_frame(start, Vec3d(xz.x(), ctx.pose.y, xz.y())).cast<float>();
      if (oracle.is_navigable(w) && oracle.path_distance(me, w)) return xz;
    }
    return std::nullopt;
  }

  Decision follow(const StepContext& ctx, const NavigationOracle& oracle, const Vec2d& goal) const {
    const MapPose& pose = ctx.pose;
    const AgentState& start = oracle.start();
    AgentState s;
    s.position = from_start_frame(start, Vec3d(pose.x, pose.y, pose.z)).cast<float>();
    s.yaw = wrap_angle(start.yaw + pose.yaw);
    const Vec3f goal_w = from_start_frame(start, Vec3d(goal.x(), pose.y, goal.y())).cast<float>();
    if (!oracle.is_navigable(goal_w)) return Decision::halt(StopReason::kNonNavigableGoal);
    const auto d0 = oracle.path_distance(s.position, goal_w);
    if (!d0) return Decision::halt(StopReason::kUnreachableGoal);
    if (*d0 < info_->success_distance) return Decision::halt(StopReason::kArrived);
    GreedyFollower f;
    f.simulate = [&oracle](const AgentState& st, Action a) { return oracle.simulate(st, a); };
    f.distance = [&oracle, &goal_w](const Vec3f& p) {
      const auto d = oracle.path_distance(p, goal_w);
      return d ? *d : std::numeric_limits<double>::infinity();
    };
    f.turn_angle = info_->actions.turn_angle;
    if (auto a = f.step(s, *d0, config_.depth)) return Decision::act(*a);
    return Decision::halt(StopReason::kArrived);
  }

  FollowerConfig config_;
  const EpisodeInfo* info_ = nullptr;
};

[[maybe_unused]] const bool kRegisteredNavOracleFollower =
    register_module<Navigator, OracleFollower>(
        "oracle-follower",
        "privileged (navigation only): the greedy follower to the point goal on the true navmesh",
        follower_table());

}  // namespace

}  // namespace beyond
