#pragma once
/// @file The modular agent (agent module "modular"): the loop that calls one module of each role
/// (roles.hpp) per step. The thesis' BEyond with Oracle (`beyond-oracle`), our `frontier` and the
/// thesis' EXchangeable (`exchangeable`) are presets of it (lib/agents/presets/*.json); a user's
/// preset composes the registered modules in any other way (lib/agents/PRESETS.md).
///
/// Preset params (every key optional; a module key takes its name or {"type": name, <params>}):
///   perception, depth, localisation, map, goal_selector, navigation, recovery: modules;
///   temporal_consistency: false | true | {"period": [1, 500] (8)} (the thesis' rule on point
///     goals: the goal becomes the mean of all predictions when t mod period == 0 or when the
///     agent is within the success distance of the current goal);
///   look_around: bool (false): turn a full circle before anything else.
///
/// One step (act()):
///  1. the goal selector checks the observation (a point goal for "point-goal");
///  2. localisation: the pose estimate from the GPS+Compass reading;
///  3. perception and depth modules turn the frame into what the pipeline sees (a copy only when
///     one of them changes it);
///  4. the map integrates it (collision marking when a forward step did not move);
///  5. look_around turns; a disabled map ("none") only turns;
///  6. goal selection: a STOP from its rule, or a goal choice (the temporal rule applies to its
///     point);
///  7. navigation: the action toward it (the recovery module when stuck); nothing to navigate to:
///     turn left, and STOP ("nothing-to-explore") after a full turn without a goal.
#include <beyond/agents/roles.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// The modules of one modular agent and its loop parameters.
struct ModularParts {
  std::unique_ptr<SemanticPerception> perception;
  std::unique_ptr<DepthPerception> depth;
  std::unique_ptr<Localiser> localisation;
  std::unique_ptr<MapModule> map;
  std::unique_ptr<GoalSelector> goal_selector;
  std::unique_ptr<Navigator> navigation;
  std::unique_ptr<RecoveryModule> recovery;
  bool temporal_consistency = false;
  int period = 8;
  bool look_around = false;
};

/// The parts of a preset's params (see the file comment); InputError naming
/// "params.<key>[.<field>]" for unknown modules or keys, wrong types, values out of range and
/// incompatible modules.
ModularParts modular_parts(const json& params, const std::string& file);

class ModularAgent : public Agent, public TimedAgent {
 public:
  explicit ModularAgent(ModularParts parts);
  void reset(const EpisodeInfo& info, uint64_t seed) override;
  /// act_with(obs, the navigation part of obs.privileged when granted).
  Action act(const Observation& obs) override;
  /// One step with an explicit navigation oracle (tests pass a recording one); nullptr: none.
  Action act_with(const Observation& obs, const NavigationOracle* oracle);
  AgentNeeds needs() const override;
  const ModuleTimes& module_times() const override { return times_; }
  void clear_module_times() override { times_ = ModuleTimes{}; }

  /// Introspection for tests and tools.
  MapModule& map() { return *parts_.map; }
  const MapModule& map() const { return *parts_.map; }
  const OccupancyMap& occupancy_map() const { return parts_.map->occupancy(); }
  const SemanticMap& semantic_map() const { return *parts_.map->semantic(); }
  const MapPose& pose() const { return pose_; }
  /// The current point goal (map x, z), if any.
  std::optional<Vec2d> goal() const { return goals_.goal; }
  bool target_seen() const { return !parts_.map->target_cells().empty(); }
  /// Why the last STOP was chosen (kNone before any).
  StopReason stop_reason() const { return stop_reason_; }
  /// The recovery behaviours run in this episode, in order.
  const std::vector<std::string>& recoveries() const { return parts_.recovery->log(); }
  const ModularParts& parts() const { return parts_; }

 private:
  Action remember(Action a);
  Action stop(StopReason r);
  Action plan(StepContext& ctx, int n_turns);

  ModularParts parts_;
  EpisodeInfo info_;
  std::vector<std::string> labels_;
  Frame perceived_;
  PlanningGrid grid_;
  GoalState goals_;
  MapPose pose_;
  Action last_action_ = Action::Stop;
  int turns_done_ = 0;
  int idle_turns_ = 0;
  StopReason stop_reason_ = StopReason::kNone;
  ModuleTimes times_;
};

}  // namespace beyond
