// The stages of run_eval on their own (stages.hpp): selection, scene plan, run folder, one
// episode on one worker, summary; and what the episode runner renders for an agent's needs.
#include <beyond/core/error.hpp>
#include <beyond/eval/stages.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <map>

#include "eval_fixture.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

Episode episode(const std::string& scene, const std::string& id, const std::string& category) {
  Episode e;
  e.scene_id = scene;
  e.episode_id = id;
  e.object_category = category;
  return e;
}

/// Five episodes of two scenes, out of order: sorted they are a/1 a/10 a/2 b/1 b/2.
EpisodeDataset five() {
  EpisodeDataset d;
  d.episodes = {episode("b.glb", "2", "bed"), episode("a.glb", "2", "chair"),
                episode("b.glb", "1", "chair"), episode("a.glb", "10", "bed"),
                episode("a.glb", "1", "chair")};
  return d;
}

std::vector<std::string> keys(const std::vector<const Episode*>& eps) {
  std::vector<std::string> out;
  for (const Episode* e : eps) out.push_back(e->scene_id + "/" + e->episode_id);
  return out;
}

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("beyond_stages_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

ResultRecord record(const std::string& scene, const std::string& id, const std::string& bin,
                    const std::string& category, bool valid, double success, double spl,
                    double softspl) {
  ResultRecord r;
  r.scene_id = scene;
  r.episode_id = id;
  r.bin = bin;
  r.category = category;
  r.measures.valid = valid;
  r.measures.invalid_reason = valid ? InvalidReason::None : InvalidReason::DInitZero;
  r.measures.success = success;
  r.measures.spl = spl;
  r.measures.softspl = softspl;
  return r;
}

/// The lines of a results file by episode key.
std::map<std::string, std::string> lines_by_key(const fs::path& file) {
  std::map<std::string, std::string> out;
  read_result_lines(file, PartialLastLine::Drop, true,
                    [&](ResultLine& line) { out[line.record.key()] = std::string(line.text); });
  return out;
}

}  // namespace

TEST(EvalStages, SelectEpisodesByClassOrderShardAndMax) {
  const EpisodeDataset d = five();
  using V = std::vector<std::string>;
  EXPECT_EQ(keys(select_episodes(d, {}, {}, 0)),
            (V{"a.glb/1", "a.glb/10", "a.glb/2", "b.glb/1", "b.glb/2"}));
  EXPECT_EQ(keys(select_episodes(d, {"chair"}, {}, 0)), (V{"a.glb/1", "a.glb/2", "b.glb/1"}));
  EXPECT_EQ(keys(select_episodes(d, {}, Shard{1, 2}, 0)), (V{"a.glb/10", "b.glb/1"}));
  EXPECT_EQ(keys(select_episodes(d, {}, Shard{0, 2}, 0)), (V{"a.glb/1", "a.glb/2", "b.glb/2"}));
  // --max-episodes spreads over the order: indices floor(i * n / M).
  EXPECT_EQ(keys(select_episodes(d, {}, {}, 2)), (V{"a.glb/1", "a.glb/2"}));
  EXPECT_EQ(keys(select_episodes(d, {}, {}, 3)), (V{"a.glb/1", "a.glb/10", "b.glb/1"}));
  EXPECT_EQ(keys(select_episodes(d, {}, {}, 9)).size(), 5u);
  // Shard first, then max.
  EXPECT_EQ(keys(select_episodes(d, {}, Shard{0, 2}, 2)), (V{"a.glb/1", "a.glb/2"}));
  EXPECT_TRUE(select_episodes(d, {"sofa"}, {}, 0).empty());  // warned about, not an error
  // The shards partition the selection.
  std::vector<std::string> all;
  for (int k = 0; k < 3; ++k)
    for (const auto& key : keys(select_episodes(d, {}, Shard{k, 3}, 0))) all.push_back(key);
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, keys(select_episodes(d, {}, {}, 0)));
}

TEST(EvalStages, PlanScenesGroupsAndChecksEveryScene) {
  const fs::path dir = scratch("plan");
  write_file_atomic(dir / "a.glb", "x");
  write_file_atomic(dir / "b.glb", "x");
  const EpisodeDataset d = five();
  const std::vector<SceneJob> jobs = plan_scenes(select_episodes(d, {}, {}, 0), "eps", dir);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].scene_id, "a.glb");
  EXPECT_EQ(jobs[0].path, dir / "a.glb");
  EXPECT_EQ(keys(jobs[0].episodes), (std::vector<std::string>{"a.glb/1", "a.glb/10", "a.glb/2"}));
  EXPECT_EQ(keys(jobs[1].episodes), (std::vector<std::string>{"b.glb/1", "b.glb/2"}));
  fs::remove(dir / "b.glb");
  try {
    plan_scenes(select_episodes(d, {}, {}, 0), "eps", dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "eps");
    EXPECT_EQ(e.field(), "scene_id");
    EXPECT_NE(std::string(e.what()).find((dir / "b.glb").string()), std::string::npos);
  }
  // With the Content layout the error names the scene's content file.
  write_file_atomic(dir / "eps" / "content" / "b.json.gz", "x");
  try {
    plan_scenes(select_episodes(d, {}, {}, 0), dir / "eps", dir);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "eps" / "content" / "b.json.gz").string());
  }
}

TEST(EvalStages, OpenRunFolderWritesResumesAndRefuses) {
  const fs::path dir = scratch("folder");
  EvalOptions o;
  o.out_dir = dir / "run";
  o.episodes = "episodes/x";
  o.pipeline = resolve_pipeline("random");
  const json fp = eval_fingerprint(o, "0123");
  const fs::path results = o.out_dir / "results.jsonl";
  ResultRecord a = record("s.glb", "1", "set0", "chair", true, 1, 0.5, 0.5);
  a.trajectory.emplace();
  a.trajectory->positions.push_back({0.0, 0.0, 0.0});
  a.trajectory->yaws.push_back(0.0);
  const ResultRecord b = record("s.glb", "2", "set0", "bed", false, 0, 0, 0);
  {
    const auto store = open_run_folder(o, fp);
    EXPECT_EQ(read_json(o.out_dir / "manifest.json")["fingerprint"], fp);
    EXPECT_EQ(read_file(results), "");
    store->append(a);
    store->append(b);
    store->finish();
    ASSERT_EQ(store->records().size(), 2u);
    EXPECT_FALSE(store->records()[0].trajectory);  // kept on disk only
    EXPECT_TRUE(store->has(episode("s.glb", "2", "")));
  }
  const std::string complete = read_file(results);
  EXPECT_EQ(complete, a.to_json().dump() + "\n" + b.to_json().dump() + "\n");
  // Without --resume an existing run is refused and left alone.
  EXPECT_THROW(open_run_folder(o, fp), UsageError);
  EXPECT_EQ(read_file(results), complete);
  // --resume: a partial last line is dropped from the file; the complete lines stay as they were.
  write_file_atomic(results, complete + b.to_json().dump().substr(0, 30));
  o.resume = true;
  {
    const auto store = open_run_folder(o, fp);
    EXPECT_EQ(store->records().size(), 2u);
    EXPECT_TRUE(store->has(episode("s.glb", "1", "")));
    EXPECT_FALSE(store->has(episode("s.glb", "3", "")));
  }
  EXPECT_EQ(read_file(results), complete);
  // Another fingerprint is refused.
  EvalOptions other = o;
  other.seed = 2;
  EXPECT_THROW(open_run_folder(other, eval_fingerprint(other, "0123")), UsageError);
  EXPECT_THROW(open_run_folder(o, eval_fingerprint(o, "4567")), UsageError);
  EXPECT_EQ(read_file(results), complete);
  // A corrupt line inside is an input error naming the file and line; nothing is rewritten.
  write_file_atomic(results, complete + "{\"scene_id\": 1}\n" + complete);
  try {
    open_run_folder(o, fp);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), results.string());
    EXPECT_EQ(e.field(), "line 3");
  }
  EXPECT_EQ(read_file(results), complete + "{\"scene_id\": 1}\n" + complete);
  fs::remove_all(dir);
}

TEST(EvalStages, SummariseOverTheSelection) {
  const std::vector<ResultRecord> records = {
      record("s", "1", "set0", "chair", true, 1, 0.5, 0.6),
      record("s", "2", "set0", "chair", true, 0, 0.0, 0.2),
      record("s", "3", "set0", "bed", false, 0, 0, 0),
      record("s", "4", "set1", "bed", true, 1, 0.9, 0.9),
      record("s", "5", "", "", true, 1, 1.0, 1.0),
      record("s", "6", "set1", "bed", true, 0, 0, 0),  // not selected
  };
  std::vector<Episode> eps;
  for (int i = 1; i <= 5; ++i) eps.push_back(episode("s", std::to_string(i), ""));
  std::vector<const Episode*> selection;
  for (const auto& e : eps) selection.push_back(&e);
  const EvalSummary s = summarise(records, selection);
  EXPECT_EQ(s.selected, 5);
  std::vector<std::string> names;
  for (const auto& r : s.rows) names.push_back(r.bin + "/" + r.category);
  EXPECT_EQ(names, (std::vector<std::string>{"-/", "-/all", "set0/bed", "set0/chair", "set0/all",
                                             "set1/bed", "set1/all", "all/all"}));
  const SummaryRow& chair = s.rows[3];
  EXPECT_EQ(chair.episodes, 2);
  EXPECT_EQ(chair.valid, 2);
  EXPECT_DOUBLE_EQ(chair.success, 0.5);
  EXPECT_DOUBLE_EQ(chair.spl, 0.25);
  EXPECT_DOUBLE_EQ(chair.softspl, 0.4);
  EXPECT_EQ(s.rows[2].valid, 0);  // the invalid bed: counted, not averaged
  EXPECT_EQ(s.rows[2].success, 0.0);
  EXPECT_EQ(s.rows[5].episodes, 1);  // episode 6 is not in the selection
  const SummaryRow& all = s.rows.back();
  EXPECT_EQ(all.episodes, 5);
  EXPECT_EQ(all.valid, 4);
  EXPECT_DOUBLE_EQ(all.success, 0.75);
}

TEST(EvalStages, RunOneEpisodeGivesTheLineOfTheWholeRun) {
  EvalOptions o = options("stages_whole", "oracle", "set1");
  o.record_trajectories = true;
  run_eval(o);
  const auto want = lines_by_key(o.out_dir / "results.jsonl");
  ASSERT_FALSE(want.empty());

  const EpisodeDataset d = read_dataset(o.episodes);
  std::vector<SceneJob> jobs = plan_scenes(select_episodes(d, {}, {}, 0), o.episodes, o.scenes_dir);
  ASSERT_EQ(jobs.size(), 1u);
  const EvalContext ctx(o, d.task);
  const auto scene = load_eval_scene(jobs[0], d, ctx);
  EvalWorker w = make_worker(*scene, ctx, make_eval_agent(o));
  EXPECT_EQ(w.sensors, w.agent->needs().sensors);
  // One worker, several episodes in a row, in another order than the run's.
  std::vector<const Episode*> eps = jobs[0].episodes;
  std::reverse(eps.begin(), eps.end());
  eps.resize(std::min<size_t>(eps.size(), 4));
  for (const Episode* e : eps) {
    const ResultRecord r = run_episode(w, *scene, ctx, *e);
    EXPECT_EQ(r.key(), e->scene_id + "/" + e->episode_id);
    EXPECT_EQ(r.bin, "set1");
    ASSERT_TRUE(r.trajectory);
    EXPECT_EQ(r.trajectory->positions.size(), static_cast<size_t>(r.measures.steps) + 1);
    ASSERT_TRUE(want.count(r.key()));
    EXPECT_EQ(r.to_json().dump(), want.at(r.key()));
  }
}

// ---------------------------------------------------------------------------------------------
// What the episode runner renders: what the agent asks for, plus semantic on ObjectNav.

namespace {

struct FrameChecks {
  SensorMask want = kSensorNone;
  std::atomic<int> frames{0}, bad{0}, lit{0};
};

/// Asks for RGB only; checks every frame it gets; walks a few steps, then stops.
class RgbProbe : public Agent {
 public:
  explicit RgbProbe(FrameChecks& c) : c_(c) {}
  void reset(const EpisodeInfo&, uint64_t) override { n_ = 0; }
  Action act(const Observation& obs) override {
    ++c_.frames;
    const Frame& f = *obs.frame;
    const size_t n = f.num_pixels();
    const bool semantic = (c_.want & kSensorSemantic) != 0;
    if (f.filled != c_.want || n == 0 || f.rgb.size() != 3 * n || !f.depth.empty() ||
        f.category.size() != (semantic ? n : 0u))
      ++c_.bad;
    if (std::any_of(f.rgb.begin(), f.rgb.end(), [](uint8_t v) { return v != 0; })) ++c_.lit;
    return ++n_ < 4 ? Action::MoveForward : Action::Stop;
  }
  AgentNeeds needs() const override {
    AgentNeeds n;
    n.sensors = kSensorRgb;
    return n;
  }

 private:
  FrameChecks& c_;
  int n_ = 0;
};

}  // namespace

TEST(EvalStages, AnRgbOnlyAgentGetsRgbAndNoDepth) {
  // PointNav: exactly what the agent asks for.
  FrameChecks point;
  point.want = kSensorRgb;
  EvalOptions p = options("rgb_pointnav", "random");
  p.episodes = pointnav_episodes();
  p.max_episodes = 3;
  p.agent_factory = [&](const PipelinePreset&) { return std::make_unique<RgbProbe>(point); };
  run_eval(p);
  EXPECT_GT(point.frames.load(), 0);
  EXPECT_EQ(point.bad.load(), 0);
  EXPECT_EQ(point.lit.load(), point.frames.load());  // a lit house, never a black image

  // ObjectNav: plus the semantic image, which First Target Observation is measured on.
  FrameChecks object;
  object.want = kSensorRgb | kSensorSemantic;
  EvalOptions o = options("rgb_objectnav", "random");
  o.max_episodes = 3;
  o.agent_factory = [&](const PipelinePreset&) { return std::make_unique<RgbProbe>(object); };
  run_eval(o);
  EXPECT_GT(object.frames.load(), 0);
  EXPECT_EQ(object.bad.load(), 0);
}

namespace {

/// Needs the privileged handle, saying so through needs() only.
class NeedsHandle : public Agent {
 public:
  void reset(const EpisodeInfo&, uint64_t) override {}
  Action act(const Observation& obs) override {
    return obs.privileged != nullptr ? obs.privileged->best_next_action() : Action::Stop;
  }
  AgentNeeds needs() const override {
    AgentNeeds n;
    n.privileged = true;
    return n;
  }
};

}  // namespace

TEST(EvalStages, ThePrivilegedCheckUsesNeeds) {
  EXPECT_TRUE(NeedsHandle().needs_privileged());
  EvalOptions o = options("needs_handle", "random");
  o.agent_factory = [](const PipelinePreset&) { return std::make_unique<NeedsHandle>(); };
  EXPECT_THROW(make_eval_agent(o), UsageError);
  EXPECT_THROW(run_eval(o), UsageError);
  EXPECT_FALSE(fs::exists(o.out_dir));
  // Granted by the preset: accepted.
  o.pipeline = resolve_pipeline("oracle");
  EXPECT_NE(make_eval_agent(o), nullptr);
  // The factory must make an agent.
  o.agent_factory = [](const PipelinePreset&) { return std::unique_ptr<Agent>(); };
  EXPECT_THROW(make_eval_agent(o), UsageError);
}
