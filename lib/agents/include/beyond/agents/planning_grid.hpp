#pragma once
/// @file The planning grid of a modular agent: its occupancy map cropped to the region that
/// matters (the known cells, the agent, the goal, plus a margin), the blocked cells (obstacles,
/// and unknown cells unless they count as free), their inflation by the agent's clearance, a
/// second inflation for goal clearance, and the freeing of the agent's own surroundings so it
/// can leave an inflated zone it stands in. Every planner of lib/agents prepares its grid here.
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/planners.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <initializer_list>

namespace beyond {

class PlanningGrid {
 public:
  /// Crops `occupancy` to the bounding box of its known cells, of `semantic`'s (when given) and
  /// of `include` (each clamped into the map), grown by `margin` cells and clamped to the map.
  /// blocked() = obstacle cells (and unknown ones unless unknown_free).
  void crop(const OccupancyMap& occupancy, const SemanticMap* semantic,
            std::initializer_list<Cell> include, int margin, bool unknown_free);
  /// inflated() = blocked() dilated by `radius_cells`.
  void inflate(double radius_cells);
  /// clear() = blocked() dilated by `radius_cells` when that exceeds `inflation_cells`, else a
  /// copy of inflated() (the cells a predicted goal may lie on).
  void clearance(double radius_cells, double inflation_cells);
  /// Inside the disc of `radius_cells` around `local` (local cell), only real obstacles block.
  void free_disc(const Cell& local, int radius_cells);
  /// The whole pipeline of the map-based ObjectNav pipelines: crop to the known region of both
  /// maps and the agent (margin 12 cells, unknown free), inflate, clearance, free the agent's
  /// disc of the inflation radius and its own cell, and start the agent's fast-marching front
  /// (from_agent(): settled lazily, see below).
  void prepare_around_agent(const OccupancyMap& occupancy, const SemanticMap* semantic,
                            const Cell& agent, double inflation_m, double clearance_m);

  Cell local(const Cell& map_cell) const { return {map_cell.row - row0_, map_cell.col - col0_}; }
  Cell global(const Cell& local_cell) const {
    return {local_cell.row + row0_, local_cell.col + col0_};
  }
  int row0() const { return row0_; }
  int col0() const { return col0_; }
  const Grid<uint8_t>& blocked() const { return blocked_; }
  Grid<uint8_t>& inflated() { return inflated_; }
  const Grid<uint8_t>& inflated() const { return inflated_; }
  const Grid<uint8_t>& clear() const { return clear_; }
  /// The agent's fast-marching distance on inflated(), as far as it has been settled: cells
  /// settle in increasing (value, index) order, every settled value is exact, the others read
  /// kUnreachable. finish_agent_field() settles it all.
  const Grid<float>& from_agent() const { return from_agent_; }
  void finish_agent_field() { agent_front_.finish(); }
  /// Settles the agent's field until a cell marked in `wanted` (same size as the grid) is
  /// settled, and then every cell of that same value (ties): all cells nearer than the nearest
  /// wanted cell, and all wanted cells at its distance, then read their exact values. False when
  /// no wanted cell is reachable (the field is then complete).
  bool settle_agent_field_until(const Grid<uint8_t>& wanted);
  /// Settles the agent's field until all `count` cells marked in `wanted` are settled (or the
  /// front is exhausted: the unreachable ones then read kUnreachable, exactly).
  void settle_agent_field_all(const Grid<uint8_t>& wanted, size_t count);
  FastMarching& fast_marching() { return fm_; }

 private:
  int row0_ = 0, col0_ = 0;
  Grid<uint8_t> blocked_, inflated_, clear_;
  Grid<float> from_agent_;
  Inflater inflater_;         ///< buffers reused step after step
  FastMarching fm_;           ///< likewise
  FastMarching agent_front_;  ///< the agent's field, settled on demand
};

}  // namespace beyond
