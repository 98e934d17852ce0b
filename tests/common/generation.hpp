#pragma once
// Helpers for the tests (and benches) that generate houses and episodes: a scene saved under a
// temporary folder, small-house settings, quiet generation options and common bin lists.
#include <beyond/episodes/generate.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include <unistd.h>

#include <cstdint>
#include <string>

namespace beyond::test {

/// `scene` saved (GLB + semantic JSON) as "<tmp>/<tag>_<pid>/scenes/<id>.glb"; the folder is
/// removed on destruction.
struct SavedScene {
  fs::path dir;         ///< "<tmp>/<tag>_<pid>", free for the test's own outputs
  fs::path scene_path;  ///< the saved .glb

  SavedScene(const Scene& scene, const std::string& tag) {
    dir = fs::temp_directory_path() / (tag + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    save_scene(scene, dir / "scenes");
    scene_path = dir / "scenes" / (scene.id + ".glb");
  }
  ~SavedScene() { fs::remove_all(dir); }
  SavedScene(const SavedScene&) = delete;
  SavedScene& operator=(const SavedScene&) = delete;
};

/// A small house: 8 or 9 rooms, [min_area_m2, 180] m² of floor, [min_objects, max_objects]
/// annotated objects; the other settings are the defaults.
inline HouseSettings small_house_settings(float min_area_m2, int min_objects, int max_objects) {
  HouseSettings hs;
  hs.min_rooms = 8;
  hs.max_rooms = 9;
  hs.min_area_m2 = min_area_m2;
  hs.max_area_m2 = 180.f;
  hs.min_objects = min_objects;
  hs.max_objects = max_objects;
  return hs;
}

/// Options for generating in tests and benches: `seed`, `threads`, no progress line, scene ids
/// written as "<scene_prefix>/<file>", navmeshes cached in `cache_dir` (empty = no cache).
inline GenerateOptions quiet_generate_options(int threads, uint64_t seed,
                                              const std::string& scene_prefix = "scenes",
                                              const fs::path& cache_dir = {}) {
  GenerateOptions o;
  o.seed = seed;
  o.threads = threads;
  o.progress = false;
  o.scene_prefix = scene_prefix;
  o.cache_dir = cache_dir;
  return o;
}

/// The "bins" array of a spec: near [1, 2] m, mid [2, 4] m with ratio > 1.1, far [40, 60] m (never
/// reachable in the small test scenes) and all [0.5, 20] m with STOP that must fail.
inline json four_test_bins() {
  return json::parse(R"([
          {"name": "near", "geodesic_min": 1, "geodesic_max": 2},
          {"name": "mid", "geodesic_min": 2, "geodesic_max": 4, "min_ratio": 1.1},
          {"name": "far", "geodesic_min": 40, "geodesic_max": 60},
          {"name": "all", "geodesic_min": 0.5, "geodesic_max": 20, "stop_must_fail": true, "group": "x"}
        ])");
}

/// The "bins" array of the demo's Sets 0-2: set0 [1, 2] m, set1 [2, 4] m and set2 [4, 8] m,
/// the last two with geodesic / euclidean ratio > 1.1.
inline json demo_sets_bins() {
  return json::parse(R"([{"name": "set0", "geodesic_min": 1, "geodesic_max": 2},
                 {"name": "set1", "geodesic_min": 2, "geodesic_max": 4, "min_ratio": 1.1},
                 {"name": "set2", "geodesic_min": 4, "geodesic_max": 8, "min_ratio": 1.1}])");
}

/// Generates the episode sets of `spec` (a spec's JSON, named `spec_name` in errors) on the house
/// dir/scenes/<scene_file> and writes them under dir/episodes: 2 threads, `seed`, scene ids
/// "scenes/<file>", navmeshes cached in dir/cache, no progress line.
inline void write_house_episodes(const fs::path& dir, const std::string& scene_file,
                                 const json& spec, const std::string& spec_name, uint64_t seed) {
  const EpisodeSpec s = EpisodeSpec::from_json(spec, spec_name);
  const GenerateOptions g = quiet_generate_options(2, seed, "scenes", dir / "cache");
  write_episode_sets(generate_episode_sets({dir / "scenes" / scene_file}, s, g), s,
                     dir / "episodes");
}

}  // namespace beyond::test
