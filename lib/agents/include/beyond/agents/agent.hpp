#pragma once
/// @file The Agent interface, the privileged-information handle and the baseline pipelines
/// (random, forward-only, oracle), selected by name or by a JSON preset.
///
/// An agent sees only its Observation. Ground truth (pose, geodesic distance to the goal, the
/// oracle's best next action) reaches it only through a PrivilegedHandle, which the evaluator
/// passes in the observation when the preset says "privileged": true.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/task/objectnav_task.hpp>
#include <beyond/task/simulator.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

class PrivilegedHandle;

// EpisodicPose (the GPS+Compass reading) and ActuationNoise live in beyond/task/simulator.hpp.

/// What the agent sees at one step.
struct Observation {
  const Frame* frame = nullptr;  ///< the rendered sensors (depth, semantic) of this step
  int step = 0;                  ///< index of this observation (0 right after reset)
  EpisodicPose gps_compass;      ///< true pose in the start frame (see EpisodicPose)
  /// PointNav only: the goal position in the start frame (x, y, z as EpisodicPose), as
  /// Habitat's PointGoal-with-GPS sensor; nullopt for ObjectNav.
  std::optional<Vec3d> point_goal;
  /// Ground truth, only for agents whose preset is privileged; nullptr otherwise.
  const PrivilegedHandle* privileged = nullptr;
};

/// What the agent is told at the start of an episode.
struct EpisodeInfo {
  std::string target_category;     ///< the episode's object_category ("" for PointNav)
  SensorSpec sensor;               ///< its camera
  ActionSpec actions;              ///< its action step sizes
  std::string task = "objectnav";  ///< "objectnav" or "pointnav"
  double success_distance = 0.1;   ///< the task's success distance (m)
  /// The names of Frame::category indices (SceneAppearance::categories() of this scene: the
  /// semantic sensor's label set); nullptr when the caller has none. Valid during the episode.
  const std::vector<std::string>* semantic_labels = nullptr;
  /// Per semantic label: 1 when it counts as the target category (the evaluator's own mapping
  /// through the category table, the one First Target Observation uses).
  std::vector<char> target_labels;
  /// ObjectNav: the target's id in the dataset's category map (category_to_task_category_id,
  /// Habitat's "objectgoal" observation; the category table's task_id when the dataset has no
  /// entry); -1 for PointNav or an unknown category.
  int64_t target_category_id = -1;
};

/// What an agent needs from the evaluator, declared before any episode runs.
struct AgentNeeds {
  SensorMask sensors = kSensorDepth | kSensorSemantic;  ///< the evaluator renders only these
  bool privileged = false;  ///< act() reads obs.privileged (the preset must grant it)
  /// The agent keeps state between the steps of an episode (reset() clears it); a stateless one
  /// could be shared across episodes.
  bool stateful = true;
};

/// An agent that failed during an episode for reasons of its own, not the evaluator's: an
/// external agent process that crashed, hung past its timeout or answered garbage. The evaluator
/// catches this type only: the episode is invalid (InvalidReason::AgentFailed, the message kept
/// in the result line) and the run goes on; the agent must be usable for the next episode
/// (reset() restarts what failed). what() says what happened, in one line.
class AgentFailure : public Error {
 public:
  using Error::Error;
};

class Agent {
 public:
  static constexpr const char* kRole = "agent";  ///< its registry role (registry.hpp)
  virtual ~Agent();
  /// Starts an episode; `seed` is the episode's own seed (derive_seed of the run seed).
  virtual void reset(const EpisodeInfo& info, uint64_t seed) = 0;
  /// The next action for `obs`.
  virtual Action act(const Observation& obs) = 0;
  /// Its sensors, privileges and statefulness.
  virtual AgentNeeds needs() const { return {}; }
  /// needs().privileged.
  bool needs_privileged() const { return needs().privileged; }
};

/// How often each query of a PrivilegedHandle was called (tests check which privileges a
/// pipeline really uses).
struct PrivilegedUsage {
  int pose = 0, distance_to_goal = 0, distance_from = 0, simulate = 0, best_next_action = 0,
      path_distance = 0, path = 0, is_navigable = 0, start = 0, nearest_goal_point = 0;
  /// Calls that reveal the object goal: pose, distance_to_goal, distance_from, best_next_action,
  /// nearest_goal_point.
  int goal_queries() const {
    return pose + distance_to_goal + distance_from + best_next_action + nearest_goal_point;
  }
};

/// Ground-truth queries on one running ObjectNav task (the only door to it an agent gets).
/// Holds a reference: valid while that task lives; one thread at a time (uses the task's
/// simulator query object).
class PrivilegedHandle {
 public:
  explicit PrivilegedHandle(const NavTask& task);
  /// The agent's true state.
  const AgentState& pose() const;
  /// Geodesic distance to the nearest view point from the current position.
  GeodesicResult distance_to_goal() const;
  /// The same from any point (e.g. a simulated one).
  GeodesicResult distance_from(const Vec3f& p) const;
  /// The goal point nearest by geodesic distance from the current position (for ObjectNav the
  /// view point of a goal object that distance_to_goal() measures to; world frame): the teacher's
  /// label when training a goal network. nullopt when the goal is unreachable or off the mesh.
  std::optional<Vec3d> nearest_goal_point() const;
  /// The state after `action` from `s`, simulated on the navmesh exactly as the Simulator moves.
  AgentState simulate(const AgentState& s, Action action) const;
  /// The task's success distance (m).
  double success_distance() const;
  const ActionSpec& actions() const;
  /// The greedy geodesic follower's choice (see OracleAgent), searching `depth` actions ahead.
  Action best_next_action(int depth = 3) const;
  /// Navmesh (Detour) shortest-path length between two points, Habitat's geodesic_distance:
  /// nullopt when either is off the mesh or there is no path. For followers to an arbitrary point
  /// goal (e.g. BEyond with Oracle), where building an exact field per goal would be too slow.
  std::optional<double> path_distance(const Vec3f& from, const Vec3f& to) const;
  /// The corners of that path (empty when there is none).
  std::vector<Vec3f> path(const Vec3f& from, const Vec3f& to) const;
  /// Habitat's is_navigable on the task's navmesh.
  bool is_navigable(const Vec3f& p) const;
  /// The true start state of the episode (to turn an EpisodicPose into world coordinates).
  const AgentState& start() const;
  /// The calls made so far (the handle's own internal calls are not counted).
  const PrivilegedUsage& usage() const { return usage_; }

 private:
  AgentState step(const AgentState& s, Action action) const;
  const NavTask* task_;
  mutable PrivilegedUsage usage_;
};

/// A pipeline preset (lib/agents/PRESETS.md): {"agent": module, "privileged": bool,
/// "params": {...}, "actuation": {...}, "description": "..."}. "agent" names a registered agent
/// module ("random", "forward-only", "oracle", "modular", ...) or a built-in preset to extend
/// (its params are merged with these; "privileged" is never inherited: grant it explicitly).
struct PipelinePreset {
  std::string agent;        ///< the agent module
  bool privileged = false;  ///< grant the PrivilegedHandle
  json params = json::object();
  ActuationNoise actuation;  ///< evaluator-side motion noise (default none)
  std::string source;        ///< the name or the file it came from
  std::string description;   ///< one line, from the preset
};
json to_json(const PipelinePreset& p);
/// A built-in preset name (builtin_pipelines()) or the path of a JSON preset file. Unknown keys,
/// wrong types or an unknown agent throw InputError / UsageError. Built-in presets are the JSON
/// files of lib/agents/presets/, compiled in, and go through the same parser as a user's file.
PipelinePreset resolve_pipeline(const std::string& name_or_file);
PipelinePreset pipeline_from_json(const json& j, const std::string& source);
/// The built-in preset names, sorted.
std::vector<std::string> builtin_pipelines();
/// Adds a built-in preset from another library (its modules' presets, e.g. lib/learn's learned
/// pipelines), from a static initialiser: it is then listed and resolved like the embedded ones.
bool add_builtin_preset(const std::string& name, const std::string& json_text);
/// The registered agent modules, sorted.
std::vector<std::string> agent_names();
/// A new agent for `preset`. Throws UsageError when the agent needs the privileged handle and
/// the preset does not grant it, InputError for bad params (naming "params.<key>...").
std::unique_ptr<Agent> make_agent(const PipelinePreset& preset);
/// What --describe prints: the preset, every module with its effective parameters (key, type,
/// range, unit, value, doc) and the agent's needs.
ordered_json describe_pipeline(const PipelinePreset& preset);

}  // namespace beyond
