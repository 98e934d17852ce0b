// Planners on hand-made grids: A* shortest lengths (8-connected, sqrt 2 diagonals, no corner
// cutting), no path, inflation closing a narrow gap, fast-marching distances, descent, line of
// sight and waypoints, and the local step chooser.
#include <beyond/mapping/planners.hpp>

#include <gtest/gtest.h>

#include <random>

#include <cmath>

namespace beyond {
namespace {

const double kS2 = std::sqrt(2.0);

double path_length(const std::vector<Cell>& p) {
  double len = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    const int dr = std::abs(p[i].row - p[i - 1].row), dc = std::abs(p[i].col - p[i - 1].col);
    EXPECT_LE(dr, 1);
    EXPECT_LE(dc, 1);
    EXPECT_GT(dr + dc, 0);
    len += (dr && dc) ? kS2 : 1.0;
  }
  return len;
}

void expect_free_path(const std::vector<Cell>& p, const Grid<uint8_t>& g) {
  for (size_t i = 1; i < p.size(); ++i) {
    ASSERT_EQ(g[p[i]], 0);
    const int dr = p[i].row - p[i - 1].row, dc = p[i].col - p[i - 1].col;
    if (dr && dc) {  // no corner cutting
      EXPECT_EQ(g(p[i - 1].row + dr, p[i - 1].col), 0);
      EXPECT_EQ(g(p[i - 1].row, p[i - 1].col + dc), 0);
    }
  }
}

TEST(AStar, EmptyGridOctile) {
  Grid<uint8_t> g(10, 10, 0);
  AStar a;
  auto p = a.plan(g, {0, 0}, {9, 5});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->front(), (Cell{0, 0}));
  EXPECT_EQ(p->back(), (Cell{9, 5}));
  EXPECT_NEAR(path_length(*p), 5 * kS2 + 4, 1e-9);
  EXPECT_NEAR(a.last_cost(), 5 * kS2 + 4, 1e-9);
  EXPECT_NEAR(octile_distance({0, 0}, {9, 5}), 5 * kS2 + 4, 1e-12);
  auto same = a.plan(g, {3, 3}, {3, 3});
  ASSERT_TRUE(same);
  EXPECT_EQ(same->size(), 1u);
}

TEST(AStar, WallWithGapNoCornerCutting) {
  // Wall in column 5, rows 0-8; the gap is row 9. Start (0,0), goal (0,9):
  // (0,0)->(9,4): 4 diagonals + 5 straight; (9,4)->(9,5)->(9,6): 2 (the corner at (8,5) forbids
  // the diagonals); (9,6)->(0,9): 3 diagonals + 6 straight. Total 7 sqrt2 + 13.
  Grid<uint8_t> g(10, 10, 0);
  for (int r = 0; r <= 8; ++r) g(r, 5) = 1;
  AStar a;
  auto p = a.plan(g, {0, 0}, {0, 9});
  ASSERT_TRUE(p);
  expect_free_path(*p, g);
  EXPECT_NEAR(path_length(*p), 7 * kS2 + 13, 1e-9);
  // Reusing the planner gives the same answer.
  auto q = a.plan(g, {0, 0}, {0, 9});
  ASSERT_TRUE(q);
  EXPECT_NEAR(a.last_cost(), 7 * kS2 + 13, 1e-9);
}

TEST(AStar, NoPath) {
  Grid<uint8_t> g(10, 10, 0);
  for (int r = 0; r < 10; ++r) g(r, 5) = 1;
  EXPECT_FALSE(astar(g, {0, 0}, {0, 9}));
  // Blocked goal, goal or start outside.
  EXPECT_FALSE(astar(g, {0, 0}, {3, 5}));
  EXPECT_FALSE(astar(g, {0, 0}, {0, 10}));
  EXPECT_FALSE(astar(g, {-1, 0}, {0, 1}));
  // Diagonal through two blocked corners is not a path.
  Grid<uint8_t> d(2, 2, 0);
  d(0, 1) = 1;
  d(1, 0) = 1;
  EXPECT_FALSE(astar(d, {0, 0}, {1, 1}));
  // A blocked start is still a start.
  Grid<uint8_t> s(3, 3, 0);
  s(0, 0) = 1;
  auto p = astar(s, {0, 0}, {2, 2});
  ASSERT_TRUE(p);
  EXPECT_NEAR(path_length(*p), 2 * kS2, 1e-9);
}

TEST(Inflate, DiscShape) {
  Grid<uint8_t> g(9, 9, 0), out;
  g(4, 4) = 1;
  auto count = [](const Grid<uint8_t>& x) {
    int n = 0;
    for (uint8_t v : x.data) n += v != 0;
    return n;
  };
  inflate(g, 1.5, out);
  EXPECT_EQ(count(out), 9);  // 3x3
  inflate(g, 2.0, out);
  EXPECT_EQ(count(out), 13);  // + the four at distance 2
  EXPECT_EQ(out(4, 6), 1);
  EXPECT_EQ(out(5, 6), 0);  // sqrt 5 > 2
  inflate(g, 0.0, out);
  EXPECT_EQ(count(out), 1);
}

TEST(Inflate, EqualsTheDiscDefinitionOnRandomGrids) {
  // The definition: a cell is blocked when a blocked cell's centre lies within the radius.
  std::mt19937 rng(7);
  for (const double radius : {0.5, 1.0, 1.8, 2.0, 3.5, 5.2, 9.0}) {
    for (const auto& [rows, cols] : {std::pair{1, 1}, {3, 17}, {40, 33}, {64, 5}}) {
      Grid<uint8_t> g(rows, cols, 0), out;
      for (auto& v : g.data) v = rng() % 9 == 0;
      inflate(g, radius, out);
      ASSERT_EQ(out.rows, rows);
      ASSERT_EQ(out.cols, cols);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          uint8_t want = 0;
          for (int rr = 0; rr < rows && !want; ++rr)
            for (int cc = 0; cc < cols && !want; ++cc)
              if (g(rr, cc) && (rr - r) * (rr - r) + (cc - c) * (cc - c) <= radius * radius + 1e-9)
                want = 1;
          ASSERT_EQ(out(r, c), want) << "radius " << radius << " grid " << rows << "x" << cols
                                     << " cell " << r << "," << c;
        }
    }
  }
}

TEST(Inflate, IncrementalEqualsAFullInflationAfterEachChange) {
  // An agent's grid step after step: a few cells change (added, removed, at the borders), or
  // none, or the window or radius changes. Each result must be the full inflation's, and a
  // small change must not recompute the whole grid.
  std::mt19937 rng(11);
  IncrementalInflater inc;
  Inflater full;
  Grid<uint8_t> g(60, 45, 0), got, want;
  for (auto& v : g.data) v = rng() % 11 == 0;
  double radius = 1.8;
  int partial = 0;
  for (int step = 0; step < 120; ++step) {
    const int kind = static_cast<int>(rng() % 10);
    if (kind == 0) {  // a new window
      g = Grid<uint8_t>(40 + static_cast<int>(rng() % 30), 30 + static_cast<int>(rng() % 30), 0);
      for (auto& v : g.data) v = rng() % 11 == 0;
    } else if (kind == 1) {  // the radii of the agents, a sub-cell one, and none
      radius = radius == 1.8 ? 3.5 : radius == 3.5 ? 0.5 : radius == 0.5 ? 0.0 : 1.8;
    } else if (kind >= 3) {  // a few cells flip, anywhere (borders included)
      const int n = 1 + static_cast<int>(rng() % 6);
      for (int k = 0; k < n; ++k) {
        const int r = static_cast<int>(rng() % static_cast<unsigned>(g.rows));
        const int c = static_cast<int>(rng() % static_cast<unsigned>(g.cols));
        g(r, c) = g(r, c) ? 0 : 1;
      }
    }  // kind 2: nothing changes
    inc.run(g, radius, got);
    full.run(g, radius, want);
    ASSERT_EQ(got.rows, want.rows) << "step " << step;
    ASSERT_EQ(got.cols, want.cols) << "step " << step;
    ASSERT_EQ(got.data, want.data) << "step " << step << " radius " << radius;
    if (kind == 2) {
      EXPECT_EQ(inc.last_recomputed(), 0u) << "step " << step;
    } else if (kind >= 3 && inc.last_recomputed() < g.data.size()) {
      ++partial;
    }
  }
  EXPECT_GT(partial, 40);  // most small changes stayed local
  // forget() makes the next run a full one.
  inc.forget();
  inc.run(g, radius, got);
  EXPECT_EQ(inc.last_recomputed(), g.data.size());
  EXPECT_EQ(got.data, want.data);
}

TEST(Inflate, BlocksATooNarrowGap) {
  // A wall across row 5 with a 3-cell gap at columns 4-6.
  Grid<uint8_t> g(11, 11, 0), inf1, inf2;
  for (int c = 0; c < 11; ++c)
    if (c < 4 || c > 6) g(5, c) = 1;
  ASSERT_TRUE(astar(g, {0, 5}, {10, 5}));
  inflate(g, 1.0, inf1);  // the gap shrinks to column 5
  auto p = astar(inf1, {0, 5}, {10, 5});
  ASSERT_TRUE(p);
  EXPECT_NEAR(path_length(*p), 10.0, 1e-9);
  inflate(g, 2.0, inf2);  // closed
  EXPECT_FALSE(astar(inf2, {0, 5}, {10, 5}));
}

TEST(FastMarching, KnownDistances) {
  Grid<uint8_t> g(41, 41, 0);
  Grid<float> t;
  fast_marching(g, {{20, 20}}, t);
  EXPECT_FLOAT_EQ(t(20, 20), 0.f);
  for (int k = 1; k <= 20; ++k) EXPECT_NEAR(t(20, 20 + k), k, 1e-5) << k;  // along an axis: exact
  // Off-axis: the Euclidean distance within the first-order scheme's error.
  // Off the axes: above the Euclidean distance by the first-order scheme's error, which is
  // largest next to the point goal and shrinks with the distance.
  EXPECT_NEAR(t(21, 21), 1.0 + 0.5 * std::sqrt(2.0), 1e-5);  // the first quadratic update
  const double d34 = t(23, 24);
  EXPECT_GE(d34, 5.0);
  EXPECT_LE(d34, 5.0 * 1.12);
  const double diag = t(35, 35);  // 15 sqrt 2 = 21.21
  EXPECT_GE(diag, 15 * kS2 - 1e-6);
  EXPECT_LE(diag, 15 * kS2 * 1.06);
  for (int r = 0; r < 41; ++r)
    for (int c = 0; c < 41; ++c)
      ASSERT_GE(t(r, c), std::hypot(r - 20, c - 20) - 1e-5) << r << "," << c;
}

TEST(FastMarching, WallsUnreachableAndGoalSets) {
  // Wall in column 5 rows 0-8 (gap at row 9), as the A* test.
  Grid<uint8_t> g(10, 10, 0);
  for (int r = 0; r <= 8; ++r) g(r, 5) = 1;
  Grid<float> t;
  fast_marching(g, {{0, 9}}, t);
  EXPECT_EQ(t(3, 5), kUnreachable);
  // Around the wall: at least the Euclidean length of the taut string via the gap
  // (0,0)->(9,5) corner region->(0,9): ~ sqrt(81+20.25)+sqrt(81+12.25) ~ 19.7, and within the
  // 8-connected length 7 sqrt2 + 13 = 22.9 (plus the scheme's error).
  EXPECT_GT(t(0, 0), 19.0);
  EXPECT_LT(t(0, 0), 23.5);
  // An enclosed cell is unreachable.
  Grid<uint8_t> box(7, 7, 0);
  for (int i = 1; i <= 5; ++i) box(1, i) = box(5, i) = box(i, 1) = box(i, 5) = 1;
  fast_marching(box, {{0, 0}}, t);
  EXPECT_EQ(t(3, 3), kUnreachable);
  EXPECT_TRUE(std::isfinite(t(6, 6)));
  // Two goals: each cell gets the nearer one; a blocked goal still seeds.
  Grid<uint8_t> line(1, 11, 0);
  line(0, 10) = 1;
  fast_marching(line, {{0, 0}, {0, 10}}, t);
  EXPECT_NEAR(t(0, 2), 2.0, 1e-6);
  EXPECT_NEAR(t(0, 8), 2.0, 1e-6);
  EXPECT_FLOAT_EQ(t(0, 10), 0.f);
}

TEST(FastMarching, DescendReachesTheGoal) {
  Grid<uint8_t> g(10, 10, 0);
  for (int r = 0; r <= 8; ++r) g(r, 5) = 1;
  Grid<float> t;
  fast_marching(g, {{0, 9}}, t);
  auto p = descend(t, g, {0, 0});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->back(), (Cell{0, 9}));
  expect_free_path(*p, g);
  for (size_t i = 1; i < p->size(); ++i) EXPECT_LT(t[(*p)[i]], t[(*p)[i - 1]]);
  EXPECT_FALSE(descend(t, g, {3, 5}));   // blocked start reads unreachable
  EXPECT_FALSE(descend(t, g, {0, 10}));  // outside
}

TEST(FastMarching, ReusedAndEarlyStop) {
  Grid<uint8_t> g(30, 30, 0);
  for (int r = 0; r <= 25; ++r) g(r, 15) = 1;
  Grid<float> full, part;
  fast_marching(g, {{2, 28}}, full);
  FastMarching fm;
  fm.run(g, {{2, 28}}, part);  // same as the free function
  for (size_t i = 0; i < full.data.size(); ++i) ASSERT_EQ(full.data[i], part.data[i]);
  const size_t all = fm.last_settled();
  const Cell start{2, 2};
  fm.run(g, {{2, 28}}, part, &start);
  EXPECT_LT(fm.last_settled(), all);
  EXPECT_FLOAT_EQ(part[start], full[start]);
  int skipped = 0;  // cells farther than the start are not computed; the others are exact
  for (size_t i = 0; i < full.data.size(); ++i) {
    if (std::isfinite(part.data[i])) {
      EXPECT_EQ(part.data[i], full.data[i]);
      EXPECT_LE(part.data[i], full[start]);
    } else if (std::isfinite(full.data[i]) && full.data[i] > full[start]) {
      ++skipped;
    }
  }
  EXPECT_GT(skipped, 0);
  auto a = descend(full, g, start), b = descend(part, g, start);
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_EQ(a->size(), b->size());
  EXPECT_EQ(b->back(), (Cell{2, 28}));
}

TEST(LineOfSight, AndWaypoints) {
  Grid<uint8_t> g(10, 10, 0);
  g(4, 4) = 1;
  EXPECT_TRUE(line_of_sight(g, {0, 0}, {0, 9}));
  EXPECT_FALSE(line_of_sight(g, {0, 0}, {9, 9}));  // through (4,4)
  EXPECT_FALSE(line_of_sight(g, {4, 0}, {4, 9}));
  EXPECT_TRUE(line_of_sight(g, {3, 0}, {3, 9}));
  // Through a corner touching a blocked cell: not clear.
  Grid<uint8_t> c(2, 2, 0);
  c(0, 1) = 1;
  EXPECT_FALSE(line_of_sight(c, {0, 0}, {1, 1}));

  // An L-shaped path around an obstacle block: the waypoint is the corner.
  Grid<uint8_t> l(10, 10, 0);
  for (int r = 0; r <= 5; ++r)
    for (int cc = 1; cc <= 9; ++cc) l(r, cc) = 1;
  std::vector<Cell> path;
  for (int r = 0; r <= 8; ++r) path.push_back({r, 0});
  for (int cc = 1; cc <= 9; ++cc) path.push_back({8, cc});
  const Cell wp = next_waypoint(path, l);
  EXPECT_EQ(wp.col, 0);
  EXPECT_GE(wp.row, 6);  // as far down the column as the block allows sight past its corner
  EXPECT_EQ(next_waypoint(path, l, 3.0), (Cell{3, 0}));
  const auto simple = simplify_path(path, l);
  ASSERT_GE(simple.size(), 3u);
  EXPECT_EQ(simple.front(), path.front());
  EXPECT_EQ(simple.back(), path.back());
  for (size_t i = 1; i < simple.size(); ++i)
    EXPECT_TRUE(line_of_sight(l, simple[i - 1], simple[i]));
}

TEST(NearestFree, FindsTheClosest) {
  Grid<uint8_t> g(9, 9, 1);
  g(4, 7) = 0;
  g(1, 1) = 0;
  EXPECT_EQ(nearest_free(g, {4, 4}, 5), (Cell{4, 7}));
  EXPECT_FALSE(nearest_free(g, {4, 4}, 2));
  EXPECT_EQ(nearest_free(g, {1, 1}, 0), (Cell{1, 1}));
}

TEST(StepChooser, TurnsTowardAndForwardWhenAligned) {
  const double turn = 30.0;
  const MapPose at_origin{0, 0, 0, 0.0, 0};  // facing -z
  EXPECT_EQ(step_toward(at_origin, 0, -2, turn), Action::MoveForward);
  EXPECT_EQ(step_toward(at_origin, 0.3, -2, turn), Action::MoveForward);  // 8.5 deg right
  EXPECT_EQ(step_toward(at_origin, -1, -1, turn), Action::TurnLeft);      // 45 deg left
  EXPECT_EQ(step_toward(at_origin, 1, -1, turn), Action::TurnRight);
  EXPECT_EQ(step_toward(at_origin, -2, 0.1, turn), Action::TurnLeft);  // left, slightly back
  EXPECT_NE(step_toward(at_origin, 0, 2, turn), Action::MoveForward);  // behind: turn
  // Just inside / outside half the turn angle (15 deg).
  EXPECT_EQ(step_toward(at_origin, -std::tan(14.0 * M_PI / 180), -1, turn), Action::MoveForward);
  EXPECT_EQ(step_toward(at_origin, -std::tan(16.0 * M_PI / 180), -1, turn), Action::TurnLeft);
  // Facing -x after a left turn of 90 degrees.
  const MapPose west{1.0, 0, 1.0, M_PI / 2, 0};
  EXPECT_EQ(step_toward(west, -3.0, 1.0, turn), Action::MoveForward);
  EXPECT_EQ(step_toward(west, 1.0, -2.0, turn), Action::TurnRight);  // -z is to its right
  EXPECT_NEAR(heading_error(west, 1.0, 3.0), M_PI / 2, 1e-12);       // +z is to its left
  // Turning by the chosen action reduces the error.
  MapPose p{0, 0, 0, 0.3, 0};
  for (int i = 0; i < 12; ++i) {
    const Action a = step_toward(p, 2.0, 1.0, turn);
    if (a == Action::MoveForward) break;
    p.yaw += (a == Action::TurnLeft ? 1 : -1) * turn * M_PI / 180;
  }
  EXPECT_LE(std::fabs(heading_error(p, 2.0, 1.0)), 15.0 * M_PI / 180 + 1e-9);
}

}  // namespace
}  // namespace beyond
