#include <beyond/agents/greedy_follower.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Best {
  double distance;
  int length = std::numeric_limits<int>::max();
  Action first = Action::Stop;
};

void dfs(const GreedyFollower& f, const AgentState& s, int depth, int len, Action first,
         Best& best) {
  static const Action kMoves[3] = {Action::MoveForward, Action::TurnLeft, Action::TurnRight};
  if (depth == 0) return;
  for (Action a : kMoves) {
    const AgentState n = f.simulate(s, a);
    const Action head = len == 0 ? a : first;
    if (a == Action::MoveForward) {
      const double d = f.distance(n.position);
      if (d < best.distance - 1e-9 ||
          (d <= best.distance + 1e-9 && d < kInf && len + 1 < best.length)) {
        best.distance = std::min(best.distance, d);
        best.length = len + 1;
        best.first = head;
      }
    }
    dfs(f, n, depth - 1, len + 1, head, best);
  }
}
}  // namespace

std::optional<Action> GreedyFollower::search(const AgentState& s, double current, int depth) const {
  Best best{current};
  dfs(*this, s, depth, 0, Action::Stop, best);
  if (best.distance < current - 1e-9) return best.first;
  return std::nullopt;
}

std::optional<Action> GreedyFollower::scan(const AgentState& s, double current) const {
  const int n_turns = std::max(1, static_cast<int>(std::lround(360.0 / turn_angle)));
  double best_turn = current;
  int best_k = 0;
  for (int k = 1; k < n_turns; ++k) {
    AgentState t = s;
    const bool left = k <= n_turns / 2;
    for (int i = 0; i < (left ? k : n_turns - k); ++i)
      t = simulate(t, left ? Action::TurnLeft : Action::TurnRight);
    const double d = distance(simulate(t, Action::MoveForward).position);
    if (d < best_turn - 1e-9) {
      best_turn = d;
      best_k = k;
    }
  }
  if (best_k == 0) return std::nullopt;
  return best_k <= n_turns / 2 ? Action::TurnLeft : Action::TurnRight;
}

std::optional<Action> GreedyFollower::step(const AgentState& s, double current, int depth) const {
  if (auto a = search(s, current, depth)) return a;
  return scan(s, current);
}

}  // namespace beyond
