// Camera sensors: depth (planar, clipped, normalised), semantic ids and categories, image
// geometry (HFOV, yaw, tilt), RGB, proximity, packet vs single-ray, buffer reuse, PNG/NPY
// writers and `beyond render` end to end.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/render/image_io.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include "../common/test_scenes.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <thread>

namespace beyond {
namespace {

using test::add_box;
using test::add_floor;
using test::add_quad;
using test::add_wall_z;

constexpr double kPi = 3.14159265358979323846;
float deg(double d) {
  return static_cast<float>(d * kPi / 180.0);
}

/// A camera spec with the given size and HFOV, camera 1 m above the base, depth 0.5-5 m.
SensorSpec spec_of(int w, int h, double hfov = 90.0) {
  SensorSpec s = sensor_preset("fast");
  s.width = w;
  s.height = h;
  s.hfov_deg = hfov;
  s.sensor_height = 1.0;
  s.min_depth = 0.5;
  s.max_depth = 5.0;
  s.normalize_depth = false;
  return s;
}

/// A big wall (structure) in the plane z = -distance, covering the whole view from the origin.
Scene wall_scene(float distance) {
  Scene s;
  s.id = "wall";
  add_wall_z(s, -distance, -100.f, 100.f, -100.f, 100.f);
  return s;
}

Frame render_once(const Scene& scene, const SensorSpec& spec, const CameraPose& pose,
                  SensorMask mask = kSensorAll, bool packet = true) {
  const RayScene rays(scene);
  const SceneAppearance look(scene);
  const Camera camera(spec);
  Frame f;
  render(rays, look, camera, pose, mask, f, packet);
  return f;
}

float depth_at(const Frame& f, int col, int row) {
  return f.depth[static_cast<size_t>(row * f.width + col)];
}
int32_t id_at(const Frame& f, int col, int row) {
  return f.object_id[static_cast<size_t>(row * f.width + col)];
}

// --- depth --------------------------------------------------------------------------------------

TEST(Sensors, DepthOfWallAheadIsPlanarZDepth) {
  const SensorSpec spec = spec_of(65, 49, 90.0);  // odd sizes: an exact centre pixel
  const Frame f = render_once(wall_scene(3.f), spec, CameraPose{});
  ASSERT_EQ(f.depth.size(), 65u * 49u);
  EXPECT_NEAR(depth_at(f, 32, 24), 3.f, 1e-5f);
  // Fronto-parallel wall: every pixel reads the same z-depth, not the ray length (which is
  // 3 / cos(~44 deg) ~ 4.2 m at the corners).
  for (float d : f.depth) ASSERT_NEAR(d, 3.f, 1e-5f);
  EXPECT_NEAR(depth_at(f, 0, 0), 3.f, 1e-5f);
}

TEST(Sensors, DepthAtAnAngleIsAlongTheOpticalAxis) {
  // Yawed 30 degrees left of a wall's normal: the pixel column's z-depth is d / cos(30) at the
  // centre pixel.
  const SensorSpec spec = spec_of(65, 49, 90.0);
  CameraPose pose;
  pose.yaw = deg(30.0);
  const Frame f = render_once(wall_scene(2.f), spec, pose);
  EXPECT_NEAR(depth_at(f, 32, 24), 2.f / std::cos(deg(30.0)), 1e-4f);
}

TEST(Sensors, DepthClipsLikeHabitat) {
  SensorSpec spec = spec_of(16, 16);
  // Nearer than min_depth reads min_depth.
  Frame f = render_once(wall_scene(0.3f), spec, CameraPose{});
  for (float d : f.depth) ASSERT_EQ(d, 0.5f);
  // Beyond max_depth reads max_depth.
  f = render_once(wall_scene(8.f), spec, CameraPose{});
  for (float d : f.depth) ASSERT_EQ(d, 5.f);
  // Nothing hit reads 0 before clipping, hence min_depth (habitat-sim's far-plane patch).
  Scene empty = wall_scene(8.f);
  CameraPose back;
  back.yaw = deg(180.0);  // looking away from the only wall
  f = render_once(empty, spec, back);
  for (float d : f.depth) ASSERT_EQ(d, 0.5f);
  for (int32_t id : f.object_id) ASSERT_EQ(id, 0);
  // A scene with no triangles at all reads the same.
  f = render_once(Scene{}, spec, CameraPose{});
  for (float d : f.depth) ASSERT_EQ(d, 0.5f);
  for (uint8_t c : f.rgb) ASSERT_EQ(c, 0);

  // Normalised: (d - min) / (max - min).
  spec.normalize_depth = true;
  f = render_once(wall_scene(2.75f), spec, CameraPose{});
  EXPECT_NEAR(depth_at(f, 8, 8), 0.5f, 1e-5f);
  f = render_once(wall_scene(0.3f), spec, CameraPose{});
  for (float d : f.depth) ASSERT_EQ(d, 0.f);
  f = render_once(wall_scene(8.f), spec, CameraPose{});
  for (float d : f.depth) ASSERT_EQ(d, 1.f);
}

TEST(Sensors, EveryPixelOfPartialTilesIsRendered) {
  // 130 x 67 is not a multiple of the 4x4 tile: edge tiles are partial.
  const Camera camera(spec_of(130, 67));
  std::vector<int> seen(130 * 67, 0);
  for (int k = 0; k < camera.num_tiles(); ++k)
    for (int l = 0; l < camera.tile_count(k); ++l) ++seen[camera.tile_pixels(k)[l]];
  for (int s : seen) ASSERT_EQ(s, 1);
  const Frame f = render_once(wall_scene(2.f), spec_of(130, 67), CameraPose{});
  for (float d : f.depth) ASSERT_NEAR(d, 2.f, 1e-5f);
}

// --- semantic -----------------------------------------------------------------------------------

/// A wall at z = -4 (structure), a box of object 7 ("chair") straight ahead at camera height and
/// a box of object 3 ("bed") far to the left.
Scene semantic_scene() {
  Scene s;
  s.id = "semantic";
  add_wall_z(s, -4.f, -20.f, 20.f, -10.f, 10.f);
  add_box(s, {-3.5f, 0.f, -3.5f}, {-2.5f, 0.5f, -2.5f}, 3, "bed");
  add_box(s, {-0.3f, 0.7f, -2.3f}, {0.3f, 1.3f, -1.7f}, 7, "chair");
  return s;
}

TEST(Sensors, SemanticIdsAndCategories) {
  const Scene scene = semantic_scene();
  const SceneAppearance look(scene);
  ASSERT_EQ(look.categories(), (std::vector<std::string>{"bed", "chair"}));
  EXPECT_EQ(look.category_index("chair"), 1);
  EXPECT_EQ(look.category_index("sofa"), -1);
  EXPECT_EQ(look.category_of(3), 0);
  EXPECT_EQ(look.category_of(0), -1);
  EXPECT_EQ(look.category_of(12345), -1);

  const Frame f = render_once(scene, spec_of(65, 65), CameraPose{});
  EXPECT_EQ(id_at(f, 32, 32), 7);
  EXPECT_EQ(f.category[32 * 65 + 32], 1);
  // Corners see the wall: structure, no category.
  EXPECT_EQ(id_at(f, 0, 0), 0);
  EXPECT_EQ(f.category[0], -1);
  EXPECT_EQ(id_at(f, 64, 0), 0);
  // The bed shows up at the left, in the lower half, with its category.
  bool bed = false;
  for (int r = 0; r < 65; ++r)
    for (int c = 0; c < 65; ++c)
      if (id_at(f, c, r) == 3) {
        bed = true;
        EXPECT_LT(c, 32);
        EXPECT_GT(r, 32);
        EXPECT_EQ(f.category[static_cast<size_t>(r * 65 + c)], 0);
      }
  EXPECT_TRUE(bed);
}

// --- image geometry -----------------------------------------------------------------------------

/// A thin vertical pole of object 1 at horizontal angle `angle_deg` right of -Z, 3 m away.
Scene pole_scene(double angle_deg, float height_centre = 1.f) {
  Scene s;
  s.id = "pole";
  const float x = 3.f * std::tan(deg(angle_deg)), z = -3.f;
  add_box(s, {x - 0.01f, height_centre - 2.f, z - 0.01f},
          {x + 0.01f, height_centre + 2.f, z + 0.01f}, 1, "pole");
  return s;
}

/// Mean column of the object-1 pixels in row `row` (-1 when none).
double mean_col(const Frame& f, int row, int32_t id = 1) {
  double sum = 0;
  int n = 0;
  for (int c = 0; c < f.width; ++c)
    if (id_at(f, c, row) == id) sum += c + 0.5, ++n;
  return n ? sum / n : -1.0;
}

TEST(Sensors, ObjectAtKnownAngleAppearsAtExpectedColumn) {
  for (const double hfov : {58.0, 79.0, 90.0}) {
    const SensorSpec spec = spec_of(641, 121, hfov);
    const double fx = (641 / 2.0) / std::tan(hfov * kPi / 360.0);
    for (const double angle : {-20.0, 0.0, 12.0, 25.0}) {
      const Frame f = render_once(pole_scene(angle), spec, CameraPose{}, kSensorSemantic);
      const double expected = 641 / 2.0 + fx * std::tan(angle * kPi / 180.0);
      EXPECT_NEAR(mean_col(f, 60), expected, 1.0) << "hfov " << hfov << " angle " << angle;
    }
  }
}

TEST(Sensors, YawTurnsLeftAndMovesTheViewRight) {
  const SensorSpec spec = spec_of(641, 121, 79.0);
  const double fx = (641 / 2.0) / std::tan(79.0 * kPi / 360.0);
  CameraPose pose;
  pose.yaw = deg(15.0);  // turn left: a pole straight ahead of the base moves to the right
  const Frame f = render_once(pole_scene(0.0), spec, pose, kSensorSemantic);
  EXPECT_NEAR(mean_col(f, 60), 641 / 2.0 + fx * std::tan(15.0 * kPi / 180.0), 1.0);
  // Facing -X (yaw +90) a pole at -X is centred.
  Scene s;
  add_box(s, {-3.01f, 0.f, -0.01f}, {-2.99f, 2.f, 0.01f}, 1, "pole");
  pose.yaw = deg(90.0);
  const Frame g = render_once(s, spec, pose, kSensorSemantic);
  EXPECT_NEAR(mean_col(g, 60), 641 / 2.0, 1.0);
}

TEST(Sensors, TiltMovesTheViewUpAndDown) {
  // A thin horizontal bar at camera height, 3 m ahead.
  Scene s;
  s.id = "bar";
  add_box(s, {-5.f, 1.99f, -3.01f}, {5.f, 2.01f, -2.99f}, 1, "bar");
  SensorSpec spec = spec_of(121, 481, 79.0);
  spec.sensor_height = 2.0;
  const Camera camera(spec);
  auto mean_row = [](const Frame& f) {
    double sum = 0;
    int n = 0;
    for (int r = 0; r < f.height; ++r)
      if (id_at(f, f.width / 2, r) == 1) sum += r + 0.5, ++n;
    return n ? sum / n : -1.0;
  };
  CameraPose pose;
  EXPECT_NEAR(mean_row(render_once(s, spec, pose, kSensorSemantic)), 481 / 2.0, 1.0);
  // Looking up by 10 degrees: the bar moves down the image by fy * tan(10 deg).
  pose.tilt = deg(10.0);
  EXPECT_NEAR(mean_row(render_once(s, spec, pose, kSensorSemantic)),
              481 / 2.0 + camera.fy() * std::tan(10.0 * kPi / 180.0), 1.0);
  pose.tilt = deg(-10.0);
  EXPECT_NEAR(mean_row(render_once(s, spec, pose, kSensorSemantic)),
              481 / 2.0 - camera.fy() * std::tan(10.0 * kPi / 180.0), 1.0);
}

TEST(Sensors, VerticalFieldOfView) {
  // Square pixels by default: fy == fx; an explicit VFOV (vribot's Kinect) sets fy on its own.
  const Camera square(spec_of(640, 480, 79.0));
  EXPECT_NEAR(square.fy(), square.fx(), 1e-9);
  const Camera kinect(sensor_preset("vribot"));
  EXPECT_NEAR(kinect.fx(), 320.0 / std::tan(29.0 * kPi / 180.0), 1e-9);
  EXPECT_NEAR(kinect.fy(), 240.0 / std::tan(21.5 * kPi / 180.0), 1e-9);
  // Projection and per-pixel directions agree.
  const Vec3f d = kinect.direction(100, 400);
  const auto p = kinect.project(d.cast<double>() * 2.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 100.5, 1e-4);
  EXPECT_NEAR(p->y(), 400.5, 1e-4);
  EXPECT_FALSE(kinect.project(Vec3d(0, 0, 1)).has_value());
}

// --- RGB ----------------------------------------------------------------------------------------

TEST(Sensors, RgbIsTheVertexColourInSrgb) {
  EXPECT_EQ(linear_to_srgb8(0.f), 0);
  EXPECT_EQ(linear_to_srgb8(1.f), 255);
  EXPECT_EQ(linear_to_srgb8(0.5f), 188);  // sRGB(0.5) = 0.7354
  EXPECT_EQ(linear_to_srgb8(-1.f), 0);
  EXPECT_EQ(linear_to_srgb8(std::nanf("")), 0);

  Scene s = semantic_scene();
  s.colors.assign(s.positions.size(), Vec3f(0.9f, 0.9f, 0.9f));
  // The chair box's 8 vertices are the last ones added.
  for (size_t i = s.positions.size() - 8; i < s.positions.size(); ++i)
    s.colors[i] = Vec3f(0.2f, 0.6f, 0.05f);
  const Frame f = render_once(s, spec_of(65, 65), CameraPose{}, kSensorRgb);
  const size_t c = 3 * (32 * 65 + 32);
  EXPECT_EQ(f.rgb[c + 0], linear_to_srgb8(0.2f));
  EXPECT_EQ(f.rgb[c + 1], linear_to_srgb8(0.6f));
  EXPECT_EQ(f.rgb[c + 2], linear_to_srgb8(0.05f));
  EXPECT_EQ(f.rgb[0], linear_to_srgb8(0.9f));  // the wall
  EXPECT_TRUE(f.depth.empty());                // not requested
  EXPECT_TRUE(f.object_id.empty());
}

TEST(Sensors, RgbInterpolatesVertexColours) {
  // A wall whose left edge is red and right edge blue: the image goes from red to blue.
  Scene s;
  s.id = "gradient";
  add_quad(s, {-3.f, -3.f, -3.f}, {3.f, -3.f, -3.f}, {3.f, 5.f, -3.f}, {-3.f, 5.f, -3.f}, 0);
  const Vec3f red(1, 0, 0), blue(0, 0, 1);
  s.colors = {red, blue, blue, red, blue, red};  // two triangles: (a, b, c) and (a, c, d)
  const Frame f = render_once(s, spec_of(65, 65, 90.0), CameraPose{}, kSensorRgb);
  auto px = [&](int col, int k) { return f.rgb[3 * static_cast<size_t>(32 * 65 + col) + k]; };
  EXPECT_GT(px(2, 0), px(2, 2));    // left: more red than blue
  EXPECT_LT(px(62, 0), px(62, 2));  // right: more blue than red
  // The centre column is at x = 0, halfway: both at linear 0.5.
  EXPECT_NEAR(px(32, 0), 188, 2);
  EXPECT_NEAR(px(32, 2), 188, 2);
  EXPECT_EQ(px(32, 1), 0);
}

TEST(Sensors, RgbOfATexturedQuadIsItsTexels) {
  // A wall filling the view, textured with a 2 x 2 image: red and green on its top row, blue and
  // a mid grey below. Texture coordinate (0, 0) is the quad's bottom-left corner.
  Scene s;
  s.id = "textured";
  add_quad(s, {-3.f, -3.f, -3.f}, {3.f, -3.f, -3.f}, {3.f, 5.f, -3.f}, {-3.f, 5.f, -3.f}, 0);
  const Vec2f a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  s.uvs = {a, b, c, a, c, d};  // two triangles: (a, b, c) and (a, c, d)
  Texture tex;
  tex.name = "four";
  tex.width = 2;
  tex.height = 2;
  tex.rgb = {255, 0, 0,   0,   255, 0,     // top row: red, green
             0,   0, 255, 128, 128, 128};  // bottom row: blue, grey
  s.textures = {tex};
  s.triangle_texture = {0, 0};
  s.validate("textured");
  // 90 degrees across 65 pixels, 3 m away: the view spans x in [-3, 3] and y in [-2, 4]; the
  // texture's rows meet at y = 1 (the image centre) and its columns at x = 0.
  const Frame f = render_once(s, spec_of(65, 65, 90.0), CameraPose{}, kSensorRgb);
  auto px = [&](int col, int row) {
    const size_t i = 3 * static_cast<size_t>(row * 65 + col);
    return std::array<int, 3>{f.rgb[i], f.rgb[i + 1], f.rgb[i + 2]};
  };
  EXPECT_EQ(px(10, 10), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(px(54, 10), (std::array<int, 3>{0, 255, 0}));
  EXPECT_EQ(px(10, 54), (std::array<int, 3>{0, 0, 255}));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(px(54, 54)[k], 128, 1);  // sRGB in, sRGB out
  // Each quadrant is one texel: nearest sampling, no blending across the seams.
  for (int row : {1, 20, 30})
    for (int col : {1, 20, 30}) EXPECT_EQ(px(col, row), px(10, 10)) << col << "," << row;

  // Vertex colours tint the texels; coordinates past 1 wrap around.
  s.colors.assign(s.positions.size(), Vec3f(0.5f, 0.5f, 0.5f));
  const Frame tinted = render_once(s, spec_of(65, 65, 90.0), CameraPose{}, kSensorRgb);
  EXPECT_EQ(tinted.rgb[3 * (10 * 65 + 10)], linear_to_srgb8(0.5f));
  EXPECT_EQ(tinted.rgb[3 * (10 * 65 + 10) + 1], 0);
  for (auto& uv : s.uvs) uv += Vec2f(3.f, -2.f);
  s.colors.clear();
  const Frame wrapped = render_once(s, spec_of(65, 65, 90.0), CameraPose{}, kSensorRgb);
  for (int row : {10, 54})
    for (int col : {10, 54})
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(wrapped.rgb[3 * static_cast<size_t>(row * 65 + col) + k], px(col, row)[k]);

  // A texture index past the table, or textures without coordinates, are refused.
  s.triangle_texture = {0, 1};
  EXPECT_THROW(SceneAppearance{s}, InputError);
  EXPECT_THROW(s.validate("textured"), InputError);
  s.triangle_texture = {0, 0};
  s.uvs.clear();
  EXPECT_THROW(SceneAppearance{s}, InputError);
}

TEST(Sensors, ATexturedHouseDiffersInRgbOnlyAndSurvivesASave) {
  HouseSettings settings;
  settings.textures = true;
  const Scene plain = generate_house("house_t", derive_seed(uint64_t{1}, 0));
  const Scene textured = generate_house("house_t", derive_seed(uint64_t{1}, 0), settings);
  // From the middle of the first room, looking along -z, 10 degrees down.
  const Room& room = plain.rooms.front();
  Vec2f mid = Vec2f::Zero();
  for (const Vec2f& p : room.footprint) mid += p / static_cast<float>(room.footprint.size());
  CameraPose pose;
  pose.position = Vec3f(mid.x(), 0.f, mid.y());
  pose.tilt = deg(-10.0);
  SensorSpec spec = spec_of(64, 64, 79.0);
  spec.rgb_shading = true;
  const Frame a = render_once(plain, spec, pose), b = render_once(textured, spec, pose);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.object_id, b.object_id);
  size_t differ = 0;
  for (size_t i = 0; i + 2 < a.rgb.size(); i += 3)
    differ += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  EXPECT_GT(differ, a.rgb.size() / 3 / 2);  // most of the view is floor, wall or ceiling
  // Saved and loaded again, the house renders the same bytes.
  const fs::path dir =
      fs::temp_directory_path() / ("beyond_textured_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  save_scene(textured, dir);
  const Scene loaded = load_scene(dir / "house_t.glb");
  EXPECT_EQ(loaded.textures.size(), textured.textures.size());
  const Frame c = render_once(loaded, spec, pose);
  EXPECT_EQ(c.depth, b.depth);
  EXPECT_TRUE(c.rgb == b.rgb);
  fs::remove_all(dir);
}

// --- proximity ----------------------------------------------------------------------------------

TEST(Sensors, ProximityIsTheDistanceToTheNearestWall) {
  Scene s;
  s.id = "corridor";
  add_floor(s, 0.f, 10.f);
  add_wall_z(s, -2.f, -10.f, 10.f, 0.f, 3.f);  // 2 m ahead
  // A wall in the plane x = 1.5 (1.5 m to the right).
  add_quad(s, {1.5f, 0.f, -10.f}, {1.5f, 0.f, 10.f}, {1.5f, 3.f, 10.f}, {1.5f, 3.f, -10.f}, 0);
  const RayScene rays(s);
  ProximitySpec spec;  // 19 rays over 180 degrees: one every 10 degrees, left to right
  std::vector<float> d;
  EXPECT_NEAR(read_proximity(rays, spec, CameraPose{}, d), 1.5f, 1e-5f);
  ASSERT_EQ(d.size(), 19u);
  EXPECT_NEAR(d[9], 2.f, 1e-5f);    // straight ahead
  EXPECT_NEAR(d[18], 1.5f, 1e-5f);  // pointing right
  EXPECT_EQ(d[0], 4.f);             // pointing left: clear within the 4 m range
  // Clipped to the range.
  spec.max_range = 1.0;
  EXPECT_EQ(read_proximity(rays, spec, CameraPose{}, d), 1.f);
  // Turned right by 90 degrees the x = 1.5 wall is straight ahead.
  spec.max_range = 4.0;
  CameraPose pose;
  pose.yaw = deg(-90.0);
  read_proximity(rays, spec, pose, d);
  EXPECT_NEAR(d[9], 1.5f, 1e-5f);
  // Through render(): the same reading.
  SensorSpec cam = spec_of(8, 8);
  const Frame f = render_once(s, cam, CameraPose{}, kSensorProximity);
  EXPECT_NEAR(f.proximity, 1.5f, 1e-5f);
  EXPECT_EQ(f.proximity_rays.size(), 19u);
  EXPECT_TRUE(f.depth.empty());
}

// --- paths, reuse, threads ----------------------------------------------------------------------

Scene cluttered_room() {
  Scene s;
  s.id = "cluttered";
  add_floor(s, 0.f, 6.f);
  add_wall_z(s, -4.f, -6.f, 6.f, 0.f, 3.f);
  add_wall_z(s, 4.f, -6.f, 6.f, 0.f, 3.f);
  Rng rng(11);
  for (int id = 1; id <= 40; ++id) {
    const Vec3f c(static_cast<float>(rng.uniform(-5, 5)), static_cast<float>(rng.uniform(0, 2.5)),
                  static_cast<float>(rng.uniform(-3.5, 3.5)));
    const Vec3f h(static_cast<float>(rng.uniform(0.05, 0.6)),
                  static_cast<float>(rng.uniform(0.05, 0.6)),
                  static_cast<float>(rng.uniform(0.05, 0.6)));
    add_box(s, c - h, c + h, id, id % 2 ? "chair" : "table");
  }
  s.colors.resize(s.positions.size());
  for (auto& c : s.colors)
    c = Vec3f(static_cast<float>(rng.uniform(0, 1)), static_cast<float>(rng.uniform(0, 1)),
              static_cast<float>(rng.uniform(0, 1)));
  return s;
}

CameraPose random_pose(Rng& rng) {
  CameraPose p;
  p.position =
      Vec3f(static_cast<float>(rng.uniform(-4, 4)), 0.f, static_cast<float>(rng.uniform(-3, 3)));
  p.yaw = static_cast<float>(rng.uniform(-kPi, kPi));
  p.tilt = static_cast<float>(rng.uniform(-0.5, 0.5));
  return p;
}

bool same_frame(const Frame& a, const Frame& b) {
  return a.width == b.width && a.height == b.height && a.depth == b.depth &&
         a.object_id == b.object_id && a.category == b.category && a.rgb == b.rgb &&
         a.proximity == b.proximity && a.proximity_rays == b.proximity_rays;
}

TEST(Sensors, PacketPathEqualsSingleRayRendering) {
  const Scene s = cluttered_room();
  const RayScene rays(s);
  const SceneAppearance look(s);
  SensorSpec spec = spec_of(70, 53, 79.0);
  spec.rgb_shading = true;
  const Camera camera(spec);
  Rng rng(3);
  for (int i = 0; i < 8; ++i) {
    const CameraPose pose = random_pose(rng);
    Frame a, b;
    render(rays, look, camera, pose, kSensorAll, a, true);
    render(rays, look, camera, pose, kSensorAll, b, false);
    ASSERT_TRUE(same_frame(a, b)) << "pose " << i;
    // Something other than structure is in view at least sometimes.
    if (i == 0) {
      std::set<int32_t> ids(a.object_id.begin(), a.object_id.end());
      EXPECT_GT(ids.size(), 0u);
    }
  }
}

TEST(Sensors, DepthIsRaySceneHitParameter) {
  // With no clipping in the way, depth is the t RayScene::intersect reports for the pixel's ray
  // (the direction has z = -1 in camera space, so t is the z-depth), for every pixel that hits.
  const Scene s = cluttered_room();
  const RayScene rays(s);
  const SceneAppearance look(s);
  SensorSpec spec = spec_of(40, 30, 79.0);
  spec.min_depth = 0.0;
  spec.max_depth = 1000.0;
  const Camera camera(spec);
  Rng rng(21);
  int hits = 0;
  for (int k = 0; k < 4; ++k) {
    const CameraPose pose = random_pose(rng);
    Frame f;
    render(rays, look, camera, pose, kSensorDepth | kSensorSemantic, f);
    const Eigen::Matrix3f rot = camera_rotation(pose);
    const Vec3f o = camera_center(pose, spec);
    for (int row = 0; row < 30; ++row)
      for (int col = 0; col < 40; ++col) {
        const Vec3f dir = rot * camera.direction(col, row);
        const Hit h = rays.intersect(o, dir);
        const size_t p = static_cast<size_t>(row * 40 + col);
        if (!h.hit) {
          EXPECT_EQ(f.depth[p], 0.f);
          EXPECT_EQ(f.object_id[p], 0);
          continue;
        }
        ++hits;
        ASSERT_FLOAT_EQ(f.depth[p], h.t) << col << "," << row;
        EXPECT_EQ(f.object_id[p], h.object_id);
        EXPECT_EQ(look.plane_t(h.triangle, o, dir, -1.f), h.t);
        // The z-depth is the distance of the hit point along the optical axis.
        const Vec3f forward = rot * Vec3f(0, 0, -1);
        EXPECT_NEAR(forward.dot(dir * h.t), h.t, 1e-4f * std::max(1.f, h.t));
      }
  }
  EXPECT_GT(hits, 1000);
}

TEST(Sensors, RenderingTwiceReusesTheFrameBuffers) {
  const Scene s = cluttered_room();
  const RayScene rays(s);
  const SceneAppearance look(s);
  const Camera camera(spec_of(64, 48));
  Rng rng(5);
  const CameraPose p1 = random_pose(rng), p2 = random_pose(rng);
  Frame f;
  render(rays, look, camera, p1, kSensorAll, f);
  const Frame first = f;
  const float* depth_ptr = f.depth.data();
  const int32_t* id_ptr = f.object_id.data();
  const uint8_t* rgb_ptr = f.rgb.data();
  const size_t depth_cap = f.depth.capacity(), rgb_cap = f.rgb.capacity();
  render(rays, look, camera, p2, kSensorAll, f);  // another pose in between
  EXPECT_FALSE(same_frame(f, first));
  render(rays, look, camera, p1, kSensorAll, f);
  EXPECT_TRUE(same_frame(f, first));
  EXPECT_EQ(f.depth.data(), depth_ptr);
  EXPECT_EQ(f.object_id.data(), id_ptr);
  EXPECT_EQ(f.rgb.data(), rgb_ptr);
  EXPECT_EQ(f.depth.capacity(), depth_cap);
  EXPECT_EQ(f.rgb.capacity(), rgb_cap);
  EXPECT_EQ(f.filled, kSensorAll);
  // Asking for less empties the other buffers but keeps their storage.
  render(rays, look, camera, p1, kSensorDepth, f);
  EXPECT_TRUE(f.rgb.empty());
  EXPECT_EQ(f.rgb.capacity(), rgb_cap);
  EXPECT_EQ(f.depth, first.depth);
  EXPECT_EQ(f.filled, kSensorDepth);
}

TEST(Sensors, ThreadsShareTheSceneAndGiveTheSameFrames) {
  const Scene s = cluttered_room();
  const RayScene rays(s);
  const SceneAppearance look(s);
  const Camera camera(spec_of(48, 40));
  Rng rng(9);
  std::vector<CameraPose> poses;
  for (int i = 0; i < 16; ++i) poses.push_back(random_pose(rng));
  std::vector<Frame> serial(poses.size()), parallel(poses.size());
  for (size_t i = 0; i < poses.size(); ++i)
    render(rays, look, camera, poses[i], kSensorAll, serial[i]);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (size_t i = static_cast<size_t>(t); i < poses.size(); i += 2)
        render(rays, look, camera, poses[i], kSensorAll, parallel[i]);
    });
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(same_frame(serial[i], parallel[i])) << i;
}

TEST(Sensors, MismatchedSceneIsAUsageError) {
  const Scene a = cluttered_room(), b = semantic_scene();
  const RayScene rays(a);
  const SceneAppearance look(b);
  Frame f;
  EXPECT_THROW(render(rays, look, Camera(spec_of(8, 8)), CameraPose{}, kSensorDepth, f),
               UsageError);
  // A non-finite pose is a usage error too, not a frame of NaN.
  const SceneAppearance same(a);
  CameraPose bad;
  bad.yaw = std::nanf("");
  EXPECT_THROW(render(rays, same, Camera(spec_of(8, 8)), bad, kSensorDepth, f), UsageError);
  bad = CameraPose{};
  bad.position.x() = std::numeric_limits<float>::infinity();
  std::vector<float> d;
  EXPECT_THROW(read_proximity(rays, ProximitySpec{}, bad, d), UsageError);
}

// --- specs --------------------------------------------------------------------------------------

TEST(SensorSpecs, PresetsAndJsonRoundTrip) {
  EXPECT_EQ(sensor_preset_names(),
            (std::vector<std::string>{"fast", "habitat-mp3d-2020", "vribot"}));
  const SensorSpec h = sensor_preset("habitat-mp3d-2020");
  EXPECT_EQ(h.width, 640);
  EXPECT_EQ(h.height, 480);
  EXPECT_EQ(h.hfov_deg, 79.0);
  EXPECT_EQ(h.sensor_height, 0.88);
  EXPECT_EQ(h.min_depth, 0.5);
  EXPECT_EQ(h.max_depth, 5.0);
  const SensorSpec v = sensor_preset("vribot");
  EXPECT_EQ(v.hfov_deg, 58.0);
  ASSERT_TRUE(v.vfov_deg.has_value());
  EXPECT_EQ(*v.vfov_deg, 43.0);
  const SensorSpec f = sensor_preset("fast");
  EXPECT_EQ(f.width, 128);
  EXPECT_EQ(f.height, 128);
  for (const auto& name : sensor_preset_names()) {
    const SensorSpec p = sensor_preset(name);
    EXPECT_EQ(sensor_spec_from_json(to_json(p)), p) << name;
    EXPECT_EQ(sensor_spec_from_json(json::parse(to_json(p).dump())), p) << name;
  }
  try {
    sensor_preset("kinect");
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("habitat-mp3d-2020"), std::string::npos);
  }
}

TEST(SensorSpecs, BadJsonNamesTheField) {
  auto field_of = [](const json& j) -> std::string {
    try {
      sensor_spec_from_json(j, "spec.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "spec.json");
      return e.field();
    }
    return "<no error>";
  };
  EXPECT_EQ(field_of({{"hfov", 90}}), "hfov");
  EXPECT_EQ(field_of({{"hfov_deg", 180}}), "hfov_deg");
  EXPECT_EQ(field_of({{"width", 0}}), "width");
  EXPECT_EQ(field_of({{"min_depth", 3.0}, {"max_depth", 2.0}}), "max_depth");
  EXPECT_EQ(field_of({{"max_depth", nullptr}}), "max_depth");
  EXPECT_EQ(field_of({{"proximity", {{"rays", 0}}}}), "proximity.rays");
  EXPECT_EQ(field_of({{"proximity", {{"range", 2}}}}), "proximity.range");
  EXPECT_EQ(field_of({{"proximity", 3}}), "proximity");
  EXPECT_EQ(field_of({{"name", ""}}), "name");
  EXPECT_EQ(field_of({{"width", 16}, {"height", 8000}}), "height");
  // Missing keys keep the fast preset; vfov null = square pixels.
  const SensorSpec s = sensor_spec_from_json({{"width", 320}, {"vfov_deg", nullptr}});
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 128);
  EXPECT_FALSE(s.vfov_deg.has_value());
}

TEST(SensorSpecs, ErrorsHaveTheParamTableFormat) {
  auto error_of = [](const json& j) -> std::string {
    try {
      sensor_spec_from_json(j, "spec.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  };
  EXPECT_EQ(error_of({{"hfov_deg", 180}}),
            "spec.json: hfov_deg: 180 is out of range (expected a number in (0, 170])");
  EXPECT_EQ(error_of({{"width", 0}}),
            "spec.json: width: 0 is out of range (expected an integer in [1, 8192])");
  EXPECT_EQ(error_of({{"vfov_deg", "wide"}}),
            "spec.json: vfov_deg: \"wide\" is not a number (expected a number in (0, 170])");
  EXPECT_EQ(error_of({{"max_depth", nullptr}}),
            "spec.json: max_depth: null is not a number (expected a number in (0, 1000])");
  EXPECT_EQ(error_of({{"min_depth", 3.0}, {"max_depth", 2.0}}),
            "spec.json: max_depth: 2 is not above min_depth (expected a number in (3, 1000])");
  EXPECT_EQ(error_of({{"normalize_depth", 1}}),
            "spec.json: normalize_depth: 1 is not a boolean (expected true or false)");
  EXPECT_EQ(error_of({{"hfov", 90}}),
            "spec.json: hfov: unknown parameter (expected one of: width, height, hfov_deg, "
            "vfov_deg, sensor_height, min_depth, max_depth, normalize_depth, rgb_shading, name, "
            "proximity)");
  EXPECT_EQ(error_of({{"proximity", {{"rays", 0}}}}),
            "spec.json: proximity.rays: 0 is out of range (expected an integer in [1, 4096])");
  EXPECT_EQ(error_of({{"proximity", {{"range", 2}}}}),
            "spec.json: proximity.range: unknown parameter (expected one of: rays, fov_deg, "
            "height, max_range)");
  EXPECT_EQ(error_of({{"name", ""}}),
            "spec.json: name: \"\" is empty (expected a non-empty string)");
  EXPECT_EQ(error_of({{"width", 16}, {"height", 8000}}),
            "spec.json: height: 8000 makes the square-pixel vertical field of view exceed 170 deg "
            "(expected vfov_deg set, or a height in [1, 221] for width 16 and hfov_deg 79)");
  EXPECT_EQ(error_of({{"width", 16}, {"height", 221}}), "<no error>");
  EXPECT_EQ(error_of({{"width", 16}, {"height", 222}}).substr(0, 23), "spec.json: height: 222 ");
  // Integral floats are integers, as before.
  EXPECT_EQ(sensor_spec_from_json(json::parse(R"({"width": 64.0})")).width, 64);
  // Values set in code: the same messages from validate().
  SensorSpec s = sensor_preset("fast");
  s.proximity.max_range = 0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "sensor spec: proximity.max_range: 0 is out of range (expected a number in (0, "
              "1000])");
  }
}

TEST(SensorSpecs, ToJsonKeysAndValuesAreUnchanged) {
  // These bytes feed run fingerprints: the table must keep them.
  EXPECT_EQ(to_json(sensor_preset("vribot")).dump(),
            R"({"height":480,"hfov_deg":58.0,"max_depth":4.0,"min_depth":0.8,"name":"vribot",)"
            R"("normalize_depth":false,"proximity":{"fov_deg":180.0,"height":0.25,)"
            R"("max_range":4.0,"rays":19},"rgb_shading":false,"sensor_height":0.95,)"
            R"("vfov_deg":43.0,"width":640})");
  EXPECT_EQ(to_json(sensor_preset("fast")).dump(),
            R"({"height":128,"hfov_deg":79.0,"max_depth":5.0,"min_depth":0.5,"name":"fast",)"
            R"("normalize_depth":false,"proximity":{"fov_deg":180.0,"height":0.25,)"
            R"("max_range":4.0,"rays":19},"rgb_shading":false,"sensor_height":0.88,)"
            R"("vfov_deg":null,"width":128})");
  SensorSpec s = sensor_preset("habitat-mp3d-2020");
  s.name = "custom";
  s.vfov_deg = 0.1 + 0.2;
  s.rgb_shading = true;
  s.proximity.rays = 7;
  const json j = to_json(s);
  EXPECT_EQ(sensor_spec_from_json(json::parse(j.dump()), "rt"), s);
  EXPECT_EQ(to_json(sensor_spec_from_json(j)).dump(), j.dump());
  // The tables describe every scalar field once.
  EXPECT_EQ(sensor_spec_params().describe().size(), 9u);
  EXPECT_EQ(proximity_spec_params().keys_text(), "one of: rays, fov_deg, height, max_range");
}

// --- PNG / NPY ----------------------------------------------------------------------------------

uint32_t be32(const std::string& s, size_t at) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(s[at])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(s[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<uint8_t>(s[at + 3]));
}

struct PngInfo {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
  std::string raw;  ///< decompressed IDAT (filter bytes included)
};

/// Parses a PNG: signature, chunk CRCs, IHDR, IDAT (zlib), IEND; fails the test on any defect.
PngInfo parse_png(const std::string& png) {
  PngInfo info;
  EXPECT_GE(png.size(), 8u + 25u + 12u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  size_t at = 8;
  std::string idat;
  bool end = false;
  while (at + 12 <= png.size() && !end) {
    const uint32_t len = be32(png, at);
    const std::string type = png.substr(at + 4, 4);
    EXPECT_LE(at + 12 + len, png.size());
    const uint32_t crc = static_cast<uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(png.data() + at + 4), 4 + len));
    EXPECT_EQ(crc, be32(png, at + 8 + len)) << type;
    const std::string data = png.substr(at + 8, len);
    if (type == "IHDR") {
      EXPECT_EQ(at, 8u);  // first chunk
      EXPECT_EQ(len, 13u);
      info.width = be32(data, 0);
      info.height = be32(data, 4);
      info.bit_depth = static_cast<uint8_t>(data[8]);
      info.colour_type = static_cast<uint8_t>(data[9]);
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      end = true;
    }
    at += 12 + len;
  }
  EXPECT_TRUE(end);
  EXPECT_EQ(at, png.size());
  const int channels = info.colour_type == 2 ? 3 : info.colour_type == 6 ? 4 : 1;
  uLongf raw_size = (info.width * channels + 1) * info.height;
  info.raw.assign(raw_size, '\0');
  EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(&info.raw[0]), &raw_size,
                       reinterpret_cast<const Bytef*>(idat.data()), idat.size()),
            Z_OK);
  EXPECT_EQ(raw_size, info.raw.size());
  return info;
}

TEST(ImageIo, PngIsValid) {
  const std::vector<uint8_t> rgb = {255, 0,  0,  0,  255, 0,  0,  0,  255,
                                    10,  20, 30, 40, 50,  60, 70, 80, 90};
  const PngInfo p = parse_png(encode_png(rgb.data(), rgb.size(), 3, 2, 3));
  EXPECT_EQ(p.width, 3u);
  EXPECT_EQ(p.height, 2u);
  EXPECT_EQ(p.bit_depth, 8);
  EXPECT_EQ(p.colour_type, 2);
  ASSERT_EQ(p.raw.size(), 2u * 10u);
  EXPECT_EQ(p.raw[0], 0);  // filter type None
  EXPECT_EQ(std::memcmp(p.raw.data() + 1, rgb.data(), 9), 0);
  EXPECT_EQ(std::memcmp(p.raw.data() + 11, rgb.data() + 9, 9), 0);

  const std::vector<uint8_t> grey(7 * 5, 128);
  const PngInfo g = parse_png(encode_png(grey.data(), grey.size(), 7, 5, 1));
  EXPECT_EQ(g.colour_type, 0);
  EXPECT_EQ(g.width, 7u);
  EXPECT_THROW(encode_png(grey.data(), grey.size(), 8, 5, 1), UsageError);  // too few bytes
  EXPECT_THROW(encode_png(grey.data(), grey.size(), 7, 5, 2), UsageError);
}

struct NpyInfo {
  std::string header;
  size_t data_at = 0;
};

NpyInfo parse_npy(const std::string& npy) {
  NpyInfo info;
  EXPECT_GE(npy.size(), 10u);
  EXPECT_EQ(npy.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(npy[6], 1);
  EXPECT_EQ(npy[7], 0);
  const size_t len =
      static_cast<uint8_t>(npy[8]) | (static_cast<size_t>(static_cast<uint8_t>(npy[9])) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);
  info.header = npy.substr(10, len);
  EXPECT_EQ(info.header.back(), '\n');
  info.data_at = 10 + len;
  return info;
}

TEST(ImageIo, NpyHeaderAndData) {
  const std::vector<float> v = {1.f, -2.5f, 3.f, 0.f, 1e-3f, 5.f};
  const std::string npy = encode_npy(v.data(), NpyType::kFloat32, {2, 3});
  const NpyInfo n = parse_npy(npy);
  EXPECT_NE(n.header.find("'descr': '<f4'"), std::string::npos) << n.header;
  EXPECT_NE(n.header.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(n.header.find("'shape': (2, 3)"), std::string::npos) << n.header;
  ASSERT_EQ(npy.size(), n.data_at + 6 * 4);
  std::vector<float> back(6);
  std::memcpy(back.data(), npy.data() + n.data_at, 24);  // the test host is little-endian
  EXPECT_EQ(back, v);

  const std::vector<int32_t> ids = {0, 7, -1, 3, 4};
  const NpyInfo m = parse_npy(encode_npy(ids.data(), NpyType::kInt32, {5}));
  EXPECT_NE(m.header.find("'descr': '<i4'"), std::string::npos);
  EXPECT_NE(m.header.find("'shape': (5,)"), std::string::npos) << m.header;
  const std::vector<uint8_t> rgb(2 * 2 * 3, 9);
  const NpyInfo r = parse_npy(encode_npy(rgb.data(), NpyType::kUint8, {2, 2, 3}));
  EXPECT_NE(r.header.find("'descr': '|u1'"), std::string::npos);
  EXPECT_NE(r.header.find("'shape': (2, 2, 3)"), std::string::npos);
  EXPECT_THROW(write_npy("/nonexistent/x.npy", v, {4, 2}), UsageError);  // shape mismatch
}

// --- CLI ----------------------------------------------------------------------------------------

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("beyond_test_sensors_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

int run_beyond(const std::string& args) {
  const std::string cmd = std::string("'") + BEYOND_BIN + "' " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A room: floor, four walls and a box of object 1 ahead; saved with save_scene.
Scene room_scene() {
  Scene s;
  s.id = "room";
  add_floor(s, 0.f, 3.f);
  add_wall_z(s, -3.f, -3.f, 3.f, 0.f, 2.5f);
  add_box(s, {-0.4f, 0.f, -2.f}, {0.4f, 1.f, -1.5f}, 1, "chair");
  s.colors.assign(s.positions.size(), Vec3f(0.5f, 0.4f, 0.3f));
  return s;
}

TEST(CliRender, WritesPngAndNpy) {
  TempDir dir("cli");
  save_scene(room_scene(), dir.path);
  const std::string scene = "'" + (dir.path / "room.glb").string() + "'";
  for (const char* sensor : {"depth", "semantic", "rgb"}) {
    const fs::path out = dir.path / (std::string(sensor) + ".png");
    ASSERT_EQ(run_beyond("render --scene " + scene + " --sensor fast --pose 0,0,0,0 --image " +
                         sensor + " --out '" + out.string() + "'"),
              0)
        << sensor;
    const PngInfo p = parse_png(read_file(out));
    EXPECT_EQ(p.width, 128u);
    EXPECT_EQ(p.height, 128u);
    EXPECT_EQ(p.colour_type, std::string(sensor) == "depth" ? 0 : 2);
  }
  // Semantic PNG: the centre pixel sees the chair (a non-black palette colour).
  {
    const PngInfo p = parse_png(read_file(dir.path / "semantic.png"));
    const size_t c = 64 * (128 * 3 + 1) + 1 + 3 * 64;
    uint8_t expected[3];
    semantic_color(1, expected);
    EXPECT_EQ(static_cast<uint8_t>(p.raw[c]), expected[0]);
    EXPECT_EQ(static_cast<uint8_t>(p.raw[c + 1]), expected[1]);
    EXPECT_EQ(static_cast<uint8_t>(p.raw[c + 2]), expected[2]);
  }
  // Depth as .npy: float32, (480, 640) for the Habitat preset, metres with --metric-depth.
  const fs::path npy = dir.path / "depth.npy";
  ASSERT_EQ(run_beyond("render --scene " + scene +
                       " --sensor habitat-mp3d-2020 --metric-depth --pose 0,0,0,0,0 --image depth "
                       "--out '" +
                       npy.string() + "'"),
            0);
  const std::string bytes = read_file(npy);
  const NpyInfo n = parse_npy(bytes);
  EXPECT_NE(n.header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(n.header.find("'shape': (480, 640)"), std::string::npos) << n.header;
  ASSERT_EQ(bytes.size(), n.data_at + 480u * 640u * 4u);
  float centre;
  std::memcpy(&centre, bytes.data() + n.data_at + 4 * (240 * 640 + 320), 4);
  EXPECT_NEAR(centre, 1.5f, 1e-4f);  // the chair's front face at z = -1.5
}

TEST(CliRender, BadArgumentsExitTwo) {
  TempDir dir("cli_bad");
  save_scene(room_scene(), dir.path);
  const std::string scene = "'" + (dir.path / "room.glb").string() + "'";
  const std::string out = " --out '" + (dir.path / "x.png").string() + "'";
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 1,2,three,0" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 1,2,3" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 1,2,3,4,5,6" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 0,0,0,nan" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 0,0,0,0 --agent nope" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 0,0,0,0 --sensor sonar" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 0,0,0,0 --image sonar" + out), 2);
  EXPECT_EQ(run_beyond("render --scene " + scene + " --pose 0,0,0,0 --out x.jpg"), 2);
  EXPECT_FALSE(fs::exists(dir.path / "x.png"));
}

}  // namespace
}  // namespace beyond
