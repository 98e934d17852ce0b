#pragma once
/// @file Per-episode navigation measures (objectnav-spec.md §2, §3) and the task configuration
/// they depend on. The formulas are Habitat's (habitat-lab Success, SPL, SoftSPL,
/// DistanceToGoal) plus the thesis' First Target Observation:
///   success = STOP called and distance_to_goal < success_distance (strict)
///   SPL     = success · d_init / max(d_init, p)
///   SoftSPL = max(0, 1 - d_T / d_init) · d_init / max(d_init, p)   (needs no STOP)
/// with d_init the distance to goal at reset on the navmesh in use, d_T the distance at the end
/// and p the path length (sum of 3-D Euclidean distances between consecutive positions).
///
/// Never NaN or inf: an episode whose d_init is not > 0 and finite, or whose goal cannot be
/// reached from the start, is *invalid*: valid = false, invalid_reason says why, and success,
/// spl, softspl, distance_to_goal and d_init are 0. Callers exclude invalid episodes from means
/// and count them.
#include <beyond/core/io.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/task/simulator.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace beyond {

template <class T>
class ParamTable;

/// How success is decided when STOP is called.
enum class SuccessCriterion {
  /// Habitat's ObjectNav rule (default): geodesic distance to the nearest view point of any goal
  /// object < success_distance.
  ViewPoints,
  /// The older rule the thesis describes: the agent stands (on the navmesh, which the simulator
  /// guarantees) within object_radius of the surface of a goal object of the target category,
  /// optionally with the target visible in the STOP step's observation. The object surface is
  /// approximated by its axis-aligned box; the distance is taken from the agent's body, a
  /// vertical segment [y, y + agent_height] above its position: sqrt(d_xz² + d_y²) with d_xz
  /// the horizontal distance to the box footprint and d_y the vertical gap between the segment
  /// and the box (0 where they overlap). For PointNav the "object" is the goal point.
  ObjectRadius,
};
/// "view_points" / "object_radius".
const char* to_string(SuccessCriterion c);
/// Inverse of to_string; throws UsageError for another name.
SuccessCriterion success_criterion_from_string(const std::string& name);

/// Everything that decides how an episode runs and is scored.
struct TaskConfig {
  int max_episode_steps = 500;    ///< the episode ends after this many actions (STOP counts)
  double success_distance = 0.1;  ///< m; ObjectNav 0.1, Habitat's PointNav default 0.2
  SuccessCriterion success_criterion = SuccessCriterion::ViewPoints;
  double object_radius = 1.0;  ///< m; ObjectRadius criterion only (the thesis' r)
  double agent_height = 0.88;  ///< m; body segment height for ObjectRadius (2020 agent)
  bool object_radius_requires_visible = false;  ///< ObjectRadius: target seen at the STOP step
  /// PointNav only: use the episode goal's "radius" as the success distance when it is set.
  /// Off by default, as in Habitat (its Success measure reads only success_distance).
  bool use_episode_radius = false;
  ActionSpec actions;  ///< step sizes and sliding

  /// The ObjectNav challenge 2020 settings (the defaults above).
  static TaskConfig objectnav();
  /// Habitat's PointNav defaults: success_distance 0.2 m, 500 steps, the same action sizes.
  static TaskConfig pointnav();

  /// Throws InputError(source, field, ...) naming the first out-of-range field.
  void validate(const std::string& source = "task config") const;
  bool operator==(const TaskConfig& o) const;
  bool operator!=(const TaskConfig& o) const { return !(*this == o); }
};

/// Keys max_episode_steps, success_distance, success_criterion, object_radius, agent_height,
/// object_radius_requires_visible, use_episode_radius, actions (see to_json(ActionSpec)).
json to_json(const TaskConfig& c);
/// The parameter table of TaskConfig's scalar fields (core/params.hpp).
const ParamTable<TaskConfig>& task_config_params();
/// Reads a (possibly partial) object; missing keys keep TaskConfig{}'s values; unknown keys,
/// wrong types, null or out-of-range values throw InputError(source, field, ...).
TaskConfig task_config_from_json(const json& j, const std::string& source = "<json>");

/// Why an episode is invalid. The string forms (to_string) are the "invalid_reason" values of
/// the result lines and never change.
enum class InvalidReason {
  None,              ///< "": the episode is valid
  NotReset,          ///< "not_reset": the task was never reset
  NoGoal,            ///< "no_goal": ObjectNav: no goals entry or no view point; PointNav: no goal
  GoalOffMesh,       ///< "goal_off_mesh": the PointNav goal is not on the navmesh
  StartOffNavmesh,   ///< "start_off_navmesh": nothing in the snap box
  StartOffGoalMesh,  ///< "start_off_goal_mesh": the start is not on the geodesic mesh
  GoalUnreachable,   ///< "goal_unreachable": no goal on the start's island
  DInitZero,         ///< "d_init_zero"
  DInitNotFinite,    ///< "d_init_not_finite"
  /// "agent_failed": the agent failed during the episode (an external agent that crashed, hung
  /// past its per-act timeout or answered garbage: AgentFailure); the result line's
  /// "agent_error" says how.
  AgentFailed,
};
/// The stable string form (see InvalidReason); "" for None.
const char* to_string(InvalidReason reason);
/// Inverse of to_string(InvalidReason); nullopt for any other text.
std::optional<InvalidReason> parse_invalid_reason(std::string_view text);

/// The measures of one episode (at its end, or so far while it runs).
struct EpisodeMeasures {
  bool valid = false;  ///< false: excluded from means (see invalid_reason)
  InvalidReason invalid_reason = InvalidReason::NotReset;  ///< None when valid
  bool stop_called = false;                                ///< the episode ended with STOP
  double success = 0.0;                                    ///< 1 or 0
  double spl = 0.0;                                        ///< [0, 1]
  double softspl = 0.0;                                    ///< [0, 1]
  double distance_to_goal = 0.0;  ///< d_T (m), finite; see distance_to_goal_status
  /// Status of the query at the end position. Not Ok (a round-off at a mesh border can put the
  /// position just outside the geodesic mesh's tolerances): distance_to_goal then holds the last
  /// Ok distance along the trajectory (d_init at worst) and success is 0.
  GeodesicResult::Status distance_to_goal_status = GeodesicResult::Status::Ok;
  double path_length = 0.0;  ///< p (m)
  int steps = 0;             ///< actions taken, STOP included
  int collisions = 0;        ///< MOVE_FORWARD steps that collided
  double d_init = 0.0;       ///< distance to goal at reset on the navmesh in use (m)
  int fto = -1;              ///< first step index with the target visible; -1 never

  /// Every field equal (numbers compared exactly).
  bool operator==(const EpisodeMeasures& o) const;
  bool operator!=(const EpisodeMeasures& o) const { return !(*this == o); }
};

/// "ok", "unreachable", "off_mesh".
const char* to_string(GeodesicResult::Status s);
/// Inverse of to_string(GeodesicResult::Status); nullopt for any other text.
std::optional<GeodesicResult::Status> parse_geodesic_status(std::string_view text);

/// Fixed keys in a fixed order: valid, invalid_reason, stop_called, success, spl, softspl,
/// distance_to_goal, distance_to_goal_status, path_length, steps, collisions, d_init, fto.
/// Every number is finite.
ordered_json measures_to_json(const EpisodeMeasures& m);
/// The inverse of measures_to_json: reads those keys of `j` (other keys are ignored) into `out`.
/// Required: valid (a boolean); success (0 or 1), spl, softspl, distance_to_goal, path_length,
/// d_init (finite numbers); steps, collisions, fto (integers). Optional, for lines written by
/// hand: invalid_reason (absent: None), stop_called (false), distance_to_goal_status ("ok").
/// Returns "" when fine, else what is wrong, e.g. "missing \"spl\"" or "\"invalid_reason\" is
/// not a known reason (\"nope\")".
std::string measures_from_json(const ordered_json& j, EpisodeMeasures& out);

/// success · d_init / max(d_init, p); 0 unless d_init > 0 and every input is finite.
double spl_value(bool success, double d_init, double path_length);
/// max(0, 1 - d_T / d_init) · d_init / max(d_init, p); 0 unless d_init > 0 and all finite.
double softspl_value(double d_final, double d_init, double path_length);

/// The ObjectRadius distance (see SuccessCriterion::ObjectRadius) from an agent standing at
/// `position` with body height `agent_height` to `box` (a point box for a bare centre). An empty
/// box is infinitely far (+inf: compare it, never store it in a measure).
double body_to_box_distance(const Vec3f& position, double agent_height, const Aabb& box);

}  // namespace beyond
