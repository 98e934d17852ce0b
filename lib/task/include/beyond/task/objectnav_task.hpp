#pragma once
/// @file The ObjectNav and PointNav tasks: episode reset, action steps, end of episode and the
/// measures (objectnav-spec.md §1-§3).
///
/// Typical use, one task per worker thread, the fields shared:
///   const NavMesh nav = NavMesh::build(scene, agent.navmesh_settings());
///   const GoalFields fields(nav.walkable_mesh(), dataset, scene_id);  // shared, read-only
///   ObjectNavTask task(nav, fields, TaskConfig::objectnav(), object_boxes(scene));  // per worker
///   task.reset(episode);
///   while (!task.done()) {
///     obs = render(task.state());                              // the caller's sensors
///     task.step(agent.act(obs), has_target_pixel(obs, episode.object_category));
///   }
///   EpisodeMeasures m = task.measures();
///
/// First Target Observation. The observation at step index t is the one the agent sees after t
/// actions (t = 0 right after reset). step(action, target_visible) takes the visibility of the
/// observation the action was chosen from, i.e. of observation steps() before the action is
/// applied; observe(target_visible) reports it without acting (e.g. the observation after the
/// last action, if the caller renders it). fto is the smallest reported index, -1 if none.
///
/// Distances are exact geodesics on the walkable mesh of the navmesh in use (GeodesicField),
/// never read from the dataset file (info.geodesic_distance is ignored).
#include <beyond/core/math.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/nav/trimesh.hpp>
#include <beyond/scene/scene.hpp>
#include <beyond/task/episode.hpp>
#include <beyond/task/measures.hpp>
#include <beyond/task/simulator.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// The goal objects of one goals_by_category entry, reduced to what the task needs.
struct GoalSet {
  std::string key;                     ///< goals_key(scene_id, category)
  std::vector<int64_t> object_ids;     ///< goal objects, file order
  std::vector<Vec3f> object_centres;   ///< ObjectGoal::position of each (m)
  std::vector<Vec3f> view_points;      ///< all view point positions, object by object (m)
  std::vector<int> view_point_object;  ///< index into object_ids of each view point
};
/// The GoalSet of a list of goal objects.
GoalSet make_goal_set(const std::string& key, const std::vector<ObjectGoal>& goals);

/// One (scene, category) goal: its objects and the exact multi-source geodesic field of all
/// their view points. Immutable; safe to query from any number of threads.
struct GoalField {
  GoalField(const TriMesh& walkable, GoalSet goal_set, const GeodesicOptions& options = {});
  GoalSet goals;
  GeodesicField field;
};

/// The GoalFields of one scene's navmesh, built once per goals key and shared read-only across
/// workers. get() builds a key's field on first use (under a per-key lock: concurrent first
/// uses build it once and the others wait); build() builds a set of keys eagerly, in parallel.
/// A field depends only on the mesh, the key's goals and the options, so results are the same
/// whichever thread or order built it.
class GoalFields {
 public:
  /// walkable: NavMesh::walkable_mesh() of the navmesh the tasks use. Copies the goals of every
  /// goals_by_category entry — only those of `scene_id` (keys "<basename of scene_id>_...")
  /// when scene_id is not empty.
  GoalFields(const TriMesh& walkable, const EpisodeDataset& dataset,
             const std::string& scene_id = "", const GeodesicOptions& options = {});
  ~GoalFields();
  GoalFields(const GoalFields&) = delete;
  GoalFields& operator=(const GoalFields&) = delete;

  /// The field of `key`, built on first use; nullptr when no such entry was kept. Thread-safe.
  std::shared_ptr<const GoalField> get(const std::string& key) const;
  /// get(goals_key(episode.scene_id, episode.object_category)).
  std::shared_ptr<const GoalField> for_episode(const Episode& episode) const;
  /// Builds the fields of `keys` (all kept keys when empty) now, in parallel (TBB). Unknown keys
  /// are ignored.
  void build(const std::vector<std::string>& keys = {}) const;

  std::vector<std::string> keys() const;  ///< kept keys, sorted
  std::size_t built() const;              ///< fields built so far
  const TriMesh& mesh() const { return mesh_; }

 private:
  struct Entry;
  TriMesh mesh_;
  GeodesicOptions options_;
  std::map<std::string, std::unique_ptr<Entry>> entries_;  ///< fixed after construction
};

/// Object boxes by object id (SceneObject::id), for SuccessCriterion::ObjectRadius.
using ObjectBoxes = std::map<int64_t, Aabb>;
/// The box of every object of `scene`.
ObjectBoxes object_boxes(const Scene& scene);

/// What ObjectNavTask and PointNavTask share: the episode loop and the measures.
class NavTask {
 public:
  virtual ~NavTask();
  NavTask(const NavTask&) = delete;
  NavTask& operator=(const NavTask&) = delete;

  /// Starts `episode`: agent at the navmesh point nearest to its start position (Habitat's snap
  /// box), heading from start_rotation, tilt 0; computes d_init on the navmesh in use. Returns
  /// measures().valid. An invalid episode can still be stepped (its measures stay 0).
  bool reset(const Episode& episode);
  /// Reports whether the target is visible in observation steps() (see the file comment). May be
  /// called after the end, too. Throws beyond::Error before the first reset.
  void observe(bool target_visible);
  /// observe(target_visible), then applies `action`; returns done(). The episode ends at STOP or
  /// when steps() reaches max_episode_steps. Throws beyond::Error after the end or before reset.
  bool step(Action action, bool target_visible);

  bool done() const { return done_; }
  int steps() const { return steps_; }
  const AgentState& state() const { return sim_.state(); }
  const Simulator& simulator() const { return sim_; }
  const TaskConfig& config() const { return config_; }
  /// What the last step did (default StepResult after reset).
  const StepResult& last_step() const { return last_; }
  /// Geodesic distance from the agent's current position to the goal (Ok status only when the
  /// goal is reachable). For oracle agents and diagnostics; the measures do not need it.
  GeodesicResult distance_to_goal() const;
  /// The same distance from any point p (what distance_to_goal() measures from the agent).
  GeodesicResult distance_from(const Vec3f& p) const { return goal_distance(p); }
  /// Goal point `source` of the goal's field (GeodesicResult::nearest_source), world frame;
  /// nullopt when there is no such source.
  virtual std::optional<Vec3d> goal_source_point(int source) const = 0;
  /// The state right after the last reset (the agent on the navmesh, start heading).
  const AgentState& start_state() const { return start_; }
  /// The success distance of the current episode (m).
  double success_distance() const { return episode_success_distance(); }
  /// The measures so far; final once done().
  EpisodeMeasures measures() const;
  /// Sets the simulator's actuation noise and reseeds it (Simulator::set_actuation_noise); call
  /// before reset() for each episode. Default: none.
  void set_actuation_noise(const ActuationNoise& noise, uint64_t seed) {
    sim_.set_actuation_noise(noise, seed);
  }

 protected:
  NavTask(const NavMesh& navmesh, const TaskConfig& config);
  /// Sets up the goal of `episode`; returns InvalidReason::None or why it cannot be run (NoGoal).
  virtual InvalidReason prepare(const Episode& episode) = 0;
  /// Distance from p to the goal; Unreachable when no goal is set.
  virtual GeodesicResult goal_distance(const Vec3f& p) const = 0;
  /// ObjectRadius: the smallest body_to_box_distance from p to a goal object; nullopt when none.
  virtual std::optional<double> object_distance(const Vec3f& p) const = 0;
  /// The success distance of the current episode (config().success_distance by default).
  virtual double episode_success_distance() const { return config_.success_distance; }

 private:
  void track_distance();
  bool stop_success() const;

  TaskConfig config_;
  Simulator sim_;
  bool reset_ = false;
  bool done_ = false;
  bool stop_called_ = false;
  bool visible_at_stop_ = false;
  int steps_ = 0;
  int collisions_ = 0;
  int fto_ = -1;
  double path_length_ = 0.0;
  StepResult last_;
  AgentState start_;
  InvalidReason invalid_reason_ = InvalidReason::NotReset;
  double d_init_ = 0.0;
  GeodesicResult current_;         ///< distance at the current position
  double last_ok_distance_ = 0.0;  ///< the latest Ok distance along the trajectory
};

/// ObjectNav: the goal is the nearest view point of any goal object of the episode's category
/// (the GoalFields entry goals_key(scene_id, object_category)).
class ObjectNavTask : public NavTask {
 public:
  /// `fields` must outlive the task and hold the navmesh's walkable mesh. `boxes` (optional):
  /// object boxes for SuccessCriterion::ObjectRadius; a goal object missing from it is
  /// measured to its centre point (ObjectGoal::position), a documented fallback.
  ObjectNavTask(const NavMesh& navmesh, const GoalFields& fields,
                const TaskConfig& config = TaskConfig::objectnav(), ObjectBoxes boxes = {});
  /// The goal of the current episode (nullptr before reset or when the key is unknown).
  const GoalField* goal() const { return goal_.get(); }

 protected:
  InvalidReason prepare(const Episode& episode) override;
  GeodesicResult goal_distance(const Vec3f& p) const override;
  std::optional<double> object_distance(const Vec3f& p) const override;

 public:
  std::optional<Vec3d> goal_source_point(int source) const override;

 private:
  const GoalFields* fields_;
  ObjectBoxes boxes_;
  std::shared_ptr<const GoalField> goal_;
  std::vector<Aabb> goal_boxes_;
};

/// The exact single-source geodesic fields of PointNav goal points on one walkable mesh, shared
/// read-only by the workers of a scene (as GoalFields for ObjectNav): a field is built on the
/// first get() of its goal point (under a per-point lock: concurrent first uses build it once)
/// and kept while any caller holds it, so episodes that share a goal point build it once when
/// they run one after the other (or at the same time). Only the fields in use stay in memory.
/// A field depends only on the mesh, the point and the options: results do not depend on which
/// thread built it, or how often.
class PointGoalFields {
 public:
  explicit PointGoalFields(const TriMesh& walkable, const GeodesicOptions& options = {});
  ~PointGoalFields();
  PointGoalFields(const PointGoalFields&) = delete;
  PointGoalFields& operator=(const PointGoalFields&) = delete;

  /// The field whose single source is `goal` (keyed by its exact float coordinates). Thread-safe.
  std::shared_ptr<const GeodesicField> get(const Vec3f& goal) const;
  /// Fields built so far (a point built again after all its users let go counts again).
  std::size_t builds() const;
  const TriMesh& mesh() const { return mesh_; }

 private:
  struct Entry;
  TriMesh mesh_;
  GeodesicOptions options_;
  mutable std::mutex mutex_;
  mutable std::map<std::array<uint32_t, 3>, std::shared_ptr<Entry>> entries_;
  mutable std::size_t builds_ = 0;
};

/// PointNav: the goal is episode.goals[0].position; the distance is the exact geodesic of a
/// single-source field from the goal snapped onto the navmesh (no Detour search). Building one
/// costs about 0.5 s on a 7k-triangle floor (see geodesic.hpp), so the fields come from a
/// PointGoalFields cache, shared by the tasks of a scene; the first constructor makes a private
/// one. Success distance: config().success_distance (Habitat's PointNav default 0.2 m,
/// TaskConfig::pointnav()), or the goal's radius when use_episode_radius is set and the goal has
/// one.
class PointNavTask : public NavTask {
 public:
  PointNavTask(const NavMesh& navmesh, const TriMesh& walkable,
               const TaskConfig& config = TaskConfig::pointnav());
  /// `fields` must outlive the task and hold the navmesh's walkable mesh.
  PointNavTask(const NavMesh& navmesh, const PointGoalFields& fields,
               const TaskConfig& config = TaskConfig::pointnav());
  /// The goal point of the current episode.
  const std::optional<Vec3f>& goal_point() const { return goal_point_; }

 protected:
  InvalidReason prepare(const Episode& episode) override;
  GeodesicResult goal_distance(const Vec3f& p) const override;
  std::optional<double> object_distance(const Vec3f& p) const override;
  double episode_success_distance() const override;

 public:
  std::optional<Vec3d> goal_source_point(int source) const override;

 private:
  std::unique_ptr<PointGoalFields> own_fields_;
  const PointGoalFields* fields_;
  std::optional<Vec3f> goal_point_;
  std::optional<double> goal_radius_;
  std::shared_ptr<const GeodesicField> field_;
};

}  // namespace beyond
