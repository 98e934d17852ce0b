// The BEyond semantic map: a rendered box lands in the right cells and channel, nothing else is
// written, the normalisation, the max-update, the height band and depth range, the trail and
// heading channels, reset.
#include <beyond/core/error.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include "test_map_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace beyond {
namespace {

// Floor (structure) plus a "chair" box (id 1) and a "table" box (id 2) in world coordinates.
Scene box_scene() {
  Scene s;
  s.id = "boxes";
  test::add_floor(s, 0.f, 20.f);
  test::add_box(s, {1.0f, 0.f, -3.4f}, {1.5f, 1.0f, -2.9f}, 1, "chair");
  test::add_box(s, {-1.6f, 0.f, -2.6f}, {-1.0f, 0.4f, -2.0f}, 2, "table");  // below the band
  return s;
}

struct Rendered {
  Scene scene = box_scene();
  SensorSpec spec = sensor_preset("fast");
  test::Start start{Vec3d(0.3, 0.0, 0.5), 0.35};
  Vec3d pos{0.4, 0.0, 0.2};
  double yaw = -0.1;
  Frame frame;
  PointCloud cloud;
  MapPose pose;
  std::vector<std::string> labels;
  Rendered() {
    frame = test::render_at(scene, spec, pos, yaw);
    pose = test::map_pose(start, pos, yaw);
    DepthProjector(spec).project(frame, pose, cloud);
    labels = SceneAppearance(scene).categories();
  }
};

// Distance (m) from a map cell's centre (as a world point) to the box footprint in XZ.
double footprint_distance(const SemanticMap& m, const Cell& c, const test::Start& st,
                          const Vec3f& lo, const Vec3f& hi) {
  const Vec2d xz = m.geometry().center_of(c);
  const Vec3d w = map_to_world(Vec3d(xz.x(), 0, xz.y()), st.position, st.yaw);
  const double dx = std::max({lo.x() - w.x(), 0.0, w.x() - hi.x()});
  const double dz = std::max({lo.z() - w.z(), 0.0, w.z() - hi.z()});
  return std::hypot(dx, dz);
}

TEST(SemanticMap, BoxLandsInItsCellsAndChannel) {
  Rendered r;
  const std::vector<std::string> classes = {"bed", "sofa", "table", "chair"};  // chair = 3
  const LabelChannels lc = LabelChannels::from_names(r.labels, classes);
  SemanticMap map;
  map.update(r.cloud, r.frame, lc);

  int chair_cells = 0, saturated = 0;
  const double tol = 0.5 * std::sqrt(2.0) * map.geometry().resolution + 1e-3;
  for (int row = 0; row < map.size(); ++row)
    for (int col = 0; col < map.size(); ++col)
      for (int ch = 0; ch < map.channels(); ++ch) {
        const float v = map.at(ch, row, col);
        if (v == 0.f) continue;
        ASSERT_EQ(ch, 3) << "only the chair channel is written (the table is below the band)";
        EXPECT_LE(
            footprint_distance(map, {row, col}, r.start, {1.0f, 0.f, -3.4f}, {1.5f, 1.0f, -2.9f}),
            tol)
            << row << "," << col;
        EXPECT_GT(v, 0.f);
        EXPECT_LE(v, 1.f);
        ++chair_cells;
        if (v == 1.f) ++saturated;
      }
  // The visible faces (front 0.5 m, side 0.5 m) cover several cells, most saturated.
  EXPECT_GE(chair_cells, 5);
  EXPECT_GE(saturated, 3);
  EXPECT_LE(map.row_min(), map.row_max());
}

TEST(SemanticMap, TableSeenWhenTheBandIsWide) {
  Rendered r;
  const LabelChannels lc = LabelChannels::from_names(r.labels, {"chair", "table"});
  SemanticMapConfig cfg;
  cfg.band_below = 1.0;  // down to the floor
  SemanticMap map(cfg);
  map.update(r.cloud, r.frame, lc);
  std::vector<Cell> cells;
  map.cells_at_least(1, 0.5f, cells);
  ASSERT_FALSE(cells.empty());
  for (const Cell& c : cells)
    EXPECT_LE(footprint_distance(map, c, r.start, {-1.6f, 0.f, -2.6f}, {-1.0f, 0.4f, -2.0f}), 0.08);
  map.cells_at_least(0, 0.5f, cells);
  EXPECT_FALSE(cells.empty());
}

TEST(SemanticMap, DepthRangeDropsFarPoints) {
  Rendered r;
  const LabelChannels lc = LabelChannels::from_names(r.labels, {"chair"});
  SemanticMapConfig cfg;
  cfg.max_depth = 2.0;  // the chair is ~3 m away
  SemanticMap map(cfg);
  map.update(r.cloud, r.frame, lc);
  std::vector<Cell> cells;
  map.cells_at_least(0, 1e-6f, cells);
  EXPECT_TRUE(cells.empty());
}

// A hand-made cloud: n points of one pixel label at map point (x, camera height, z).
PointCloud hand_cloud(const std::vector<Vec2d>& xz, double cam_y = 0.88) {
  PointCloud c;
  c.width = static_cast<int>(xz.size());
  c.height = 1;
  c.camera = Vec3d(0, cam_y, 0);
  for (size_t i = 0; i < xz.size(); ++i) {
    MapPoint p;
    p.x = static_cast<float>(xz[i].x());
    p.y = static_cast<float>(cam_y);
    p.z = static_cast<float>(xz[i].y());
    p.depth = static_cast<float>(std::hypot(xz[i].x(), xz[i].y()));
    p.pixel = static_cast<int32_t>(i);
    c.points.push_back(p);
  }
  return c;
}

TEST(SemanticMap, NormalisationAndMaxUpdate) {
  SemanticMap map;  // saturation 4
  const Cell a = map.geometry().cell_of(0, -2.0), b = map.geometry().cell_of(1.0, -2.0);
  // 1 point in a, 6 in b.
  std::vector<Vec2d> pts = {{0, -2.0}};
  for (int i = 0; i < 6; ++i) pts.push_back({1.0 + 0.01 * i, -2.0});
  PointCloud cloud = hand_cloud(pts);
  std::vector<int32_t> ch(pts.size(), 5);
  std::vector<float> conf(pts.size(), 1.f);
  map.update_pixels(cloud, ch.data(), conf.data());
  EXPECT_FLOAT_EQ(map.at(5, a), 0.25f);
  EXPECT_FLOAT_EQ(map.at(5, b), 1.f);
  // A weaker second observation does not lower either cell.
  std::fill(conf.begin(), conf.end(), 0.1f);
  map.update_pixels(cloud, ch.data(), conf.data());
  EXPECT_FLOAT_EQ(map.at(5, a), 0.25f);
  EXPECT_FLOAT_EQ(map.at(5, b), 1.f);
  // A stronger one raises a: 3 points of confidence 1 -> 0.75.
  PointCloud three = hand_cloud({{0, -2.0}, {0.01, -2.0}, {0.02, -2.0}});
  std::vector<int32_t> ch3(3, 5);
  std::vector<float> conf3(3, 1.f);
  map.update_pixels(three, ch3.data(), conf3.data());
  EXPECT_FLOAT_EQ(map.at(5, a), 0.75f);
  // Other channels untouched; channel -1 and channels >= semantic_channels are ignored.
  std::vector<int32_t> bad = {-1, 30, 31};
  map.update_pixels(three, bad.data(), conf3.data());
  EXPECT_FLOAT_EQ(map.at(30, a), 0.f);
  EXPECT_FLOAT_EQ(map.at(31, a), 0.f);
  EXPECT_FLOAT_EQ(map.at(4, a), 0.f);
}

TEST(SemanticMap, RenderedMaxUpdateFromFarther) {
  Rendered near;
  const LabelChannels lc = LabelChannels::from_names(near.labels, {"chair"});
  SemanticMap map;
  map.update(near.cloud, near.frame, lc);
  const std::vector<float> before(map.channel(0), map.channel(0) + map.geometry().num_cells());
  // From farther back and with a low confidence.
  Rendered far;
  far.pos = Vec3d(0.4, 0.0, 1.5);
  far.frame = test::render_at(far.scene, far.spec, far.pos, far.yaw);
  far.pose = test::map_pose(far.start, far.pos, far.yaw);
  DepthProjector(far.spec).project(far.frame, far.pose, far.cloud);
  LabelChannels weak = LabelChannels::from_names(far.labels, {"chair"}, 0.2f);
  map.update(far.cloud, far.frame, weak);
  const float* after = map.channel(0);
  for (size_t i = 0; i < before.size(); ++i) ASSERT_GE(after[i], before[i]);
}

TEST(SemanticMap, HeightBand) {
  SemanticMap map;
  PointCloud c = hand_cloud({{0, -2.0}, {1.0, -2.0}});
  c.points[0].y = 0.88f + 0.3f;  // above the +0.25 band
  c.points[1].y = 0.88f - 0.2f;  // inside
  std::vector<int32_t> ch = {0, 0};
  std::vector<float> conf = {1.f, 1.f};
  map.update_pixels(c, ch.data(), conf.data());
  EXPECT_EQ(map.at(0, map.geometry().cell_of(0, -2.0)), 0.f);
  EXPECT_GT(map.at(0, map.geometry().cell_of(1.0, -2.0)), 0.f);
}

TEST(SemanticMap, TrailAndHeading) {
  SemanticMap map;
  const GridGeometry& g = map.geometry();
  map.mark_visited(MapPose{0, 0, 0, 0.0, 0});
  EXPECT_FLOAT_EQ(map.at(31, g.cell_of(0, 0)), 1.f);
  EXPECT_FLOAT_EQ(map.at(30, g.cell_of(0, 0)), 0.5f);  // start heading
  // Turn left 90 degrees and move 1 m along -x: the segment is trail, heading 0.75.
  map.mark_visited(MapPose{-1.0, 0, 0, M_PI / 2, 0});
  for (double x = 0; x >= -1.0; x -= 0.1) {
    EXPECT_FLOAT_EQ(map.at(31, g.cell_of(x, 0)), 1.f) << x;
    EXPECT_FLOAT_EQ(map.at(30, g.cell_of(x, 0)), 0.75f) << x;
  }
  int trail = 0;
  for (int r = 0; r < map.size(); ++r)
    for (int c = 0; c < map.size(); ++c) trail += map.at(31, r, c) > 0.f;
  EXPECT_EQ(trail, 11);  // cells -10..0 of row 256
  EXPECT_EQ(map.at(31, g.cell_of(0, 0.1)), 0.f);
  // Semantic channels are untouched by the trail.
  for (int ch = 0; ch < 30; ++ch) EXPECT_EQ(map.at(ch, g.cell_of(-0.5, 0)), 0.f);

  map.reset();
  for (float v : map.data()) ASSERT_EQ(v, 0.f);
  // After reset the next mark does not connect to the old position.
  map.mark_visited(MapPose{2.0, 0, 0, 0, 0});
  EXPECT_EQ(map.at(31, g.cell_of(1.0, 0)), 0.f);
  EXPECT_EQ(map.at(31, g.cell_of(2.0, 0)), 1.f);
}

TEST(SemanticMap, ResetClearsSemantics) {
  Rendered r;
  SemanticMap map;
  map.update(r.cloud, r.frame, LabelChannels::from_names(r.labels, {"chair"}));
  map.reset();
  for (float v : map.data()) ASSERT_EQ(v, 0.f);
  EXPECT_GT(map.row_min(), map.row_max());
}

TEST(SemanticMap, ConfigValidation) {
  SemanticMapConfig c;
  c.trail_channel = 5;  // inside the semantic range
  EXPECT_THROW(SemanticMap{c}, InputError);
  c = SemanticMapConfig{};
  c.saturation = 0;
  EXPECT_THROW(SemanticMap{c}, InputError);
  c = SemanticMapConfig{};
  c.grid = {64, 0.2};
  c.channels = 10;
  c.semantic_channels = 8;
  c.heading_channel = 8;
  c.trail_channel = 9;
  SemanticMap small(c);
  EXPECT_EQ(small.data().size(), 64u * 64u * 10u);
  Frame f;
  PointCloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.points.resize(2);
  EXPECT_THROW(small.update(cloud, f, LabelChannels{}), UsageError);
}

}  // namespace
}  // namespace beyond
