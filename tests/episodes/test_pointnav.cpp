// gen-episodes --task pointnav: bins, Habitat's PointNav rules, goal sharing, determinism and the
// Habitat file layout (read back, compared with the Gibson PointNav fixture).
#include <beyond/core/error.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/habitat_io.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <map>
#include <set>

#include "../common/generation.hpp"
#include "../common/test_scenes.hpp"

using namespace beyond;

namespace {

using test::add_box;

/// A 10 x 6 m ground floor with a partition wall (so some pairs have geodesic/euclidean > 1.1),
/// and a 0.9 m high mezzanine over x in [6, 10] reached by a staircase of 0.15 m steps: starts on
/// the mezzanine never pair with goals on the ground floor (|Δy| = 0.9 > 0.5). A lone 1 x 1 m
/// tile far away is an island too small for a start.
Scene two_levels() {
  Scene s;
  s.id = "two_levels";
  add_box(s, {-0.1f, -0.1f, -0.1f}, {10.1f, 0.f, 6.1f}, 0);  // ground floor
  const float h = 2.5f;
  add_box(s, {-0.2f, 0, -0.2f}, {10.2f, h, -0.1f}, 0);   // north wall
  add_box(s, {-0.2f, 0, 6.1f}, {10.2f, h, 6.2f}, 0);     // south wall
  add_box(s, {-0.2f, 0, -0.1f}, {-0.1f, h, 6.1f}, 0);    // west wall
  add_box(s, {10.1f, 0, -0.1f}, {10.2f, h, 6.1f}, 0);    // east wall
  add_box(s, {2.0f, 0, -0.1f}, {2.1f, h, 4.0f}, 0);      // partition, open at z > 4
  add_box(s, {6.0f, 0, -0.1f}, {10.1f, 0.9f, 6.1f}, 0);  // mezzanine
  for (int i = 0; i < 6; ++i) {                          // stairs up to it, x in [4.2, 6]
    const float x0 = 4.2f + 0.3f * static_cast<float>(i);
    add_box(s, {x0, 0, 2.0f}, {6.0f, 0.15f * static_cast<float>(i + 1), 4.0f}, 0);
  }
  add_box(s, {30.f, -0.1f, 30.f}, {31.f, 0.f, 31.f}, 0);  // a lone small tile
  s.floors = {{0, 0.f}};
  s.recompute_object_boxes();
  return s;
}

EpisodeSpec pointnav_spec(int per_set, int per_goal = 8) {
  json j = json::parse(R"({"task": "pointnav", "max_retries": 500, "max_goal_retries": 50})");
  j["bins"] = test::four_test_bins();
  EpisodeSpec s = EpisodeSpec::from_json(j, "pointnav-spec");
  s.episodes_per_set = per_set;
  s.starts_per_goal = per_goal;
  return s;
}

const test::SavedScene& pointnav_fixture() {
  static const test::SavedScene f(two_levels(), "beyond_pointnav");
  return f;
}

GeneratedSets generate_pointnav(int threads, int per_set = 40, uint64_t seed = 7,
                                int per_goal = 8) {
  return generate_episode_sets({pointnav_fixture().scene_path}, pointnav_spec(per_set, per_goal),
                               test::quiet_generate_options(threads, seed));
}

const CellReport& cell(const GenerationSummary& s, const std::string& bin) {
  for (const auto& c : s.cells)
    if (c.bin == bin) return c;
  throw std::runtime_error("no cell " + bin);
}

std::set<std::string> keys_of(const ordered_json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

}  // namespace

TEST(GenPointNav, EveryEpisodeInsideItsBinAndOnTheGoalsFloorWhenRemeasured) {
  const GeneratedSets sets = generate_pointnav(2);
  const Scene scene = load_scene(pointnav_fixture().scene_path);
  const AgentSpec agent = agent_preset("habitat-mp3d-2020");
  const NavMesh nav = NavMesh::build(scene, agent.navmesh_settings());
  const TriMesh walk = nav.walkable_mesh();
  const EpisodeSpec spec = pointnav_spec(40);
  ASSERT_EQ(sets.datasets.size(), 4u);
  size_t checked = 0, upstairs_goals = 0;
  for (size_t b = 0; b < sets.bins.size(); ++b) {
    const EpisodeDataset& d = sets.datasets[b];
    const EpisodeBin& bin = spec.bins[b];
    EXPECT_EQ(d.task, EpisodeDataset::Task::PointNav);
    EXPECT_TRUE(d.goals_by_category.empty());
    for (const Episode& e : d.episodes) {
      ASSERT_EQ(e.goals.size(), 1u);
      EXPECT_FALSE(e.goals[0].radius.has_value());
      EXPECT_TRUE(e.object_category.empty());
      const Vec3f start = e.start_position.cast<float>();
      const Vec3f goal = e.goals[0].position.cast<float>();
      // Re-measure with a field built independently from the goal.
      const GeodesicField field(walk, {goal});
      const GeodesicResult r = field.distance(start);
      ASSERT_TRUE(r.ok());
      EXPECT_GE(r.distance, bin.geodesic_min - 1e-6);
      EXPECT_LE(r.distance, bin.geodesic_max + 1e-6);
      EXPECT_NEAR(r.distance, *e.geodesic_distance(), 1e-6);
      const double euclid = (goal - start).norm();
      EXPECT_NEAR(euclid, *e.euclidean_distance(), 1e-5);
      if (bin.min_ratio) {
        EXPECT_GT(r.distance / euclid, *bin.min_ratio);
      }
      EXPECT_LE(std::abs(goal.y() - start.y()), spec.same_floor_max_dy + 1e-6);
      if (goal.y() > 0.7f) ++upstairs_goals;
      // Start on a large island, navigable; yaw-only quaternion.
      EXPECT_TRUE(nav.is_navigable(start));
      EXPECT_TRUE(nav.is_navigable(goal));
      const auto island = nav.island_of(start);
      ASSERT_TRUE(island.has_value());
      EXPECT_GE(nav.islands()[static_cast<size_t>(*island)].radius, spec.min_island_radius);
      EXPECT_EQ(e.start_rotation[0], 0.0);
      EXPECT_EQ(e.start_rotation[2], 0.0);
      EXPECT_NEAR(e.start_rotation.norm(), 1.0, 1e-9);
      EXPECT_EQ(e.info["bin"], bin.name);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
  EXPECT_GT(upstairs_goals, 0u);  // goals are drawn on both levels
}

TEST(GenPointNav, RatioFilterRejectsStraightPairs) {
  const GeneratedSets sets = generate_pointnav(2);
  // Without the filter, many pairs in [2, 4] m are nearly straight; with it, none is kept.
  const CellReport& mid = cell(sets.summary, "mid");
  EXPECT_GT(mid.rejected.ratio, 0u);
  for (const Episode& e : sets.datasets[1].episodes)
    EXPECT_GT(*e.geodesic_distance() / *e.euclidean_distance(), 1.1);
  // The unfiltered bin keeps straight pairs.
  size_t straight = 0;
  for (const Episode& e : sets.datasets[3].episodes)
    if (*e.geodesic_distance() / *e.euclidean_distance() < 1.01) ++straight;
  EXPECT_GT(straight, 0u);
}

TEST(GenPointNav, EpisodesShareGoalPointsAndCountsAreKept) {
  const GeneratedSets sets = generate_pointnav(2, 40, 7, 8);
  for (const std::string bin : {"near", "mid", "all"}) {
    const CellReport& c = cell(sets.summary, bin);
    EXPECT_EQ(c.requested, 40) << bin;
    EXPECT_EQ(c.generated, 40) << bin;
    EXPECT_GE(c.goals, 5u) << bin;
  }
  std::map<std::array<double, 3>, int> per_goal;
  for (const Episode& e : sets.datasets[0].episodes) {
    const Vec3d& p = e.goals[0].position;
    ++per_goal[{p.x(), p.y(), p.z()}];
  }
  EXPECT_LT(per_goal.size(), 40u);
  int most = 0;
  for (const auto& [p, n] : per_goal) most = std::max(most, n);
  EXPECT_GT(most, 1);
  EXPECT_LE(most, 8 * 2);  // a group may move to a second goal; goals rarely coincide
  // Episode ids unique.
  std::set<std::string> ids;
  for (const Episode& e : sets.datasets[0].episodes) EXPECT_TRUE(ids.insert(e.episode_id).second);
  // Nothing lies 40-60 m away: reported, not silent.
  const CellReport& far = cell(sets.summary, "far");
  EXPECT_EQ(far.generated, 0);
  EXPECT_FALSE(far.note.empty());
  EXPECT_GT(far.rejected.goal_unusable, 0u);
  EXPECT_TRUE(sets.datasets[2].episodes.empty());
}

TEST(GenPointNav, SameSeedSameBytesWhateverTheThreadCount) {
  const fs::path out1 = pointnav_fixture().dir / "out1", out2 = pointnav_fixture().dir / "out2",
                 out3 = pointnav_fixture().dir / "out3";
  const EpisodeSpec spec = pointnav_spec(40);
  write_episode_sets(generate_pointnav(1), spec, out1);
  write_episode_sets(generate_pointnav(3), spec, out2);
  write_episode_sets(generate_pointnav(2, 40, 8), spec, out3);
  for (const std::string bin : {"near", "mid", "all"}) {
    const std::string f1 = read_file(out1 / bin / "content" / "two_levels.json.gz");
    const std::string f2 = read_file(out2 / bin / "content" / "two_levels.json.gz");
    const std::string f3 = read_file(out3 / bin / "content" / "two_levels.json.gz");
    EXPECT_EQ(f1, f2) << bin;
    EXPECT_NE(f1, f3) << bin;
  }
}

TEST(GenPointNav, FilesLookLikeHabitatsGibsonPointNavSet) {
  const fs::path out = pointnav_fixture().dir / "layout";
  const EpisodeSpec spec = pointnav_spec(16);
  const GeneratedSets sets = generate_pointnav(2, 16);
  write_episode_sets(sets, spec, out);
  // Same layout as the fixture: <set>/<set>.json.gz with "episodes": [] + content/<scene>.json.gz.
  const fs::path fixture_dir =
      fs::path(BEYOND_FIXTURES) / "habitat" / "pointnav_gibson_v2_val_mini";
  ASSERT_TRUE(fs::exists(fixture_dir / "content" / "Pablo.json.gz")) << fixture_dir;
  const ordered_json ref_split = read_ordered_json(fixture_dir / "val_mini.json.gz");
  const ordered_json ref = read_ordered_json(fixture_dir / "content" / "Pablo.json.gz");
  const ordered_json split = read_ordered_json(out / "near" / "near.json.gz");
  const ordered_json content = read_ordered_json(out / "near" / "content" / "two_levels.json.gz");
  EXPECT_EQ(keys_of(split), keys_of(ref_split));
  EXPECT_TRUE(split["episodes"].empty());
  EXPECT_EQ(keys_of(content), keys_of(ref));  // {"episodes"}: no goals_by_category, no maps
  ASSERT_FALSE(content["episodes"].empty());
  const ordered_json& e = content["episodes"][0];
  const ordered_json& r = ref["episodes"][0];
  EXPECT_EQ(keys_of(e), keys_of(r));
  EXPECT_EQ(keys_of(e["goals"][0]), keys_of(r["goals"][0]));  // position, radius
  EXPECT_TRUE(e["goals"][0]["radius"].is_null());
  EXPECT_TRUE(e["info"].contains("geodesic_distance"));
  EXPECT_TRUE(e["info"].contains("euclidean_distance"));
  EXPECT_EQ(e["scene_id"], "scenes/two_levels.glb");

  // Read back by the Habitat reader, equal to what was generated; the fixture reads as PointNav.
  const EpisodeDataset back = read_dataset(out / "near");
  EXPECT_EQ(back.task, EpisodeDataset::Task::PointNav);
  ASSERT_EQ(back.episodes.size(), sets.datasets[0].episodes.size());
  for (size_t i = 0; i < back.episodes.size(); ++i)
    EXPECT_EQ(back.episodes[i], sets.datasets[0].episodes[i]) << i;
  EXPECT_EQ(read_dataset(fixture_dir).task, EpisodeDataset::Task::PointNav);
}

TEST(GenPointNav, DetourMethodAgreesWithTheExactField) {
  GenerateOptions o;
  o.seed = 3;
  o.threads = 2;
  o.progress = false;
  o.method = DistanceMethod::kDetourPerQuery;
  const GeneratedSets sets =
      generate_episode_sets({pointnav_fixture().scene_path}, pointnav_spec(16), o);
  const Scene scene = load_scene(pointnav_fixture().scene_path);
  const TriMesh walk =
      NavMesh::build(scene, agent_preset("habitat-mp3d-2020").navmesh_settings()).walkable_mesh();
  size_t n = 0;
  for (const Episode& e : sets.datasets[3].episodes) {
    const GeodesicField field(walk, {e.goals[0].position.cast<float>()});
    const GeodesicResult r = field.distance(e.start_position.cast<float>());
    ASSERT_TRUE(r.ok());
    // Detour's string-pulled polygon path is close to the exact geodesic (it measures over the
    // coarse polygon heights, so on the stairs it may even come out a little shorter).
    EXPECT_NEAR(*e.geodesic_distance(), r.distance, 0.05 * r.distance + 0.05);
    ++n;
  }
  EXPECT_EQ(n, 16u);
}

TEST(GenPointNavSpec, ClassesOptionalCountsValidated) {
  const EpisodeSpec s = pointnav_spec(0);
  EXPECT_TRUE(s.classes.empty());
  EXPECT_EQ(s.pointnav_episodes_per_set(), s.episodes_per_class);
  EpisodeSpec t = s;
  t.classes = {"chair", "bed"};
  EXPECT_EQ(t.pointnav_episodes_per_set(), 2 * s.episodes_per_class);
  t.episodes_per_set = 5;
  EXPECT_EQ(t.pointnav_episodes_per_set(), 5);
  const auto bad = [](const std::string& key, const std::string& value) {
    const json j =
        json::parse(R"({"task": "pointnav", ")" + key + R"(": )" + value +
                    R"(, "bins": [{"name": "a", "geodesic_min": 1, "geodesic_max": 2}]})");
    try {
      EpisodeSpec::from_json(j, "s.json");
    } catch (const InputError& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(bad("starts_per_goal", "0"));
  EXPECT_TRUE(bad("episodes_per_set", "-1"));
  EXPECT_TRUE(bad("max_goal_retries", "0"));
  // ObjectNav still needs classes.
  EXPECT_THROW(EpisodeSpec::from_json(json::parse(R"({"bins": [{"name": "a", "geodesic_min": 1,
                                                      "geodesic_max": 2}]})"),
                                      "s.json"),
               InputError);
}

TEST(GenPointNavCli, GenerateThenInfo) {
  const fs::path out = pointnav_fixture().dir / "cli";
  const fs::path err = pointnav_fixture().dir / "cli.err";
  const std::string gen =
      std::string("'") + BEYOND_BIN + "' gen-episodes --task pointnav --scenes '" +
      pointnav_fixture().scene_path.string() + "' --spec '" + BEYOND_SOURCE_DIR +
      "/episodes/specs/demo.json' --per-set 12 --starts-per-goal 4 --out '" + out.string() +
      "' --cache '' --threads 2 >/dev/null 2>'" + err.string() + "'";
  ASSERT_EQ(std::system(gen.c_str()), 0) << read_file(err);
  const EpisodeDataset d = read_dataset(out / "set0");
  EXPECT_EQ(d.task, EpisodeDataset::Task::PointNav);
  EXPECT_EQ(d.episodes.size(), 12u);
  const fs::path info_out = pointnav_fixture().dir / "info.json";
  const std::string info = std::string("'") + BEYOND_BIN + "' info '" + (out / "set0").string() +
                           "' --json >'" + info_out.string() + "' 2>'" + err.string() + "'";
  ASSERT_EQ(std::system(info.c_str()), 0) << read_file(err);
  const json j = json::parse(read_file(info_out));
  EXPECT_EQ(j["task"], "PointNav");
  EXPECT_EQ(j["episodes"], 12);
  EXPECT_GE(j["pointnav"]["goal_points"].get<int>(), 3);
  EXPECT_LE(j["pointnav"]["episodes_per_goal_max"].get<int>(), 8);
  EXPECT_EQ(j["pointnav"]["goal_radius_null"], 12);
  EXPECT_GE(j["pointnav"]["geodesic_over_euclidean"]["min"].get<double>(), 1.0 - 1e-4);
  // --per-set is for PointNav only.
  const std::string bad = std::string("'") + BEYOND_BIN + "' gen-episodes --scenes '" +
                          pointnav_fixture().scene_path.string() + "' --spec '" +
                          BEYOND_SOURCE_DIR + "/episodes/specs/demo.json' --per-set 3 --out '" +
                          out.string() + "x' >/dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}
