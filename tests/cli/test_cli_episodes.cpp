// End-to-end: gen-scenes -> scene-stats -> gen-episodes -> info, and the bad-input contract
// (one line naming the file and field, exit code 2, no output left behind).
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <utility>

using namespace beyond;

namespace {

struct CliResult {
  int rc;
  std::string out, err;
};

CliResult run(const std::string& args) {
  static const fs::path dir =
      fs::temp_directory_path() / ("beyond_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string(BEYOND_BIN) + " " + args + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir / "out"),
          read_file(dir / "err")};
}

fs::path work() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("beyond_cli_work_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

const std::string kDemoSpec = std::string(BEYOND_SOURCE_DIR) + "/episodes/specs/demo.json";

/// A run folder's (episodes, successes), from its results.jsonl.
std::pair<int, int> run_successes(const fs::path& run_dir) {
  int n = 0, success = 0;
  std::istringstream lines(read_file(run_dir / "results.jsonl"));
  for (std::string line; std::getline(lines, line); ++n)
    success += json::parse(line)["success"].get<double>() > 0.5 ? 1 : 0;
  return {n, success};
}

}  // namespace

TEST(CliEpisodes, DemoPipelineEndToEnd) {
  const fs::path w = work();
  ASSERT_EQ(
      run("-q gen-scenes --out " + (w / "scenes").string() + " --count 2 --train 1 --seed 5").rc,
      0);
  const CliResult stats = run("scene-stats --json --scenes " + (w / "scenes").string() +
                              " --cache " + (w / "cache").string());
  ASSERT_EQ(stats.rc, 0) << stats.err;
  const json j = json::parse(stats.out);
  ASSERT_EQ(j["scenes"].size(), 2u);
  EXPECT_GE(j["scenes"][0]["navigation_complexity"]["max_ratio"].get<double>(), 1.0);

  const CliResult gen =
      run("gen-episodes --scenes " + (w / "scenes").string() + " --split test --spec " + kDemoSpec +
          " --per-class 3 --out " + (w / "episodes").string() + " --cache " +
          (w / "cache").string() + " --json");
  ASSERT_EQ(gen.rc, 0) << gen.err;
  const json summary = json::parse(gen.out);
  EXPECT_EQ(summary["scenes"].size(), 1u);  // only the test split
  EXPECT_GT(summary["episodes"].get<int>(), 0);
  for (const char* set : {"set0", "set1", "set2", "set3"}) {
    EXPECT_TRUE(fs::exists(w / "episodes" / set / (std::string(set) + ".json.gz"))) << set;
    const CliResult info = run("info --json " + (w / "episodes" / set).string());
    ASSERT_EQ(info.rc, 0) << info.err;
    EXPECT_GT(json::parse(info.out)["episodes"].get<int>(), 0) << set;
  }
  EXPECT_TRUE(fs::exists(w / "episodes" / "summary.json"));
}

TEST(CliEpisodes, OpenLayoutHousesAreAsEasyToWalkAsTheThesisScenes) {
  // The thesis' Gibson scenes (Table 6.5) have navigation complexities of 1.3-6.6; the classic
  // houses 7.7-16.5, as their rooms join only through long corridors.
  const fs::path w = work() / "open_layout";
  for (const char* layout : {"classic", "open"})
    ASSERT_EQ(run("-q gen-scenes --out " + (w / layout).string() +
                  " --count 6 --train 2 --seed 1 --layout " + layout)
                  .rc,
              0);
  EXPECT_EQ(read_json(w / "open" / "manifest.json")["layout"], "open");
  EXPECT_FALSE(read_json(w / "classic" / "manifest.json").contains("layout"));
  EXPECT_FALSE(read_json(w / "classic" / "manifest.json").contains("textures"));
  ASSERT_EQ(run("-q gen-scenes --out " + (w / "textured").string() + " --count 1 --textures").rc,
            0);
  EXPECT_EQ(read_json(w / "textured" / "manifest.json")["textures"], true);
  auto complexities = [&](const char* layout) {
    const CliResult r = run("scene-stats --json --scenes " + (w / layout).string() + " --cache " +
                            (w / "cache").string());
    EXPECT_EQ(r.rc, 0) << r.err;
    std::vector<double> v;
    const json stats = json::parse(r.out);
    for (const auto& sc : stats["scenes"]) {
      const json& nc = sc["navigation_complexity"];
      v.push_back(nc["max_ratio"].get<double>());
      // The pair behind the maximum is given, and it is that far apart at least.
      const json& p = nc["worst_pair"];
      const double dx = p[0][0].get<double>() - p[1][0].get<double>();
      const double dz = p[0][2].get<double>() - p[1][2].get<double>();
      EXPECT_GE(std::hypot(dx, dz), 1.0);
    }
    return v;
  };
  const std::vector<double> classic = complexities("classic"), open = complexities("open");
  ASSERT_EQ(open.size(), 6u);
  ASSERT_EQ(classic.size(), 6u);
  for (size_t i = 0; i < open.size(); ++i) {
    EXPECT_GE(open[i], 1.3) << "house " << i;
    EXPECT_LE(open[i], 6.6) << "house " << i;
    EXPECT_LT(open[i], classic[i]) << "house " << i;
  }
}

TEST(CliEpisodes, FurnishedHousesCreditTheirModelsAndMakeEpisodes) {
  // Real data: Debian's sweethome3d-furniture (make deps installs it).
  const fs::path furniture = "/usr/share/sweethome3d/furniture";
  size_t catalogues = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(furniture, ec))
    catalogues += e.path().extension() == ".sh3f";
  ASSERT_GT(catalogues, 0u) << "sweethome3d-furniture is not installed (make deps does it)";
  const fs::path w = work();
  const std::string gen = "-q gen-scenes --count 1 --seed 5 --furniture " + furniture.string();
  ASSERT_EQ(run(gen + " --out " + (w / "a").string()).rc, 0);
  ASSERT_EQ(run(gen + " --out " + (w / "b").string()).rc, 0);
  EXPECT_EQ(read_file(w / "a" / "house_00.glb"), read_file(w / "b" / "house_00.glb"));

  const json m = read_json(w / "a" / "manifest.json");
  ASSERT_TRUE(m.contains("furniture"));
  EXPECT_EQ(m["furniture"]["hash"].get<std::string>().size(), 16u);
  EXPECT_EQ(m["furniture"]["catalogues"].size(), catalogues);
  const json& credits = m["scenes"][0]["furniture"];
  ASSERT_GT(credits.size(), 10u);
  for (const json& c : credits) {
    EXPECT_FALSE(c["license"].get<std::string>().empty()) << c.dump();
    EXPECT_NE(c["model"].get<std::string>().find('#'), std::string::npos) << c.dump();
  }
  // Without --furniture, no such keys.
  ASSERT_EQ(run("-q gen-scenes --count 1 --seed 5 --out " + (w / "c").string()).rc, 0);
  EXPECT_FALSE(read_json(w / "c" / "manifest.json").contains("furniture"));

  // The real models stand on a navmesh that episodes come from, for every class in the house.
  const CliResult eps = run("gen-episodes --scenes " + (w / "a").string() + " --spec " + kDemoSpec +
                            " --per-class 2 --out " + (w / "episodes").string() + " --cache " +
                            (w / "cache").string() + " --json");
  ASSERT_EQ(eps.rc, 0) << eps.err;
  EXPECT_GT(json::parse(eps.out)["episodes"].get<int>(), 0);
}

TEST(CliEpisodes, BadInputIsOneLineExitTwoAndNoOutput) {
  const fs::path w = work();
  const fs::path out = w / "never";
  ASSERT_EQ(run("-q gen-scenes --out " + (w / "scenes").string() + " --count 1 --seed 5").rc, 0);
  // A scene folder that is not there.
  CliResult r = run("gen-episodes --scenes " + (w / "missing").string() + " --spec " + kDemoSpec +
                    " --out " + out.string());
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // A spec with overlapping bins names the file and the field.
  json spec = read_json(kDemoSpec);
  spec["bins"][1]["geodesic_min"] = 1.5;
  write_json(w / "bad_spec.json", spec);
  r = run("gen-episodes --scenes " + (w / "scenes").string() + " --spec " +
          (w / "bad_spec.json").string() + " --out " + out.string());
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("bad_spec.json: bins[1]"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // An unknown class in the spec.
  spec = read_json(kDemoSpec);
  spec["classes"].push_back("unicorn");
  write_json(w / "bad_class.json", spec);
  r = run("gen-episodes --scenes " + (w / "scenes").string() + " --spec " +
          (w / "bad_class.json").string() + " --out " + out.string());
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("unicorn"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // An unknown split.
  r = run("gen-episodes --scenes " + (w / "scenes").string() + " --split val --spec " + kDemoSpec +
          " --out " + out.string());
  EXPECT_EQ(r.rc, kExitBadInput);
  EXPECT_NE(r.err.find("val"), std::string::npos) << r.err;
}

TEST(CliEpisodes, SceneStatsTakesARealIfcHousesObjectsFromItsNamesAndExplainsThem) {
  // The KIT FZK-Haus from Debian's assimp-testmodels (`make deps` installs it): no sidecar, every
  // element a named IFC node (docs/real-buildings.md).
  const std::string house = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";
  ASSERT_TRUE(fs::exists(house)) << house << " missing: `make deps` installs assimp-testmodels";
  const CliResult stats = run("scene-stats --json --no-nav --scenes " + house);
  ASSERT_EQ(stats.rc, 0) << stats.err;
  const json s = json::parse(stats.out)["scenes"][0];
  EXPECT_EQ(s["objects"].get<int>(), 21);
  EXPECT_EQ(s["floors"].get<int>(), 2);  // the ground floor and the attic, found from the geometry
  ASSERT_EQ(s["storeys"].size(), 2u);
  EXPECT_NEAR(s["storeys"][0]["indoor_floor_area_m2"].get<double>(), 101.39, 10.1);
  EXPECT_EQ(s["goal_counts"]["bed"].get<int>(), 1);
  EXPECT_EQ(s["goal_counts"]["toilet"].get<int>(), 1);
  EXPECT_EQ(s["goal_counts"]["chair"].get<int>(), 2);  // the office chair and the armchair
  EXPECT_EQ(s["goal_counts"]["dining table"].get<int>(), 0);
  // The storeys by the model's own names (its IfcBuildingStorey nodes), in both outputs.
  EXPECT_EQ(s["storeys"][0]["name"], "0.Erdgeschoss");
  EXPECT_EQ(s["storeys"][1]["name"], "1.Dachgeschoss");
  const CliResult text = run("scene-stats --no-nav --scenes " + house);
  ASSERT_EQ(text.rc, 0) << text.err;
  EXPECT_NE(text.out.find("storey 1 (1.Dachgeschoss): floor at 2.6"), std::string::npos)
      << text.out;

  const CliResult ex = run("scene-stats --explain --json --scenes " + house);
  ASSERT_EQ(ex.rc, 0) << ex.err;
  std::map<std::string, json> by_element;
  const json explained = json::parse(ex.out);
  for (const json& e : explained["scenes"][0]["elements"]) {
    const std::string node = e["node"];
    by_element[node.substr(0, node.size() - 23)] = e;  // the GUID dropped
  }
  const json bed = by_element.at("IfcFurnishingElement_Doppelbett");
  EXPECT_EQ(bed["kind"], "object");
  EXPECT_EQ(bed["category"], "bed");
  EXPECT_EQ(bed["goal"], "bed");
  EXPECT_EQ(bed["rule"], "suffix \"bett\" (builtin name patterns)");
  EXPECT_GT(bed["triangles"].get<int>(), 0);
  EXPECT_EQ(by_element.at("IfcFurnishingElement_WC")["goal"], "toilet");
  EXPECT_EQ(by_element.at("IfcDoor_Haustuer")["kind"], "door");
  EXPECT_EQ(by_element.at("IfcFurnishingElement_Buerotisch")["goal"], "");  // a desk

  // The user's rules come first: here the desk counts as a dining table.
  const fs::path mine = work() / "my_patterns.json";
  write_file_atomic(mine, R"({"format": "beyond-name-patterns/1",
                              "rules": [{"suffix": "buerotisch", "category": "dining table"}]})");
  const CliResult with =
      run("scene-stats --json --no-nav --scenes " + house + " --name-patterns " + mine.string());
  ASSERT_EQ(with.rc, 0) << with.err;
  EXPECT_EQ(json::parse(with.out)["scenes"][0]["goal_counts"]["dining table"].get<int>(), 1);

  // A bad rule file is one line naming the file and the rule, exit 2.
  write_file_atomic(mine, R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x"}]})");
  const CliResult bad =
      run("scene-stats --explain --scenes " + house + " --name-patterns " + mine.string());
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find(mine.string()), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("rules[0]"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST(CliEpisodes, ARealIfcHouseIsWalkableWithItsDoorsOpenAndTheOracleReachesEveryGoalClass) {
  const std::string house = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";
  ASSERT_TRUE(fs::exists(house)) << house << " missing: `make deps` installs assimp-testmodels";
  const json stats = json::parse(run("scene-stats --json --no-nav --scenes " + house).out);
  const json& storeys = stats["scenes"][0]["storeys"];
  ASSERT_EQ(storeys.size(), 2u);
  const double ground = storeys[0]["y"], attic = storeys[1]["y"];
  // Islands of at least 5 m2 on each storey, and any other island, by the doors' reading.
  auto islands = [&](const std::string& doors) {
    const CliResult nav = run("navmesh --json --top 100 --doors " + doors + " --scene " + house);
    EXPECT_EQ(nav.rc, 0) << nav.err;
    const json j = json::parse(nav.out);
    EXPECT_FALSE(j["open_sky_walkable"].get<bool>());
    std::array<int, 3> n{0, 0, 0};  // ground floor, attic, elsewhere (the roof tops)
    for (const json& i : j["islands"]) {
      const double y = i["centroid"][1];
      if (std::abs(y - ground) < 0.5 && i["area_m2"].get<double>() >= 5)
        ++n[0];
      else if (std::abs(y - attic) < 0.5 && i["area_m2"].get<double>() >= 5)
        ++n[1];
      else if (y > attic + 0.5)
        ++n[2];
    }
    return n;
  };
  // As IFC draws them, the doors are closed: the ground floor's rooms are islands of their own.
  // Open (the default), the ground floor is one island. The roof is never walked on.
  const std::array<int, 3> as_modelled = islands("as-modelled"), open = islands("open");
  EXPECT_GE(as_modelled[0], 3);
  EXPECT_EQ(as_modelled[2], 0);
  EXPECT_EQ(open[0], 1);
  EXPECT_EQ(open[1], 1);
  EXPECT_EQ(open[2], 0);
  EXPECT_GE(islands("closed")[0], 3);
  // scene-stats lists the same islands, largest first: with the doors open the two storeys are
  // the two largest (the stair does not join them: docs/real-buildings.md).
  const json with_nav = json::parse(run("scene-stats --json --scenes " + house).out)["scenes"][0];
  const json& areas = with_nav["navmesh_island_areas_m2"];
  ASSERT_GE(areas.size(), 2u);
  EXPECT_GT(areas[1].get<double>(), 50.0);
  EXPECT_GE(areas[0].get<double>(), areas[1].get<double>());
  const CliResult text = run("scene-stats --scenes " + house);
  EXPECT_NE(text.out.find("AC14-FZK-Haus navmesh (habitat-mp3d-2020): " +
                          std::to_string(areas.size()) + " island(s), the largest"),
            std::string::npos)
      << text.out;

  // Episodes for every goal class the house has (bed, chair, toilet), and the oracle finds them.
  const fs::path eps = work() / "fzk_episodes";
  const CliResult gen = run("gen-episodes --scenes " + house + " --split test --spec " +
                            (fs::path(BEYOND_SOURCE_DIR) / "episodes/specs/demo.json").string() +
                            " --out " + eps.string() + " --seed 1");
  ASSERT_EQ(gen.rc, 0) << gen.err;
  const json set1 = read_json(eps / "set1/content/AC14-FZK-Haus.json.gz");
  std::map<std::string, int> per_class;
  for (const json& e : set1["episodes"]) ++per_class[e["object_category"].get<std::string>()];
  EXPECT_EQ(per_class, (std::map<std::string, int>{{"bed", 16}, {"chair", 16}, {"toilet", 16}}));
  const fs::path out = work() / "fzk_oracle";
  const CliResult ev = run("-q eval --episodes " + (eps / "set1").string() +
                           " --pipeline oracle --scenes-dir /usr/share/assimp/models --out " +
                           out.string() + " --seed 1");
  ASSERT_EQ(ev.rc, 0) << ev.err;
  const auto [n, success] = run_successes(out);
  EXPECT_EQ(n, 48);
  EXPECT_GE(success, 0.95 * n);
}

TEST(CliEpisodes, GenEpisodesAndEvalLoadScenesWithTheUsersDoorsAndNamePatterns) {
  const std::string house = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";
  ASSERT_TRUE(fs::exists(house)) << house << " missing: `make deps` installs assimp-testmodels";
  const std::string spec = (fs::path(BEYOND_SOURCE_DIR) / "episodes/specs/demo.json").string();
  // The user's table makes the desk a dining table, a class the house has none of otherwise.
  const fs::path mine = work() / "desk_is_a_table.json";
  write_file_atomic(mine, R"({"format": "beyond-name-patterns/1",
                              "rules": [{"suffix": "buerotisch", "category": "dining table"}]})");
  const fs::path eps = work() / "fzk_user_table";
  const CliResult gen =
      run("-q gen-episodes --scenes " + house + " --split test --spec " + spec +
          " --per-class 4 --seed 1 --name-patterns " + mine.string() + " --out " + eps.string());
  ASSERT_EQ(gen.rc, 0) << gen.err;
  std::map<std::string, int> per_class;
  const json set1 = read_json(eps / "set1/content/AC14-FZK-Haus.json.gz");
  for (const json& e : set1["episodes"]) ++per_class[e["object_category"].get<std::string>()];
  EXPECT_GT(per_class["dining table"], 0);
  EXPECT_EQ(per_class.size(), 4u);  // with the bed, the chairs and the toilet
  const json load = read_json(eps / "summary.json")["scene_load"];
  EXPECT_EQ(load["doors"], "open");
  EXPECT_EQ(load["name_patterns"], fs::absolute(mine).lexically_normal().string());
  EXPECT_EQ(load["name_patterns_fnv1a"].get<std::string>().size(), 16u);

  int total = 0;
  for (const auto& [c, n] : per_class) total += n;
  // The oracle, given the same table, reaches every goal; behind closed doors it cannot reach the
  // goals in other rooms.
  auto successes = [&](const std::string& name, const std::string& load_args) {
    const fs::path out = work() / name;
    const CliResult ev = run("-q eval --episodes " + (eps / "set1").string() +
                             " --pipeline oracle --scenes-dir /usr/share/assimp/models --seed 1 " +
                             load_args + " --out " + out.string());
    EXPECT_EQ(ev.rc, 0) << ev.err;
    const auto [n, success] = run_successes(out);
    EXPECT_EQ(n, total);
    return success;
  };
  const int open = successes("fzk_user_table_open", "--name-patterns " + mine.string());
  EXPECT_GE(open, 0.9 * total);
  EXPECT_LT(successes("fzk_user_table_closed", "--doors closed --name-patterns " + mine.string()),
            open);
  // A run resumes only with the choice it was made with.
  const CliResult other =
      run("-q eval --episodes " + (eps / "set1").string() +
          " --pipeline oracle --scenes-dir /usr/share/assimp/models --seed 1 --resume --out " +
          (work() / "fzk_user_table_open").string());
  EXPECT_EQ(other.rc, 2);
  EXPECT_NE(other.err.find("--resume"), std::string::npos) << other.err;

  // A missing table: one line naming it, exit 2, nothing written.
  const fs::path none = work() / "no_such_table.json";
  const fs::path eps2 = work() / "fzk_no_table";
  const CliResult bad =
      run("-q gen-episodes --scenes " + house + " --split test --spec " + spec +
          " --per-class 1 --name-patterns " + none.string() + " --out " + eps2.string());
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find(none.string()), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(eps2));
  const fs::path run_dir = work() / "fzk_no_table_run";
  const CliResult bad_eval = run("-q eval --episodes " + (eps / "set1").string() +
                                 " --pipeline oracle --scenes-dir /usr/share/assimp/models "
                                 "--name-patterns " +
                                 none.string() + " --out " + run_dir.string());
  EXPECT_EQ(bad_eval.rc, 2);
  EXPECT_NE(bad_eval.err.find(none.string()), std::string::npos) << bad_eval.err;
  EXPECT_FALSE(fs::exists(run_dir / "manifest.json"));
}

// An HM3D-like tree found through Habitat's dataset config, the semantic files under names only
// the config knows: scene-stats, gen-episodes and eval read it as habitat-sim would.
TEST(CliEpisodes, ASceneDatasetConfigFindsTheStagesAndTheirSemanticFiles) {
  const fs::path w = work() / "dataset_config";
  ASSERT_EQ(run("gen-scenes --out " + (w / "gen").string() + " --count 1 --seed 3").rc, 0);
  const std::string house = (w / "gen/house_00.glb").string();
  const fs::path scene_dir = w / "hm3d/val/00001-house_00";
  ASSERT_EQ(run("export-scene --scene " + house + " --layout hm3d --out " + scene_dir.string()).rc,
            0);
  fs::rename(scene_dir / "house_00.glb", scene_dir / "house_00.basis.glb");
  fs::rename(scene_dir / "house_00.semantic.txt", scene_dir / "house_00.objects.txt");
  fs::rename(scene_dir / "house_00.semantic.glb", scene_dir / "house_00.objects.glb");
  const fs::path config = w / "hm3d/hm3d_annotated_basis.scene_dataset_config.json";
  write_file_atomic(config, R"({"stages": {"paths": {".glb": ["*/*/*.basis.glb"]},
    "default_attributes": {"semantic_asset": "%%CONFIG_NAME_AS_ASSET_FILENAME%%.objects.glb",
      "semantic_descriptor_filename": "%%CONFIG_NAME_AS_ASSET_FILENAME%%.objects.txt"}}})");

  auto goal_counts = [&](const std::string& args) {
    const CliResult r = run("scene-stats --json --no-nav " + args);
    EXPECT_EQ(r.rc, 0) << r.err;
    return json::parse(r.out)["scenes"][0]["goal_counts"];
  };
  const json original = goal_counts("--scenes " + house);
  EXPECT_EQ(goal_counts("--scenes " + config.string()), original);
  const std::string glb = (scene_dir / "house_00.basis.glb").string();
  EXPECT_NE(goal_counts("--scenes " + glb), original);  // alone, the mesh has no semantics
  EXPECT_EQ(goal_counts("--scenes " + glb + " --scene-dataset-config " + config.string()),
            original);

  const fs::path eps = w / "eps";
  const CliResult gen = run("-q gen-episodes --scenes " + config.string() + " --split val --spec " +
                            kDemoSpec + " --per-class 2 --seed 1 --out " + eps.string());
  ASSERT_EQ(gen.rc, 0) << gen.err;
  const json d = read_json(eps / "set1/content/house_00.json.gz");
  ASSERT_FALSE(d["episodes"].empty());
  // Habitat's scene id: the path below the scenes folder, split and scene folders kept.
  EXPECT_EQ(d["episodes"][0]["scene_id"], "hm3d/val/00001-house_00/house_00.basis.glb");
  EXPECT_EQ(read_json(eps / "summary.json")["scene_load"]["dataset_config"],
            fs::absolute(config).lexically_normal().string());
  const size_t episodes = d["episodes"].size();

  const fs::path out = w / "run";
  const CliResult ev = run("-q eval --episodes " + (eps / "set1").string() +
                           " --pipeline oracle --seed 1 --scenes-dir " + w.string() +
                           " --scene-dataset-config " + config.string() + " --out " + out.string());
  ASSERT_EQ(ev.rc, 0) << ev.err;
  const auto [n, success] = run_successes(out);
  EXPECT_EQ(n, static_cast<int>(episodes));
  EXPECT_GE(success, n * 9 / 10);

  // The split is the stage's first folder below the config; an unknown one names those there.
  const CliResult bad =
      run("-q gen-episodes --scenes " + config.string() + " --split test --spec " + kDemoSpec +
          " --out " + (w / "eps_bad").string());
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("folders: val"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(w / "eps_bad"));
  const CliResult two =
      run("scene-stats --no-nav --scenes " + config.string() + " --scene-dataset-config " +
          (w / "other.scene_dataset_config.json").string());
  EXPECT_EQ(two.rc, 2);
  EXPECT_EQ(std::count(two.err.begin(), two.err.end(), '\n'), 1) << two.err;
}

TEST(CliEpisodes, ExportSceneWritesLayoutsThatEveryCommandReadsBackAlike) {
  const fs::path w = work() / "export";
  ASSERT_EQ(run("gen-scenes --out " + (w / "gen").string() + " --count 1 --seed 3").rc, 0);
  const std::string house = (w / "gen/house_00.glb").string();
  auto stats = [&](const std::string& scene) {
    const CliResult r = run("scene-stats --json --no-nav --scenes " + scene);
    EXPECT_EQ(r.rc, 0) << r.err;
    return json::parse(r.out)["scenes"][0];
  };
  const json original = stats(house);
  const CliResult ex =
      run("export-scene --scene " + house + " --layout hm3d --out " + (w / "hm3d").string());
  ASSERT_EQ(ex.rc, 0) << ex.err;
  EXPECT_NE(ex.out.find("house_00.semantic.txt"), std::string::npos) << ex.out;
  const json back = stats((w / "hm3d/house_00.glb").string());
  EXPECT_EQ(back["objects"], original["objects"]);
  EXPECT_EQ(back["goal_counts"], original["goal_counts"]);
  ASSERT_EQ(
      run("export-scene --scene " + house + " --layout replica --out " + (w / "replica").string())
          .rc,
      0);
  EXPECT_EQ(stats((w / "replica/house_00").string())["goal_counts"], original["goal_counts"]);
  ASSERT_EQ(
      run("export-scene --scene " + house + " --layout mp3d --out " + (w / "mp3d").string()).rc, 0);
  const json mp3d = stats((w / "mp3d/house_00.glb").string());
  EXPECT_EQ(mp3d["goal_counts"], original["goal_counts"]);
  EXPECT_EQ(mp3d["rooms"], original["rooms"]);
  // The folder lists the render mesh alone (not its semantic mesh), and episodes come from it.
  const CliResult gen =
      run("gen-episodes --scenes " + (w / "hm3d").string() + " --split test --spec " +
          (fs::path(BEYOND_SOURCE_DIR) / "episodes/specs/demo.json").string() + " --out " +
          (w / "eps").string() + " --seed 1");
  ASSERT_EQ(gen.rc, 0) << gen.err;
  EXPECT_NE((gen.out + gen.err).find("1 scene(s)"), std::string::npos) << gen.out << gen.err;
  // Habitat's default prefix on the scene ids: eval and report find the scene all the same.
  const fs::path content = w / "eps/set1/content/house_00.json.gz";
  json d = read_json(content);
  ASSERT_FALSE(d["episodes"].empty());
  const std::string id = d["episodes"][0]["scene_id"];
  EXPECT_EQ(id, "hm3d/house_00.glb");  // relative to the folder above the scenes' folder
  for (json& e : d["episodes"]) e["scene_id"] = "data/scene_datasets/" + id;
  write_json(content, d);
  const CliResult ev = run("-q eval --episodes " + (w / "eps/set1").string() +
                           " --pipeline oracle --max-episodes 4 --scenes-dir " + w.string() +
                           " --out " + (w / "run").string() + " --seed 1");
  ASSERT_EQ(ev.rc, 0) << ev.err;
  const CliResult rep = run("report --no-plots --no-maps --runs " + (w / "run").string() +
                            " --out " + (w / "rep").string());
  ASSERT_EQ(rep.rc, 0) << rep.err;
  EXPECT_EQ(rep.err.find("not found"), std::string::npos) << rep.err;

  // An IFC model as a glb and a sidecar keeps its objects and its reading of the open sky.
  const std::string fzk = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";
  ASSERT_TRUE(fs::exists(fzk)) << fzk << " missing: `make deps` installs assimp-testmodels";
  ASSERT_EQ(
      run("export-scene --scene " + fzk + " --layout beyond --out " + (w / "fzk").string()).rc, 0);
  const std::string glb = (w / "fzk/AC14-FZK-Haus.glb").string();
  EXPECT_EQ(stats(glb)["objects"].get<int>(), 21);
  const CliResult nav = run("navmesh --json --scene " + glb);
  ASSERT_EQ(nav.rc, 0) << nav.err;
  EXPECT_FALSE(json::parse(nav.out)["open_sky_walkable"].get<bool>());

  const CliResult bad =
      run("export-scene --scene " + house + " --layout gibson --out " + (w / "bad").string());
  EXPECT_EQ(bad.rc, 2);
  EXPECT_FALSE(fs::exists(w / "bad"));
}
