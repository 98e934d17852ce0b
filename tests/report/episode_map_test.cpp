#include "../common/test_scenes.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/report/episode_map.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/habitat_io.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>

using namespace beyond;

namespace {

const Vec3d kStart(-3.0, 0.0, -3.0);
const Vec3d kViewPoint(2.6, 0.0, 2.4);

/// A 10 m x 10 m room with a table in the middle and a chair (the goal) near a corner; one
/// ObjectNav episode from kStart to the chair and one PointNav episode, in a temp dir.
struct Fixture {
  fs::path dir;
  Scene scene;
  AgentSpec agent;
  Fixture() {
    dir = fs::temp_directory_path() / ("beyond_map_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    scene.id = "tiny";
    test::add_floor(scene, 0.f, 5.f);
    test::add_box(scene, {-1.f, 0.f, -1.f}, {1.f, 1.f, 1.f}, 1, "table");
    test::add_box(scene, {3.f, 0.f, 3.f}, {3.5f, 0.8f, 3.5f}, 2, "chair");
    scene.floors.push_back(Floor{0, 0.f});
    save_scene(scene, dir / "scenes");

    EpisodeDataset ds;
    ds.task = EpisodeDataset::Task::ObjectNav;
    Episode ep;
    ep.episode_id = "7";
    ep.scene_id = "scenes/tiny.glb";
    ep.start_position = kStart;
    ep.start_rotation = yaw_to_quat_xyzw(0.0);
    ep.object_category = "chair";
    ep.info = ordered_json{{"geodesic_distance", 8.0}};
    ds.episodes.push_back(ep);
    ObjectGoal g;
    g.position = Vec3d(3.25, 0.4, 3.25);
    g.object_id = 2;
    g.object_name = "chair_2";
    g.object_category = "chair";
    ViewPoint vp;
    vp.position = kViewPoint;
    g.view_points.push_back(vp);
    vp.position = Vec3d(2.4, 0.0, 3.3);
    g.view_points.push_back(vp);
    ds.goals_by_category[goals_key(ep.scene_id, "chair")] = {g};
    ds.category_to_task_category_id["chair"] = 0;
    write_dataset(ds, dir / "episodes" / "val", "val", DatasetLayout::Split);

    EpisodeDataset pn;
    pn.task = EpisodeDataset::Task::PointNav;
    Episode p = ep;
    p.episode_id = "3";
    p.object_category.clear();
    PointGoal goal;
    goal.position = Vec3d(3.0, 0.0, -3.0);
    goal.radius = 0.2;
    p.goals = {goal};
    pn.episodes.push_back(p);
    write_dataset(pn, dir / "episodes" / "pointnav", "pointnav", DatasetLayout::Split);
  }
  ~Fixture() { fs::remove_all(dir); }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// The shortest path from kStart to `goal`, resampled every 0.2 m, as a trajectory.
ordered_json trajectory_to(const NavMesh& nav, const Vec3d& goal, std::vector<Vec3d>* points) {
  const PathResult r = nav.path(kStart.cast<float>(), goal.cast<float>());
  EXPECT_TRUE(r.ok());
  points->clear();
  points->push_back(kStart);
  for (size_t i = 1; i < r.points.size(); ++i) {
    const Vec3d a = r.points[i - 1].cast<double>(), b = r.points[i].cast<double>();
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.2)));
    for (int k = 1; k <= steps; ++k) points->push_back(a + (b - a) * (double(k) / steps));
  }
  ordered_json t;
  t["positions"] = ordered_json::array();
  t["yaws"] = ordered_json::array();
  t["actions"] = ordered_json::array();
  for (const auto& p : *points) {
    t["positions"].push_back({p.x(), p.y(), p.z()});
    t["yaws"].push_back(0.0);
    t["actions"].push_back(1);
  }
  return t;
}

EpisodeMapRequest request(const std::string& name) {
  Fixture& f = fixture();
  EpisodeMapRequest r;
  r.scene_file = f.dir / "scenes" / "tiny.glb";
  r.episodes = f.dir / "episodes" / "val" / "val.json.gz";
  r.scene_id = "scenes/tiny.glb";
  r.episode_id = "7";
  r.agent = f.agent;
  r.cache_dir = f.dir / "cache";
  r.title = "oracle set0 ep 7: success (SPL 0.93)";
  r.out_png = f.dir / "maps" / (name + ".png");
  return r;
}

cv::Vec3b pixel_of(const MapColor& c) {
  return cv::Vec3b(c.b, c.g, c.r);
}

bool is_viridis(const cv::Vec3b& px) {
  static const cv::Mat colours = [] {
    cv::Mat ramp(1, 256, CV_8UC1), out;
    for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
    cv::applyColorMap(ramp, out, cv::COLORMAP_VIRIDIS);
    return out;
  }();
  for (int i = 0; i < 256; ++i)
    if (colours.at<cv::Vec3b>(0, i) == px) return true;
  return false;
}

/// The frame of a map of the fixture's scene: its navmesh floor is all at the start's level and
/// holds the start, the path and the goals.
EpisodeMapFrame frame_of(const NavMesh& nav) {
  const TriMesh walk = nav.walkable_mesh();
  double min_x = 1e9, min_z = 1e9, max_x = -1e9, max_z = -1e9;
  for (const auto& t : walk.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3f& p = walk.positions[t[k]];
      min_x = std::min<double>(min_x, p.x());
      max_x = std::max<double>(max_x, p.x());
      min_z = std::min<double>(min_z, p.z());
      max_z = std::max<double>(max_z, p.z());
    }
  return episode_map_frame(min_x, min_z, max_x, max_z);
}

}  // namespace

TEST(EpisodeMapFrame, ScaleMarginAndCap) {
  const EpisodeMapFrame f = episode_map_frame(-5, -4, 15, 6);
  EXPECT_DOUBLE_EQ(f.px_per_m, 20.0);
  EXPECT_EQ(f.map_width, 440);   // (20 + 2) m
  EXPECT_EQ(f.map_height, 240);  // (10 + 2) m
  EXPECT_EQ(f.col(-6.0), 0);
  EXPECT_EQ(f.row(-5.0), f.top);
  EXPECT_GT(f.top, 0);
  EXPECT_GT(f.bottom, 0);
  EXPECT_EQ(f.height(), f.top + 240 + f.bottom);

  const EpisodeMapFrame big = episode_map_frame(0, 0, 198, 48);
  EXPECT_EQ(big.map_width, 1600);
  EXPECT_DOUBLE_EQ(big.px_per_m, 8.0);

  const EpisodeMapFrame small = episode_map_frame(0, 0, 1, 1);
  EXPECT_EQ(small.map_width, 360);  // widened, centred
  EXPECT_EQ(small.col(0.5), 180);
}

TEST(EpisodeMap, DrawsFloorObstaclesGoalStartAndPath) {
  Fixture& f = fixture();
  const NavMesh nav = NavMesh::build(f.scene, f.agent.navmesh_settings());
  std::vector<Vec3d> pts;
  EpisodeMapRequest r = request("objectnav");
  r.trajectory = trajectory_to(nav, kViewPoint, &pts);
  ASSERT_GT(pts.size(), 20u);

  const auto files = draw_episode_maps({r});
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0], r.out_png);
  ASSERT_TRUE(fs::exists(r.out_png));
  EXPECT_EQ(read_file(r.out_png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const cv::Mat img = cv::imread(r.out_png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());

  // Cropped to the floor (the navmesh, eroded by the agent radius) with the frame's margin.
  const EpisodeMapFrame frame = frame_of(nav);
  EXPECT_EQ(img.cols, frame.width());
  EXPECT_EQ(img.rows, frame.height());
  EXPECT_EQ(frame.map_width, 360);  // widened so that the legend fits
  EXPECT_NEAR(frame.map_height, (9.8 + 2.0) * 20, 4);
  auto at = [&](double x, double z) { return img.at<cv::Vec3b>(frame.row(z), frame.col(x)); };

  EXPECT_EQ(at(kStart.x(), kStart.z()), pixel_of(kMapStart));
  EXPECT_EQ(at(0.0, 0.0), pixel_of(kMapObstacle));     // the table
  EXPECT_EQ(at(3.25, 3.25), pixel_of(kMapGoal));       // the chair
  EXPECT_EQ(at(-4.0, 4.0), pixel_of(kMapFloor));       // open floor
  EXPECT_EQ(at(-5.8, 0.0), pixel_of(kMapBackground));  // margin outside the floor
  EXPECT_EQ(at(pts.back().x(), pts.back().z()), pixel_of(kMapEnd));

  // The path is coloured by time: viridis pixels, early ones different from late ones.
  const size_t early = 4, late = pts.size() - 4;
  const cv::Vec3b pe = at(pts[early].x(), pts[early].z()), pl = at(pts[late].x(), pts[late].z());
  EXPECT_TRUE(is_viridis(pe)) << pe;
  EXPECT_TRUE(is_viridis(pl)) << pl;
  EXPECT_NE(pe, pl);
  EXPECT_TRUE(is_viridis(at(pts[pts.size() / 2].x(), pts[pts.size() / 2].z())));

  // Deterministic bytes.
  EpisodeMapRequest again = r;
  again.out_png = f.dir / "maps" / "again.png";
  draw_episode_maps({again});
  EXPECT_EQ(read_file(r.out_png), read_file(again.out_png));
}

TEST(EpisodeMap, ShortestPathAndViewPointsAreDrawn) {
  Fixture& f = fixture();
  const NavMesh nav = NavMesh::build(f.scene, f.agent.navmesh_settings());
  EpisodeMapRequest r = request("nopath");  // no trajectory: only the shortest path shows
  const auto files = draw_episode_maps({r});
  const cv::Mat img = cv::imread(files.at(0).string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  const EpisodeMapFrame frame = frame_of(nav);
  ASSERT_EQ(img.rows, frame.height());
  size_t dashes = 0, view_points = 0, path = 0;
  for (int y = frame.top; y < frame.top + frame.map_height; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      dashes += p == pixel_of(kMapShortestPath);
      view_points += p == pixel_of(kMapViewPoint);
      path += p != pixel_of(kMapBackground) && p != pixel_of(kMapFloor) && is_viridis(p);
    }
  EXPECT_GT(dashes, 100u);     // ~8 m of dashed line, 2 px wide
  EXPECT_GE(view_points, 4u);  // two view points, 3 px dots
  EXPECT_EQ(path, 0u);
}

TEST(EpisodeMap, PointNavAndSeveralRequestsOfOneScene) {
  Fixture& f = fixture();
  EpisodeMapRequest a = request("point");
  a.episodes = f.dir / "episodes" / "pointnav";
  a.episode_id = "3";
  a.trajectory =
      ordered_json{{"positions", {{-3.0, 0.0, -3.0}, {0.0, 0.0, -3.0}, {3.0, 0.0, -3.0}}}};
  EpisodeMapRequest b = request("second");
  b.cache_dir.clear();  // another group: built without a cache
  EpisodeMapRequest c = request("third");
  const auto files = draw_episode_maps({a, b, c});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0], a.out_png);
  EXPECT_EQ(files[1], b.out_png);
  EXPECT_EQ(files[2], c.out_png);
  for (const auto& p : files) EXPECT_TRUE(fs::exists(p)) << p;
  const cv::Mat img = cv::imread(a.out_png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_GT(img.cols, 0);
}

TEST(EpisodeMap, MissingEpisodeSceneOrBadTrajectoryIsInputError) {
  Fixture& f = fixture();
  EpisodeMapRequest r = request("missing");
  r.episode_id = "999";
  EXPECT_THROW(draw_episode_maps({r}), InputError);
  r = request("missing");
  r.scene_id = "scenes/other.glb";
  EXPECT_THROW(draw_episode_maps({r}), InputError);
  r = request("missing");
  r.scene_file = f.dir / "scenes" / "nope.glb";
  EXPECT_THROW(draw_episode_maps({r}), InputError);
  r = request("missing");
  r.episodes = f.dir / "episodes" / "none.json.gz";
  EXPECT_THROW(draw_episode_maps({r}), InputError);
  r = request("missing");
  r.trajectory = ordered_json{{"positions", {{1.0, 2.0}}}};
  EXPECT_THROW(draw_episode_maps({r}), InputError);
  EXPECT_FALSE(fs::exists(f.dir / "maps" / "missing.png"));
}
