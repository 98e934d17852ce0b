// The occupancy map: free / obstacle / unknown on a rendered box scene, frontier cells and
// clusters, collision marking, obstacle clearing, the blocked grid.
#include <beyond/core/error.hpp>
#include <beyond/core/params.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include "test_map_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace beyond {
namespace {

// Floor and one box 0.6 m wide, 0.5 m tall, its near face 1.8 m in front of the start (world =
// map: the start is the origin with yaw 0).
OccupancyMap observe_box(OccupancyConfig cfg = {}) {
  Scene s;
  s.id = "occ";
  test::add_floor(s, 0.f, 20.f);
  test::add_box(s, {-0.3f, 0.f, -2.2f}, {0.3f, 0.5f, -1.8f}, 1, "box");
  const SensorSpec spec = sensor_preset("fast");
  const Frame f = test::render_at(s, spec, Vec3d::Zero(), 0.0);
  PointCloud cloud;
  DepthProjector(spec).project(f, MapPose{}, cloud);
  OccupancyMap occ(cfg);
  occ.update(cloud);
  return occ;
}

TEST(Grid, FloorToIntIsStdFloorOnTheMapsRange) {
  // Every float the maps can meet (cells of points within a few km), integers, halves, the
  // neighbours of integers, negatives and +-0.
  std::vector<float> vs = {0.f,        -0.f,   0.5f,    -0.5f,      1.f,
                           -1.f,       1e-30f, -1e-30f, 16777216.f, -16777216.f,
                           16777217.f, 3e7f,   -3e7f,   255.49998f, -255.49998f};
  for (float v = -3000.f; v <= 3000.f; v += 0.37f) vs.push_back(v);
  for (int i = -600; i <= 600; ++i) {
    const float x = static_cast<float>(i);
    vs.insert(vs.end(), {x, std::nextafter(x, -1e9f), std::nextafter(x, 1e9f), x + 0.5f});
  }
  for (const float v : vs)
    ASSERT_EQ(floor_to_int(v), static_cast<int>(std::floor(v))) << "v = " << v;
}

TEST(OccupancyMap, BoxScene) {
  const OccupancyMap occ = observe_box();
  const GridGeometry& g = occ.geometry();
  auto at = [&](double x, double z) { return occ.state(g.cell_of(x, z)); };
  // The box's near face is obstacle across its width.
  for (double x = -0.2; x <= 0.2; x += 0.1) EXPECT_EQ(at(x, -1.8), CellState::Obstacle) << x;
  // Between the agent and the box: free. The agent's own cell: free.
  for (double z = -0.1; z >= -1.6; z -= 0.1) EXPECT_EQ(at(0, z), CellState::Free) << z;
  EXPECT_EQ(at(0, 0), CellState::Free);
  // Beside the box, floor up to ~4.5 m: free.
  EXPECT_EQ(at(-1.0, -3.0), CellState::Free);
  EXPECT_EQ(at(1.0, -3.0), CellState::Free);
  // Behind the box (its shadow), behind the agent, outside the field of view: unknown.
  EXPECT_EQ(at(0, -2.8), CellState::Unknown);
  EXPECT_EQ(at(0, 2.0), CellState::Unknown);
  EXPECT_EQ(at(3.0, -0.5), CellState::Unknown);
  // No obstacle anywhere but at the box (one cell of tolerance).
  for (int r = 0; r < g.size; ++r)
    for (int c = 0; c < g.size; ++c)
      if (occ.state(r, c) == CellState::Obstacle) {
        const Vec2d xz = g.center_of({r, c});
        EXPECT_TRUE(xz.x() >= -0.3 - 0.1 && xz.x() <= 0.3 + 0.1 && xz.y() >= -2.2 - 0.1 &&
                    xz.y() <= -1.8 + 0.1)
            << xz.transpose();
      }
}

TEST(OccupancyMap, PixelStrideKeepsTheBoxScene) {
  OccupancyConfig cfg;
  cfg.pixel_stride = 4;
  cfg.min_obstacle_points = 1;
  const OccupancyMap occ = observe_box(cfg);
  const GridGeometry& g = occ.geometry();
  auto at = [&](double x, double z) { return occ.state(g.cell_of(x, z)); };
  for (double x = -0.2; x <= 0.2; x += 0.1) EXPECT_EQ(at(x, -1.8), CellState::Obstacle) << x;
  for (double z = -0.1; z >= -1.6; z -= 0.1) EXPECT_EQ(at(0, z), CellState::Free) << z;
  EXPECT_EQ(at(0, -2.8), CellState::Unknown);
  // No gaps in the free wedge: nearly the free cells of stride 1 (a few fewer at the box's edges
  // and the view's edges, where empty bins take the nearer neighbour), and hardly any more.
  const OccupancyMap full = observe_box();
  int both = 0, only_full = 0, only_strided = 0;
  for (size_t i = 0; i < full.cells().size(); ++i) {
    const bool f1 = full.cells()[i] == static_cast<uint8_t>(CellState::Free);
    const bool f4 = occ.cells()[i] == static_cast<uint8_t>(CellState::Free);
    both += f1 && f4;
    only_full += f1 && !f4;
    only_strided += f4 && !f1;
  }
  EXPECT_GT(both, 1000);
  EXPECT_LT(only_full, both / 10);
  EXPECT_LT(only_strided, both / 50);
}

TEST(OccupancyMap, FloorOnlyIsNeverObstacle) {
  Scene s;
  s.id = "floor";
  test::add_floor(s, 0.f, 20.f);
  const SensorSpec spec = sensor_preset("fast");
  const Frame f = test::render_at(s, spec, Vec3d::Zero(), 0.7, -0.4);  // tilted down
  PointCloud cloud;
  DepthProjector(spec).project(f, MapPose{0, 0, 0, 0.7, -0.4}, cloud);
  OccupancyMap occ;
  occ.update(cloud);
  int free = 0;
  for (uint8_t v : occ.cells()) {
    ASSERT_NE(v, static_cast<uint8_t>(CellState::Obstacle));
    free += v == static_cast<uint8_t>(CellState::Free);
  }
  EXPECT_GT(free, 100);
  // Looking left (yaw 0.7): a point 2 m along the heading is free.
  EXPECT_EQ(occ.state(occ.geometry().cell_of(-2 * std::sin(0.7), -2 * std::cos(0.7))),
            CellState::Free);
}

TEST(OccupancyMap, SteepTiltSeesTheFloorAroundTheFeet) {
  // Tilted 69 degrees down: the lower image rows see the floor behind the agent (the angle bins
  // then span the full circle).
  Scene s;
  s.id = "floor";
  test::add_floor(s, 0.f, 20.f);
  const SensorSpec spec = sensor_preset("fast");
  const double tilt = -1.2;
  const Frame f = test::render_at(s, spec, Vec3d::Zero(), 0.0, tilt);
  PointCloud cloud;
  DepthProjector(spec).project(f, MapPose{0, 0, 0, 0, tilt}, cloud);
  OccupancyMap occ;
  occ.update(cloud);
  for (uint8_t v : occ.cells()) ASSERT_NE(v, static_cast<uint8_t>(CellState::Obstacle));
  EXPECT_EQ(occ.state(occ.geometry().cell_of(0, -1.0)), CellState::Free);
  EXPECT_EQ(occ.state(occ.geometry().cell_of(0, 0.1)), CellState::Free);
}

TEST(OccupancyMap, FrontierCellsOnTheBoxScene) {
  const OccupancyMap occ = observe_box();
  std::vector<Cell> fr;
  occ.frontier_cells(fr);
  ASSERT_FALSE(fr.empty());
  const GridGeometry& g = occ.geometry();
  for (const Cell& c : fr) {
    ASSERT_EQ(occ.state(c), CellState::Free);
    bool unknown_nb = false;
    for (const Cell& n : {Cell{c.row - 1, c.col}, Cell{c.row + 1, c.col}, Cell{c.row, c.col - 1},
                          Cell{c.row, c.col + 1}})
      unknown_nb = unknown_nb || occ.state(n) == CellState::Unknown;
    EXPECT_TRUE(unknown_nb);
  }
  // Every free cell with an unknown 4-neighbour is listed.
  std::set<std::pair<int, int>> listed;
  for (const Cell& c : fr) listed.insert({c.row, c.col});
  for (int r = 1; r < g.size - 1; ++r)
    for (int c = 1; c < g.size - 1; ++c)
      if (occ.is_frontier({r, c})) {
        EXPECT_TRUE(listed.count({r, c}));
      }
  const auto clusters = occ.frontier_clusters(1);
  size_t total = 0;
  for (const auto& cl : clusters) total += cl.cells.size();
  EXPECT_EQ(total, fr.size());
}

TEST(OccupancyMap, FrontierClustersHandMade) {
  OccupancyConfig cfg;
  cfg.grid = {20, 0.1};
  OccupancyMap occ(cfg);
  // A 5x5 free block (rows 2-6, cols 2-6) and a 1x3 free strip (row 12, cols 10-12).
  for (int r = 2; r <= 6; ++r)
    for (int c = 2; c <= 6; ++c) occ.set({r, c}, CellState::Free);
  for (int c = 10; c <= 12; ++c) occ.set({12, c}, CellState::Free);
  std::vector<Cell> fr;
  occ.frontier_cells(fr);
  EXPECT_EQ(fr.size(), 16u + 3u);  // the block's border ring, the whole strip
  EXPECT_FALSE(occ.is_frontier({4, 4}));
  EXPECT_TRUE(occ.is_frontier({2, 4}));
  const auto cl = occ.frontier_clusters();
  ASSERT_EQ(cl.size(), 2u);
  EXPECT_EQ(cl[0].size, 16);
  EXPECT_NEAR(cl[0].centroid.x(), 4.0, 1e-12);
  EXPECT_NEAR(cl[0].centroid.y(), 4.0, 1e-12);
  EXPECT_EQ(cl[1].size, 3);
  EXPECT_EQ(cl[1].nearest_to_centroid, (Cell{12, 11}));
  const Vec2d xz = occ.geometry().center_of({12, 11});
  EXPECT_NEAR(cl[1].centroid_xz.x(), xz.x(), 1e-12);
  EXPECT_NEAR(cl[1].centroid_xz.y(), xz.y(), 1e-12);
  EXPECT_EQ(occ.frontier_clusters(4).size(), 1u);
  // An obstacle wall on one side removes that side from the frontier.
  for (int c = 1; c <= 7; ++c) occ.set({1, c}, CellState::Obstacle);
  occ.frontier_cells(fr);
  EXPECT_FALSE(occ.is_frontier({2, 4}));
  EXPECT_TRUE(occ.is_frontier({2, 2}));  // still unknown on its left
}

TEST(OccupancyMap, CollisionMarking) {
  OccupancyMap occ;  // radius 0.18, depth 0.15, half width 0.18, 0.1 m cells
  const GridGeometry& g = occ.geometry();
  occ.mark_collision(MapPose{0, 0, 0, 0, 0});  // facing -z
  EXPECT_EQ(occ.state(g.cell_of(0, -0.2)), CellState::Obstacle);
  EXPECT_EQ(occ.state(g.cell_of(0.1, -0.3)), CellState::Obstacle);
  EXPECT_EQ(occ.state(g.cell_of(0, 0)), CellState::Unknown);
  EXPECT_EQ(occ.state(g.cell_of(0, 0.2)), CellState::Unknown);     // behind
  EXPECT_EQ(occ.state(g.cell_of(0, -0.5)), CellState::Unknown);    // too far ahead
  EXPECT_EQ(occ.state(g.cell_of(0.4, -0.2)), CellState::Unknown);  // too far aside
  // Facing -x (a left turn of 90 degrees).
  occ.reset();
  occ.mark_collision(MapPose{1.0, 0, 1.0, M_PI / 2, 0});
  EXPECT_EQ(occ.state(g.cell_of(0.8, 1.0)), CellState::Obstacle);
  EXPECT_EQ(occ.state(g.cell_of(1.2, 1.0)), CellState::Unknown);
  // Free evidence does not clear an obstacle; clear_obstacles does.
  occ.mark_footprint(MapPose{0.8, 0, 1.0, 0, 0});
  EXPECT_EQ(occ.state(g.cell_of(0.8, 1.0)), CellState::Obstacle);
  EXPECT_EQ(occ.clear_obstacles(1.0, 1.0, 0.5, /*inside=*/false), 0);
  EXPECT_GT(occ.clear_obstacles(1.0, 1.0, 0.5, /*inside=*/true), 0);
  EXPECT_EQ(occ.state(g.cell_of(0.8, 1.0)), CellState::Unknown);
}

TEST(OccupancyMap, ClearFarObstacles) {
  OccupancyMap occ;
  const GridGeometry& g = occ.geometry();
  occ.set(g.cell_of(0.5, 0), CellState::Obstacle);
  occ.set(g.cell_of(3.0, 0), CellState::Obstacle);
  EXPECT_EQ(occ.clear_obstacles(0, 0, 1.0, /*inside=*/false), 1);
  EXPECT_EQ(occ.state(g.cell_of(3.0, 0)), CellState::Unknown);
  EXPECT_EQ(occ.state(g.cell_of(0.5, 0)), CellState::Obstacle);
}

TEST(OccupancyMap, BlockedGridAndReset) {
  OccupancyMap occ = observe_box();
  Grid<uint8_t> b;
  occ.blocked_grid(b, false);
  ASSERT_EQ(b.rows, occ.size());
  const Cell face = occ.geometry().cell_of(0, -1.8);
  EXPECT_EQ(b[face], 1);
  EXPECT_EQ(b[occ.geometry().cell_of(0, 2.0)], 0);  // unknown, not blocked
  occ.blocked_grid(b, true);
  EXPECT_EQ(b[occ.geometry().cell_of(0, 2.0)], 1);
  EXPECT_EQ(b[occ.geometry().cell_of(0, -1.0)], 0);
  EXPECT_EQ(occ.radius_cells(), 2.0);
  occ.reset();
  for (uint8_t v : occ.cells()) ASSERT_EQ(v, 0);
}

TEST(OccupancyMap, MinObstaclePointsAndValidation) {
  OccupancyConfig cfg;
  cfg.min_obstacle_points = 100000;
  EXPECT_THROW(OccupancyMap{cfg}, InputError);
  cfg = OccupancyConfig{};
  cfg.agent_height = 0.1;  // below floor_height
  EXPECT_THROW(OccupancyMap{cfg}, InputError);
  cfg = OccupancyConfig{};
  cfg.min_obstacle_points = 60000;  // nothing reaches it
  const OccupancyMap occ = observe_box(cfg);
  for (uint8_t v : occ.cells()) ASSERT_NE(v, static_cast<uint8_t>(CellState::Obstacle));
}

}  // namespace
}  // namespace beyond

namespace beyond {

TEST(OccupancyConfig, BadFieldsNameTheFieldAndTheRange) {
  auto message = [](const auto& config) {
    try {
      config.validate("cfg");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  OccupancyConfig c;
  EXPECT_EQ(message(c), "<no error>");
  c.pixel_stride = 0;
  EXPECT_EQ(message(c), "cfg: pixel_stride: 0 is out of range (expected an integer in [1, 64])");
  c = OccupancyConfig{};
  c.agent_height = 0.1;  // below the floor band
  EXPECT_EQ(message(c),
            "cfg: agent_height: 0.1 is not above floor_height (expected a number > floor_height "
            "= 0.15)");
  c = OccupancyConfig{};
  c.grid.resolution = 0;
  EXPECT_EQ(message(c), "cfg: grid.resolution: 0 is out of range (expected a number in (0, 1000])");
  SemanticMapConfig s;
  s.trail_channel = s.heading_channel;
  EXPECT_EQ(message(s),
            "cfg: trail_channel: 30 is the heading channel (expected a channel other than "
            "heading_channel)");
  // The table gives the JSON form for free.
  const ordered_json j = occupancy_config_params().to_json(OccupancyConfig{});
  EXPECT_EQ(j["agent_radius"], 0.18);
  EXPECT_EQ(j["pixel_stride"], 1);
}

}  // namespace beyond
