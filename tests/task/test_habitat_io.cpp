// Habitat episode datasets: parsing the real fixtures, round trips in both layouts, unknown keys,
// determinism, strict validation, and the summary.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/task/habitat_io.hpp>
#include <beyond/task/scene_path.hpp>
#include <beyond/task/summary.hpp>

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <functional>
#include <limits>

using namespace beyond;

namespace {

const fs::path kHabitatFixtures = fs::path(BEYOND_FIXTURES) / "habitat";
const fs::path kMp3dDir = kHabitatFixtures / "objectnav_mp3d_2020_val_mini";
const fs::path kMp3d = kMp3dDir / "val_mini.json.gz";
const fs::path kGibsonDir = kHabitatFixtures / "pointnav_gibson_v2_val_mini";
const fs::path kGibson = kGibsonDir / "val_mini.json.gz";
const std::string kScene = "mp3d/x8F5xyUWy9e/x8F5xyUWy9e.glb";

fs::path temp_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("beyond_test_task_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// All regular files under `dir` (relative path -> bytes).
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_file(e.path());
  return out;
}

/// Writes a modified copy of the MP3D fixture and returns its path.
fs::path mp3d_variant(const fs::path& dir, const std::function<void(ordered_json&)>& edit) {
  ordered_json doc = read_ordered_json(kMp3d);
  edit(doc);
  const fs::path out = dir / "val_mini.json.gz";
  write_json(out, doc, -1);
  return out;
}

/// Reads `path` and returns the InputError it throws (fails the test if it throws none).
InputError read_error(const fs::path& path) {
  try {
    read_dataset(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return InputError("", "", "");
}

}  // namespace

TEST(HabitatScenes, SceneIdsResolveUnderTheScenesDirAsHabitatLabDoes) {
  // The real fixture's own id, with and without habitat-lab's default prefix.
  const EpisodeDataset d = read_dataset(kMp3d);
  ASSERT_FALSE(d.episodes.empty());
  EXPECT_EQ(d.episodes[0].scene_id, kScene);
  EXPECT_EQ(scene_path("/data/sd", d.episodes[0].scene_id), fs::path("/data/sd") / kScene);
  EXPECT_EQ(scene_path("/data/sd", "data/scene_datasets/" + kScene), fs::path("/data/sd") / kScene);
  EXPECT_EQ(scene_path("sd", "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"),
            fs::path("sd/hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"));
  // Only that exact prefix goes; an absolute id stays absolute.
  EXPECT_EQ(scene_path("sd", "data/other/x.glb"), fs::path("sd/data/other/x.glb"));
  EXPECT_EQ(scene_path("sd", "/abs/x.glb"), fs::path("/abs/x.glb"));
}

TEST(HabitatRead, Mp3dObjectNavFixtureValues) {
  const EpisodeDataset d = read_dataset(kMp3d);
  EXPECT_EQ(d.task, EpisodeDataset::Task::ObjectNav);
  ASSERT_EQ(d.episodes.size(), 30u);
  EXPECT_EQ(d.goals_by_category.size(), 8u);
  EXPECT_TRUE(d.legacy_mp3d_key);
  EXPECT_EQ(d.category_to_task_category_id.size(), 21u);
  EXPECT_EQ(*d.category_to_task_category_id.find("tv_monitor"), 13);
  EXPECT_EQ(*d.category_to_scene_annotation_category_id.find("chair"), 3);
  EXPECT_EQ(d.goals_by_category.begin()->first, "x8F5xyUWy9e.glb_towel");  // file order kept

  const Episode& e = d.episodes[0];
  EXPECT_EQ(e.episode_id, "2706");
  EXPECT_EQ(e.scene_id, kScene);
  EXPECT_EQ(e.object_category, "towel");
  EXPECT_EQ(e.start_position, Vec3d(-6.59814, 1.04611, -2.87544));
  EXPECT_EQ(e.start_rotation, Eigen::Vector4d(0, 0.9828, 0, 0.18469));
  EXPECT_EQ(e.geodesic_distance(), 7.12287);
  EXPECT_EQ(e.euclidean_distance(), 6.65629);
  EXPECT_EQ(e.info["closest_goal_object_id"], 237);
  EXPECT_TRUE(e.info.contains("navigation_bounds"));
  EXPECT_TRUE(e.goals.empty());
  EXPECT_FALSE(e.start_room.has_value());
  ASSERT_TRUE(e.shortest_paths.is_array());
  EXPECT_EQ(e.shortest_paths[0][0]["action"], 2);
  EXPECT_TRUE(e.extra.empty());
  EXPECT_EQ(d.episodes[1].episode_id, "2436");
  EXPECT_EQ(d.episodes[29].episode_id, "3573");

  const std::vector<ObjectGoal>* goals = d.goals_for(e);
  ASSERT_NE(goals, nullptr);
  ASSERT_EQ(goals->size(), 5u);
  const ObjectGoal& g = (*goals)[0];
  EXPECT_EQ(g.object_id, 230);
  EXPECT_EQ(g.object_name, "0_9_230");
  EXPECT_EQ(g.object_category, "towel");
  EXPECT_EQ(g.position, Vec3d(-0.91688, 0.17111, 1.49826));
  EXPECT_FALSE(g.radius.has_value());
  EXPECT_FALSE(g.room_id.has_value());
  EXPECT_FALSE(g.room_name.has_value());
  ASSERT_EQ(g.view_points.size(), 149u);
  EXPECT_EQ(g.view_points[0].position, Vec3d(0.19105, 0.04611, 1.79758));
  EXPECT_EQ(g.view_points[0].rotation, Eigen::Vector4d(0.0, 0.60794, 0.0, 0.79398));
  EXPECT_EQ(g.view_points[0].iou, 0.08376);
  EXPECT_EQ(d.goals_by_category.find("x8F5xyUWy9e.glb_chair")->size(), 8u);
  EXPECT_EQ(goals_key(kScene, "chair"), "x8F5xyUWy9e.glb_chair");
}

TEST(HabitatRead, GibsonPointNavContentFixtureValues) {
  const EpisodeDataset d = read_dataset(kGibson);  // split has "episodes": [], content/ beside it
  EXPECT_EQ(d.task, EpisodeDataset::Task::PointNav);
  ASSERT_EQ(d.episodes.size(), 30u);
  EXPECT_TRUE(d.goals_by_category.empty());
  const Episode& e = d.episodes[0];
  EXPECT_EQ(e.episode_id, "0");
  EXPECT_EQ(e.scene_id, "gibson/Pablo.glb");
  EXPECT_EQ(e.start_position, Vec3d(-2.128077983856201, 0.168515145778656, 0.9308841228485107));
  EXPECT_EQ(e.start_rotation, Eigen::Vector4d(0, 0.8620087109939094, 0, -0.5068934623474826));
  ASSERT_EQ(e.goals.size(), 1u);
  EXPECT_EQ(e.goals[0].position, Vec3d(-0.6586841344833374, 0.168515145778656, 0.9659122228622437));
  EXPECT_EQ(e.goals[0].radius, 0.2);
  EXPECT_EQ(e.geodesic_distance(), 1.469811201095581);
  EXPECT_FALSE(e.euclidean_distance().has_value());
  EXPECT_TRUE(e.shortest_paths.is_null());
  EXPECT_EQ(d.episodes[29].episode_id, "29");
  EXPECT_EQ(scene_name(e.scene_id), "Pablo");
}

TEST(HabitatRead, FoldersReadLikeTheirSplitFile) {
  EXPECT_TRUE(read_dataset(kMp3dDir) == read_dataset(kMp3d));  // its only *.json.gz
  EXPECT_TRUE(read_dataset(kGibsonDir) == read_dataset(kGibson));
  EXPECT_TRUE(read_dataset(kGibsonDir / "content") == read_dataset(kGibson));
  EXPECT_TRUE(read_dataset(kGibsonDir / "content" / "Pablo.json.gz") == read_dataset(kGibson));
}

TEST(HabitatWrite, RoundTripBothFixturesBothLayouts) {
  const fs::path dir = temp_dir("roundtrip");
  for (const fs::path& src : {kMp3d, kGibson}) {
    const EpisodeDataset d = read_dataset(src);
    for (DatasetLayout layout : {DatasetLayout::Split, DatasetLayout::Content}) {
      const fs::path out = dir / (src.parent_path().filename().string() +
                                  (layout == DatasetLayout::Split ? "_split" : "_content"));
      write_dataset(d, out, "val_mini", layout);
      const EpisodeDataset back = read_dataset(out / "val_mini.json.gz");
      EXPECT_TRUE(back == d) << out;
      EXPECT_EQ(dataset_to_json(back), dataset_to_json(d)) << out;
      EXPECT_TRUE(read_dataset(out) == d) << out;  // the folder reads the same
      const bool has_content = fs::exists(out / "content");
      EXPECT_EQ(has_content, layout == DatasetLayout::Content) << out;
    }
  }
  // Content layout: the split file has no episodes; the scene's file has all of them and its goals.
  const fs::path content = dir / "objectnav_mp3d_2020_val_mini_content";
  const ordered_json split = read_ordered_json(content / "val_mini.json.gz");
  EXPECT_TRUE(split["episodes"].empty());
  EXPECT_TRUE(split.contains("category_to_mp3d_category_id"));
  const ordered_json scene = read_ordered_json(content / "content" / "x8F5xyUWy9e.json.gz");
  EXPECT_EQ(scene["episodes"].size(), 30u);
  EXPECT_EQ(scene["goals_by_category"].size(), 8u);
  EXPECT_TRUE(
      fs::exists(dir / "pointnav_gibson_v2_val_mini_content" / "content" / "Pablo.json.gz"));
  fs::remove_all(dir);
}

TEST(HabitatWrite, ContentLayoutSplitsScenesAndKeepsOrphanGoals) {
  // Two scenes, episodes grouped in scene-file order, plus a goals entry no episode uses.
  const EpisodeDataset mp3d = read_dataset(kMp3d);
  EpisodeDataset d = mp3d;
  d.episodes.clear();
  d.goals_by_category.clear();
  d.goals_by_category["ZZZ.glb_chair"] = *mp3d.goals_by_category.find("x8F5xyUWy9e.glb_chair");
  for (const auto& [key, goals] : mp3d.goals_by_category)
    d.goals_by_category["AAA.glb" + key.substr(key.find('_'))] = goals;
  for (const auto& [key, goals] : mp3d.goals_by_category) d.goals_by_category[key] = goals;
  for (Episode e : mp3d.episodes) {
    e.scene_id = "mp3d/AAA/AAA.glb";
    d.episodes.push_back(e);
  }
  for (const Episode& e : mp3d.episodes) d.episodes.push_back(e);

  const fs::path dir = temp_dir("scenes");
  write_dataset(d, dir, "val", DatasetLayout::Content);
  EXPECT_TRUE(read_dataset(dir / "val.json.gz") == d);
  const ordered_json split = read_ordered_json(dir / "val.json.gz");
  ASSERT_TRUE(split.contains("goals_by_category"));
  EXPECT_EQ(split["goals_by_category"].size(), 1u);
  EXPECT_TRUE(split["goals_by_category"].contains("ZZZ.glb_chair"));
  const ordered_json a = read_ordered_json(dir / "content" / "AAA.json.gz");
  EXPECT_EQ(a["episodes"].size(), 30u);
  EXPECT_EQ(a["goals_by_category"].size(), 8u);
  EXPECT_EQ(a["episodes"][0]["scene_id"], "mp3d/AAA/AAA.glb");

  // Content files of another dataset in the way: refused before anything is written.
  const auto before = tree(dir);
  EXPECT_THROW(write_dataset(read_dataset(kGibson), dir, "val", DatasetLayout::Content),
               UsageError);
  EXPECT_THROW(write_dataset(mp3d, dir, "val", DatasetLayout::Split), UsageError);
  EXPECT_EQ(tree(dir), before);
  fs::remove_all(dir);
}

TEST(HabitatWrite, ByteDeterministic) {
  const fs::path dir = temp_dir("bytes");
  for (const fs::path& src : {kMp3d, kGibson}) {
    const EpisodeDataset d = read_dataset(src);
    for (DatasetLayout layout : {DatasetLayout::Split, DatasetLayout::Content}) {
      write_dataset(d, dir / "a", "s", layout);
      write_dataset(read_dataset(dir / "a" / "s.json.gz"), dir / "b", "s", layout);
      const auto first = tree(dir / "a");
      write_dataset(d, dir / "a", "s", layout);  // rewrite in place
      EXPECT_EQ(tree(dir / "a"), first);
      EXPECT_EQ(tree(dir / "b"), first);  // a re-read dataset writes the same bytes
      fs::remove_all(dir / "a");
      fs::remove_all(dir / "b");
    }
  }
  fs::remove_all(dir);
}

TEST(HabitatWrite, UnknownKeysSurviveInOrder) {
  const fs::path dir = temp_dir("unknown");
  const fs::path src = mp3d_variant(dir / "in", [](ordered_json& doc) {
    doc["zeta_top"] = {{"b", 1}, {"a", 2}};
    doc["alpha_top"] = "x";
    ordered_json& e = doc["episodes"][2];
    e["zeta"] = 1;
    e["alpha"] = ordered_json::array({1, 2});
    e["info"]["my_info"] = "kept";
    ordered_json& g = doc["goals_by_category"]["x8F5xyUWy9e.glb_chair"][1];
    g["bbox"] = {1.5, 2.5};
    ordered_json& vp = g["view_points"][3];
    vp["vp_key"] = true;
    vp["agent_state"]["sensor_data"] = ordered_json::object();
  });
  const EpisodeDataset d = read_dataset(src);
  EXPECT_EQ(d.extra.size(), 2u);
  EXPECT_EQ(d.episodes[2].extra["zeta"], 1);
  EXPECT_EQ(d.goals_by_category.find("x8F5xyUWy9e.glb_chair")->at(1).view_points[3].extra["vp_key"],
            true);

  for (DatasetLayout layout : {DatasetLayout::Split, DatasetLayout::Content}) {
    const fs::path out = dir / (layout == DatasetLayout::Split ? "split" : "content");
    write_dataset(d, out, "val_mini", layout);
    EXPECT_TRUE(read_dataset(out) == d);
    const ordered_json split = read_ordered_json(out / "val_mini.json.gz");
    const ordered_json body = layout == DatasetLayout::Split
                                  ? split
                                  : read_ordered_json(out / "content" / "x8F5xyUWy9e.json.gz");
    // Unknown top-level keys stay in the split file, after the known ones, in their order.
    std::vector<std::string> top;
    for (auto it = split.begin(); it != split.end(); ++it) top.push_back(it.key());
    ASSERT_GE(top.size(), 2u);
    EXPECT_EQ(top[top.size() - 2], "zeta_top");
    EXPECT_EQ(top[top.size() - 1], "alpha_top");
    EXPECT_EQ(split["zeta_top"].dump(), R"({"b":1,"a":2})");

    const ordered_json& e = body["episodes"][2];
    std::vector<std::string> keys;
    for (auto it = e.begin(); it != e.end(); ++it) keys.push_back(it.key());
    ASSERT_GE(keys.size(), 2u);
    EXPECT_EQ(keys[keys.size() - 2], "zeta");
    EXPECT_EQ(keys[keys.size() - 1], "alpha");
    EXPECT_EQ(e["info"]["my_info"], "kept");
    const ordered_json& g = body["goals_by_category"]["x8F5xyUWy9e.glb_chair"][1];
    EXPECT_EQ(g["bbox"], ordered_json({1.5, 2.5}));
    EXPECT_EQ(g["view_points"][3]["vp_key"], true);
    EXPECT_TRUE(g["view_points"][3]["agent_state"].contains("sensor_data"));
  }
  fs::remove_all(dir);
}

TEST(HabitatWrite, CategoryMapKeyWrittenAsRead) {
  const fs::path dir = temp_dir("legacy");
  EpisodeDataset d = read_dataset(kMp3d);
  ASSERT_TRUE(d.legacy_mp3d_key);
  write_dataset(d, dir / "old", "val", DatasetLayout::Split);
  const ordered_json old_doc = read_ordered_json(dir / "old" / "val.json.gz");
  EXPECT_TRUE(old_doc.contains("category_to_mp3d_category_id"));
  EXPECT_FALSE(old_doc.contains("category_to_scene_annotation_category_id"));
  EXPECT_EQ(old_doc["category_to_mp3d_category_id"]["clothes"], 38);

  d.legacy_mp3d_key = false;
  write_dataset(d, dir / "new", "val", DatasetLayout::Split);
  const ordered_json new_doc = read_ordered_json(dir / "new" / "val.json.gz");
  EXPECT_FALSE(new_doc.contains("category_to_mp3d_category_id"));
  EXPECT_EQ(new_doc["category_to_scene_annotation_category_id"]["clothes"], 38);
  const EpisodeDataset back = read_dataset(dir / "new");
  EXPECT_FALSE(back.legacy_mp3d_key);
  EXPECT_TRUE(back == d);
  fs::remove_all(dir);
}

TEST(HabitatRead, BadInputNamesFileAndField) {
  const fs::path dir = temp_dir("bad");
  int n = 0;
  auto fresh = [&] { return dir / std::to_string(n++); };

  {  // truncated gzip
    const std::string bytes = read_file(kMp3d);
    const fs::path p = fresh() / "val.json.gz";
    write_file_atomic(p, bytes.substr(0, bytes.size() / 2));
    const InputError e = read_error(p);
    EXPECT_EQ(e.file(), p.string());
    EXPECT_NE(std::string(e.what()).find("gzip"), std::string::npos) << e.what();
  }
  {  // malformed JSON inside valid gzip
    const fs::path p = fresh() / "val.json.gz";
    write_file_atomic(p, gzip_compress(R"({"episodes": [{"episode_id": "1",)"));
    const InputError e = read_error(p);
    EXPECT_EQ(e.file(), p.string());
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
  {  // a literal NaN (what Python's json writes) is not JSON
    const fs::path p = fresh() / "val.json.gz";
    write_file_atomic(p, gzip_compress(R"({"episodes": [{"episode_id": "1", "scene_id": "a.glb",
        "start_position": [NaN, 0, 0], "start_rotation": [0, 0, 0, 1], "goals": []}]})"));
    EXPECT_EQ(read_error(p).file(), p.string());
  }
  struct Case {
    std::string what, field, message;
    std::function<void(ordered_json&)> edit;
  };
  const std::vector<Case> cases = {
      {"missing key", "episodes[3].start_position", "missing key",
       [](ordered_json& d) { d["episodes"][3].erase("start_position"); }},
      {"missing top key", "episodes", "missing key", [](ordered_json& d) { d.erase("episodes"); }},
      {"NaN start (written as null)", "episodes[3].start_position", "not a finite number",
       [](ordered_json& d) {
         d["episodes"][3]["start_position"][1] = std::numeric_limits<double>::quiet_NaN();
       }},
      {"NaN rotation", "episodes[4].start_rotation", "not a finite number",
       [](ordered_json& d) { d["episodes"][4]["start_rotation"][3] = nullptr; }},
      {"NaN view point",
       "goals_by_category.x8F5xyUWy9e.glb_towel[0].view_points[2].agent_state.position",
       "not a finite number",
       [](ordered_json& d) {
         d["goals_by_category"]["x8F5xyUWy9e.glb_towel"][0]["view_points"][2]["agent_state"]
          ["position"][0] = std::numeric_limits<double>::infinity();
       }},
      {"category not in the task map", "episodes[5].object_category", "unknown category",
       [](ordered_json& d) { d["episodes"][5]["object_category"] = "piano"; }},
      {"category with no goals in this scene", "episodes[5].object_category", "unknown category",
       [](ordered_json& d) { d["episodes"][5]["object_category"] = "sofa"; }},
      {"missing category", "episodes[6].object_category", "missing key",
       [](ordered_json& d) { d["episodes"][6].erase("object_category"); }},
      {"wrong type", "episodes[0].episode_id", "expected a string",
       [](ordered_json& d) { d["episodes"][0]["episode_id"] = 2706; }},
      {"wrong type in goal", "goals_by_category.x8F5xyUWy9e.glb_bed[0].object_id",
       "expected an integer",
       [](ordered_json& d) {
         d["goals_by_category"]["x8F5xyUWy9e.glb_bed"][0]["object_id"] = "7";
       }},
      {"bad geodesic type", "episodes[1].info.geodesic_distance", "expected a number",
       [](ordered_json& d) { d["episodes"][1]["info"]["geodesic_distance"] = "far"; }},
      {"bad quaternion", "episodes[2].start_rotation", "quaternion",
       [](ordered_json& d) {
         d["episodes"][2]["start_rotation"] = {0, 1, 0};
       }},
      {"category maps disagree", "category_to_mp3d_category_id.clothes", "missing key",
       [](ordered_json& d) { d["category_to_mp3d_category_id"].erase("clothes"); }},
  };
  for (const Case& c : cases) {
    const fs::path p = mp3d_variant(fresh(), c.edit);
    const InputError e = read_error(p);
    EXPECT_EQ(e.file(), p.string()) << c.what;
    EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
        << c.what << ": " << e.what();
  }

  {  // an error in a content file names that file
    const fs::path d = fresh();
    fs::create_directories(d / "content");
    fs::copy_file(kGibson, d / "val_mini.json.gz");
    ordered_json doc = read_ordered_json(kGibsonDir / "content" / "Pablo.json.gz");
    doc["episodes"][2]["goals"][0]["position"] = {1.0, nullptr, 2.0};
    write_json(d / "content" / "Pablo.json.gz", doc, -1);
    const InputError e = read_error(d / "val_mini.json.gz");
    EXPECT_EQ(e.file(), (d / "content" / "Pablo.json.gz").string());
    EXPECT_EQ(e.field(), "episodes[2].goals[0].position");
  }
  {  // a PointNav episode without a goal
    const fs::path d = fresh();
    ordered_json doc = read_ordered_json(kGibsonDir / "content" / "Pablo.json.gz");
    doc["episodes"][7]["goals"] = ordered_json::array();
    write_json(d / "Pablo.json.gz", doc, -1);
    EXPECT_EQ(read_error(d / "Pablo.json.gz").field(), "episodes[7].goals");
  }
  EXPECT_EQ(read_error(dir / "missing.json.gz").file(), (dir / "missing.json.gz").string());
  fs::remove_all(dir);
}

TEST(HabitatSummary, CountsEpisodesGoalsAndBins) {
  const DatasetSummary s = summarize(read_dataset(kMp3d));
  EXPECT_EQ(s.task, EpisodeDataset::Task::ObjectNav);
  EXPECT_EQ(s.episodes, 30u);
  EXPECT_EQ(s.goal_keys, 8u);
  ASSERT_EQ(s.episodes_per_scene.size(), 1u);
  EXPECT_EQ(s.episodes_per_scene.at(kScene), 30u);
  ASSERT_EQ(s.categories.size(), 8u);
  EXPECT_EQ(s.categories.at("towel").episodes, 10u);
  EXPECT_EQ(s.categories.at("towel").goals, 5u);
  EXPECT_EQ(s.categories.at("towel").view_points, 666u);
  EXPECT_EQ(s.categories.at("chair").episodes, 7u);
  EXPECT_EQ(s.categories.at("chair").goals, 8u);
  EXPECT_EQ(s.categories.at("chair").view_points, 2184u);
  EXPECT_EQ(s.categories.at("bed").view_points, 307u);
  // Sets overlap: each bin is counted on its own.
  ASSERT_EQ(s.episodes_per_bin.size(), 4u);
  EXPECT_EQ(s.episodes_per_bin, (std::vector<uint64_t>{2, 5, 13, 30}));
  EXPECT_EQ(s.unknown_distance, 0u);
  EXPECT_EQ(s.geodesic_min_m, 1.4278);
  EXPECT_EQ(s.geodesic_max_m, 13.65876);

  const ordered_json j = s.to_json();
  EXPECT_EQ(j["episodes"], 30);
  EXPECT_EQ(j["categories"]["towel"]["view_points"], 666);
  EXPECT_EQ(j["geodesic_bins"][2]["episodes"], 13);

  const DatasetSummary g = summarize(read_dataset(kGibson));
  EXPECT_EQ(g.task, EpisodeDataset::Task::PointNav);
  EXPECT_EQ(g.point_goals, 30u);
  EXPECT_TRUE(g.categories.empty());
  EXPECT_EQ(g.episodes_per_bin, (std::vector<uint64_t>{2, 12, 14, 30}));

  // An episode without a known geodesic distance is "unknown", in no bin.
  EpisodeDataset d = read_dataset(kGibson);
  d.episodes[0].info = nullptr;
  d.episodes[1].info["geodesic_distance"] = nullptr;  // how nlohmann writes NaN/inf
  const DatasetSummary u = summarize(d);
  EXPECT_EQ(u.unknown_distance, 2u);
  EXPECT_EQ(u.episodes_per_bin[3], 28u);

  EXPECT_THROW(summarize(d, {{"bad", 3.0, 1.0}}), UsageError);
}
