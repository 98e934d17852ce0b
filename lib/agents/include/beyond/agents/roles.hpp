#pragma once
/// @file The role interfaces of a modular pipeline. A modular agent (modular_agent.hpp) is the
/// loop that calls one module of each role per step:
///
///   perception (semantic) ─┐
///   depth ─────────────────┼─▶ frame ─▶ map ◀─ localisation (pose)
///                          │             │
///                          │     goal selection ─▶ GoalChoice (+ the STOP rule)
///                          │             │
///                          │     navigation ─▶ action   (recovery: when it is stuck)
///
/// Every module is registered by name with its parameter table (registry.hpp) and chosen by a
/// preset (lib/agents/presets/*.json, lib/agents/PRESETS.md). A module declares the sensors it
/// needs and whether it needs the privileged handle; the agent's needs are their union.
#include <beyond/agents/agent.hpp>
#include <beyond/agents/planning_grid.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// Why a modular agent called STOP (stable string forms: to_string / stop_reason_from_string).
enum class StopReason {
  kNone,              ///< "" (no STOP yet)
  kArrived,           ///< "arrived": at the (point) goal
  kClosest,           ///< "closest": no move gets closer and the goal is within success distance
  kAbort,             ///< "abort": the last recovery behaviour
  kNonNavigableGoal,  ///< "non-navigable-goal": the predicted goal is off the navmesh
  kUnreachableGoal,   ///< "unreachable-goal": no navmesh path to the predicted goal
  kTargetReached,     ///< "target-reached": the goal selector's STOP rule
  kNothingToExplore,  ///< "nothing-to-explore": a full turn without any goal
};
const char* to_string(StopReason r);
/// The reason of a string form; nullopt for an unknown one.
std::optional<StopReason> stop_reason_from_string(const std::string& s);

/// Seconds spent per module since the last reset of the accounting (steady_clock).
struct ModuleTimes {
  double perception = 0.0;    ///< perception + depth modules
  double localisation = 0.0;  ///< pose estimate
  double mapping = 0.0;       ///< projection + map updates
  double planning = 0.0;      ///< goal selection + navigation (distance fields, paths, follower)
  long steps = 0;             ///< act() calls
  double total() const { return perception + localisation + mapping + planning; }
};

/// Adds the time of its scope to one ModuleTimes field.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};

/// An agent that accounts its time per module (the modular pipelines); benchmarks dynamic_cast
/// to it.
class TimedAgent {
 public:
  virtual ~TimedAgent();
  virtual const ModuleTimes& module_times() const = 0;
  virtual void clear_module_times() = 0;
};

/// How the last MOVE_FORWARD went, by the agent's own pose estimate.
enum class ForwardOutcome {
  kNotForward,  ///< the last action was not MOVE_FORWARD (or this is the first step)
  kMoved,       ///< it moved at least 20% of a step
  kBlocked,     ///< it did not: a collision (the map marks the cells in front)
};

/// The agent's maps (role "map"): occupancy from depth, optionally the semantic map, the target
/// cells, and the per-step planning grid (planning_grid.hpp) that goal selection and navigation
/// share.
class MapModule {
 public:
  static constexpr const char* kRole = "map";
  virtual ~MapModule();
  /// Starts an episode: clears the maps, maps the labels to channels (target labels first when
  /// there are more labels than channels).
  virtual void reset(const EpisodeInfo& info) = 0;
  /// False for "none": the agent then only turns.
  virtual bool enabled() const { return true; }
  /// Integrates one frame at `pose`; detects a forward step that did not move (marking it).
  virtual ForwardOutcome update(const Frame* frame, const MapPose& pose, Action last) = 0;
  virtual SensorMask sensors() const = 0;
  virtual OccupancyMap& occupancy() = 0;
  /// nullptr when the map keeps no semantics.
  virtual const SemanticMap* semantic() const = 0;
  /// Cells of the target's channels with evidence >= 0.5 (empty without semantics).
  virtual const std::vector<Cell>& target_cells() const = 0;
};

/// The navigation part of the privileged handle: all that an oracle-follower navigation (BEyond
/// with Oracle) may use — never the distance to the object goal nor the oracle's best action.
class NavigationOracle {
 public:
  virtual ~NavigationOracle();
  virtual std::optional<double> path_distance(const Vec3f& from, const Vec3f& to) const = 0;
  virtual AgentState simulate(const AgentState& s, Action action) const = 0;
  virtual bool is_navigable(const Vec3f& p) const = 0;
  virtual const AgentState& start() const = 0;
};

/// Forwards those four functions to a PrivilegedHandle (and nothing else).
class HandleNavigationOracle : public NavigationOracle {
 public:
  explicit HandleNavigationOracle(const PrivilegedHandle& h) : h_(&h) {}
  std::optional<double> path_distance(const Vec3f& from, const Vec3f& to) const override {
    return h_->path_distance(from, to);
  }
  AgentState simulate(const AgentState& s, Action action) const override {
    return h_->simulate(s, action);
  }
  bool is_navigable(const Vec3f& p) const override { return h_->is_navigable(p); }
  const AgentState& start() const override { return h_->start(); }

 private:
  const PrivilegedHandle* h_;
};

/// The state the modules of one step share (the loop fills it).
struct StepContext {
  const Observation* obs = nullptr;
  const EpisodeInfo* info = nullptr;
  MapPose pose;  ///< this step's pose estimate (map frame = the episode's start frame)
  ForwardOutcome forward = ForwardOutcome::kNotForward;
  MapModule* map = nullptr;
  /// The navigation oracle, when the preset grants the privileged handle (else nullptr).
  const NavigationOracle* oracle = nullptr;
  /// The planning grid of this step around the agent (PlanningGrid::prepare_around_agent with
  /// the navigation's inflation and the goal selector's clearance), prepared on first use.
  PlanningGrid& grid();

  // Set by the loop.
  PlanningGrid* grid_ = nullptr;
  bool grid_ready_ = false;
  double inflation_ = 0.18;
  double clearance_ = 0.0;
};

/// What the goal selection chose this step.
struct GoalChoice {
  std::optional<StopReason> stop;  ///< its STOP rule fired
  bool target = false;             ///< the goal is at the target (not an exploration goal)
  /// The goal set the point was chosen from (map cells: the approach cells, reachable or not; a
  /// frontier cluster's eligible cells); the point is its cell nearest on the agent's field.
  std::vector<Cell> cells;
  std::optional<Cell> point;        ///< the single predicted cell (none: nothing to aim at)
  std::optional<Vec3d> point_goal;  ///< a metric point goal (PointNav), map frame
  double stop_distance = 0.0;       ///< the point goal's STOP distance (m), when point_goal
};

/// The thesis' temporal-consistency rule on map-frame point goals (x, z).
class TemporalConsistency {
 public:
  explicit TemporalConsistency(int period = 8) : period_(period) {}
  void reset();
  /// Records prediction `p` of step t; when t mod period == 0, or when `agent` is within
  /// `success_distance` of the current goal, the goal becomes the mean of all predictions so far.
  /// The first call always sets the goal. Returns the goal.
  Vec2d update(int t, const Vec2d& p, const Vec2d& agent, double success_distance);
  const std::optional<Vec2d>& goal() const { return goal_; }
  /// Replaces the goal by the mean of the predictions now (none yet: no goal).
  void force();
  size_t predictions() const { return count_; }
  /// True when the last update() replaced the goal.
  bool replaced() const { return replaced_; }

 private:
  int period_;
  Vec2d sum_ = Vec2d::Zero();
  size_t count_ = 0;
  std::optional<Vec2d> goal_;
  bool replaced_ = false;
};

/// The current point goal (map x, z) across steps: the latest prediction, or the temporal rule's
/// mean when it is on.
struct GoalState {
  std::optional<Vec2d> goal;
  bool temporal = false;
  TemporalConsistency rule;
  void reset() {
    goal.reset();
    rule.reset();
  }
};

/// The decision of a navigation or recovery module.
struct Decision {
  Action action = Action::TurnLeft;
  StopReason stop = StopReason::kNone;  ///< why, when action is Stop
  static Decision act(Action a) { return {a, StopReason::kNone}; }
  static Decision halt(StopReason r) { return {Action::Stop, r}; }
};

/// Role "perception": the semantic image the pipeline believes it sees.
class SemanticPerception {
 public:
  static constexpr const char* kRole = "perception";
  virtual ~SemanticPerception();
  /// num_labels: labels are [0, num_labels).
  virtual void reset(uint64_t seed, int num_labels) = 0;
  /// False when apply() never changes a frame (ground truth: no copy is made).
  virtual bool modifies() const = 0;
  virtual void apply(Frame& frame) = 0;
  virtual SensorMask sensors() const = 0;
};

/// Role "depth": the depth image the pipeline believes it measures.
class DepthPerception {
 public:
  static constexpr const char* kRole = "depth";
  virtual ~DepthPerception();
  virtual void reset(uint64_t seed, const SensorSpec& sensor) = 0;
  virtual bool modifies() const = 0;
  virtual void apply(Frame& frame) = 0;
};

/// Role "localisation": the pose the pipeline uses, from the evaluator's GPS+Compass.
class Localiser {
 public:
  static constexpr const char* kRole = "localisation";
  virtual ~Localiser();
  virtual void reset(uint64_t seed) = 0;
  virtual EpisodicPose update(const EpisodicPose& truth) = 0;
};

/// Role "goal_selector": where to go (and its STOP rule).
class GoalSelector {
 public:
  static constexpr const char* kRole = "goal_selector";
  virtual ~GoalSelector();
  virtual void reset(const EpisodeInfo& info) = 0;
  /// Throws UsageError when the observation lacks what it reads (e.g. a point goal).
  virtual void check(const Observation& obs) const { (void)obs; }
  /// Clearance its predicted cells keep from obstacles (m; the planning grid's clear()).
  virtual double clearance() const { return 0.0; }
  virtual GoalChoice select(StepContext& ctx) = 0;
};

/// Role "recovery": what to do when navigation is stuck.
class RecoveryModule {
 public:
  static constexpr const char* kRole = "recovery";
  virtual ~RecoveryModule();
  virtual void reset(const EpisodeInfo& info) = 0;
  /// Called every planning step before navigation plans, with the distance to the goal: a
  /// decision when a behaviour is running or the agent counts as stuck. `replan` plans one step
  /// (nullopt: no path), used after clearing obstacles.
  virtual std::optional<Decision> before_planning(
      StepContext& ctx, double goal_distance,
      const std::function<std::optional<Action>()>& replan) = 0;
  /// Navigation found no path: the next behaviour (nullopt: none, navigation decides).
  virtual std::optional<Decision> no_path(StepContext& ctx,
                                          const std::function<std::optional<Action>()>& replan) = 0;
  /// The behaviours run in this episode, in order.
  virtual const std::vector<std::string>& log() const = 0;
};

/// Role "navigation": the next action toward the goal choice.
class Navigator {
 public:
  static constexpr const char* kRole = "navigation";
  virtual ~Navigator();
  virtual void reset(const EpisodeInfo& info) = 0;
  /// Inflation of the planning grid (m).
  virtual double inflation() const = 0;
  virtual bool needs_privileged() const { return false; }
  /// The decision, or nullopt when there is nothing to navigate to (the agent then looks
  /// around). `goals` holds the current point goal (and the temporal rule); `recovery` is the
  /// pipeline's recovery module.
  virtual std::optional<Decision> navigate(StepContext& ctx, const GoalChoice& choice,
                                           GoalState& goals, RecoveryModule& recovery) = 0;
};

}  // namespace beyond
