#pragma once
/// @file The registered modules of lib/agents whose behaviour tests and tools reach directly.
/// Each is defined in its own source file (lib/agents/src/<role>_<name>.cpp) with its parameter
/// table and its registration; lib/agents/PRESETS.md documents them for preset writers.
///
/// Perception ("perception" and "depth" roles) turns the evaluator's ground-truth Frame into what
/// the pipeline believes it sees:
///  - perception "gt": Frame::category as rendered; "noisy": per frame and per visible object
///    instance (a distinct Frame::object_id > 0 with a category), the instance is *missed* (its
///    pixels read -1) with probability miss_rate; otherwise it is *confused* (all its pixels get
///    one other label, uniform over the scene's other labels) with probability confusion_rate.
///    Per frame, with probability false_positive_rate, a *false positive* is painted: a rectangle
///    (10-25% of the image side each way, at a uniform place) of one uniform label over its
///    background pixels (those with no category).
///  - depth "gt": as rendered; "kinect": a Kinect-like model: each valid pixel's depth d (metres)
///    gets N(0, (sigma_coeff * d^2)^2) (the axial noise of structured light grows with d^2), the
///    result clamped to the sensor range; with probability dropout a pixel reads no return
///    (min_depth, or 0 when normalised: Habitat's reading for "nothing hit").
/// Localisation turns the evaluator's GPS+Compass (the true pose in the start frame) into the
/// pose the pipeline uses:
///  - "gt": Observation::gps_compass as it is;
///  - "odometry": the per-step motion (the change of the true pose, in the body frame of the
///    previous step) with noise, integrated from the start (0, 0, 0, 0): each body-frame component
///    of a translation t gets N(0, (sigma_per_m * |t|)^2), a rotation r gets
///    N(0, (sigma_per_rad * |r|)^2), so the error drifts like a random walk (std ~ sqrt(steps)).
/// Every draw comes from the episode seed given to reset() (one Rng per module, derived with a
/// label), so a run is reproducible.
#include <beyond/agents/roles.hpp>
#include <beyond/core/params.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/mapping/projection.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

/// Semantic noise rates (all in [0, 1]; all 0 = ground truth).
struct SemanticNoise {
  double miss_rate = 0.0;            ///< per visible instance per frame
  double false_positive_rate = 0.0;  ///< per frame
  double confusion_rate = 0.0;       ///< per detected (not missed) instance per frame
  bool enabled() const {
    return miss_rate > 0.0 || false_positive_rate > 0.0 || confusion_rate > 0.0;
  }
};
const ParamTable<SemanticNoise>& semantic_noise_table();

/// Perception "noisy".
class NoisySemantics : public SemanticPerception {
 public:
  explicit NoisySemantics(const SemanticNoise& noise = {}) : noise_(noise) {}
  void reset(uint64_t seed, int num_labels) override;
  bool modifies() const override { return noise_.enabled(); }
  void apply(Frame& frame) override;
  SensorMask sensors() const override { return kSensorSemantic; }

 private:
  SemanticNoise noise_;
  int num_labels_ = 0;
  Rng rng_{0};
  std::vector<int32_t> ids_;
};

/// Kinect-like depth noise (depth "kinect").
struct DepthNoise {
  double sigma_coeff = 0.0015;  ///< sigma = sigma_coeff * d^2 (m^-1; Kinect v1 ~ 1.5e-3)
  double dropout = 0.0;         ///< per pixel probability of no return
};
const ParamTable<DepthNoise>& depth_noise_table();

class KinectDepth : public DepthPerception {
 public:
  explicit KinectDepth(const DepthNoise& noise = {}) : noise_(noise) {}
  void reset(uint64_t seed, const SensorSpec& sensor) override;
  bool modifies() const override { return true; }
  void apply(Frame& frame) override;

 private:
  DepthNoise noise_;
  SensorSpec sensor_;
  Rng rng_{0};
};

/// Odometry noise (localisation "odometry").
struct OdometryNoise {
  double sigma_per_m = 0.02;    ///< std of the translation error per metre moved
  double sigma_per_rad = 0.02;  ///< std of the rotation error per radian turned
};
const ParamTable<OdometryNoise>& odometry_noise_table();

class OdometryLocaliser : public Localiser {
 public:
  explicit OdometryLocaliser(const OdometryNoise& noise = {}) : noise_(noise) {}
  void reset(uint64_t seed) override;
  EpisodicPose update(const EpisodicPose& truth) override;

 private:
  OdometryNoise noise_;
  Rng rng_{0};
  bool has_last_ = false;
  EpisodicPose last_truth_, estimate_;
};

/// Localisation "gt".
class TrueLocaliser : public Localiser {
 public:
  void reset(uint64_t) override {}
  EpisodicPose update(const EpisodicPose& truth) override { return truth; }
};

/// The map modules "semantic-occupancy" (the thesis' 32-channel semantic map and an occupancy
/// map from one projection), "occupancy" (occupancy only) and "none".
struct MapConfig {
  int size = 512;              ///< cells per side
  double resolution = 0.1;     ///< m per cell
  double band_below = 0.75;    ///< semantic points kept down to camera height - band_below (m)
  double band_above = 0.5;     ///< and up to camera height + band_above (m)
  double agent_radius = 0.18;  ///< footprint and collision marking (m)
  double agent_height = 0.88;  ///< points up to this height are obstacles (m)
  bool semantic = true;        ///< keep the semantic map ("occupancy": false)
  /// Which semantic channel a label feeds: "scene" (the scene's labels in order, the target's
  /// first when they do not all fit) or "fixed" (fixed_map_classes(): the same class is the same
  /// channel in every scene, what a learned goal network needs).
  std::string channels = "scene";
};
/// The 30 class names of the "fixed" channel assignment, channel i = name i: the demo goal
/// classes first, then the procedural houses' other categories. A label whose name is not in it
/// is not mapped, except a target label, which feeds its goal class's channel when that is in it.
const std::vector<std::string>& fixed_map_classes();
const ParamTable<MapConfig>& map_table();
const ParamTable<MapConfig>& occupancy_map_table();

class AgentMaps : public MapModule {
 public:
  explicit AgentMaps(const MapConfig& config);
  void reset(const EpisodeInfo& info) override;
  ForwardOutcome update(const Frame* frame, const MapPose& pose, Action last) override;
  SensorMask sensors() const override;
  OccupancyMap& occupancy() override { return occupancy_; }
  const SemanticMap* semantic() const override { return semantic_.get(); }
  const std::vector<Cell>& target_cells() const override { return target_cells_; }
  const MapConfig& config() const { return config_; }

 private:
  MapConfig config_;
  OccupancyMap occupancy_;
  std::unique_ptr<SemanticMap> semantic_;
  std::unique_ptr<DepthProjector> projector_;
  double forward_step_ = 0.25;
  LabelChannels label_channels_;
  std::vector<int> target_channels_;
  std::vector<Cell> target_cells_, scratch_;
  PointCloud cloud_;
  MapPose last_pose_;
  bool has_last_ = false;
};

/// Goal selector "nearest-target" (see PRESETS.md): the approach cell of the seen target nearest
/// by fast marching, else a frontier; its STOP rule: within stop_distance of a target cell.
struct NearestTargetConfig {
  std::string frontier = "nearest";     ///< "nearest" or "largest" cluster
  int min_frontier_size = 3;            ///< cells
  double approach_distance = 0.6;       ///< approach point within this of a target cell (m)
  double goal_clearance = 0.0;          ///< predicted cells keep this from obstacles (m)
  std::optional<double> stop_distance;  ///< STOP within this map distance of a target (m)
  /// Keep the approach cell and its path while they stay valid (PlanningGrid::kept_goal) and no
  /// newly seen target cell can be nearer; false: choose afresh on every step.
  bool keep_plan = true;
};
const ParamTable<NearestTargetConfig>& nearest_target_table();
/// nearest-target's rows but "frontier" (the cell selection rows), for the table of a selector
/// whose config derives from NearestTargetConfig (lib/learn's "potential").
template <class C>
ParamTable<C>& add_target_rows(ParamTable<C>& t) {
  return t
      .integer("min_frontier_size", &C::min_frontier_size, 1, 1000, "cells",
               "smallest frontier cluster considered")
      .number("approach_distance", &C::approach_distance, 0.05, 1.5, "m",
              "approach points lie within this of a target cell")
      .number("goal_clearance", &C::goal_clearance, 0, 1, "m",
              "predicted cells keep this from mapped obstacles")
      .optional_number("stop_distance", &C::stop_distance, 0, 2, "m",
                       "STOP within this map distance of a target cell (null: never; the "
                       "navigation decides)",
                       /*lo_open=*/true)
      .boolean("keep_plan", &C::keep_plan,
               "keep the approach cell and its path while valid (false: replan every step)");
}

class NearestTargetSelector : public GoalSelector {
 public:
  explicit NearestTargetSelector(const NearestTargetConfig& config) : config_(config) {}
  void reset(const EpisodeInfo&) override {
    seen_targets_.clear();
    eligible_.clear();
  }
  double clearance() const override { return config_.goal_clearance; }
  GoalChoice select(StepContext& ctx) override;

 protected:
  /// The exploration goal while no target is seen: the nearest (or largest) frontier cluster's
  /// cell. Derived selectors choose the frontier cell otherwise (lib/learn's "potential");
  /// the STOP rule and the approach stay these.
  virtual void frontier(StepContext& ctx, GoalChoice& out);
  /// A frontier cell the exploration may aim at: inside the planning grid, off the clearance and
  /// at least 0.8 m from the agent's cell `me` (nearer ones are the edge of its unseen footprint).
  static bool eligible_frontier_cell(const PlanningGrid& grid, const GridGeometry& g,
                                     const Cell& me, const Cell& c);
  /// Appends the eligible cells of `cells` (a frontier cluster) to `out`.
  static void append_eligible(const PlanningGrid& grid, const GridGeometry& g, const Cell& me,
                              const std::vector<Cell>& cells, std::vector<Cell>& out);
  NearestTargetConfig config_;

 private:
  bool stop_rule(StepContext& ctx) const;
  bool approach(StepContext& ctx, GoalChoice& out);
  bool keep_approach(StepContext& ctx, const std::vector<Cell>& sorted_targets, int rad);
  Grid<uint8_t> wanted_;            ///< approach or eligible frontier cells of this step (reused)
  std::vector<Cell> seen_targets_;  ///< target cells of the last approach, sorted
  std::vector<Cell> eligible_;      ///< eligible frontier cells of the last frontier step, sorted
  std::vector<Cell> sorted_;        ///< scratch
};

/// Navigation "oracle-follower" and the shared greedy follower (greedy_follower.hpp).
struct FollowerConfig {
  int depth = 3;            ///< actions searched ahead
  double inflation = 0.18;  ///< inflation of the planning grid the goal selector uses (m)
  /// A non-navigable or unreachable goal: "stop" (the thesis' early STOP) or "nearest-navigable"
  /// (ours: head for the navigable, reachable point nearest to it within 1 m; when there is none,
  /// turn and let the selector choose again).
  std::string non_navigable = "stop";
};
const ParamTable<FollowerConfig>& follower_table();

/// The thesis' recovery sequence: each next() returns the following behaviour, Abort for ever
/// after the last; reset() starts over.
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

}  // namespace beyond
