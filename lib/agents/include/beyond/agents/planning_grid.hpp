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
  /// The path from the agent's cell to `local_goal` (a local cell): steepest descent on the
  /// agent's field from the goal, reversed (agent first, goal last). The field is settled as far
  /// as the goal first (nothing more when it already is), so one field serves both the goal
  /// choice and the path. nullopt when the goal is outside, blocked in inflated() or unreachable.
  /// Path reuse: the path is kept (map cells) for later steps. When this step's kept_goal() is
  /// `local_goal`, the path is the kept one's remainder from the agent instead (no settling).
  std::optional<std::vector<Cell>> path_from_agent(const Cell& local_goal);

  /// The goal (map cell) of the path kept from an earlier path_from_agent() when that path still
  /// leads there on this step's grid: the agent's cell within 2 cells (Euclidean) of one of its
  /// next 40 cells and in line of sight of it on inflated(), and every cell from there on free in
  /// inflated(). nullopt otherwise (or when nothing is kept). Checked once per prepared grid.
  std::optional<Cell> kept_goal();
  /// The length (cells) of the kept remainder, from the agent; valid after kept_goal() gave a
  /// goal.
  double kept_length() const { return kept_length_; }
  /// Drops the kept path (a new episode, or a selector that replans every step).
  void forget_path();
  FastMarching& fast_marching() { return fm_; }

 private:
  bool check_kept();
  int row0_ = 0, col0_ = 0;
  Cell agent_;              ///< the agent's map cell of the prepared grid
  std::vector<Cell> kept_;  ///< the kept path (map cells), agent first
  size_t kept_at_ = 0;      ///< where the agent joins it (this step, when valid)
  int kept_state_ = 0;      ///< 0 not checked on this grid, 1 valid, 2 not
  double kept_length_ = 0.0;
  Grid<uint8_t> blocked_, inflated_, clear_;
  Grid<float> from_agent_;
  /// One per grid it fills: each recomputes only around the cells blocked() changed in since
  /// its last call (same window and radius), so a step that adds few obstacles costs little.
  IncrementalInflater inflater_, clear_inflater_;
  FastMarching fm_;           ///< buffers reused step after step
  FastMarching agent_front_;  ///< the agent's field, settled on demand
};

}  // namespace beyond
