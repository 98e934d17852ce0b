#pragma once
// The learn tests' fixture: a small generated house with episodes, and tiny training options.
#include <beyond/learn/model_card.hpp>
#include <beyond/learn/train_goal_net.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "../common/generation.hpp"

namespace beyond::test {

/// A small generated house with 3 episodes per class on set0 and set1.
struct LearnFixture {
  fs::path dir;
  LearnFixture() {
    dir = fs::temp_directory_path() / ("beyond_learn_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    save_scene(generate_house("house_l", 4, small_house_settings(100.f, 25, 50)), dir / "scenes");
    json j = json::parse(R"({"classes": ["chair", "bed", "couch", "potted plant"],
                             "episodes_per_class": 3, "max_retries": 500})");
    json bins = demo_sets_bins();
    bins.erase(2);
    j["bins"] = bins;
    write_house_episodes(dir, "house_l.glb", j, "learn-spec", 5);
  }
  ~LearnFixture() { fs::remove_all(dir); }
};

inline const LearnFixture& fixture() {
  static LearnFixture f;
  return f;
}

inline GoalNetTrainOptions tiny_options(const std::string& out, int steps, int rounds = 1) {
  const LearnFixture& f = fixture();
  GoalNetTrainOptions o;
  o.episodes = f.dir / "episodes" / "set0";
  o.scenes_dir = f.dir;
  o.out = f.dir / "models" / out;
  o.cache_dir = f.dir / "cache";
  o.config = "tiny";
  o.steps = steps;
  o.rounds = rounds;
  o.threads = 1;
  o.seed = 3;
  o.progress = false;
  o.log_every = 10;
  o.val_every = 20;
  o.checkpoint_every = 10;
  return o;
}

/// tiny_options for an overfit test: `config`, the first `episodes` episodes, a sample every
/// step, no augmentation (the samples are memorised as recorded).
inline GoalNetTrainOptions overfit_options(const std::string& out, int steps,
                                           const std::string& config, int episodes) {
  GoalNetTrainOptions o = tiny_options(out, steps);
  o.config = config;
  o.max_episodes = episodes;
  o.record_every = 1;
  o.augment = false;
  return o;
}

inline std::vector<json> read_log(const fs::path& p) {
  std::vector<json> out;
  std::ifstream f(p);
  for (std::string line; std::getline(f, line);) out.push_back(json::parse(line));
  return out;
}

}  // namespace beyond::test
