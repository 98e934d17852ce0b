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
  for (int r = 0; r < blocked_.rows; ++r) {
    const uint8_t* src = cells.data() + g.index({r + row0_, col0_});
    uint8_t* dst = &blocked_(r, 0);
    if (unknown_free)
      for (int c = 0; c < blocked_.cols; ++c) dst[c] = src[c] == kObstacle;
    else
      for (int c = 0; c < blocked_.cols; ++c) dst[c] = src[c] == kObstacle || src[c] == kUnknown;
  }
}

void PlanningGrid::inflate(double radius_cells) {
  inflater_.run(blocked_, radius_cells, inflated_);
}

void PlanningGrid::clearance(double radius_cells, double inflation_cells) {
  if (radius_cells > inflation_cells)
    clear_inflater_.run(blocked_, radius_cells, clear_);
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
  agent_ = agent;
  kept_state_ = 0;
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

std::optional<std::vector<Cell>> PlanningGrid::path_from_agent(const Cell& local_goal) {
  if (!inflated_.inside(local_goal) || inflated_[local_goal] != 0) return std::nullopt;
  if (const auto g = kept_goal(); g && *g == global(local_goal)) {
    const Cell me = local(agent_);
    std::vector<Cell> path{me};
    for (size_t i = kept_at_; i < kept_.size(); ++i)
      if (const Cell c = local(kept_[i]); !(c == me)) path.push_back(c);
    return path;
  }
  const size_t goal = inflated_.index(local_goal);
  while (!std::isfinite(from_agent_.data[goal]))
    if (agent_front_.settle_next() < 0) return std::nullopt;
  auto path = descend(from_agent_, inflated_, local_goal);
  if (!path) return path;
  std::reverse(path->begin(), path->end());
  kept_.clear();
  for (const Cell& c : *path) kept_.push_back(global(c));
  kept_at_ = 0;
  kept_state_ = 1;
  kept_length_ = from_agent_.data[goal];
  return path;
}

std::optional<Cell> PlanningGrid::kept_goal() {
  if (kept_state_ == 0) kept_state_ = check_kept() ? 1 : 2;
  if (kept_state_ != 1) return std::nullopt;
  return kept_.back();
}

void PlanningGrid::forget_path() {
  kept_.clear();
  kept_state_ = 2;
}

bool PlanningGrid::check_kept() {
  if (kept_.size() < 2) return false;
  const Cell me = local(agent_);
  // The farthest of the next cells near the agent and in its line of sight.
  constexpr size_t kWindow = 40;
  constexpr double kNear = 2.0;
  std::optional<size_t> join;
  for (size_t i = 0; i < kWindow && i < kept_.size(); ++i) {
    const Cell c = local(kept_[i]);
    if (std::hypot(c.row - me.row, c.col - me.col) <= kNear && inflated_.inside(c) &&
        line_of_sight(inflated_, me, c))
      join = i;
  }
  if (!join) return false;
  double length = std::hypot(local(kept_[*join]).row - me.row, local(kept_[*join]).col - me.col);
  for (size_t i = *join; i < kept_.size(); ++i) {
    const Cell c = local(kept_[i]);
    if (!inflated_.inside(c) || inflated_[c] != 0) return false;
    if (i > *join)
      length += std::hypot(c.row - local(kept_[i - 1]).row, c.col - local(kept_[i - 1]).col);
  }
  // The agent advanced along the path: drop what lies behind it.
  kept_.erase(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(*join));
  kept_at_ = 0;
  kept_length_ = length;
  return true;
}

}  // namespace beyond
