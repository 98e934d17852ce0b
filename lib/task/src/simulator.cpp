#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/task/simulator.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {

double deg2rad(double d) {
  return d * kPi / 180.0;
}

const char* const kActionNames[kNumActions] = {"STOP",       "MOVE_FORWARD", "TURN_LEFT",
                                               "TURN_RIGHT", "LOOK_UP",      "LOOK_DOWN"};

}  // namespace

const char* action_name(Action a) {
  const int i = static_cast<int>(a);
  return i >= 0 && i < kNumActions ? kActionNames[i] : "UNKNOWN";
}

Action action_from_int(int id) {
  if (id < 0 || id >= kNumActions)
    throw UsageError("unknown action id " + std::to_string(id) + " (valid: 0..5)");
  return static_cast<Action>(id);
}

Action action_from_name(const std::string& name) {
  for (int i = 0; i < kNumActions; ++i)
    if (name == kActionNames[i]) return static_cast<Action>(i);
  throw UsageError("unknown action \"" + name +
                   "\" (valid: STOP, MOVE_FORWARD, TURN_LEFT, TURN_RIGHT, LOOK_UP, LOOK_DOWN)");
}

const ParamTable<ActionSpec>& action_spec_params() {
  using A = ActionSpec;
  static const ParamTable<A> table = [] {
    const double inf = std::numeric_limits<double>::infinity();
    ParamTable<A> t;
    t.number("forward_step_size", &A::forward_step_size, 0.0, inf, "m", "MOVE_FORWARD distance",
             true, true)
        .number("turn_angle", &A::turn_angle, 0.0, 180.0, "deg", "TURN_LEFT / TURN_RIGHT angle",
                true)
        .number("tilt_angle", &A::tilt_angle, 0.0, 180.0, "deg", "LOOK_UP / LOOK_DOWN angle", true)
        .number("max_tilt", &A::max_tilt, 0.0, 90.0, "deg",
                "largest |tilt| (90 = straight up / down)")
        .boolean("allow_sliding", &A::allow_sliding, "slide along navmesh boundaries");
    return t;
  }();
  return table;
}

void ActionSpec::validate(const std::string& source) const {
  action_spec_params().validate(*this, source, "");
}

bool ActionSpec::operator==(const ActionSpec& o) const {
  return forward_step_size == o.forward_step_size && turn_angle == o.turn_angle &&
         tilt_angle == o.tilt_angle && max_tilt == o.max_tilt && allow_sliding == o.allow_sliding;
}

json to_json(const ActionSpec& a) {
  return action_spec_params().to_json(a);
}

ActionSpec action_spec_from_json(const json& j, const std::string& source) {
  return action_spec_params().parse(j, source, "");
}

Vec3d AgentState::forward() const {
  return {-std::sin(yaw), 0.0, -std::cos(yaw)};
}

Eigen::Vector4d AgentState::rotation_xyzw() const {
  return yaw_to_quat_xyzw(yaw);
}

double wrap_angle(double angle) {
  if (!std::isfinite(angle)) return 0.0;
  double a = std::fmod(angle + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  a -= kPi;
  return a >= kPi ? -kPi : a;
}

double yaw_from_quat_xyzw(const Eigen::Vector4d& q) {
  const double n = q.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return 0.0;
  const Eigen::Quaterniond r(q[3] / n, q[0] / n, q[1] / n, q[2] / n);
  const Vec3d f = r * Vec3d(0.0, 0.0, -1.0);
  if (std::hypot(f.x(), f.z()) < 1e-12) return 0.0;
  // forward = (-sin yaw, 0, -cos yaw)  =>  yaw = atan2(-f.x, -f.z).
  return wrap_angle(std::atan2(-f.x(), -f.z()));
}

Vec3d to_start_frame(const AgentState& start, const Vec3d& p) {
  const Vec3d d = p - start.position.cast<double>();
  const double c = std::cos(start.yaw), s = std::sin(start.yaw);
  return {c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z()};
}

Vec3d from_start_frame(const AgentState& start, const Vec3d& local) {
  const double c = std::cos(start.yaw), s = std::sin(start.yaw);
  const Vec3d d(c * local.x() + s * local.z(), local.y(), -s * local.x() + c * local.z());
  return start.position.cast<double>() + d;
}

EpisodicPose episodic_pose(const AgentState& start, const AgentState& now) {
  const Vec3d p = to_start_frame(start, now.position.cast<double>());
  EpisodicPose e;
  e.x = p.x();
  e.y = p.y();
  e.z = p.z();
  e.yaw = wrap_angle(now.yaw - start.yaw);
  return e;
}

bool habitat_collided(double moved_sq, double commanded_sq) {
  return moved_sq + 1e-5 < commanded_sq;
}

Simulator::Simulator(const NavMesh& navmesh, const ActionSpec& actions)
    : navmesh_(navmesh), query_(navmesh.make_query()), actions_(actions) {
  actions_.validate();
}

const ParamTable<ActuationNoise>& actuation_noise_params() {
  static const ParamTable<ActuationNoise> t =
      ParamTable<ActuationNoise>()
          .number("forward_sigma", &ActuationNoise::forward_sigma, 0, 1, "",
                  "relative std of a forward step's length")
          .number("drift_sigma_deg", &ActuationNoise::drift_sigma_deg, 0, 45, "deg",
                  "std of a forward step's heading error")
          .number("turn_sigma_deg", &ActuationNoise::turn_sigma_deg, 0, 45, "deg",
                  "std of a turn's error");
  return t;
}

void Simulator::set_actuation_noise(const ActuationNoise& noise, uint64_t seed) {
  actuation_noise_params().validate(noise, "actuation noise", "");
  noise_ = noise;
  noise_rng_ = Rng(seed);
}

ResetResult Simulator::reset(const Vec3f& requested, double yaw) {
  const Vec3f position = requested;  // `requested` may alias state_.position
  ResetResult r;
  state_ = AgentState{};
  state_.yaw = wrap_angle(yaw);
  const std::optional<Vec3f> snapped = query_.snap(position);
  if (snapped) {
    state_.position = *snapped;
    r.on_navmesh = true;
    r.snap_distance = static_cast<double>((*snapped - position).norm());
  } else {
    state_.position = position;
  }
  on_navmesh_ = r.on_navmesh;
  return r;
}

StepResult Simulator::step(Action action) {
  StepResult r;
  switch (action) {
    case Action::Stop:
      break;
    case Action::MoveForward: {
      const Vec3f start = state_.position;
      double distance = actions_.forward_step_size;
      Vec3d direction = state_.forward();
      if (noise_.forward_sigma > 0.0)
        distance *= std::max(0.0, 1.0 + noise_.forward_sigma * noise_rng_.normal());
      if (noise_.drift_sigma_deg > 0.0) {
        AgentState drifted = state_;
        drifted.yaw += deg2rad(noise_.drift_sigma_deg * noise_rng_.normal());
        direction = drifted.forward();
      }
      const Vec3f target = start + (distance * direction).cast<float>();
      const Vec3f end = query_.try_step(start, target, actions_.allow_sliding);
      const Vec3d moved = (end - start).cast<double>();
      const Vec3d commanded = (target - start).cast<double>();
      r.moved = moved.norm();
      r.collided = habitat_collided(moved.squaredNorm(), commanded.squaredNorm());
      state_.position = end;
      break;
    }
    case Action::TurnLeft:
    case Action::TurnRight: {
      double angle = actions_.turn_angle;
      if (noise_.turn_sigma_deg > 0.0) angle += noise_.turn_sigma_deg * noise_rng_.normal();
      const double sign = action == Action::TurnLeft ? 1.0 : -1.0;
      state_.yaw = wrap_angle(state_.yaw + sign * deg2rad(angle));
      break;
    }
    case Action::LookUp:
    case Action::LookDown: {
      const double lim = deg2rad(actions_.max_tilt);
      const double d = deg2rad(actions_.tilt_angle) * (action == Action::LookUp ? 1.0 : -1.0);
      state_.tilt = std::clamp(state_.tilt + d, -lim, lim);
      break;
    }
    default:
      throw UsageError("unknown action id " + std::to_string(static_cast<int>(action)));
  }
  return r;
}

}  // namespace beyond
