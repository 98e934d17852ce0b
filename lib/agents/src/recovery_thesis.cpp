// Recovery "thesis" (ROS move_base's order, as the thesis' EXchangeable used it) and "none".
//
// "thesis": when navigation finds no path, or after max_collisions blocked forward steps in a
// row, or when the goal has not got closer by 0.1 m for patience_steps steps, the next behaviour
// of
//   clear far obstacles (those beyond clear_far_distance of the agent) -> rotate in place (a
//   full circle, mapping as it turns) -> clear the surroundings (obstacles within
//   clear_near_radius) -> rotate in place -> abort (STOP, "abort")
// runs. After a clearing the agent replans at once (the next behaviour follows when that still
// fails). The sequence restarts from the beginning once the agent has moved progress_distance
// away from where the last recovery began.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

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

struct ThesisRecoveryConfig {
  int max_collisions = 3;
  int patience_steps = 60;
  double clear_far_distance = 3.0;
  double clear_near_radius = 1.0;
  double progress_distance = 1.0;
};
const ParamTable<ThesisRecoveryConfig>& thesis_recovery_table() {
  using C = ThesisRecoveryConfig;
  static const ParamTable<C> t =
      ParamTable<C>()
          .integer("max_collisions", &C::max_collisions, 1, 100, "steps",
                   "blocked forward steps in a row before a recovery")
          .integer("patience_steps", &C::patience_steps, 10, 10000, "steps",
                   "steps without 0.1 m of progress toward the goal before a recovery")
          .number("clear_far_distance", &C::clear_far_distance, 0.5, 50, "m",
                  "clear-far forgets the obstacles beyond this distance")
          .number("clear_near_radius", &C::clear_near_radius, 0.1, 10, "m",
                  "clear-surroundings forgets the obstacles within this radius")
          .number("progress_distance", &C::progress_distance, 0.1, 20, "m",
                  "moving this far from the last recovery restarts the sequence");
  return t;
}

class ThesisRecovery : public RecoveryModule {
 public:
  explicit ThesisRecovery(const ThesisRecoveryConfig& c) : config_(c) {}
  void reset(const EpisodeInfo& info) override {
    info_ = &info;
    behaviours_.reset();
    log_.clear();
    anchor_ = Vec2d::Zero();
    best_distance_ = std::numeric_limits<double>::infinity();
    best_step_ = 0;
    rotate_left_ = 0;
    collisions_ = 0;
  }
  std::optional<Decision> before_planning(
      StepContext& ctx, double goal_distance,
      const std::function<std::optional<Action>()>& replan) override {
    if (ctx.forward == ForwardOutcome::kBlocked) ++collisions_;
    if (ctx.forward == ForwardOutcome::kMoved) collisions_ = 0;
    const int step = ctx.obs->step;
    if (behaviours_.level() > 0 &&
        std::hypot(ctx.pose.x - anchor_.x(), ctx.pose.z - anchor_.y()) >= config_.progress_distance)
      behaviours_.reset();
    if (goal_distance < best_distance_ - 0.1) {
      best_distance_ = goal_distance;
      best_step_ = step;
    }
    if (rotate_left_ > 0) {
      --rotate_left_;
      return Decision::act(Action::TurnLeft);
    }
    if (collisions_ >= config_.max_collisions || step - best_step_ > config_.patience_steps) {
      collisions_ = 0;
      best_step_ = step;
      return recover(ctx, replan);
    }
    return std::nullopt;
  }
  std::optional<Decision> no_path(StepContext& ctx,
                                  const std::function<std::optional<Action>()>& replan) override {
    return recover(ctx, replan);
  }
  const std::vector<std::string>& log() const override { return log_; }

 private:
  Decision recover(StepContext& ctx, const std::function<std::optional<Action>()>& replan) {
    using Kind = RecoveryBehaviours::Kind;
    for (;;) {
      const Kind k = behaviours_.next();
      log_.push_back(RecoveryBehaviours::name(k));
      anchor_ = Vec2d(ctx.pose.x, ctx.pose.z);
      collisions_ = 0;
      switch (k) {
        case Kind::ClearFar:
        case Kind::ClearSurroundings: {
          const bool far = k == Kind::ClearFar;
          ctx.map->occupancy().clear_obstacles(
              ctx.pose.x, ctx.pose.z, far ? config_.clear_far_distance : config_.clear_near_radius,
              /*inside=*/!far);
          if (const auto a = replan()) return Decision::act(*a);
          break;  // still no way: the next behaviour
        }
        case Kind::Rotate: {
          const int turns =
              std::max(1, static_cast<int>(std::lround(360.0 / info_->actions.turn_angle)));
          rotate_left_ = turns - 1;
          return Decision::act(Action::TurnLeft);
        }
        case Kind::Abort:
          return Decision::halt(StopReason::kAbort);
      }
    }
  }

  ThesisRecoveryConfig config_;
  const EpisodeInfo* info_ = nullptr;
  RecoveryBehaviours behaviours_;
  std::vector<std::string> log_;
  Vec2d anchor_ = Vec2d::Zero();
  double best_distance_ = 0.0;
  int best_step_ = 0;
  int rotate_left_ = 0;
  int collisions_ = 0;
};

class NoRecovery : public RecoveryModule {
 public:
  explicit NoRecovery(const NoParams&) {}
  void reset(const EpisodeInfo&) override {}
  std::optional<Decision> before_planning(StepContext&, double,
                                          const std::function<std::optional<Action>()>&) override {
    return std::nullopt;
  }
  std::optional<Decision> no_path(StepContext&,
                                  const std::function<std::optional<Action>()>&) override {
    return std::nullopt;
  }
  const std::vector<std::string>& log() const override { return log_; }

 private:
  std::vector<std::string> log_;
};

[[maybe_unused]] const bool kThesis = register_module<RecoveryModule, ThesisRecovery>(
    "thesis", "clear far -> rotate -> clear surroundings -> rotate -> abort (move_base's order)",
    thesis_recovery_table());
[[maybe_unused]] const bool kNone =
    register_module<RecoveryModule, NoRecovery>("none", "no recovery behaviours", no_params());

}  // namespace

}  // namespace beyond
