// beyond gen-episodes: distance-binned ObjectNav or PointNav episode sets (Habitat format) from
// scene meshes.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/table.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/scene/dataset.hpp>

#include <iostream>

namespace {

struct Options {
  std::string scenes, spec, out, split = "all", cache = ".cache/navmesh", categories;
  uint64_t seed = 1;
  int per_class = 0;
  int threads = 0;
  bool json_out = false;
  std::string method = "exact";
  std::string task = "objectnav";
  int per_set = 0;
  int starts_per_goal = 0;
  beyond::cli::SceneLoadArgs load;
};

int run(const Options& o) {
  using namespace beyond;
  EpisodeSpec spec = EpisodeSpec::from_json_file(o.spec);
  if (o.task != "objectnav" && o.task != "pointnav")
    throw UsageError("--task must be objectnav or pointnav, not \"" + o.task + "\"");
  spec.task = o.task;
  if (o.task == "pointnav") {
    // Per-class counts mean nothing for point goals: --per-set wins, else --per-class is read as
    // "episodes per set and scene", else the spec's episodes_per_set (0: classes x per class).
    if (o.per_set > 0)
      spec.episodes_per_set = o.per_set;
    else if (o.per_class > 0)
      spec.episodes_per_set = o.per_class;
    if (o.starts_per_goal > 0) spec.starts_per_goal = o.starts_per_goal;
  } else {
    if (o.per_set > 0 || o.starts_per_goal > 0)
      throw UsageError("--per-set and --starts-per-goal are for --task pointnav");
    if (o.per_class > 0) spec.episodes_per_class = o.per_class;
  }
  spec.validate(o.spec);
  GenerateOptions g;
  g.seed = o.seed;
  g.threads = o.threads;
  g.cache_dir = o.cache;
  g.scene_load = o.load.choice_for(o.scenes);
  if (!o.categories.empty()) g.categories = CategoryTable::from_json_file(o.categories);
  fs::path scenes_dir = fs::absolute(o.scenes).lexically_normal();
  if (scenes_dir.filename().empty()) scenes_dir = scenes_dir.parent_path();
  std::error_code ec;
  g.scene_prefix = fs::is_directory(scenes_dir, ec) ? scenes_dir.filename().string()
                                                    : scenes_dir.parent_path().filename().string();
  // A dataset config's stages lie in folders below it; their ids keep those folders, as Habitat's.
  if (SceneDatasetConfig::is_config_file(scenes_dir)) g.scene_base = scenes_dir.parent_path();
  if (o.method == "detour")
    g.method = DistanceMethod::kDetourPerQuery;
  else if (o.method != "exact")
    throw UsageError("--method must be exact or detour, not \"" + o.method + "\"");
  const std::vector<fs::path> scenes = list_scenes_in_split(o.scenes, o.split);
  if (spec.task == "pointnav")
    log_info("gen-episodes pointnav: " + std::to_string(scenes.size()) + " scene(s), " +
             std::to_string(spec.bins.size()) + " set(s) x " +
             std::to_string(spec.pointnav_episodes_per_set()) + " episodes, " +
             std::to_string(spec.starts_per_goal) + " per goal point");
  else
    log_info("gen-episodes: " + std::to_string(scenes.size()) + " scene(s), " +
             std::to_string(spec.bins.size()) + " set(s) x " + std::to_string(spec.classes.size()) +
             " class(es) x " + std::to_string(spec.episodes_per_class) + " episodes");
  const GeneratedSets sets = generate_episode_sets(scenes, spec, g);
  write_episode_sets(sets, spec, o.out);
  const GenerationSummary& s = sets.summary;
  if (o.json_out) {
    std::cout << s.to_json().dump(2) << "\n";
  } else {
    std::cout << s.table();
    for (const auto& obj : s.objects)
      if (obj.view_points == 0)
        std::cout << "left out: " << obj.scene << " object " << obj.object_id << " ("
                  << obj.category << "): " << to_string(obj.verdict) << "\n";
    std::cout << s.episodes() << " of " << s.requested() << " episodes in "
              << fmt_seconds(s.seconds) << " -> " << o.out << "\n";
    if (spec.task == "pointnav") {
      uint64_t goals = 0;
      for (const auto& c : s.cells) goals += c.goals;
      std::cout << goals << " goal points drawn (one geodesic field each)\n";
    }
  }
  for (const auto& c : s.cells)
    if (c.generated < c.requested)
      log_warn(c.scene + " " + c.bin + " " + c.category + ": " + std::to_string(c.generated) + "/" +
               std::to_string(c.requested) + " (" + c.note + ")");
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(
    gen_episodes, "gen-episodes",
    "Generate distance-binned ObjectNav or PointNav episode sets (Habitat json.gz) from scene "
    "meshes",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--scenes", o->scenes, "A scene file or a dataset folder")->required();
      sub.add_option("--spec", o->spec, "Episode spec JSON (e.g. episodes/specs/thesis.json)")
          ->required();
      sub.add_option("--out", o->out, "Output folder: one Habitat split per set")->required();
      sub.add_option("--seed", o->seed, "Random seed")->capture_default_str();
      sub.add_option("--task", o->task,
                     "objectnav, or pointnav: Habitat PointNav sets with the spec's bins and "
                     "Habitat's PointNav rules (same floor, island radius, ratio filter); the "
                     "spec's classes are ignored")
          ->capture_default_str();
      sub.add_option("--per-class", o->per_class,
                     "ObjectNav: episodes per class, set and scene (overrides the spec). "
                     "PointNav: episodes per set and scene, unless --per-set is given")
          ->check(CLI::Range(1, 1000000));
      sub.add_option("--per-set", o->per_set,
                     "PointNav: episodes per set and scene (default: the spec's episodes_per_set, "
                     "or classes x episodes_per_class, the size of the ObjectNav set)")
          ->check(CLI::Range(1, 100000000));
      sub.add_option("--starts-per-goal", o->starts_per_goal,
                     "PointNav: episodes sharing one goal point (one geodesic field each; "
                     "default: the spec's starts_per_goal, 8)")
          ->check(CLI::Range(1, 100000));
      sub.add_option("--threads", o->threads, "Worker threads (0 = all cores)")
          ->check(CLI::Range(0, 1024));
      sub.add_option("--split", o->split, "Scenes of this manifest split (test, train, all)")
          ->capture_default_str();
      sub.add_option("--cache", o->cache, "Navmesh cache folder")->capture_default_str();
      sub.add_option("--categories", o->categories, "Category table JSON");
      sub.add_option("--method", o->method,
                     "Distance method: exact (geodesic field) or detour (per-query "
                     "Detour searches, Habitat's way; slow, for comparison)")
          ->capture_default_str();
      sub.add_flag("--json", o->json_out, "Print the summary as JSON");
      beyond::cli::add_scene_load_options(sub, o->load);
      return [o] { return run(*o); };
    });
