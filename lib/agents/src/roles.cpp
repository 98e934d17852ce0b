// Shared pieces of the role interfaces (roles.hpp): stop reasons, the step context's planning
// grid, the temporal-consistency rule.
#include <beyond/agents/roles.hpp>

namespace beyond {

TimedAgent::~TimedAgent() = default;
NavigationOracle::~NavigationOracle() = default;
GoalSelector::~GoalSelector() = default;
RecoveryModule::~RecoveryModule() = default;
Navigator::~Navigator() = default;

namespace {
struct StopName {
  StopReason reason;
  const char* name;
};
constexpr StopName kStopNames[] = {
    {StopReason::kNone, ""},
    {StopReason::kArrived, "arrived"},
    {StopReason::kClosest, "closest"},
    {StopReason::kAbort, "abort"},
    {StopReason::kNonNavigableGoal, "non-navigable-goal"},
    {StopReason::kUnreachableGoal, "unreachable-goal"},
    {StopReason::kTargetReached, "target-reached"},
    {StopReason::kNothingToExplore, "nothing-to-explore"},
};
}  // namespace

const char* to_string(StopReason r) {
  for (const auto& n : kStopNames)
    if (n.reason == r) return n.name;
  return "";
}

std::optional<StopReason> stop_reason_from_string(const std::string& s) {
  for (const auto& n : kStopNames)
    if (s == n.name) return n.reason;
  return std::nullopt;
}

PlanningGrid& StepContext::grid() {
  if (!grid_ready_) {
    const OccupancyMap& occ = map->occupancy();
    grid_->prepare_around_agent(occ, map->semantic(), occ.geometry().cell_of(pose.x, pose.z),
                                inflation_, clearance_);
    grid_ready_ = true;
  }
  return *grid_;
}

void TemporalConsistency::reset() {
  sum_ = Vec2d::Zero();
  count_ = 0;
  goal_.reset();
  replaced_ = false;
}

void TemporalConsistency::force() {
  if (count_ == 0) return;
  goal_ = sum_ / static_cast<double>(count_);
  replaced_ = true;
}

Vec2d TemporalConsistency::update(int t, const Vec2d& p, const Vec2d& agent,
                                  double success_distance) {
  sum_ += p;
  ++count_;
  const bool periodic = period_ > 0 && t % period_ == 0;
  const bool near = goal_ && (agent - *goal_).norm() < success_distance;
  replaced_ = !goal_ || periodic || near;
  if (replaced_) goal_ = sum_ / static_cast<double>(count_);
  return *goal_;
}

}  // namespace beyond
