// Depth projection into the map frame: exact geometry against an analytic wall, normalised depth,
// tilt, clip flags, and the world <-> map transforms.
#include <beyond/core/error.hpp>
#include <beyond/mapping/projection.hpp>

#include "test_map_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace beyond {
namespace {

TEST(MapTransform, WorldMapRoundTrip) {
  const Vec3d start(1.5, 0.2, -3.0);
  const double yaw = 0.7;
  const Vec3d w(4.0, 1.0, 2.0);
  const Vec3d m = world_to_map(w, start, yaw);
  EXPECT_NEAR((map_to_world(m, start, yaw) - w).norm(), 0.0, 1e-12);
  // The start heading is -z in the map: a point 2 m ahead of the start in the world.
  const Vec3d ahead = start + 2.0 * Vec3d(-std::sin(yaw), 0, -std::cos(yaw));
  const Vec3d ma = world_to_map(ahead, start, yaw);
  EXPECT_NEAR(ma.x(), 0.0, 1e-12);
  EXPECT_NEAR(ma.z(), -2.0, 1e-12);
  // Its right-hand side is +x.
  const Vec3d right = start + Vec3d(std::cos(yaw), 0, -std::sin(yaw));
  EXPECT_NEAR(world_to_map(right, start, yaw).x(), 1.0, 1e-12);
}

TEST(GridGeometry, CellConvention) {
  GridGeometry g{512, 0.1};
  EXPECT_EQ(g.cell_of(0, 0), (Cell{256, 256}));
  EXPECT_EQ(g.cell_of(1.0, -2.0), (Cell{236, 266}));  // rows follow +z, cols +x
  EXPECT_EQ(g.cell_of(0.049, -0.049), (Cell{256, 256}));
  EXPECT_EQ(g.cell_of(0.051, 0), (Cell{256, 257}));
  const Vec2d c = g.center_of({236, 266});
  EXPECT_NEAR(c.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.y(), -2.0, 1e-12);
  EXPECT_FALSE(g.inside(g.cell_of(30.0, 0)));
  EXPECT_THROW((GridGeometry{0, 0.1}.validate()), InputError);
  EXPECT_THROW((GridGeometry{10, 0.0}.validate()), InputError);
}

// A wall at world z = wz seen from a rotated start frame: every wall pixel projects onto the wall.
void check_wall(const SensorSpec& spec, double tilt) {
  Scene s;
  s.id = "wall";
  const float wz = -3.f;
  test::add_wall_z(s, wz, -50.f, 50.f, -50.f, 50.f);
  test::Start start{Vec3d(0.7, 0.0, 1.2), 0.9};
  const Vec3d pos(0.2, 0.0, 0.4);
  const double yaw = 0.15;  // world yaw: almost facing the wall
  const Frame f = test::render_at(s, spec, pos, yaw, tilt);
  const DepthProjector proj(spec);
  PointCloud cloud;
  proj.project(f, test::map_pose(start, pos, yaw, tilt), cloud);
  ASSERT_EQ(cloud.points.size(), f.num_pixels());
  int valid = 0;
  for (const MapPoint& p : cloud.points) {
    if (p.flags != kPointValid) continue;
    ++valid;
    const Vec3d w = map_to_world(Vec3d(p.x, p.y, p.z), start.position, start.yaw);
    EXPECT_NEAR(w.z(), wz, 2e-3) << "pixel " << p.pixel;
  }
  EXPECT_GT(valid, static_cast<int>(f.num_pixels()) / 2);
  // The camera centre in the map frame.
  const Vec3d cam = map_to_world(cloud.camera, start.position, start.yaw);
  EXPECT_NEAR((cam - (pos + Vec3d(0, spec.sensor_height, 0))).norm(), 0.0, 1e-9);
}

TEST(DepthProjector, WallLandsOnWallMetres) {
  SensorSpec spec = sensor_preset("fast");
  check_wall(spec, 0.0);
  check_wall(spec, -0.3);
}

TEST(DepthProjector, WallLandsOnWallNormalisedNonSquare) {
  SensorSpec spec = sensor_preset("fast");
  spec.width = 64;
  spec.height = 40;
  spec.hfov_deg = 70;
  spec.vfov_deg = 50;
  spec.normalize_depth = true;
  check_wall(spec, 0.25);
}

TEST(DepthProjector, ClipFlags) {
  Scene s;
  s.id = "far";
  test::add_wall_z(s, -8.f, -50.f, 50.f, -50.f, 50.f);  // beyond max_depth 5
  const SensorSpec spec = sensor_preset("fast");
  Frame f = test::render_at(s, spec, Vec3d::Zero(), 0.0);
  const DepthProjector proj(spec);
  PointCloud cloud;
  proj.project(f, MapPose{}, cloud);
  for (const MapPoint& p : cloud.points) EXPECT_EQ(p.flags, kPointClippedFar);
  // Nothing at all: reads min_depth, flagged near.
  Scene empty;
  empty.id = "none";
  test::add_wall_z(empty, 8.f, -1.f, 1.f, -1.f, 1.f);  // behind the camera
  f = test::render_at(empty, spec, Vec3d::Zero(), 0.0);
  proj.project(f, MapPose{}, cloud);
  for (const MapPoint& p : cloud.points) EXPECT_EQ(p.flags, kPointClippedNear);
}

TEST(DepthProjector, RejectsWrongFrames) {
  const DepthProjector proj(sensor_preset("fast"));
  Frame f;
  f.width = 10;
  f.height = 10;
  f.depth.assign(100, 1.f);
  PointCloud cloud;
  EXPECT_THROW(proj.project(f, MapPose{}, cloud), UsageError);
  f.width = 128;
  f.height = 128;
  f.depth.clear();
  EXPECT_THROW(proj.project(f, MapPose{}, cloud), UsageError);
  f.depth.assign(128 * 128, 1.f);
  MapPose bad;
  bad.yaw = std::nan("");
  EXPECT_THROW(proj.project(f, bad, cloud), UsageError);
}

}  // namespace
}  // namespace beyond
