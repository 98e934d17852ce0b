#pragma once
/// @file `exchangeable`: the thesis' EXchangeable pipeline in discrete form — classical point-goal
/// navigation (objectnav-spec.md §7) on the agent's own occupancy map.
///
/// Per step (act()):
///  1. Pose: Observation::gps_compass (the start frame is the map frame); the goal estimate is
///     Observation::point_goal (same frame). No privileged data is read, ever.
///  2. Collision marking: a MOVE_FORWARD after which the pose moved less than 20% of a step marks
///     the cells in front of the agent as obstacles (OccupancyMap::mark_collision).
///  3. Mapping: the depth frame is projected (DepthProjector) into the OccupancyMap (lib/mapping).
///  4. STOP when the goal estimate is within stop_distance (3-D, metres; default: the episode's
///     success distance minus min(0.05, a quarter of it), so a STOP counts even with the
///     geodesic/euclidean slack of the last few centimetres).
///  5. Local approach (the discrete stand-in for the thesis' DWA local planner): within
///     approach_distance of the goal, a search over every sequence of up to approach_depth
///     actions (forward / left / right, ideal motion, forward moves into a mapped obstacle cell
///     refused) picks the shortest one that ends within stop_distance, else the one ending
///     nearest the goal; its first action is taken when it gets closer. When nothing gets
///     closer and the goal is within the success distance: STOP ("closest").
///  6. Global planner: A* (8-connected) from the agent's cell to the goal cell on the occupancy map
///     cropped to the known region plus planning_margin, obstacles inflated by `inflation`,
///     unknown cells free (unknown_free) — a goal cell inside an inflated obstacle moves to the
///     nearest free cell within 1 m. When no path exists, A* runs again with the cells around
///     the agent freed (hugging a wall), then with half the inflation (a narrow door, or a
///     collision mark in it), before it counts as "no path". The local step chooser (step_toward)
///     turns toward the farthest waypoint in line of sight up to waypoint_distance along the path,
///     forward when aligned.
///  7. Recovery behaviours, the thesis' (ROS move_base's) order: when A* finds no path, or after
///     max_collisions blocked forward steps in a row, or when the goal estimate has not got
///     closer by 0.1 m for patience_steps steps, the next behaviour of
///       clear far obstacles (those beyond clear_far_distance of the agent) -> rotate in place
///       (a full circle, mapping as it turns) -> clear the surroundings (obstacles within
///       clear_near_radius) -> rotate in place -> abort (STOP, stop_reason "abort")
///     runs. After a clearing the agent replans at once (the next behaviour follows when that
///     still fails). The sequence restarts from the beginning once the agent has moved
///     progress_distance away from where the last recovery began.
///
/// Params (preset "params", every key optional; unknown keys or out-of-range values throw
/// InputError(source, "params.<key>", ...) before any episode):
///   map_size [64, 4096] cells (512), map_resolution [0.02, 0.5] m (0.1), agent_radius
///   [0.05, 1] m (0.18), agent_height [0.2, 3] m (0.88), inflation [0, 1] m (0.18),
///   unknown_free bool (true), waypoint_distance [0.1, 10] m (1.0), stop_distance (0, 2] m
///   (derived, see 4), approach_distance [0, 5] m (1.0), approach_depth [1, 7] (5),
///   max_collisions [1, 100] (3), patience_steps [10, 10000] (60), clear_far_distance
///   [0.5, 50] m (3.0), clear_near_radius [0.1, 10] m (1.0), progress_distance [0.1, 20] m (1.0),
///   planning_margin [2, 1000] cells (20).
#include <beyond/agents/agent.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/planners.hpp>
#include <beyond/mapping/projection.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

struct ExchangeableConfig {
  int map_size = 512;
  double map_resolution = 0.1;
  double agent_radius = 0.18;
  double agent_height = 0.88;
  double inflation = 0.18;
  bool unknown_free = true;
  double waypoint_distance = 1.0;
  std::optional<double> stop_distance;  ///< unset: derived from the episode's success distance
  double approach_distance = 1.0;
  int approach_depth = 5;
  int max_collisions = 3;
  int patience_steps = 60;
  double clear_far_distance = 3.0;
  double clear_near_radius = 1.0;
  double progress_distance = 1.0;
  int planning_margin = 20;
};

/// Parses and validates preset.params (see the file comment).
ExchangeableConfig exchangeable_config_from_preset(const PipelinePreset& preset);
json to_json(const ExchangeableConfig& c);

/// The recovery sequence: each next() returns the following behaviour, Abort for ever after the
/// last; reset() starts over.
class RecoveryBehaviours {
 public:
  enum class Kind { ClearFar, Rotate, ClearSurroundings, Abort };
  /// ClearFar, Rotate, ClearSurroundings, Rotate, Abort.
  static const std::vector<Kind>& sequence();
  static const char* name(Kind k);  ///< "clear-far", "rotate", "clear-surroundings", "abort"
  Kind next();
  void reset() { level_ = 0; }
  /// Behaviours run since the last reset().
  int level() const { return level_; }

 private:
  int level_ = 0;
};

class ExchangeableAgent : public Agent {
 public:
  explicit ExchangeableAgent(ExchangeableConfig config = {});
  void reset(const EpisodeInfo& info, uint64_t seed) override;
  /// @throws UsageError when the observation has no point_goal (PointNav only).
  Action act(const Observation& obs) override;

  const ExchangeableConfig& config() const { return config_; }
  const OccupancyMap& occupancy_map() const { return occupancy_; }
  /// The recovery behaviours run in this episode, in order (RecoveryBehaviours::name).
  const std::vector<std::string>& recoveries() const { return recovery_log_; }
  /// Why the last STOP was chosen ("" before any): "arrived", "closest", "abort".
  const std::string& stop_reason() const { return stop_reason_; }
  /// The stop distance in use this episode (m).
  double stop_distance() const { return stop_distance_; }
  /// Test hook: sets one cell of the agent's own map (e.g. to wall the agent in).
  void set_map_cell(const Cell& c, CellState s) { occupancy_.set(c, s); }

 private:
  Action plan_step(const Vec2d& goal, bool* no_path);
  std::optional<Action> approach(const Vec3d& goal, double distance);
  Action recover(const Vec2d& goal);
  Action stop(const char* reason);

  ExchangeableConfig config_;
  EpisodeInfo info_;
  OccupancyMap occupancy_;
  std::unique_ptr<DepthProjector> projector_;
  PointCloud cloud_;
  MapPose pose_, last_pose_;
  Action last_action_ = Action::Stop;
  bool has_last_ = false;
  int consecutive_collisions_ = 0;
  int rotate_left_ = 0;
  RecoveryBehaviours recovery_;
  Vec2d recovery_anchor_ = Vec2d::Zero();
  double best_distance_ = 0.0;
  int best_step_ = 0;
  int step_ = 0;
  double stop_distance_ = 0.15;
  std::vector<std::string> recovery_log_;
  std::string stop_reason_;
  int crop_row_ = 0, crop_col_ = 0;
  Grid<uint8_t> blocked_, inflated_;
  AStar astar_;
  Inflater inflater_;  ///< inflation buffers reused step after step
};

/// An ExchangeableAgent for `preset` (agent "exchangeable"); InputError for bad params.
std::unique_ptr<ExchangeableAgent> make_exchangeable_agent(const PipelinePreset& preset);

}  // namespace beyond
