#pragma once
/// @file The modular ObjectNav pipelines, composed from exchangeable modules chosen by a preset:
/// `beyond-oracle` (the thesis' BEyond with Oracle, with a classical goal selector until the
/// learned goal network lands) and `frontier` (our own: frontier exploration, then the planner on
/// the agent's own map). lib/agents/PRESETS.md documents the same keys with examples.
///
/// Preset ({"agent": "beyond-oracle" | "frontier", "privileged": bool, "params": {...}}): the
/// agent name picks the defaults below, "params" overrides any of them. A module key takes either
/// its type name ("gt") or an object {"type": "...", <parameters>}.
///
///   key                  types / values                          beyond-oracle   frontier
///   perception           "gt" | "noisy" {miss_rate,               "gt"            "gt"
///                        false_positive_rate, confusion_rate}
///   depth                "gt" | "kinect" {sigma_coeff, dropout}  "gt"            "gt"
///   localisation         "gt" | "odometry" {sigma_per_m,          "gt"            "gt"
///                        sigma_per_rad}
///   map                  "none" | {"size", "resolution",          512 x 0.1 m,    same
///                        "band_below", "band_above"}             band -0.75/+0.5
///   goal_selector        "nearest-target" {frontier: "nearest"|   nearest-target  nearest-target
///                        "largest", min_frontier_size,
///                        approach_distance, goal_clearance}     (clearance 0.35) (clearance 0)
///   temporal_consistency false | true | {"period"}               {"period": 8}   false
///   navigation           "oracle-follower" {depth} | "planner"   oracle-follower planner
///                        {planner: "fmm"|"astar", inflation}
///   stop_distance        metres, (0, 2]                          -               0.7
///   look_around          bool: turn a full circle first          false           true
///   (ranges and defaults of every field: lib/agents/PRESETS.md)
///
/// Modules and what they need (checked before any episode, InputError naming the field):
///  - goal_selector "nearest-target" needs the map (it reads the target channels of the semantic
///    map and the frontiers of the occupancy map); "network" is reserved for the learned goal
///    network and not available yet;
///  - navigation "planner" needs the map; "oracle-follower" needs "privileged": true (UsageError,
///    as for every agent that needs the handle) and a point goal, i.e. it is used with
///    "nearest-target" (which produces one);
///  - temporal_consistency applies to point goals only (any navigation).
///
/// The goal selector "nearest-target": every step, the target cells are the cells of the
/// semantic channels whose labels are the episode's target (EpisodeInfo::target_labels, else
/// label names equal to target_category) with evidence >= 0.5. When there are some, the
/// prediction is the *approach point*: the free map cell within approach_distance of a target
/// cell that is nearest to the agent by fast marching on the inflated occupancy map (unknown =
/// free); the target cells themselves sit on the object and are never navigable, the network it
/// stands in for predicts a view point (the end of the oracle's path), which this imitates. When
/// there are none (or none is reachable), the prediction is a frontier cluster (the nearest by
/// fast-marching distance, or the largest) and its cell nearest to the agent, at least 0.8 m away
/// (frontier cells nearer are the edge of its own unseen footprint, not a place to explore).
/// With no prediction at all the agent turns left to look around (recording no prediction), and
/// STOPs ("nothing-to-explore") after a full turn without one.
/// Predicted cells keep goal_clearance from the map's obstacles: beyond-oracle's follower treats
/// a non-navigable goal as the end, and a free map cell next to a wall is often off the navmesh
/// (which keeps the agent radius, 0.18 m, plus Recast's 0.05 m cells from walls).
///
/// Temporal consistency (the thesis): every step's prediction is kept; the point goal is
/// replaced by the mean of all the episode's predictions so far when t mod period == 0 or when
/// the agent is within the success distance of the current goal (map distance).
///
/// Navigation "oracle-follower" (BEyond with Oracle): the greedy follower to the point goal on
/// the true navmesh through the privileged handle — and only its navigation part: path_distance,
/// simulate, is_navigable and start (NavigationOracle below; never distance_to_goal nor
/// best_next_action, which would be the goal oracle). The map goal goes to the world with
/// start(); the follower tries every action sequence of `depth` actions and takes the first action
/// of the one whose forward moves reach the smallest path distance to the goal. A goal that is
/// not navigable is an early STOP (as in the thesis). Arrival (within the success distance, or no
/// sequence gets closer: at most a step's length away) first applies the temporal rule's
/// replacement when this step did not (the follower's arrival stands for "within the success
/// distance"); arriving at the replaced goal is the STOP. While the target has not been seen,
/// arriving at an exploration goal is not a STOP: the goal becomes the latest prediction.
///
/// Navigation "planner" (frontier): the goal set (the approach cells when the target is known,
/// else the chosen frontier cluster) by fast marching (or A* to the single goal cell) on the
/// agent's inflated occupancy map (unknown = free), a waypoint up to 1 m along the path in line
/// of sight, and the local step chooser (turn toward it, forward when aligned). A forward step
/// that does not move the agent (by its own pose estimate) marks a collision in front of it.
/// STOP when the map distance from the agent to the nearest target cell is <= stop_distance.
/// Why 0.7 m: success needs a STOP within 0.1 m of a view point, and view points are the
/// navigable grid points (0.1 m grid) within 1.0 m (horizontal) of the object's box that see
/// it; a target cell lies on the object's surface, so the box is at most as far as the nearest
/// target cell. The 0.3 m margin covers the cell quantisation (<= 0.07 m), a projected point
/// landing one cell (0.1 m) outside the box, and the 0.1 m to the nearest view point grid point;
/// stopping nearer costs path length (SPL) and risks the inflated obstacles around the object.
///
/// The agent never reads obs.privileged unless its navigation is "oracle-follower".
#include <beyond/agents/agent.hpp>
#include <beyond/agents/modules.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/planners.hpp>
#include <beyond/mapping/projection.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// The parsed and validated preset params of a modular pipeline (see the file comment).
struct ModularConfig {
  std::string pipeline;  ///< "beyond-oracle" or "frontier"
  std::string perception = "gt";
  SemanticNoise semantic_noise;
  std::string depth = "gt";
  DepthNoise depth_noise;
  std::string localisation = "gt";
  OdometryNoise odometry;
  bool map = true;
  int map_size = 512;
  double map_resolution = 0.1;
  double band_below = 0.25;  ///< semantic points kept down to camera height - band_below (m)
  double band_above = 0.25;  ///< and up to camera height + band_above (m)
  std::string goal_selector = "nearest-target";
  std::string frontier = "nearest";  ///< "nearest" or "largest" cluster
  int min_frontier_size = 3;         ///< cells
  double approach_distance = 0.6;    ///< approach point within this of a target cell (m)
  /// Predicted cells keep at least this from obstacles (m; <= inflation: the inflation only).
  double goal_clearance = 0.0;
  bool temporal_consistency = false;
  int period = 8;
  std::string navigation = "planner";  ///< "oracle-follower" or "planner"
  int follower_depth = 3;
  std::string planner = "fmm";  ///< "fmm" or "astar"
  double inflation = 0.18;      ///< obstacle inflation radius (m)
  double stop_distance = 0.7;   ///< planner: STOP within this map distance of a target cell (m)
  bool look_around = false;

  /// The defaults of "beyond-oracle" or "frontier".
  static ModularConfig defaults(const std::string& pipeline);
};

/// The defaults of preset.agent overridden by preset.params; throws InputError(preset.source,
/// "params.<key>[.<field>]", ...) for unknown modules or keys, wrong types, values out of range
/// and incompatible modules.
ModularConfig modular_config_from_preset(const PipelinePreset& preset);
json to_json(const ModularConfig& c);

/// The navigation part of the privileged handle: all that BEyond with Oracle may use.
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

/// A modular pipeline (both presets are this class with different modules).
class ModularAgent : public Agent, public TimedAgent {
 public:
  explicit ModularAgent(ModularConfig config);
  void reset(const EpisodeInfo& info, uint64_t seed) override;
  /// act_with(obs, handle navigation of obs.privileged when the navigation is oracle-follower).
  Action act(const Observation& obs) override;
  /// One step with an explicit navigation oracle (tests pass a recording one); `oracle` is only
  /// used by "oracle-follower" (throws UsageError there when it is null).
  Action act_with(const Observation& obs, const NavigationOracle* oracle);
  bool needs_privileged() const override { return config_.navigation == "oracle-follower"; }
  const ModuleTimes& module_times() const override { return times_; }
  void clear_module_times() override { times_ = ModuleTimes{}; }

  const ModularConfig& config() const { return config_; }
  /// Introspection for tests and tools.
  const SemanticMap& semantic_map() const { return *semantic_; }
  const OccupancyMap& occupancy_map() const { return *occupancy_; }
  const MapPose& pose() const { return pose_; }
  /// The current point goal (map x, z), if any.
  std::optional<Vec2d> goal() const { return goal_; }
  bool target_seen() const { return !target_cells_.empty(); }
  /// Why the last STOP was chosen ("" before any): "arrived", "non-navigable-goal",
  /// "unreachable-goal", "target-reached", "nothing-to-explore".
  const std::string& stop_reason() const { return stop_reason_; }

 private:
  struct Choice {
    bool target = false;        ///< the goal is an approach point of the target
    std::vector<Cell> cells;    ///< goal set (approach cells or a frontier cluster)
    std::optional<Cell> point;  ///< the single predicted cell
  };
  void update_maps(const Observation& obs, const MapPose& pose, Action last);
  void prepare_planning_grid();
  Choice select_goal();
  Action navigate_planner(const Choice& choice);
  Action follow_oracle(const NavigationOracle& oracle, const Vec2d& goal);
  Action stop(const char* reason);

  ModularConfig config_;
  EpisodeInfo info_;
  std::vector<std::string> labels_;
  Perception perception_;
  Localisation localisation_;
  std::unique_ptr<DepthProjector> projector_;
  std::unique_ptr<SemanticMap> semantic_;
  std::unique_ptr<OccupancyMap> occupancy_;
  LabelChannels label_channels_;
  std::vector<int> target_channels_;
  PointCloud cloud_;
  MapPose pose_, last_pose_;
  Action last_action_ = Action::Stop;
  bool has_last_ = false;
  int turns_done_ = 0;
  int idle_turns_ = 0;
  TemporalConsistency temporal_;
  std::optional<Vec2d> goal_;
  std::vector<Cell> target_cells_;
  // Planning scratch: the crop of the map around the known region (offset in map cells).
  int crop_row_ = 0, crop_col_ = 0;
  Grid<uint8_t> blocked_, inflated_, clear_;
  Grid<float> from_agent_, to_goal_;
  AStar astar_;
  FastMarching fm_;              ///< its buffers are reused step after step
  Inflater inflater_;            ///< likewise
  Grid<uint8_t> approach_mark_;  ///< approach cells of the current step (reused)
  std::string stop_reason_;
  ModuleTimes times_;
};

/// A ModularAgent for a preset whose agent is "beyond-oracle" or "frontier" (InputError for bad
/// params, see modular_config_from_preset).
std::unique_ptr<ModularAgent> make_modular_agent(const PipelinePreset& preset);
/// The agent names make_modular_agent accepts.
bool is_modular_agent(const std::string& name);

}  // namespace beyond
