#pragma once
/// @file The greedy geodesic follower both oracles use: the `oracle` baseline (distance to the
/// object goal through the privileged handle) and the `oracle-follower` navigation of BEyond with
/// Oracle (navmesh path distance to its own point goal). One search, two distance functions.
#include <beyond/task/simulator.hpp>

#include <functional>
#include <optional>

namespace beyond {

/// How the follower moves and measures.
struct GreedyFollower {
  /// The state after an action, as the simulator would move.
  std::function<AgentState(const AgentState&, Action)> simulate;
  /// Distance to the goal from a point (+inf when unreachable).
  std::function<double(const Vec3f&)> distance;
  double turn_angle = 30.0;  ///< degrees

  /// Depth-first search over every {F, L, R} sequence of up to `depth` actions from `s`: the
  /// first action of the earliest (shortest, then F < L < R) sequence whose forward moves reach
  /// the smallest distance below `current`; nullopt when none gets closer.
  std::optional<Action> search(const AgentState& s, double current, int depth) const;
  /// Looks all around: the turn toward the heading whose single forward step gets closer than
  /// `current` (the nearest such heading, left first on ties); nullopt when none does.
  std::optional<Action> scan(const AgentState& s, double current) const;
  /// search() then scan().
  std::optional<Action> step(const AgentState& s, double current, int depth) const;
};

}  // namespace beyond
