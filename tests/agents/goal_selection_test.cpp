// The goal selector "nearest-target" on hand-made maps: approach cells (nearest by fast marching,
// not by straight line; clearance), the frontier choice (nearest or largest), and its STOP rule.
#include <beyond/agents/modules.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace beyond;

namespace {

/// A map module whose occupancy and target cells the test writes by hand.
class HandMap : public MapModule {
 public:
  HandMap() : occupancy_(OccupancyConfig{GridGeometry{64, 0.1}}) {}
  void reset(const EpisodeInfo&) override {}
  ForwardOutcome update(const Frame*, const MapPose&, Action) override {
    return ForwardOutcome::kNotForward;
  }
  SensorMask sensors() const override { return kSensorNone; }
  OccupancyMap& occupancy() override { return occupancy_; }
  const SemanticMap* semantic() const override { return nullptr; }
  const std::vector<Cell>& target_cells() const override { return targets; }

  void fill(int r0, int r1, int c0, int c1, CellState s) {
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) occupancy_.set({r, c}, s);
  }
  std::vector<Cell> targets;

 private:
  OccupancyMap occupancy_;
};

/// One selection by `config` with the agent at map (x, z).
struct Selection {
  GoalChoice choice;
  Cell agent;
};
Selection select(HandMap& map, const NearestTargetConfig& config, double x = 0.0, double z = 0.0) {
  NearestTargetSelector selector(config);
  PlanningGrid grid;
  StepContext ctx;
  ctx.pose = MapPose{x, 0.0, z, 0.0, 0.0};
  ctx.map = &map;
  ctx.grid_ = &grid;
  ctx.inflation_ = 0.18;
  ctx.clearance_ = selector.clearance();
  Selection s{selector.select(ctx), map.occupancy().geometry().cell_of(x, z)};
  return s;
}

double cells_apart(const Cell& a, const Cell& b) {
  return std::hypot(a.row - b.row, a.col - b.col);
}

}  // namespace

TEST(GoalSelection, ApproachCellIsTheNearestByFastMarching) {
  HandMap map;
  map.fill(10, 54, 10, 54, CellState::Free);
  const Cell me = map.occupancy().geometry().cell_of(0, 0);
  ASSERT_EQ(me, (Cell{32, 32}));
  // A target 14 cells east of the agent.
  map.targets = {{32, 46}};
  NearestTargetConfig c;  // approach within 0.6 m: floor(0.6 / 0.1) cells
  const int rad = static_cast<int>(std::floor(c.approach_distance / 0.1));
  const Selection open = select(map, c);
  ASSERT_TRUE(open.choice.point);
  EXPECT_TRUE(open.choice.target);
  EXPECT_FALSE(open.choice.stop);
  EXPECT_EQ(*open.choice.point, (Cell{32, 46 - rad}));  // on the straight line, rad cells short
  // Every approach cell lies within the approach distance of the target, and every such cell
  // is one (the floor is free).
  int disc = 0;
  for (int dr = -rad; dr <= rad; ++dr)
    for (int dc = -rad; dc <= rad; ++dc) disc += dr * dr + dc * dc <= rad * rad;
  EXPECT_EQ(static_cast<int>(open.choice.cells.size()), disc);
  for (const Cell& a : open.choice.cells) EXPECT_LE(cells_apart(a, {32, 46}), rad);

  // A wall between agent and target, open only at its south end: the approach cell nearest by
  // fast marching is then on the south side, not the straight-line one behind the wall.
  map.fill(10, 44, 38, 38, CellState::Obstacle);
  const Selection walled = select(map, c);
  ASSERT_TRUE(walled.choice.point);
  EXPECT_TRUE(walled.choice.target);
  EXPECT_GT(walled.choice.point->row, 33) << walled.choice.point->row;  // came from the south
  EXPECT_GT(walled.choice.point->col, 38);                              // beyond the wall
  EXPECT_LE(cells_apart(*walled.choice.point, {32, 46}), rad);
}

TEST(GoalSelection, PredictedCellsKeepTheirClearance) {
  HandMap map;
  map.fill(10, 54, 10, 54, CellState::Free);
  map.fill(30, 34, 40, 40, CellState::Obstacle);  // a post just west of the target
  map.targets = {{32, 44}};
  NearestTargetConfig c;
  c.goal_clearance = 0.35;  // 3.5 cells: more than the 0.18 m inflation
  const Selection s = select(map, c);
  ASSERT_TRUE(s.choice.point);
  for (const Cell& a : s.choice.cells)
    for (int r = 30; r <= 34; ++r) EXPECT_GT(cells_apart(a, {r, 40}), 3.5);
  // Without the clearance more cells qualify, and the chosen one hugs the post.
  const Selection tight = select(map, NearestTargetConfig{});
  ASSERT_TRUE(tight.choice.point);
  EXPECT_GT(tight.choice.cells.size(), s.choice.cells.size());
  double nearest_post = 1e9;
  for (int r = 30; r <= 34; ++r)
    nearest_post = std::min(nearest_post, cells_apart(*tight.choice.point, {r, 40}));
  EXPECT_LT(nearest_post, 3.5);
}

namespace {

/// A corridor west (rows 30-34, cols 14-49) into a room east (rows 26-38, cols 50-54), walled,
/// open to the unknown at the corridor's west end (col 13) and the room's east side (col 55):
/// two frontier clusters, the small one nearer.
HandMap corridor_and_room() {
  HandMap map;
  map.fill(20, 44, 8, 58, CellState::Obstacle);
  map.fill(30, 34, 14, 49, CellState::Free);
  map.fill(26, 38, 50, 54, CellState::Free);
  map.fill(30, 34, 13, 13, CellState::Unknown);
  map.fill(26, 38, 55, 55, CellState::Unknown);
  return map;
}

}  // namespace

TEST(GoalSelection, FrontierChoiceNearestOrLargest) {
  HandMap map = corridor_and_room();
  NearestTargetConfig c;
  const Selection nearest = select(map, c, /*x=*/-0.4);  // agent at col 28
  ASSERT_EQ(nearest.agent, (Cell{32, 28}));
  ASSERT_TRUE(nearest.choice.point);
  EXPECT_FALSE(nearest.choice.target);
  EXPECT_EQ(nearest.choice.point->col, 14);  // the corridor's end, 14 cells away (the room: 26)
  for (const Cell& f : nearest.choice.cells) EXPECT_EQ(f.col, 14);
  c.frontier = "largest";
  const Selection largest = select(map, c, -0.4);
  ASSERT_TRUE(largest.choice.point);
  EXPECT_EQ(largest.choice.point->col, 54);  // the room's side: 13 cells against 5
  for (const Cell& f : largest.choice.cells) EXPECT_EQ(f.col, 54);
  // Frontier cells nearer than 0.8 m are the agent's own unseen footprint, never a goal.
  const Selection near_end = select(map, NearestTargetConfig{}, /*x=*/-1.5);  // col 17
  ASSERT_TRUE(near_end.choice.point);
  EXPECT_EQ(near_end.choice.point->col, 54);
  // Nothing left to explore: no point.
  map.fill(30, 34, 13, 13, CellState::Obstacle);
  map.fill(26, 38, 55, 55, CellState::Obstacle);
  EXPECT_FALSE(select(map, NearestTargetConfig{}, -0.4).choice.point);
}

TEST(GoalSelection, StopRuleWithinTheStopDistanceOfATarget) {
  HandMap map;
  map.fill(10, 54, 10, 54, CellState::Free);
  map.targets = {{32, 38}};  // 0.6 m east of the agent's cell centre
  NearestTargetConfig c;
  c.stop_distance = 0.7;
  EXPECT_EQ(select(map, c).choice.stop, StopReason::kTargetReached);
  c.stop_distance = 0.55;
  const Selection s = select(map, c);
  EXPECT_FALSE(s.choice.stop);
  EXPECT_TRUE(s.choice.point);
  // Without a stop distance the rule never fires (the navigation decides).
  c.stop_distance.reset();
  map.targets = {{32, 33}};
  EXPECT_FALSE(select(map, c).choice.stop);
}

TEST(GoalSelection, KeptApproachIsTheFreshChoiceWhileTheAgentFollowsItsPath) {
  HandMap map;
  map.fill(10, 54, 10, 54, CellState::Free);
  map.fill(24, 40, 38, 38, CellState::Obstacle);  // a wall between the agent and the target
  map.targets = {{32, 48}};
  NearestTargetConfig keep;  // keep_plan = true (the default)
  NearestTargetConfig fresh;
  fresh.keep_plan = false;
  NearestTargetSelector selector(keep);
  PlanningGrid grid;
  const GridGeometry& g = map.occupancy().geometry();
  Cell at = g.cell_of(0.0, 0.0);
  auto step = [&](const Cell& agent) {
    StepContext ctx;
    const Vec2d xz = g.center_of(agent);
    ctx.pose = MapPose{xz.x(), 0.0, xz.y(), 0.0, 0.0};
    ctx.map = &map;
    ctx.grid_ = &grid;
    ctx.inflation_ = 0.18;
    ctx.clearance_ = selector.clearance();
    GoalChoice c = selector.select(ctx);
    // What the planner does with it: the path from the agent (kept or fresh).
    std::optional<std::vector<Cell>> path;
    if (c.point) path = grid.path_from_agent(grid.local(*c.point));
    return std::make_pair(c, path);
  };
  int kept_steps = 0;
  for (int k = 0; k < 4; ++k) {
    const auto [choice, path] = step(at);
    ASSERT_TRUE(choice.point);
    ASSERT_TRUE(path);
    ASSERT_GE(path->size(), 2u);
    EXPECT_EQ(path->front(), grid.local(at));
    EXPECT_EQ(path->back(), grid.local(*choice.point));
    const Vec2d xz = g.center_of(at);
    const Selection f = select(map, fresh, xz.x(), xz.y());
    ASSERT_TRUE(f.choice.point);
    EXPECT_EQ(*choice.point, *f.choice.point) << "step " << k;
    // A kept step settles nothing: the agent's field does not reach the goal.
    if (k > 0 && !std::isfinite(grid.from_agent()[grid.local(*choice.point)])) ++kept_steps;
    at = grid.global((*path)[std::min<size_t>(2, path->size() - 1)]);  // two cells along it
  }
  EXPECT_EQ(kept_steps, 3);

  // An obstacle across the rest of the path: it is dropped, and the new one goes around.
  const auto [before, old_path] = step(at);
  ASSERT_TRUE(old_path);
  ASSERT_GE(old_path->size(), 5u);
  const Cell ahead = grid.global((*old_path)[old_path->size() / 2]);
  map.fill(ahead.row - 1, ahead.row + 1, ahead.col - 1, ahead.col + 1, CellState::Obstacle);
  const auto [after, new_path] = step(at);
  ASSERT_TRUE(after.point);
  ASSERT_TRUE(new_path);
  EXPECT_TRUE(std::isfinite(grid.from_agent()[grid.local(*after.point)]));  // planned afresh
  for (const Cell& c : *new_path) EXPECT_EQ(grid.inflated()[c], 0);
  const Vec2d xz = g.center_of(at);
  EXPECT_EQ(*after.point, *select(map, fresh, xz.x(), xz.y()).choice.point);

  // A target cell seen next to the agent: nearer than the kept goal, so it wins at once.
  map.targets.push_back({at.row + 8, at.col});
  const auto [near_choice, near_path] = step(at);
  ASSERT_TRUE(near_choice.point);
  EXPECT_LE(cells_apart(*near_choice.point, {at.row + 8, at.col}), 6.0);
  EXPECT_EQ(*near_choice.point, *select(map, fresh, xz.x(), xz.y()).choice.point);
}
