#pragma once
// The eval tests' shared data: a small generated house with 4 episodes per class on set0 / set1
// / set2, and a PointNav set made from set0, in a temp folder removed at exit.
#include <beyond/core/error.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>
#include <beyond/task/habitat_io.hpp>

#include <unistd.h>

#include <string>

#include "../common/generation.hpp"

namespace beyond::test {

struct EvalFixture {
  fs::path dir;
  EvalFixture() {
    dir = fs::temp_directory_path() / ("beyond_eval_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    save_scene(generate_house("house_t", 3, small_house_settings(120.f, 30, 60)), dir / "scenes");
    json j = json::parse(R"({"classes": ["chair", "bed", "potted plant", "couch"],
                             "episodes_per_class": 4, "max_retries": 500})");
    j["bins"] = demo_sets_bins();
    write_house_episodes(dir, "house_t.glb", j, "tiny-spec", 5);
  }
  ~EvalFixture() { fs::remove_all(dir); }
};

/// The one fixture of the test binary (built on first use).
inline const EvalFixture& fixture() {
  static EvalFixture f;
  return f;
}

/// Options for a run of `pipeline` on `set` into runs/<run>: one thread, seed 9, quiet.
inline EvalOptions options(const std::string& run, const std::string& pipeline = "random",
                           const std::string& set = "set0") {
  const EvalFixture& f = fixture();
  EvalOptions o;
  o.episodes = f.dir / "episodes" / set;
  o.scenes_dir = f.dir;
  o.out_dir = f.dir / "runs" / run;
  o.pipeline = resolve_pipeline(pipeline);
  o.cache_dir = f.dir / "cache";
  o.threads = 1;
  o.seed = 9;
  o.progress = false;
  return o;
}

/// A PointNav dataset from the fixture's set0: each episode's goal is the first view point of its
/// category's first goal object, so the episodes of one category share a goal point.
inline fs::path pointnav_episodes() {
  const EvalFixture& f = fixture();
  const fs::path out = f.dir / "episodes" / "pointnav";
  static bool written = false;
  if (written) return out;
  const EpisodeDataset obj = read_dataset(f.dir / "episodes" / "set0");
  EpisodeDataset d;
  d.task = EpisodeDataset::Task::PointNav;
  for (const Episode& e : obj.episodes) {
    const auto* goals = obj.goals_for(e);
    if (goals == nullptr || goals->empty() || goals->front().view_points.empty()) continue;
    Episode p = e;
    p.object_category.clear();
    PointGoal g;
    g.position = goals->front().view_points.front().position;
    g.radius = 0.2;
    p.goals = {g};
    d.episodes.push_back(p);
  }
  write_dataset(d, out, "pointnav", DatasetLayout::Split);
  written = true;
  return out;
}

}  // namespace beyond::test
