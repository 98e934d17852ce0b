// Evaluation throughput: agent steps per second of `beyond eval` (run_eval) with the sensors on
// (depth + semantic at the "fast" 128x128 preset), on a generated demo house, for 1 and 2
// threads, and the scaling efficiency steps/s(2) / (2 x steps/s(1)). Pipelines: oracle (geodesic
// follower; Sets 0-2) and forward-only (500-step episodes). Then the PointNav cost per episode:
// with goal points shared by several episodes (the shared field cache) and with one goal point
// per episode (a field built per episode), and the bare cost of one single-source field.
//
// forward-only spends most of its steps pressed against a wall: such a step leaves the camera
// where it was, and the evaluator then reuses the frame instead of rendering it again (same
// results), so its steps/s is mostly the cost of the task and the agent, not of rendering.
//
// Steps/s count only the episode loops (EvalSummary::episode_seconds: rendering, agent, task), not
// scene loading or the ObjectNav goal fields built before them.
//
// Usage: bench_eval [--episodes-per-class N] [--forward-episodes M] [--keep DIR]
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>
#include <beyond/task/habitat_io.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../tests/common/generation.hpp"
#include "bench_common.hpp"

using namespace beyond;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Run {
  EvalSummary s;
  double steps_per_s() const { return bench::loop_steps_per_s(s); }
};

Run run(const fs::path& dir, const fs::path& episodes, const std::string& pipeline, int threads,
        int max_episodes, const std::string& name) {
  Run r;
  r.s = bench::eval_run(episodes, dir, dir / "runs" / name, dir / "cache", pipeline, threads,
                        max_episodes);
  return r;
}

double success_of(const EvalSummary& s) {
  return s.rows.empty() ? 0.0 : s.rows.back().success;
}

/// A PointNav copy of an ObjectNav set: goal = a view point of the episode's category; `shared`:
/// the first view point of the first goal object (all episodes of a category share it), else
/// view point k of the category's list for the k-th episode of that category (one each).
fs::path pointnav_copy(const fs::path& objectnav, const fs::path& out, bool shared) {
  const EpisodeDataset obj = read_dataset(objectnav);
  EpisodeDataset d;
  d.task = EpisodeDataset::Task::PointNav;
  std::map<std::string, size_t> used;
  for (const Episode& e : obj.episodes) {
    const auto* goals = obj.goals_for(e);
    if (goals == nullptr) continue;
    std::vector<Vec3d> vps;
    for (const auto& g : *goals)
      for (const auto& v : g.view_points) vps.push_back(v.position);
    if (vps.empty()) continue;
    const size_t k = shared ? 0 : (used[e.object_category]++ * 7) % vps.size();
    Episode p = e;
    p.object_category.clear();
    PointGoal g;
    g.position = vps[k];
    p.goals = {g};
    d.episodes.push_back(p);
  }
  write_dataset(d, out, "pointnav", DatasetLayout::Split);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int per_class = 4;
  int forward_episodes = 12;
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--episodes-per-class"))
      per_class = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--forward-episodes"))
      forward_episodes = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--keep"))
      keep = argv[i + 1];
  }
  const fs::path dir =
      keep.empty() ? fs::temp_directory_path() / ("beyond_bench_eval_" + std::to_string(::getpid()))
                   : fs::path(keep);
  fs::create_directories(dir);

  // One demo-sized house (the gen-scenes defaults) and Sets 0-2 of the demo classes.
  const double t_gen = now_s();
  if (!fs::exists(dir / "scenes" / "bench_house.glb"))
    save_scene(generate_house("bench_house", 11), dir / "scenes");
  if (!fs::exists(dir / "episodes" / "set0")) {
    json j = json::parse(R"({"classes": ["chair", "potted plant", "couch", "bed", "dining table",
                                          "toilet", "tv", "refrigerator"],
                             "max_retries": 2000})");
    j["episodes_per_class"] = per_class;
    j["bins"] = test::demo_sets_bins();
    test::write_house_episodes(dir, "bench_house.glb", j, "bench-spec", 3);
  }
  std::printf("setup (house, navmesh, episodes): %.1f s in %s\n", now_s() - t_gen,
              dir.string().c_str());

  std::printf("\n%-13s %-5s %7s %8s %9s %9s %8s %8s\n", "pipeline", "set", "threads", "episodes",
              "steps", "loop_s", "steps/s", "success");
  for (const char* pipeline : {"oracle", "forward-only"}) {
    const int max = std::string(pipeline) == "forward-only" ? forward_episodes : 0;
    const std::vector<std::string> sets = std::string(pipeline) == "oracle"
                                              ? std::vector<std::string>{"set0", "set1", "set2"}
                                              : std::vector<std::string>{"set1"};
    double rate[3] = {0, 0, 0};
    for (int threads : {1, 2}) {
      long long steps = 0;
      double secs = 0;
      for (const auto& set : sets) {
        const Run r = run(dir, dir / "episodes" / set, pipeline, threads, max,
                          std::string(pipeline) + "-" + set + "-t" + std::to_string(threads));
        std::printf("%-13s %-5s %7d %8d %9lld %9.2f %8.0f %8.3f\n", pipeline, set.c_str(), threads,
                    r.s.ran, r.s.steps, r.s.episode_seconds, r.steps_per_s(), success_of(r.s));
        steps += r.s.steps;
        secs += r.s.episode_seconds;
      }
      rate[threads] = secs > 0 ? static_cast<double>(steps) / secs : 0;
      std::printf("%-13s %-5s %7d %8s %9lld %9.2f %8.0f\n", pipeline, "all", threads, "", steps,
                  secs, rate[threads]);
    }
    std::printf("%s: %.0f steps/s on 1 thread, %.0f on 2, scaling efficiency %.2f\n\n", pipeline,
                rate[1], rate[2], rate[1] > 0 ? rate[2] / (2.0 * rate[1]) : 0.0);
  }

  // PointNav: the cost per episode with and without goal points shared between episodes.
  for (bool shared : {true, false}) {
    const fs::path eps = pointnav_copy(
        dir / "episodes" / "set1", dir / "episodes" / (shared ? "pn_shared" : "pn_each"), shared);
    for (int threads : {1, 2}) {
      const Run r = run(
          dir, eps, "oracle", threads, 0,
          std::string("pointnav-") + (shared ? "shared" : "each") + "-t" + std::to_string(threads));
      std::printf(
          "pointnav oracle, %s goal points, %d thread(s): %d episodes, %.3f s per episode "
          "(loop %.2f s, %lld steps, %.0f steps/s), success %.3f\n",
          shared ? "shared" : "one per episode", threads, r.s.ran,
          r.s.ran ? r.s.episode_seconds / r.s.ran : 0.0, r.s.episode_seconds, r.s.steps,
          r.steps_per_s(), success_of(r.s));
    }
  }
  {
    const Scene scene = load_scene(dir / "scenes" / "bench_house.glb");
    const NavMesh nav = NavMesh::build_cached(
        scene, agent_preset("habitat-mp3d-2020").navmesh_settings(), dir / "cache");
    const TriMesh walk = nav.walkable_mesh();
    const EpisodeDataset d = read_dataset(dir / "episodes" / "set1");
    const double t0 = now_s();
    const int n = 3;
    for (int i = 0; i < n; ++i)
      GeodesicField f(walk, {d.episodes[static_cast<size_t>(i)].start_position.cast<float>()});
    std::printf("one single-source field on this house (%zu walkable triangles): %.3f s\n",
                walk.triangles.size(), (now_s() - t0) / n);
  }
  if (keep.empty()) fs::remove_all(dir);
  return 0;
}
