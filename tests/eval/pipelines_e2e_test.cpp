// End to end: frontier and beyond-oracle on a small generated house, Set 0 episodes, through
// the evaluator (run_eval), with agent factories that check what each agent is given and uses.
#include <beyond/agents/modular_agent.hpp>
#include <beyond/core/error.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>

#include "../common/generation.hpp"

using namespace beyond;

namespace {

struct House {
  fs::path root;      ///< scenes_dir: root / "small" / house.glb
  fs::path episodes;  ///< the set0 folder
};

const House& small_house() {
  static const House h = [] {
    House out;
    out.root = fs::temp_directory_path() / ("beyond_pipelines_e2e_" + std::to_string(::getpid()));
    fs::remove_all(out.root);
    const Scene scene = generate_house("small_house", 3, test::small_house_settings(90.f, 15, 80));
    save_scene(scene, out.root / "small");
    const json spec = {
        {"format", "beyond-episode-spec/1"},
        {"task", "objectnav"},
        {"agent", "habitat-mp3d-2020"},
        {"classes",
         {"chair", "couch", "bed", "toilet", "tv", "refrigerator", "dining table", "potted plant"}},
        {"episodes_per_class", 2},
        {"success_distance", 0.1},
        {"same_floor_max_dy", 0.5},
        {"min_island_radius", 1.5},
        {"max_retries", 2000},
        {"view_points",
         {{"grid", 0.1}, {"max_distance", 1.0}, {"visibility_samples", 64}, {"min_iou", 0.0}}},
        {"bins", {{{"name", "set0"}, {"geodesic_min", 1.0}, {"geodesic_max", 2.0}}}}};
    const GenerateOptions g = test::quiet_generate_options(2, 1, "small");
    const GeneratedSets sets = generate_episode_sets({out.root / "small" / "small_house.glb"},
                                                     EpisodeSpec::from_json(spec, "spec"), g);
    write_episode_sets(sets, EpisodeSpec::from_json(spec, "spec"), out.root / "episodes");
    out.episodes = out.root / "episodes" / "set0";
    return out;
  }();
  static const struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{h.root};
  return h;
}

EvalOptions e2e_options(const std::string& pipeline, const std::string& out) {
  const House& h = small_house();
  EvalOptions o;
  o.episodes = h.episodes;
  o.scenes_dir = h.root;
  o.out_dir = h.root / out;
  fs::remove_all(o.out_dir);
  o.pipeline = resolve_pipeline(pipeline);
  o.cache_dir.clear();
  o.threads = 2;
  o.progress = false;
  return o;
}

double overall_success(const EvalSummary& s) {
  for (const auto& r : s.rows)
    if (r.bin == "all" && r.category == "all") return r.success;
  return -1;
}

std::unique_ptr<ModularAgent> make_modular_agent(const PipelinePreset& p) {
  std::unique_ptr<Agent> a = make_agent(p);
  auto* m = dynamic_cast<ModularAgent*>(a.get());
  if (m == nullptr) throw Error("pipeline " + p.source + " is not a modular agent");
  a.release();
  return std::unique_ptr<ModularAgent>(m);
}

/// Wraps a ModularAgent; counts observations that carried a privileged handle.
class FrontierProbe : public Agent {
 public:
  FrontierProbe(std::unique_ptr<ModularAgent> a, std::atomic<int>& seen)
      : a_(std::move(a)), seen_(seen) {}
  void reset(const EpisodeInfo& info, uint64_t seed) override { a_->reset(info, seed); }
  Action act(const Observation& obs) override {
    if (obs.privileged != nullptr) ++seen_;
    return a_->act(obs);
  }
  AgentNeeds needs() const override { return a_->needs(); }

 private:
  std::unique_ptr<ModularAgent> a_;
  std::atomic<int>& seen_;
};

/// Gives a ModularAgent the observation WITHOUT the handle, and the handle's navigation part
/// only, through a counting NavigationOracle.
class OracleProbe : public Agent {
 public:
  OracleProbe(std::unique_ptr<ModularAgent> a, std::atomic<int>& calls)
      : a_(std::move(a)), calls_(calls) {}
  void reset(const EpisodeInfo& info, uint64_t seed) override { a_->reset(info, seed); }
  Action act(const Observation& obs) override {
    if (obs.privileged == nullptr) throw Error("the evaluator granted no handle");
    struct Counting : HandleNavigationOracle {
      Counting(const PrivilegedHandle& h, std::atomic<int>& c) : HandleNavigationOracle(h), n(c) {}
      std::optional<double> path_distance(const Vec3f& a, const Vec3f& b) const override {
        ++n;
        return HandleNavigationOracle::path_distance(a, b);
      }
      std::atomic<int>& n;
    } oracle(*obs.privileged, calls_);
    Observation stripped = obs;
    stripped.privileged = nullptr;
    return a_->act_with(stripped, &oracle);
  }
  AgentNeeds needs() const override {
    AgentNeeds n = a_->needs();
    n.privileged = true;
    return n;
  }

 private:
  std::unique_ptr<ModularAgent> a_;
  std::atomic<int>& calls_;
};

}  // namespace

TEST(PipelinesEndToEnd, FrontierSucceedsOnSet0WithoutPrivilegedData) {
  EvalOptions o = e2e_options("frontier", "run-frontier");
  std::atomic<int> seen{0};
  o.agent_factory = [&](const PipelinePreset& p) -> std::unique_ptr<Agent> {
    return std::make_unique<FrontierProbe>(make_modular_agent(p), seen);
  };
  const EvalSummary s = run_eval(o);
  ASSERT_GT(s.ran, 4);
  EXPECT_EQ(seen.load(), 0);
  // Easy episodes (1-2 m): our own pipeline must succeed on a good share of them.
  EXPECT_GE(overall_success(s), 0.4) << s.table();
}

TEST(PipelinesEndToEnd, BeyondOracleSucceedsThroughTheNavigationOracleOnly) {
  EvalOptions o = e2e_options("beyond-oracle", "run-beyond-oracle");
  std::atomic<int> calls{0};
  o.agent_factory = [&](const PipelinePreset& p) -> std::unique_ptr<Agent> {
    return std::make_unique<OracleProbe>(make_modular_agent(p), calls);
  };
  const EvalSummary s = run_eval(o);
  ASSERT_GT(s.ran, 4);
  EXPECT_GT(calls.load(), 0);
  EXPECT_GT(overall_success(s), 0.0) << s.table();
}

TEST(PipelinesEndToEnd, BadPresetFailsBeforeAnyEpisode) {
  EvalOptions o = e2e_options("frontier", "run-bad");
  o.pipeline.params = {{"map", "none"}};
  try {
    run_eval(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "params.goal_selector");
  }
  EXPECT_FALSE(fs::exists(o.out_dir / "results.jsonl"));
}
