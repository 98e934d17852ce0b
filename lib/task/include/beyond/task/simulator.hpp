#pragma once
/// @file The headless agent simulator: a point agent on the navmesh with a heading and a camera
/// tilt, driven by Habitat's discrete actions (objectnav-spec.md §1).
///
/// Conventions: metres, radians in the state, degrees in ActionSpec (as Habitat's configs);
/// Y up, forward is -Z. yaw is the rotation about +Y: the body's forward direction is
/// (-sin yaw, 0, -cos yaw), so TURN_LEFT (+yaw) turns counter-clockwise seen from above.
/// tilt > 0 looks up.
///
/// Motion: MOVE_FORWARD commands target = position + forward_step_size · forward and moves with
/// NavQuery::try_step(position, target, allow_sliding) — Habitat's step filter. Sliding off (the
/// challenge setting) stops at the first navmesh boundary the segment crosses; sliding on slides
/// along it. The step *collided* exactly as Habitat defines it: |end - start|² + 1e-5 <
/// |target - start|² (see habitat_collided). Turns and looks never move and never collide.
///
/// Thread safety: a Simulator owns a NavQuery (Detour scratch memory): one thread at a time;
/// make one per worker. The NavMesh it was made from is shared read-only (copies share data).
#include <beyond/core/io.hpp>
#include <beyond/core/math.hpp>
#include <beyond/core/params.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/render/camera.hpp>

#include <cstdint>
#include <string>

namespace beyond {

template <class T>
class ParamTable;

/// Habitat's discrete action ids (habitat-lab's HabitatSimActions order).
enum class Action : int {
  Stop = 0,         ///< ends the episode (counts as a step)
  MoveForward = 1,  ///< forward_step_size along the heading, constrained to the navmesh
  TurnLeft = 2,     ///< +turn_angle about +Y
  TurnRight = 3,    ///< -turn_angle about +Y
  LookUp = 4,       ///< +tilt_angle camera tilt (clamped to ±max_tilt)
  LookDown = 5,     ///< -tilt_angle camera tilt (clamped to ±max_tilt)
};
constexpr int kNumActions = 6;

/// "STOP", "MOVE_FORWARD", "TURN_LEFT", "TURN_RIGHT", "LOOK_UP", "LOOK_DOWN".
const char* action_name(Action a);
/// The action with this id; throws UsageError for an id outside [0, 5].
Action action_from_int(int id);
/// The action with this name (as action_name, case-sensitive); throws UsageError otherwise.
Action action_from_name(const std::string& name);

/// Step sizes of the discrete actions (habitat-lab's SIMULATOR.FORWARD_STEP_SIZE, TURN_ANGLE,
/// TILT_ANGLE and ALLOW_SLIDING). Defaults: the ObjectNav challenge 2020 values.
struct ActionSpec {
  double forward_step_size = 0.25;  ///< MOVE_FORWARD distance (m), finite and > 0
  double turn_angle = 30.0;         ///< TURN_LEFT / TURN_RIGHT angle (degrees), (0, 180]
  double tilt_angle = 30.0;         ///< LOOK_UP / LOOK_DOWN angle (degrees), (0, 180]
  /// Largest |tilt| (degrees), [0, 90]. Habitat's look actions are unconstrained unless given a
  /// ConstrainedActuationSpec, which clamps the look angle to ±constraint; we always clamp (90 =
  /// straight up / down, never over the top).
  double max_tilt = 90.0;
  bool allow_sliding = false;  ///< slide along navmesh boundaries (challenge setting: off)

  /// Throws InputError(source, field, ...) naming the first out-of-range field, in the format of
  /// ParamTable.
  void validate(const std::string& source = "action spec") const;
  bool operator==(const ActionSpec& o) const;
  bool operator!=(const ActionSpec& o) const { return !(*this == o); }
};

/// The parameter table (keys, units, ranges, docs) of ActionSpec, declared once in simulator.cpp.
const ParamTable<ActionSpec>& action_spec_params();

/// Keys forward_step_size, turn_angle, tilt_angle, max_tilt, allow_sliding.
json to_json(const ActionSpec& a);
/// Reads a (possibly partial) object: missing keys keep the default; an unknown key, a wrong
/// type, null or an out-of-range value throws InputError(source, field, ...), e.g.
/// `task.json: actions: turn_angle: 190 is out of range (expected a number in (0, 180])`.
ActionSpec action_spec_from_json(const json& j, const std::string& source = "<json>");

/// Where the agent is.
struct AgentState {
  Vec3f position = Vec3f::Zero();  ///< on the navmesh surface (m)
  double yaw = 0.0;                ///< heading about +Y (radians), kept in [-pi, pi)
  double tilt = 0.0;               ///< camera tilt (radians), > 0 looks up

  /// (-sin yaw, 0, -cos yaw).
  Vec3d forward() const;
  /// Habitat's body rotation [x, y, z, w] = [0, sin(yaw/2), 0, cos(yaw/2)].
  Eigen::Vector4d rotation_xyzw() const;
};

/// The camera pose render() takes for the agent in state `s` (its position, yaw and tilt).
inline CameraPose camera_pose(const AgentState& s) {
  CameraPose pose;
  pose.position = s.position;
  pose.yaw = static_cast<float>(s.yaw);
  pose.tilt = static_cast<float>(s.tilt);
  return pose;
}

/// The heading (radians, [-pi, pi)) of a Habitat rotation [x, y, z, w]: the yaw of the rotated
/// forward vector (0, 0, -1) projected on XZ. Exactly inverts yaw_to_quat_xyzw up to rounding;
/// 0 for a zero quaternion or a rotation that points the forward vector straight up or down.
double yaw_from_quat_xyzw(const Eigen::Vector4d& q);
/// `angle` wrapped into [-pi, pi).
double wrap_angle(double angle);

/// Where the agent is relative to where its episode started: Habitat's EpisodicGPS and
/// Compass sensors, which the ObjectNav and PointNav challenges give every agent (so this is
/// not privileged). The start frame: origin at the start position, -z along the start heading,
/// x to the right, y up (metres); yaw is the heading minus the start heading (radians, [-pi, pi),
/// > 0 = turned left). The evaluator fills it from the true state; noisy odometry is a module
/// of the agent's own (it may ignore this and integrate its own estimate).
struct EpisodicPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;
};

/// World point `p` in the start frame of `start` (see EpisodicPose): the offset from the start
/// position rotated by -start.yaw about +Y.
Vec3d to_start_frame(const AgentState& start, const Vec3d& p);
/// The pose of `now` in the start frame of `start`: position to_start_frame(start, now.position),
/// yaw wrap_angle(now.yaw - start.yaw). The inverse is from_start_frame.
EpisodicPose episodic_pose(const AgentState& start, const AgentState& now);
/// The world point of start-frame coordinates `local` (inverse of to_start_frame).
Vec3d from_start_frame(const AgentState& start, const Vec3d& local);

/// Actuation noise, applied by the simulator (not by the agent): each MOVE_FORWARD commands
/// forward_step_size * max(0, 1 + N(0, forward_sigma)) along the heading rotated by
/// N(0, drift_sigma_deg) (the body heading itself does not change); each turn turns
/// turn_angle + N(0, turn_sigma_deg). Looks are exact. The collision rule compares the moved
/// distance with the noisy commanded one. All zero (the default) = noiseless, exactly as before.
struct ActuationNoise {
  double forward_sigma = 0.0;    ///< relative, [0, 1]
  double drift_sigma_deg = 0.0;  ///< heading error of a forward step (degrees, [0, 45])
  double turn_sigma_deg = 0.0;   ///< degrees, [0, 45]
  bool enabled() const {
    return forward_sigma > 0.0 || drift_sigma_deg > 0.0 || turn_sigma_deg > 0.0;
  }
};

/// The parameter table of ActuationNoise (core/params.hpp): the preset key "actuation".
const ParamTable<ActuationNoise>& actuation_noise_params();

/// Habitat's collision rule on the squared commanded and actually moved distances (m²):
/// moved_sq + 1e-5 < commanded_sq.
bool habitat_collided(double moved_sq, double commanded_sq);

/// What one action did.
struct StepResult {
  bool collided = false;  ///< MOVE_FORWARD only: moved less than commanded (Habitat's rule)
  double moved = 0.0;     ///< 3-D Euclidean distance between the positions before and after (m)
};

/// What reset did with the requested start.
struct ResetResult {
  bool on_navmesh = false;     ///< a navmesh point was found in Habitat's snap box
  double snap_distance = 0.0;  ///< |snapped - requested| (m); 0 when not on the navmesh
};

class Simulator {
 public:
  explicit Simulator(const NavMesh& navmesh, const ActionSpec& actions = {});

  /// Places the agent at the navmesh point nearest to `position` (Habitat's snap box) with the
  /// given heading and tilt 0. When nothing is in the snap box the agent stays exactly at
  /// `position` and every MOVE_FORWARD is blocked (try_step keeps an off-mesh point in place).
  ResetResult reset(const Vec3f& position, double yaw);
  /// Executes one action. STOP does nothing here (the task ends the episode).
  StepResult step(Action action);
  /// Sets the actuation noise and reseeds its generator (the evaluator does this before each
  /// episode, with a seed derived from the run seed and the episode). Each noisy draw comes from
  /// this generator in step order: forward (when forward_sigma > 0), then drift (when
  /// drift_sigma_deg > 0) for MOVE_FORWARD; one draw per turn when turn_sigma_deg > 0. reset()
  /// does not touch it. Throws InputError for a negative or non-finite sigma.
  void set_actuation_noise(const ActuationNoise& noise, uint64_t seed);
  const ActuationNoise& actuation_noise() const { return noise_; }

  const AgentState& state() const { return state_; }
  /// False after a reset to a point with no navmesh in the snap box.
  bool on_navmesh() const { return on_navmesh_; }
  const ActionSpec& actions() const { return actions_; }
  const NavMesh& navmesh() const { return navmesh_; }
  const NavQuery& query() const { return query_; }

 private:
  NavMesh navmesh_;
  NavQuery query_;
  ActionSpec actions_;
  AgentState state_;
  bool on_navmesh_ = false;
  ActuationNoise noise_;
  Rng noise_rng_{0};
};

}  // namespace beyond
