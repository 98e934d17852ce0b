#include <beyond/agents/planning_grid.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

void PlanningGrid::crop(const OccupancyMap& occupancy, const SemanticMap* semantic,
                        std::initializer_list<Cell> include, int margin, bool unknown_free) {
  const GridGeometry& g = occupancy.geometry();
  int r0 = occupancy.row_min(), r1 = occupancy.row_max();
  int c0 = occupancy.col_min(), c1 = occupancy.col_max();
  if (semantic != nullptr) {
    // Empty maps read row_min = INT_MAX, row_max = INT_MIN: min/max leave the others.
    r0 = std::min(r0, semantic->row_min());
    r1 = std::max(r1, semantic->row_max());
    c0 = std::min(c0, semantic->col_min());
    c1 = std::max(c1, semantic->col_max());
  }
  for (Cell c : include) {
    c.row = std::clamp(c.row, 0, g.size - 1);
    c.col = std::clamp(c.col, 0, g.size - 1);
    r0 = std::min(r0, c.row);
    r1 = std::max(r1, c.row);
    c0 = std::min(c0, c.col);
    c1 = std::max(c1, c.col);
  }
  row0_ = std::max(0, r0 - margin);
  col0_ = std::max(0, c0 - margin);
  r1 = std::min(g.size - 1, r1 + margin);
  c1 = std::min(g.size - 1, c1 + margin);
  blocked_.assign(r1 - row0_ + 1, c1 - col0_ + 1, 0);
  const auto& cells = occupancy.cells();
  constexpr auto kObstacle = static_cast<uint8_t>(CellState::Obstacle);
  constexpr auto kUnknown = static_cast<uint8_t>(CellState::Unknown);
  for (int r = 0; r < blocked_.rows; ++r)
    for (int c = 0; c < blocked_.cols; ++c) {
      const uint8_t s = cells[g.index({r + row0_, c + col0_})];
      blocked_(r, c) = s == kObstacle || (!unknown_free && s == kUnknown);
    }
}

void PlanningGrid::inflate(double radius_cells) {
  inflater_.run(blocked_, radius_cells, inflated_);
}

void PlanningGrid::clearance(double radius_cells, double inflation_cells) {
  if (radius_cells > inflation_cells)
    inflater_.run(blocked_, radius_cells, clear_);
  else
    clear_ = inflated_;
}

void PlanningGrid::free_disc(const Cell& local, int radius_cells) {
  for (int dr = -radius_cells; dr <= radius_cells; ++dr)
    for (int dc = -radius_cells; dc <= radius_cells; ++dc) {
      const Cell q{local.row + dr, local.col + dc};
      if (inflated_.inside(q) && dr * dr + dc * dc <= radius_cells * radius_cells)
        inflated_[q] = blocked_[q];
    }
}

void PlanningGrid::prepare_around_agent(const OccupancyMap& occupancy, const SemanticMap* semantic,
                                        const Cell& agent, double inflation_m, double clearance_m) {
  constexpr int kMargin = 12;
  const double res = occupancy.geometry().resolution;
  crop(occupancy, semantic, {agent}, kMargin, /*unknown_free=*/true);
  inflate(inflation_m / res);
  clearance(clearance_m / res, inflation_m / res);
  // Let the agent leave an inflated zone it stands in: near it, only real obstacles block.
  const Cell me = local(agent);
  free_disc(me, static_cast<int>(std::ceil(inflation_m / res)));
  if (inflated_.inside(me)) inflated_[me] = 0;
  agent_front_.start(inflated_, {me}, from_agent_);
}

bool PlanningGrid::settle_agent_field_until(const Grid<uint8_t>& wanted) {
  for (int64_t cur; (cur = agent_front_.settle_next()) >= 0;) {
    if (!wanted.data[static_cast<size_t>(cur)]) continue;
    const float v = from_agent_.data[static_cast<size_t>(cur)];
    while (agent_front_.next_value() == v) agent_front_.settle_next();
    return true;
  }
  // Exhausted: also when a wanted cell had settled in an earlier call (its value is final).
  for (size_t i = 0; i < wanted.data.size(); ++i)
    if (wanted.data[i] && std::isfinite(from_agent_.data[i])) return true;
  return false;
}

}  // namespace beyond

namespace beyond {

void PlanningGrid::settle_agent_field_all(const Grid<uint8_t>& wanted, size_t count) {
  size_t settled = 0;
  for (size_t i = 0; i < wanted.data.size(); ++i)
    settled += wanted.data[i] && std::isfinite(from_agent_.data[i]);
  for (int64_t cur; settled < count && (cur = agent_front_.settle_next()) >= 0;)
    settled += wanted.data[static_cast<size_t>(cur)];
}

}  // namespace beyond
