// Goal selector "nearest-target" (modules.hpp, PRESETS.md): the approach cell of the seen target
// nearest to the agent by fast marching, else a frontier cluster; its STOP rule.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <cmath>
#include <limits>

namespace beyond {

const ParamTable<NearestTargetConfig>& nearest_target_table() {
  using C = NearestTargetConfig;
  static const ParamTable<C> t =
      ParamTable<C>()
          .choice("frontier", &C::frontier, {"nearest", "largest"},
                  "which frontier cluster to explore while the target is unseen")
          .integer("min_frontier_size", &C::min_frontier_size, 1, 1000, "cells",
                   "smallest frontier cluster considered")
          .number("approach_distance", &C::approach_distance, 0.05, 1.5, "m",
                  "approach points lie within this of a target cell")
          .number("goal_clearance", &C::goal_clearance, 0, 1, "m",
                  "predicted cells keep this from mapped obstacles")
          .optional_number("stop_distance", &C::stop_distance, 0, 2, "m",
                           "STOP within this map distance of a target cell (null: never; the "
                           "navigation decides)",
                           /*lo_open=*/true);
  return t;
}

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
  // Approach cells: free, reachable cells within approach_distance of a target cell.
  const int rad = static_cast<int>(std::floor(config_.approach_distance / g.resolution));
  // The agent's field as far as the farthest candidate (all of it when one is unreachable):
  // every value read below is then exact.
  wanted_.assign(grid.inflated().rows, grid.inflated().cols, 0);
  size_t candidates = 0;
  for (const Cell& t : targets) {
    const Cell tl = grid.local(t);
    for (int dr = -rad; dr <= rad; ++dr)
      for (int dc = -rad; dc <= rad; ++dc) {
        const Cell q{tl.row + dr, tl.col + dc};
        if (dr * dr + dc * dc > rad * rad || !wanted_.inside(q) || wanted_[q] || grid.clear()[q])
          continue;
        wanted_[q] = 1;
        ++candidates;
      }
  }
  grid.settle_agent_field_all(wanted_, candidates);
  mark_.assign(grid.inflated().rows, grid.inflated().cols, 0);
  for (const Cell& t : targets) {
    const Cell tl = grid.local(t);
    for (int dr = -rad; dr <= rad; ++dr)
      for (int dc = -rad; dc <= rad; ++dc) {
        const Cell q{tl.row + dr, tl.col + dc};
        if (dr * dr + dc * dc > rad * rad || !mark_.inside(q) || mark_[q]) continue;
        if (grid.clear()[q] || !std::isfinite(grid.from_agent()[q])) continue;
        mark_[q] = 1;
        out.cells.push_back(grid.global(q));
      }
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
    return true;
  }
  out.cells.clear();
  return false;
}

void NearestTargetSelector::frontier(StepContext& ctx, GoalChoice& out) {
  PlanningGrid& grid = ctx.grid();
  OccupancyMap& occ = ctx.map->occupancy();
  const GridGeometry& g = occ.geometry();
  const Cell me = g.cell_of(ctx.pose.x, ctx.pose.z);
  // Frontiers, 0.8 m away at least (nearer ones are the edge of the agent's unseen footprint).
  const auto clusters = occ.frontier_clusters(config_.min_frontier_size);
  const double min_cells = 0.8 / g.resolution;
  const bool largest = config_.frontier == "largest";
  auto eligible_cell = [&](const Cell& c, const Cell& l) {
    return grid.from_agent().inside(l) && !grid.clear()[l] &&
           std::hypot(c.row - me.row, c.col - me.col) >= min_cells;
  };
  // The agent's field only as far as needed. "nearest" wants the smallest distance to an
  // eligible cell: settling up to the nearest one and its ties gives every value the choice
  // below reads exactly (farther cells read unreachable and cannot win). "largest" may pick a
  // far cluster: the whole field.
  if (largest) {
    grid.finish_agent_field();
  } else {
    wanted_.assign(grid.inflated().rows, grid.inflated().cols, 0);
    for (const auto& cl : clusters)
      for (const Cell& c : cl.cells) {
        const Cell l = grid.local(c);
        if (eligible_cell(c, l)) wanted_[l] = 1;
      }
    grid.settle_agent_field_until(wanted_);
  }
  float best = kUnreachable;
  for (const auto& cl : clusters) {
    std::optional<Cell> nearest;
    float nd = kUnreachable;
    std::vector<Cell> eligible;
    for (const Cell& c : cl.cells) {
      const Cell l = grid.local(c);
      if (!eligible_cell(c, l)) continue;
      eligible.push_back(c);
      const float d = grid.from_agent()[l];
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
}

GoalChoice NearestTargetSelector::select(StepContext& ctx) {
  GoalChoice out;
  ctx.grid();  // both the rule's caller and the choices plan on this step's grid
  if (stop_rule(ctx)) {
    out.stop = StopReason::kTargetReached;
    return out;
  }
  if (!approach(ctx, out)) frontier(ctx, out);
  return out;
}

namespace {
[[maybe_unused]] const bool kRegistered = register_module<GoalSelector, NearestTargetSelector>(
    "nearest-target",
    "the seen target's approach cell nearest by fast marching, else the nearest (or largest) "
    "frontier; the classical stand-in for the thesis' goal network",
    nearest_target_table());
}  // namespace

}  // namespace beyond
