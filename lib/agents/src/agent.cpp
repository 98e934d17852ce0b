#include <beyond/agents/agent.hpp>
#include <beyond/agents/greedy_follower.hpp>
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {
double deg_to_rad(double d) {
  return d * 3.14159265358979323846 / 180.0;
}
}  // namespace

Agent::~Agent() = default;

PrivilegedHandle::PrivilegedHandle(const NavTask& task) : task_(&task) {}

const AgentState& PrivilegedHandle::pose() const {
  ++usage_.pose;
  return task_->state();
}

GeodesicResult PrivilegedHandle::distance_to_goal() const {
  ++usage_.distance_to_goal;
  return task_->distance_to_goal();
}

std::optional<Vec3d> PrivilegedHandle::nearest_goal_point() const {
  ++usage_.nearest_goal_point;
  const GeodesicResult r = task_->distance_to_goal();
  if (!r.ok() || r.nearest_source < 0) return std::nullopt;
  return task_->goal_source_point(r.nearest_source);
}

GeodesicResult PrivilegedHandle::distance_from(const Vec3f& p) const {
  ++usage_.distance_from;
  return task_->distance_from(p);
}

double PrivilegedHandle::success_distance() const {
  return task_->success_distance();
}

std::optional<double> PrivilegedHandle::path_distance(const Vec3f& from, const Vec3f& to) const {
  ++usage_.path_distance;
  const PathResult r = task_->simulator().query().path(from, to, /*with_points=*/false);
  if (r.status != PathResult::Status::kOk) return std::nullopt;
  return r.length;
}

std::vector<Vec3f> PrivilegedHandle::path(const Vec3f& from, const Vec3f& to) const {
  ++usage_.path;
  PathResult r = task_->simulator().query().path(from, to);
  if (r.status != PathResult::Status::kOk) return {};
  return std::move(r.points);
}

bool PrivilegedHandle::is_navigable(const Vec3f& p) const {
  ++usage_.is_navigable;
  return task_->simulator().query().is_navigable(p);
}

const AgentState& PrivilegedHandle::start() const {
  ++usage_.start;
  return task_->start_state();
}

const ActionSpec& PrivilegedHandle::actions() const {
  return task_->simulator().actions();
}

AgentState PrivilegedHandle::simulate(const AgentState& s, Action action) const {
  ++usage_.simulate;
  return step(s, action);
}

AgentState PrivilegedHandle::step(const AgentState& s, Action action) const {
  const ActionSpec& a = actions();
  AgentState out = s;
  switch (action) {
    case Action::MoveForward: {
      const Vec3f target = s.position + (a.forward_step_size * s.forward()).cast<float>();
      out.position = task_->simulator().query().try_step(s.position, target, a.allow_sliding);
      break;
    }
    case Action::TurnLeft:
      out.yaw = wrap_angle(s.yaw + deg_to_rad(a.turn_angle));
      break;
    case Action::TurnRight:
      out.yaw = wrap_angle(s.yaw - deg_to_rad(a.turn_angle));
      break;
    default:
      break;
  }
  return out;
}

Action PrivilegedHandle::best_next_action(int depth) const {
  ++usage_.best_next_action;
  const GeodesicResult now = task_->distance_to_goal();
  if (!now.ok()) return Action::Stop;
  const double current = now.distance;
  if (current < success_distance()) return Action::Stop;
  GreedyFollower follower;
  follower.simulate = [this](const AgentState& s, Action a) { return step(s, a); };
  follower.distance = [this](const Vec3f& p) {
    const GeodesicResult r = task_->distance_from(p);
    return r.ok() ? r.distance : std::numeric_limits<double>::infinity();
  };
  follower.turn_angle = actions().turn_angle;
  const AgentState& here = task_->state();
  if (auto a = follower.step(here, current, depth)) return *a;
  // Stuck (typically wedged in a corner after collisions, where every single forward step is
  // blocked or leads away): a deeper search, which may first step away and then round the
  // obstacle. Only here, so it costs nothing on the usual steps (3^kDeep simulated states).
  constexpr int kDeep = 6;
  if (depth < kDeep)
    if (auto a = follower.search(here, current, kDeep)) return *a;
  return Action::Stop;  // cannot get closer than it is
}

}  // namespace beyond
