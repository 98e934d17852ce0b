// Goal selector "nearest-target" (modules.hpp, PRESETS.md): the approach cell of the seen target
// nearest to the agent by fast marching, else a frontier cluster; its STOP rule.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

const ParamTable<NearestTargetConfig>& nearest_target_table() {
  using C = NearestTargetConfig;
  static ParamTable<C> t = [] {
    ParamTable<C> r;
    r.choice("frontier", &C::frontier, {"nearest", "largest"},
             "which frontier cluster to explore while the target is unseen");
    add_target_rows(r);
    return r;
  }();
  return t;
}

namespace {

bool cell_less(const Cell& a, const Cell& b) {
  return a.row != b.row ? a.row < b.row : a.col < b.col;
}

/// True when a cell of `now` that is not in `before` (both sorted by cell_less) lies less than
/// `length` + `slack` cells from `me` in a straight line: a lower bound of its distance on the
/// agent's field, so only such a cell could be nearer than a kept path of that length.
bool nearer_new_cell(const Cell& me, const std::vector<Cell>& now, const std::vector<Cell>& before,
                     double length, int slack) {
  for (const Cell& c : now) {
    if (std::binary_search(before.begin(), before.end(), c, cell_less)) continue;
    if (std::hypot(c.row - me.row, c.col - me.col) - slack < length) return true;
  }
  return false;
}

}  // namespace

bool NearestTargetSelector::stop_rule(StepContext& ctx) const {
  const auto& targets = ctx.map->target_cells();
  if (!config_.stop_distance || targets.empty()) return false;
  const GridGeometry& g = ctx.map->occupancy().geometry();
  double dmin = std::numeric_limits<double>::infinity();
  for (const Cell& c : targets) {
    const Vec2d xz = g.center_of(c);
    dmin = std::min(dmin, std::hypot(xz.x() - ctx.pose.x, xz.y() - ctx.pose.z));
  }
  return dmin <= *config_.stop_distance;
}

bool NearestTargetSelector::approach(StepContext& ctx, GoalChoice& out) {
  const auto& targets = ctx.map->target_cells();
  if (targets.empty()) return false;
  PlanningGrid& grid = ctx.grid();
  const GridGeometry& g = ctx.map->occupancy().geometry();
  // Approach cells: cells off the clearance within approach_distance of a target cell; the
  // point is the one nearest on the agent's field (unreachable ones never are).
  const int rad = static_cast<int>(std::floor(config_.approach_distance / g.resolution));
  // out.cells: the candidates, once each, in target order. The agent's field as far as the
  // nearest candidate and its ties (all of it when none is reachable): the candidates settled
  // then read exact values, the others kUnreachable and cannot be nearer.
  wanted_.assign(grid.inflated().rows, grid.inflated().cols, 0);
  for (const Cell& t : targets) {
    const Cell tl = grid.local(t);
    for (int dr = -rad; dr <= rad; ++dr)
      for (int dc = -rad; dc <= rad; ++dc) {
        const Cell q{tl.row + dr, tl.col + dc};
        if (dr * dr + dc * dc > rad * rad || !wanted_.inside(q) || wanted_[q] || grid.clear()[q])
          continue;
        wanted_[q] = 1;
        out.cells.push_back(grid.global(q));
      }
  }
  sorted_ = targets;
  std::sort(sorted_.begin(), sorted_.end(), cell_less);
  const bool keep = config_.keep_plan && keep_approach(ctx, sorted_, rad);
  seen_targets_.swap(sorted_);
  if (!keep) grid.settle_agent_field_until(wanted_);
  if (keep) {
    out.point = grid.kept_goal();
    out.target = true;
    return true;
  }
  float best = kUnreachable;
  for (const Cell& c : out.cells) {
    const float d = grid.from_agent()[grid.local(c)];
    if (d < best) {
      best = d;
      out.point = c;
    }
  }
  if (out.point) {
    out.target = true;
    // Kept for the next steps (and the planner's path this step): a descent, the field is there.
    if (config_.keep_plan) grid.path_from_agent(grid.local(*out.point));
    return true;
  }
  out.cells.clear();
  return false;
}

bool NearestTargetSelector::keep_approach(StepContext& ctx, const std::vector<Cell>& sorted_targets,
                                          int rad) {
  PlanningGrid& grid = ctx.grid();
  const auto goal = grid.kept_goal();
  if (!goal) return false;
  const Cell gl = grid.local(*goal);
  if (!wanted_.inside(gl) || !wanted_[gl]) return false;  // not an approach cell (any more)
  // A target cell seen since could give a nearer approach cell: not when it lies farther (in a
  // straight line, a lower bound of the distance on the field) than the kept path is long.
  const GridGeometry& g = ctx.map->occupancy().geometry();
  const Cell me = g.cell_of(ctx.pose.x, ctx.pose.z);
  return !nearer_new_cell(me, sorted_targets, seen_targets_, grid.kept_length(), rad);
}

void NearestTargetSelector::frontier(StepContext& ctx, GoalChoice& out) {
  PlanningGrid& grid = ctx.grid();
  OccupancyMap& occ = ctx.map->occupancy();
  const GridGeometry& g = occ.geometry();
  const Cell me = g.cell_of(ctx.pose.x, ctx.pose.z);
  // Frontiers, 0.8 m away at least (nearer ones are the edge of the agent's unseen footprint).
  const auto clusters = occ.frontier_clusters(config_.min_frontier_size);
  const bool largest = config_.frontier == "largest";
  auto eligible_cell = [&](const Cell& c) { return eligible_frontier_cell(grid, g, me, c); };
  // The agent's field only as far as needed. "nearest" wants the smallest distance to an
  // eligible cell: settling up to the nearest one and its ties gives every value the choice
  // below reads exactly (farther cells read unreachable and cannot win). "largest" may pick a
  // far cluster: the whole field.
  if (largest) {
    grid.finish_agent_field();
  } else {
    wanted_.assign(grid.inflated().rows, grid.inflated().cols, 0);
    sorted_.clear();
    for (const auto& cl : clusters)
      for (const Cell& c : cl.cells) {
        const Cell l = grid.local(c);
        if (!eligible_cell(c)) continue;
        wanted_[l] = 1;
        sorted_.push_back(c);
      }
    std::sort(sorted_.begin(), sorted_.end(), cell_less);
    // The kept goal while it is still an eligible frontier cell on a valid path, and no cell
    // that became eligible since can be nearer (as for the approach cells).
    const auto kept = config_.keep_plan ? grid.kept_goal() : std::nullopt;
    const bool keep = kept && wanted_[grid.local(*kept)] &&
                      !nearer_new_cell(me, sorted_, eligible_, grid.kept_length(), 0);
    eligible_.swap(sorted_);
    if (keep) {
      for (const auto& cl : clusters)
        if (std::binary_search(cl.cells.begin(), cl.cells.end(), *kept, cell_less)) {
          append_eligible(grid, g, me, cl.cells, out.cells);
          break;
        }
      out.point = kept;
      return;
    }
    grid.settle_agent_field_until(wanted_);
  }
  float best = kUnreachable;
  for (const auto& cl : clusters) {
    std::optional<Cell> nearest;
    float nd = kUnreachable;
    std::vector<Cell> eligible;
    for (const Cell& c : cl.cells) {
      if (!eligible_cell(c)) continue;
      eligible.push_back(c);
      const float d = grid.from_agent()[grid.local(c)];
      if (d < nd) {
        nd = d;
        nearest = c;
      }
    }
    if (!nearest) continue;
    // Clusters come largest first: "largest" takes the first with a reachable cell.
    const bool better = largest ? !out.point : nd < best;
    if (better) {
      best = nd;
      out.point = nearest;
      out.cells = std::move(eligible);
    }
  }
  // Kept for the next steps (and the planner's path this step).
  if (!largest && config_.keep_plan && out.point) grid.path_from_agent(grid.local(*out.point));
}

bool NearestTargetSelector::eligible_frontier_cell(const PlanningGrid& grid, const GridGeometry& g,
                                                   const Cell& me, const Cell& c) {
  const Cell l = grid.local(c);
  return grid.from_agent().inside(l) && !grid.clear()[l] &&
         std::hypot(c.row - me.row, c.col - me.col) >= 0.8 / g.resolution;
}

void NearestTargetSelector::append_eligible(const PlanningGrid& grid, const GridGeometry& g,
                                            const Cell& me, const std::vector<Cell>& cells,
                                            std::vector<Cell>& out) {
  for (const Cell& c : cells)
    if (eligible_frontier_cell(grid, g, me, c)) out.push_back(c);
}

GoalChoice NearestTargetSelector::select(StepContext& ctx) {
  GoalChoice out;
  PlanningGrid& grid = ctx.grid();  // both the rule's caller and the choices plan on this grid
  if (!config_.keep_plan) grid.forget_path();
  if (stop_rule(ctx)) {
    out.stop = StopReason::kTargetReached;
    return out;
  }
  if (!approach(ctx, out)) frontier(ctx, out);
  return out;
}

namespace {
[[maybe_unused]] const bool kRegisteredGoalNearestTarget =
    register_module<GoalSelector, NearestTargetSelector>(
        "nearest-target",
        "the seen target's approach cell nearest by fast marching, else the nearest (or largest) "
        "frontier; the classical stand-in for the thesis' goal network",
        nearest_target_table());
}  // namespace

}  // namespace beyond
