#include <beyond/core/error.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>
#include <beyond/task/habitat_io.hpp>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

#include <fcntl.h>

#include "eval_fixture.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

/// The result lines, sorted.
std::vector<std::string> sorted_lines(const fs::path& run) {
  std::vector<std::string> out;
  for (const auto& r : read_results(run / "results.jsonl")) out.push_back(r.dump());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Eval, OracleSucceedsOnGeneratedEpisodes) {
  for (const char* set : {"set0", "set1", "set2"}) {
    EvalOptions o = options(std::string("oracle_") + set, "oracle", set);
    o.threads = 2;
    const EvalSummary s = run_eval(o);
    const auto records = read_results(o.out_dir / "results.jsonl");
    ASSERT_GE(records.size(), 8u) << set;
    EXPECT_EQ(static_cast<int>(records.size()), s.ran);
    int valid = 0, seen = 0;
    double success = 0;
    for (const auto& r : records) {
      EXPECT_EQ(r["bin"], set);
      EXPECT_EQ(r["task"], "objectnav");
      // FTO comes from the rendered semantic frames: an index of an observation, or -1.
      const int fto = r["fto"].get<int>();
      EXPECT_GE(fto, -1);
      EXPECT_LE(fto, r["steps"].get<int>());
      seen += fto >= 0 ? 1 : 0;
      if (!r["valid"].get<bool>()) continue;
      ++valid;
      success += r["success"].get<double>();
    }
    ASSERT_GT(valid, 0);
    EXPECT_GE(success / valid, 0.95) << set;
    EXPECT_GT(seen, 0) << set;  // the oracle walks up to its targets: it sees some
    const SummaryRow& all = s.rows.back();
    EXPECT_EQ(all.bin, "all");
    EXPECT_NEAR(all.success, success / valid, 1e-12);
    // The manifest names the pipeline, the sensor, the seed and the episodes' hash.
    const json m = read_json(o.out_dir / "manifest.json");
    EXPECT_EQ(m["fingerprint"]["pipeline"]["agent"], "oracle");
    EXPECT_EQ(m["fingerprint"]["sensor"]["width"], 128);
    EXPECT_EQ(m["fingerprint"]["seed"], 9);
    EXPECT_EQ(m["fingerprint"]["episodes_hash"], dataset_hash(o.episodes));
  }
}

TEST(Eval, SameResultsForOneAndTwoThreads) {
  EvalOptions a = options("t1");
  EvalOptions b = options("t2");
  b.threads = 2;
  run_eval(a);
  run_eval(b);
  const auto la = sorted_lines(a.out_dir), lb = sorted_lines(b.out_dir);
  ASSERT_FALSE(la.empty());
  EXPECT_EQ(la, lb);
}

TEST(Eval, ResumeAfterTruncationGivesTheFullSet) {
  EvalOptions full = options("full");
  run_eval(full);
  EvalOptions part = options("part");
  run_eval(part);
  const fs::path res = part.out_dir / "results.jsonl";
  const std::string bytes = read_file(res);
  ASSERT_GT(bytes.size(), 40u);
  // Keep the first line and half of the second one.
  const size_t first = bytes.find('\n');
  const size_t second = bytes.find('\n', first + 1);
  ASSERT_NE(second, std::string::npos);
  write_file_atomic(res, bytes.substr(0, first + 1 + (second - first) / 2));
  part.resume = true;
  const EvalSummary s = run_eval(part);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(sorted_lines(part.out_dir), sorted_lines(full.out_dir));
  // Every line of the file is complete JSON.
  const std::string after = read_file(res);
  EXPECT_EQ(after.back(), '\n');
  EXPECT_EQ(static_cast<size_t>(std::count(after.begin(), after.end(), '\n')),
            sorted_lines(full.out_dir).size());
}

TEST(Eval, ShardsMakeTheFullRun) {
  EvalOptions full = options("shard_full");
  run_eval(full);
  EvalOptions s0 = options("shard0"), s1 = options("shard1");
  s0.shard = parse_shard("0/2");
  s1.shard = parse_shard("1/2");
  run_eval(s0);
  run_eval(s1);
  auto l0 = sorted_lines(s0.out_dir), l1 = sorted_lines(s1.out_dir);
  EXPECT_FALSE(l0.empty());
  EXPECT_FALSE(l1.empty());
  l0.insert(l0.end(), l1.begin(), l1.end());
  std::sort(l0.begin(), l0.end());
  EXPECT_EQ(l0, sorted_lines(full.out_dir));
  EXPECT_THROW(parse_shard("2/2"), UsageError);
  EXPECT_THROW(parse_shard("a/2"), UsageError);
}

TEST(Eval, MaxEpisodesSpreadsOverClasses) {
  // set0 has 4 episodes of each of 4 classes; 4 episodes must not all be of the first class.
  EvalOptions o = options("max_spread");
  o.max_episodes = 4;
  run_eval(o);
  const auto lines = read_results(o.out_dir / "results.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  std::set<std::string> categories;
  for (const auto& l : lines) categories.insert(l["category"].get<std::string>());
  EXPECT_GE(categories.size(), 3u);
  // The same subset on a rerun (deterministic), and a subset of the full run's lines.
  EvalOptions again = options("max_spread_again");
  again.max_episodes = 4;
  run_eval(again);
  EXPECT_EQ(sorted_lines(o.out_dir), sorted_lines(again.out_dir));
}

TEST(Eval, ResumeRefusesAnotherPipeline) {
  EvalOptions a = options("refuse");
  run_eval(a);
  const std::string before = read_file(a.out_dir / "results.jsonl");
  EvalOptions b = options("refuse", "forward-only");
  b.resume = true;
  EXPECT_THROW(run_eval(b), UsageError);
  EvalOptions c = options("refuse");  // no --resume on an existing run
  EXPECT_THROW(run_eval(c), UsageError);
  EXPECT_EQ(read_file(a.out_dir / "results.jsonl"), before);
}

namespace {

int run_cli(const std::string& args) {
  const std::string cmd = std::string(BEYOND_BIN) + " eval " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(EvalCli, BadInputsExitTwoWithoutDamage) {
  const EvalFixture& f = fixture();
  const fs::path run = f.dir / "runs" / "cli";
  const std::string base = "--episodes " + (f.dir / "episodes" / "set0").string() +
                           " --scenes-dir " + f.dir.string() + " --cache " +
                           (f.dir / "cache").string() + " --out " + run.string() + " --threads 1";
  ASSERT_EQ(run_cli(base + " --pipeline random"), 0);
  const std::string before = read_file(run / "results.jsonl");
  ASSERT_FALSE(before.empty());
  EXPECT_EQ(run_cli(base + " --pipeline no-such-pipeline --resume"), 2);
  const fs::path preset = f.dir / "bad_preset.json";
  std::ofstream(preset) << R"({"agent": "random", "extra_key": true})";
  EXPECT_EQ(run_cli(base + " --pipeline " + preset.string() + " --resume"), 2);
  const fs::path noprivilege = f.dir / "noprivilege.json";
  std::ofstream(noprivilege) << R"({"agent": "oracle"})";
  EXPECT_EQ(run_cli(base + " --pipeline " + noprivilege.string() + " --resume"), 2);
  EXPECT_EQ(run_cli("--episodes " + (f.dir / "episodes" / "set0").string() + " --scenes-dir " +
                    (f.dir / "nowhere").string() + " --out " + run.string() +
                    " --pipeline random --resume"),
            2);
  EXPECT_EQ(read_file(run / "results.jsonl"), before);
  // A resumed complete run adds nothing.
  EXPECT_EQ(run_cli(base + " --pipeline random --resume"), 0);
  EXPECT_EQ(read_file(run / "results.jsonl"), before);
}

TEST(Eval, UngrantedPrivilegedAgentIsRefusedBeforeAnyEpisode) {
  EvalOptions o = options("ungranted");
  o.pipeline = pipeline_from_json(json{{"agent", "oracle"}, {"privileged", false}}, "preset");
  EXPECT_THROW(run_eval(o), UsageError);
  EXPECT_FALSE(fs::exists(o.out_dir));
}

TEST(Eval, MissingSceneIsAnInputErrorAndWritesNothing) {
  EvalOptions o = options("missing_scene");
  o.scenes_dir = fixture().dir / "nowhere";
  try {
    run_eval(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scenes/house_t.glb"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out_dir));
}

// ---------------------------------------------------------------------------------------------
// What the runner gives the agent, PointNav, actuation noise, trajectories.

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Counts what an agent saw against the ground truth; follows the oracle.
struct Checks {
  std::atomic<int> episodes{0}, observations{0}, bad_info{0}, bad_gps{0}, bad_goal{0};
  std::atomic<int> target_labelled{0};
  std::string task = "objectnav";
  double success_distance = 0.1;
  /// PointNav: the goal of each episode id (world).
  std::map<std::string, Vec3d> goals;
};

class CheckingAgent : public Agent {
 public:
  explicit CheckingAgent(Checks& c) : c_(c) {}
  void reset(const EpisodeInfo& info, uint64_t) override {
    ++c_.episodes;
    info_ = info;
    if (info.task != c_.task || info.success_distance != c_.success_distance ||
        info.semantic_labels == nullptr ||
        info.target_labels.size() != info.semantic_labels->size() || info.sensor.width != 128 ||
        info.actions != ActionSpec{})
      ++c_.bad_info;
    if (info.task == "objectnav") {
      if (info.target_category.empty()) ++c_.bad_info;
      // The label named like the target category is marked (others may map onto it too).
      bool any = false;
      for (size_t i = 0; info.semantic_labels != nullptr && i < info.target_labels.size(); ++i) {
        if (info.target_labels[i]) any = true;
        if ((*info.semantic_labels)[i] == info.target_category && !info.target_labels[i])
          ++c_.bad_info;
      }
      if (any) ++c_.target_labelled;
    } else if (!info.target_category.empty()) {
      ++c_.bad_info;
    }
  }
  Action act(const Observation& obs) override {
    ++c_.observations;
    const PrivilegedHandle& h = *obs.privileged;
    const EpisodicPose want = episodic_pose(h.start(), h.pose());
    const EpisodicPose& got = obs.gps_compass;
    if (got.x != want.x || got.y != want.y || got.z != want.z || got.yaw != want.yaw) ++c_.bad_gps;
    if (obs.step == 0 && (got.x != 0 || got.z != 0 || got.yaw != 0)) ++c_.bad_gps;
    // The start frame, independently: forward is -z, right is +x.
    const Vec3d d = (h.pose().position - h.start().position).cast<double>();
    const Vec3d fwd = h.start().forward(),
                right(std::cos(h.start().yaw), 0, -std::sin(h.start().yaw));
    if (std::abs(d.dot(fwd) + got.z) > 1e-5 || std::abs(d.dot(right) - got.x) > 1e-5) ++c_.bad_gps;
    if (info_.task == "pointnav") {
      if (!obs.point_goal) {
        ++c_.bad_goal;
      } else {
        const Vec3d world = from_start_frame(h.start(), *obs.point_goal);
        // The goal in the start frame, and its distance from the agent as the GPS sees it.
        bool near_one = false;
        for (const auto& [id, g] : c_.goals) near_one = near_one || (world - g).norm() < 1e-5;
        if (!near_one) ++c_.bad_goal;
      }
    } else if (obs.point_goal) {
      ++c_.bad_goal;
    }
    return h.best_next_action();
  }
  AgentNeeds needs() const override {
    AgentNeeds n;
    n.privileged = true;
    return n;
  }

 private:
  Checks& c_;
  EpisodeInfo info_;
};

std::vector<std::string> lines_without(const fs::path& run, const char* key) {
  std::vector<std::string> out;
  for (auto r : read_results(run / "results.jsonl")) {
    r.erase(key);
    out.push_back(r.dump());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Eval, AgentGetsGpsCompassAndEpisodeInfo) {
  Checks c;
  EvalOptions o = options("checks", "oracle");
  o.threads = 2;
  o.agent_factory = [&c](const PipelinePreset&) { return std::make_unique<CheckingAgent>(c); };
  const EvalSummary s = run_eval(o);
  EXPECT_EQ(s.task, EpisodeDataset::Task::ObjectNav);
  EXPECT_EQ(s.to_json()["task"], "objectnav");
  EXPECT_GT(c.episodes.load(), 0);
  EXPECT_GT(c.observations.load(), c.episodes.load());
  EXPECT_EQ(c.bad_info.load(), 0);
  EXPECT_EQ(c.bad_gps.load(), 0);
  EXPECT_EQ(c.bad_goal.load(), 0);
  EXPECT_EQ(c.target_labelled.load(), c.episodes.load());
  // The same agent through the factory and through make_agent: the oracle's results.
  EvalOptions plain = options("checks_plain", "oracle");
  run_eval(plain);
  EXPECT_EQ(sorted_lines(o.out_dir), sorted_lines(plain.out_dir));
  // A factory agent that needs privileges the preset does not grant is refused.
  EvalOptions refused = options("checks_refused", "random");
  refused.agent_factory = o.agent_factory;
  EXPECT_THROW(run_eval(refused), UsageError);
  EXPECT_FALSE(fs::exists(refused.out_dir));
}

TEST(Eval, PointNavEpisodesRunPointNav) {
  const fs::path eps = pointnav_episodes();
  ASSERT_EQ(read_dataset(eps).task, EpisodeDataset::Task::PointNav);
  Checks c;
  c.task = "pointnav";
  c.success_distance = 0.2;
  for (const Episode& e : read_dataset(eps).episodes) c.goals[e.episode_id] = e.goals[0].position;
  EvalOptions o = options("pointnav_oracle", "oracle");
  o.episodes = eps;
  o.threads = 2;
  o.agent_factory = [&c](const PipelinePreset&) { return std::make_unique<CheckingAgent>(c); };
  const EvalSummary s = run_eval(o);
  EXPECT_EQ(s.task, EpisodeDataset::Task::PointNav);
  EXPECT_EQ(s.to_json()["task"], "pointnav");
  EXPECT_EQ(c.bad_info.load(), 0);
  EXPECT_EQ(c.bad_gps.load(), 0);
  EXPECT_EQ(c.bad_goal.load(), 0);
  const auto records = read_results(o.out_dir / "results.jsonl");
  ASSERT_GE(records.size(), 8u);
  int valid = 0;
  double success = 0;
  for (const auto& r : records) {
    EXPECT_EQ(r["task"], "pointnav");
    EXPECT_EQ(r["category"], "");
    EXPECT_EQ(r["fto"], -1);
    if (!r["valid"].get<bool>()) continue;
    ++valid;
    success += r["success"].get<double>();
    // Success at 0.2 m: the oracle stops within it.
    if (r["success"] == 1.0) {
      EXPECT_LT(r["distance_to_goal"].get<double>(), 0.2);
    }
  }
  ASSERT_GT(valid, 0);
  EXPECT_GE(success / valid, 0.95);
  // Deterministic across thread counts, with the shared field cache.
  EvalOptions t1 = options("pointnav_t1", "random"), t2 = options("pointnav_t2", "random");
  t1.episodes = t2.episodes = eps;
  t2.threads = 2;
  run_eval(t1);
  run_eval(t2);
  EXPECT_EQ(sorted_lines(t1.out_dir), sorted_lines(t2.out_dir));
}

TEST(Eval, ActuationNoiseIsSeededPerEpisode) {
  auto with_noise = [](const std::string& run, double sigma) {
    EvalOptions o = options(run, "random");
    o.pipeline = pipeline_from_json(
        json{{"agent", "random"},
             {"actuation",
              {{"forward_sigma", sigma}, {"drift_sigma_deg", 20 * sigma}, {"turn_sigma_deg", 0}}}},
        "noise-preset");
    return o;
  };
  EvalOptions a = with_noise("noise_t1", 0.2), b = with_noise("noise_t2", 0.2);
  b.threads = 2;
  run_eval(a);
  run_eval(b);
  EXPECT_EQ(sorted_lines(a.out_dir), sorted_lines(b.out_dir));
  // Noise changes the outcome; zero noise is exactly the noiseless run.
  EvalOptions plain = options("noise_plain", "random");
  EvalOptions zero = with_noise("noise_zero", 0.0);
  run_eval(plain);
  run_eval(zero);
  EXPECT_EQ(sorted_lines(zero.out_dir), sorted_lines(plain.out_dir));
  EXPECT_NE(sorted_lines(a.out_dir), sorted_lines(plain.out_dir));
  // The noise is part of the fingerprint: a noisy run does not resume a noiseless one.
  EvalOptions mix = with_noise("noise_plain", 0.2);
  mix.resume = true;
  EXPECT_THROW(run_eval(mix), UsageError);
}

TEST(Eval, RecordTrajectories) {
  EvalOptions o = options("traj", "oracle");
  o.threads = 2;
  o.record_trajectories = true;
  run_eval(o);
  const auto records = read_results(o.out_dir / "results.jsonl");
  ASSERT_FALSE(records.empty());
  const double turn = 30.0 * kPi / 180.0;
  for (const auto& r : records) {
    ASSERT_TRUE(r.contains("trajectory")) << r.dump();
    const auto& t = r["trajectory"];
    const auto& pos = t["positions"];
    const auto& yaws = t["yaws"];
    const auto& acts = t["actions"];
    const size_t steps = r["steps"].get<size_t>();
    ASSERT_EQ(acts.size(), steps);
    ASSERT_EQ(pos.size(), steps + 1);
    ASSERT_EQ(yaws.size(), steps + 1);
    if (r["stop_called"].get<bool>()) {
      EXPECT_EQ(acts.back(), 0);
    }
    double length = 0;
    for (size_t i = 0; i < steps; ++i) {
      const Vec3d p0(pos[i][0].get<double>(), pos[i][1].get<double>(), pos[i][2].get<double>());
      const Vec3d p1(pos[i + 1][0].get<double>(), pos[i + 1][1].get<double>(),
                     pos[i + 1][2].get<double>());
      length += (p1 - p0).norm();
      const int a = acts[i].get<int>();
      ASSERT_GE(a, 0);
      ASSERT_LE(a, 5);
      const double dyaw = wrap_angle(yaws[i + 1].get<double>() - yaws[i].get<double>());
      const double want = a == 2 ? turn : a == 3 ? -turn : 0.0;
      EXPECT_NEAR(dyaw, want, 2e-4) << "action " << i;
      if (a != 1) {
        EXPECT_EQ(p1, p0) << "action " << i;
      }
      // Rounded to 1e-4 m.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(p1[k] * 1e4, std::round(p1[k] * 1e4), 1e-6);
    }
    EXPECT_NEAR(length, r["path_length"].get<double>(), 2e-4 * static_cast<double>(steps) + 1e-9);
  }
  // The same results as a run without the record, apart from the trajectory.
  EvalOptions plain = options("traj_plain", "oracle");
  run_eval(plain);
  EXPECT_EQ(lines_without(o.out_dir, "trajectory"), sorted_lines(plain.out_dir));
  // Recording is part of the fingerprint: neither run resumes as the other.
  EvalOptions flip = options("traj", "oracle");
  flip.resume = true;
  EXPECT_THROW(run_eval(flip), UsageError);
  EvalOptions flip2 = options("traj_plain", "oracle");
  flip2.resume = true;
  flip2.record_trajectories = true;
  EXPECT_THROW(run_eval(flip2), UsageError);
}

TEST(EvalCli, RecordFlag) {
  const EvalFixture& f = fixture();
  const fs::path run = f.dir / "runs" / "cli_record";
  const std::string base = "--episodes " + (f.dir / "episodes" / "set0").string() +
                           " --scenes-dir " + f.dir.string() + " --cache " +
                           (f.dir / "cache").string() + " --threads 1 --max-episodes 2" +
                           " --pipeline random --out " + run.string();
  EXPECT_EQ(run_cli(base + " --record nothing"), 2);
  EXPECT_FALSE(fs::exists(run));
  ASSERT_EQ(run_cli(base + " --record trajectories"), 0);
  const auto records = read_results(run / "results.jsonl");
  ASSERT_EQ(records.size(), 2u);
  for (const auto& r : records) EXPECT_TRUE(r.contains("trajectory"));
}

TEST(EvalCli, KillNineThenResumeGivesTheUninterruptedResults) {
  const EvalFixture& f = fixture();
  auto args = [&](const fs::path& run) {
    return std::vector<std::string>{"eval",
                                    "--episodes",
                                    (f.dir / "episodes" / "set1").string(),
                                    "--scenes-dir",
                                    f.dir.string(),
                                    "--cache",
                                    (f.dir / "cache").string(),
                                    "--out",
                                    run.string(),
                                    "--threads",
                                    "2",
                                    "--pipeline",
                                    "forward-only",
                                    "--max-episodes",
                                    "6",
                                    "--record",
                                    "trajectories"};
  };
  auto join = [](const std::vector<std::string>& a) {
    std::string s;
    for (const auto& x : a) s += " " + x;
    return s.substr(std::string(" eval").size());
  };
  const fs::path full = f.dir / "runs" / "kill_full", killed = f.dir / "runs" / "kill_resumed";
  ASSERT_EQ(run_cli(join(args(full))), 0);
  const size_t total = read_results(full / "results.jsonl").size();
  ASSERT_EQ(total, 6u);

  // Start the same run and kill -9 it once some (not all) results are written.
  std::vector<std::string> a = args(killed);
  std::vector<char*> argv;
  std::string bin = BEYOND_BIN;
  argv.push_back(bin.data());
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  bool killed_early = false;
  for (int i = 0; i < 6000; ++i) {  // up to 60 s
    std::error_code ec;
    const fs::path res = killed / "results.jsonl";
    if (fs::exists(res, ec)) {
      const std::string bytes = read_file(res);
      if (std::count(bytes.begin(), bytes.end(), '\n') >= 1) {
        ::kill(pid, SIGKILL);
        killed_early = true;
        break;
      }
    }
    ::usleep(10000);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(killed_early);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the kill";
  EXPECT_LT(read_results(killed / "results.jsonl").size(), total);
  // Resume: the same set of lines as the uninterrupted run, none lost or duplicated.
  ASSERT_EQ(run_cli(join(args(killed)) + " --resume"), 0);
  EXPECT_EQ(sorted_lines(killed), sorted_lines(full));
}

TEST(Eval, HabitatPointNavFixtureNeedsItsScenes) {
  // The Gibson PointNav fixture reads as PointNav; its scenes are not shipped: a clear error.
  EvalOptions o = options("gibson", "oracle");
  o.episodes = fs::path(BEYOND_FIXTURES) / "habitat" / "pointnav_gibson_v2_val_mini";
  ASSERT_TRUE(fs::exists(o.episodes)) << "no fixture at " << o.episodes;
  try {
    run_eval(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gibson/Pablo.glb"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out_dir));
}
