// lib/learn: the goal network (configs, input, save/load), its training (overfit, determinism,
// resume) and the "network" goal selector in a pipeline. Only tiny configs train here.
#include <beyond/agents/agent.hpp>
#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/train_goal_net.hpp>
#include <beyond/mapping/semantic_map.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "../common/cli.hpp"
#include "../common/generation.hpp"
#include "learn_fixture.hpp"

using namespace beyond;
using namespace beyond::test;

TEST(GoalNetConfig, ThesisConfigIsTable51) {
  const GoalNetConfig t = GoalNetConfig::preset("thesis");
  EXPECT_EQ(t.input_size, 512);
  EXPECT_EQ(t.channels, 32);
  EXPECT_EQ(t.widths, (std::vector<int>{32, 64, 128, 256, 128, 64, 32}));
  EXPECT_EQ(t.encoder_features(), 2048);  // 32 x 8 x 8: 512 -> 8 through six stride-2 blocks
  EXPECT_EQ(t.norm, "batch");
  EXPECT_FALSE(t.separable);  // the authors' code; the text says depthwise-separable
  EXPECT_EQ(t.optimizer, "sgd");
  EXPECT_DOUBLE_EQ(t.lr, 2.5e-3);
  const GoalNetConfig r = GoalNetConfig::preset("small-regression");
  EXPECT_EQ(r.input_size, 128);
  EXPECT_EQ(r.norm, "group");
  EXPECT_EQ(r.head, "regression");
  EXPECT_EQ(r.widths, t.widths);  // the thesis' network on the pooled map
  // The shipped config is ours: the heatmap head on the map and its occupancy.
  const GoalNetConfig s = GoalNetConfig::preset("small");
  EXPECT_EQ(s.input_size, 128);
  EXPECT_EQ(s.head, "heatmap");
  EXPECT_EQ(s.input, "semantic+occupancy");
  EXPECT_EQ(s.channels, 33);
  EXPECT_EQ(s.trail_channel(), 32);
  EXPECT_EQ(s.heading_channel(), -1);
  EXPECT_EQ(GoalNetConfig::from_json(s.to_json(), "x").to_json(), s.to_json());
  EXPECT_THROW(GoalNetConfig::preset("huge"), UsageError);
  json bad = s.to_json();
  bad["input_size"] = 100;  // does not divide 512
  EXPECT_THROW(GoalNetConfig::from_json(bad, "model.json"), InputError);
  for (const auto& [field, value] :
       std::vector<std::pair<std::string, json>>{{"head", "mlp"},
                                                 {"input", "rgb"},
                                                 {"unet_widths", {8, 8}},
                                                 {"channels", 32},
                                                 {"classes", {"couch", "chair"}}}) {
    json b = s.to_json();
    b[field] = value;
    try {
      GoalNetConfig::from_json(b, "model.json");
      ADD_FAILURE() << "a config with a bad " << field << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  // A card written before the heatmap head (no head / input fields) reads as the regression head.
  json old = r.to_json();
  old.erase("head");
  old.erase("input");
  old.erase("unet_widths");
  EXPECT_EQ(GoalNetConfig::from_json(old, "x").to_json(), r.to_json());
}

TEST(GoalNet, HeatmapHeadPredictsTheCellOfItsHighestLogitFromTheTargetChannel) {
  const GoalNetConfig c = GoalNetConfig::preset("tiny-heatmap");
  GoalNet net(c, 5);
  const fs::path dir = fixture().dir / "models" / "heatmap_saved";
  net.save(dir);
  GoalNet back = GoalNet::load(dir);
  EXPECT_EQ(back.flat_parameters(), net.flat_parameters());
  EXPECT_EQ(read_json(dir / kModelCardName)["config"]["head"], "heatmap");
  MapInput in;
  in.channels = c.channels;
  in.size = c.input_size;
  in.values.assign(static_cast<size_t>(c.channels) * c.input_size * c.input_size, 0.f);
  const int plane = c.input_size * c.input_size;
  in.values[static_cast<size_t>(3 * plane + 5 * c.input_size + 9)] = 1.f;  // a "bed" cell
  for (int cls = 0; cls <= static_cast<int>(c.classes.size()); ++cls) {
    const Vec2d a = net.predict(in, cls, 0.3), b = back.predict(in, cls, 0.3);
    EXPECT_EQ(a, b);
    // A cell centre of the input grid.
    for (double x : {a.x(), a.y()}) {
      const double cell = x * c.input_size - 0.5;
      EXPECT_NEAR(cell, std::round(cell), 1e-5);
      EXPECT_GE(cell, 0.0);
      EXPECT_LT(cell, c.input_size);
    }
  }
  MapInput wrong = in;
  wrong.channels = 32;
  wrong.values.resize(static_cast<size_t>(32) * plane);
  EXPECT_THROW(net.predict(wrong, 0, 0.0), UsageError);
}

TEST(GoalNetInput, PoolingKeepsTheMaximumAndSparseStorageRoundTrips) {
  SemanticMapConfig mc;
  mc.grid = GridGeometry{64, 0.1};
  SemanticMap map(mc);
  // One visited cell: trail (channel 31) = 1 and the heading (channel 30) there.
  MapPose pose;
  pose.x = 0.35;
  pose.z = -1.05;
  pose.yaw = 1.0;
  map.mark_visited(pose);
  MapInput in;
  pool_map(map, 16, in);
  ASSERT_EQ(in.values.size(), 32u * 16 * 16);
  const Cell c = map.geometry().cell_of(pose.x, pose.z);
  EXPECT_FLOAT_EQ(in.values[(31 * 16 + c.row / 4) * 16 + c.col / 4], 1.f);
  EXPECT_FLOAT_EQ(in.values[(30 * 16 + c.row / 4) * 16 + c.col / 4], map.at(30, c));
  EXPECT_GT(map.at(30, c), 0.f);
  float total = 0.f;
  for (float v : in.values) total += v;
  EXPECT_FLOAT_EQ(total, 1.f + map.at(30, c));  // nothing else is written
  const SparseMap s = SparseMap::from_dense(in);
  EXPECT_EQ(s.index.size(), 2u);
  std::vector<float> back(in.values.size());
  s.to_dense(back.data());
  for (size_t i = 0; i < back.size(); ++i) EXPECT_NEAR(back[i], in.values[i], 0.5 / 255.0);
  EXPECT_THROW(pool_map(map, 24, in), UsageError);
}

TEST(GoalNetInput, SampleFilesRoundTripAndRejectTruncation) {
  const fs::path p = fixture().dir / "samples.bin";
  GoalSample a;
  a.episode = 42;
  a.step = 6;
  a.class_index = 2;
  a.yaw = -0.5f;
  a.u = 0.25f;
  a.v = 0.75f;
  a.map.channels = 2;
  a.map.size = 4;
  a.map.index = {1, 17, 30};
  a.map.value = {9, 255, 1};
  write_samples(p, {a, a});
  const auto back = read_samples(p);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].episode, 42u);
  EXPECT_EQ(back[1].map.index, a.map.index);
  EXPECT_EQ(back[1].map.value, a.map.value);
  EXPECT_EQ(back[1].v, 0.75f);
  std::string bytes = read_file(p);
  write_file_atomic(p, bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(read_samples(p), InputError);
  write_file_atomic(p, "not samples");
  EXPECT_THROW(read_samples(p), InputError);
}

TEST(GoalNet, SaveThenLoadPredictsIdenticallyAndChecksTheCard) {
  const GoalNetConfig c = GoalNetConfig::preset("tiny");
  GoalNet net(c, 7);
  const fs::path dir = fixture().dir / "models" / "saved";
  net.save(dir, json{{"note", "test"}});
  GoalNet back = GoalNet::load(dir);
  EXPECT_EQ(back.flat_parameters(), net.flat_parameters());
  MapInput in;
  in.channels = c.channels;
  in.size = c.input_size;
  in.values.assign(static_cast<size_t>(c.channels) * c.input_size * c.input_size, 0.f);
  in.values[100] = 1.f;
  in.values[4000] = 0.5f;
  const Vec2d a = net.predict(in, 1, 0.3), b = back.predict(in, 1, 0.3);
  EXPECT_EQ(a, b);
  EXPECT_GE(a.x(), 0.0);
  EXPECT_LE(a.x(), 1.0);
  EXPECT_EQ(back.class_index("bed"), 3);
  EXPECT_EQ(back.class_index("piano"), 8);  // the "unseen class" row
  const json card = read_json(dir / kModelCardName);
  EXPECT_EQ(card["sha256"], sha256_file(dir / "model.pt"));
  EXPECT_EQ(card["note"], "test");
  // A model written when cards were named card.json still loads.
  fs::rename(dir / kModelCardName, dir / "card.json");
  EXPECT_EQ(GoalNet::load(dir).flat_parameters(), net.flat_parameters());
  fs::rename(dir / "card.json", dir / kModelCardName);
  // A wrong input size, a changed weight file, a missing card: clear errors.
  MapInput wrong = in;
  wrong.size = 8;
  EXPECT_THROW(net.predict(wrong, 0, 0.0), UsageError);
  std::string w = read_file(dir / "model.pt");
  w[w.size() / 2] ^= 0x5a;
  write_file_atomic(dir / "model.pt", w);
  try {
    GoalNet::load(dir);
    ADD_FAILURE() << "a modified model.pt loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sha256"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GoalNet::load(fixture().dir / "models" / "nothing"), InputError);
  // A card whose kind or sha256 is not a string (found by fuzz_model_card): an input error that
  // names the field, not a JSON library exception.
  for (const char* field : {"kind", "sha256"}) {
    json bad = card;
    bad[field] = 1386.35;
    write_file_atomic(dir / kModelCardName, bad.dump());
    try {
      GoalNet::load(dir);
      ADD_FAILURE() << "a card with a numeric " << field << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

namespace {

/// `config` trained 300 steps on the samples of 3 episodes (overfit_options): the result and the
/// first logged interval's loss; checks the log, the sample count and the card.
std::pair<GoalNetTrainResult, double> overfit(const std::string& out, const std::string& config) {
  const GoalNetTrainOptions o = overfit_options(out, 300, config, 3);
  const GoalNetTrainResult r = train_goal_net(o);
  const auto log = read_log(o.out / "train_log.jsonl");
  EXPECT_GE(log.size(), 10u);
  EXPECT_GT(r.train_samples, 10u);
  const json card = read_json(o.out / kModelCardName);
  EXPECT_EQ(card["steps"], 300);
  EXPECT_EQ(card["config"]["name"], config);
  EXPECT_EQ(card["sha256"], sha256_file(o.out / "model.pt"));
  return {r, log.empty() ? 0.0 : log.front()["loss"].get<double>()};
}

}  // namespace

TEST(GoalNetTraining, TinyConfigOverfitsAFewEpisodes) {
  const auto [r, first] = overfit("overfit", "tiny");
  // Stated value: within 300 steps the training MSE falls below a fifth of the first interval's
  // and below 0.004 (a goal error of about 0.09 x the map side).
  EXPECT_LT(r.loss, 0.2 * first) << "first " << first << ", last " << r.loss;
  EXPECT_LT(r.loss, 0.004);
}

TEST(GoalNetTraining, TinyHeatmapConfigOverfitsAFewEpisodes) {
  const auto [r, first] = overfit("overfit_heatmap", "tiny-heatmap");
  // Stated value: the cross-entropy starts at log(16^2) = 5.5 (a flat heatmap; 3.9 as the mean of
  // the first 10 steps) and within 300 steps falls below 3.2, 0.46 above the target's own
  // entropy (a Gaussian of one cell away from the edges: 2.74).
  EXPECT_LT(r.loss, first - 0.5);
  EXPECT_LT(r.loss, 3.2) << "first " << first;
  const fs::path dir = fixture().dir / "models" / "overfit_heatmap";
  EXPECT_TRUE(read_json(dir / kModelCardName)["validation"].contains("cross_entropy"));
  // The decoded goal (the highest logit's cell, through the class's own channel) is the memorised
  // target's cell: on the training samples, within one cell on average.
  const GoalNet net = GoalNet::load(dir);
  const GoalNetConfig& c = net.config();
  const auto samples = read_samples(dir / "rounds" / "0" / "samples.bin");
  ASSERT_FALSE(samples.empty());
  double cells = 0.0;
  for (const GoalSample& smp : samples) {
    MapInput in;
    in.channels = c.channels;
    in.size = c.input_size;
    in.values.resize(static_cast<size_t>(c.channels) * c.input_size * c.input_size);
    smp.map.to_dense(in.values.data());
    const Vec2d uv = net.predict(in, smp.class_index, smp.yaw * kPi);
    cells += std::hypot(uv.x() - smp.u, uv.y() - smp.v) * c.input_size;
  }
  EXPECT_LT(cells / static_cast<double>(samples.size()), 1.0);
}

TEST(GoalNetTraining, OneThreadSameSeedGivesIdenticalWeightsThroughDaggerRounds) {
  GoalNetTrainOptions a = tiny_options("det_a", 40, 2);
  a.max_episodes = 4;
  GoalNetTrainOptions b = a;
  b.out = fixture().dir / "models" / "det_b";
  train_goal_net(a);
  train_goal_net(b);
  EXPECT_EQ(GoalNet::load(a.out).flat_parameters(), GoalNet::load(b.out).flat_parameters());
  const json card = read_json(a.out / kModelCardName);
  ASSERT_EQ(card["data"]["rounds"].size(), 2u);
  EXPECT_EQ(card["data"]["rounds"][1]["beta"], 0.5);
  // Without --resume a non-empty output is refused.
  EXPECT_THROW(train_goal_net(a), UsageError);
}

TEST(GoalNetTraining, KilledThenResumedEqualsUninterrupted) {
  const LearnFixture& f = fixture();
  GoalNetTrainOptions ref = tiny_options("resume_ref", 160, 2);
  ref.max_episodes = 4;
  train_goal_net(ref);
  const fs::path out = f.dir / "models" / "resume_cut";
  const std::string args = "-q train goal-net --config tiny --episodes " +
                           (f.dir / "episodes" / "set0").string() + " --scenes-dir " +
                           f.dir.string() + " --out " + out.string() +
                           " --steps 160 --rounds 2 --threads 1 --seed 3 --max-episodes 4 "
                           "--log-every 10 --val-every 20 --checkpoint-every 10";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + std::string(BEYOND_BIN) + " " + args).c_str(),
            nullptr);
    ::_exit(127);
  }
  // Kill it once a checkpoint past the first round's end exists, mid-training.
  const auto t0 = std::chrono::steady_clock::now();
  bool cut = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    const fs::path st = out / "checkpoint" / "state.json";
    if (fs::exists(st)) {
      try {
        if (read_json(st).value("step", 0) >= 50) {
          ::kill(pid, SIGKILL);
          cut = true;
          break;
        }
      } catch (const std::exception&) {
      }
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(cut) << "the run ended before its step-50 checkpoint could be seen";
  EXPECT_FALSE(fs::exists(out / kModelCardName));
  const fs::path work = cli_work("beyond_learn_resume");
  const CliResult r = run_beyond(args + " --resume", work);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(GoalNet::load(out).flat_parameters(), GoalNet::load(ref.out).flat_parameters());
  const auto la = read_log(ref.out / "train_log.jsonl"), lb = read_log(out / "train_log.jsonl");
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i]["loss"], lb[i]["loss"]) << i;
}

TEST(NetworkGoalSelector, PipelineIsDeterministicAcrossEvalThreads) {
  const LearnFixture& f = fixture();
  GoalNetTrainOptions o = tiny_options("pipeline_model", 30);
  o.max_episodes = 4;
  train_goal_net(o);
  json preset = json::parse(R"({"agent": "beyond", "privileged": true,
      "params": {"map": {"size": 64, "resolution": 0.1},
                 "goal_selector": {"type": "network"}}})");
  preset["params"]["goal_selector"]["model"] = o.out.string();
  std::vector<std::string> lines[2];
  for (int threads : {1, 2}) {
    EvalOptions e;
    e.episodes = f.dir / "episodes" / "set1";
    e.scenes_dir = f.dir;
    e.out_dir = f.dir / "runs" / ("net" + std::to_string(threads));
    e.pipeline = pipeline_from_json(preset, "test-preset");
    e.cache_dir = f.dir / "cache";
    e.threads = threads;
    e.progress = false;
    const EvalSummary s = run_eval(e);
    EXPECT_GT(s.ran, 0);
    std::ifstream in(e.out_dir / "results.jsonl");
    for (std::string line; std::getline(in, line);) {
      json j = json::parse(line);
      j.erase("wall_seconds");
      j.erase("agent_seconds");
      lines[threads - 1].push_back(j.dump());
    }
    std::sort(lines[threads - 1].begin(), lines[threads - 1].end());
  }
  EXPECT_EQ(lines[0], lines[1]);
  // A map the model was not trained for: a clear error naming both sizes.
  preset["params"]["map"]["size"] = 128;
  EvalOptions e;
  e.episodes = f.dir / "episodes" / "set1";
  e.scenes_dir = f.dir;
  e.out_dir = f.dir / "runs" / "net_bad";
  e.pipeline = pipeline_from_json(preset, "test-preset");
  e.cache_dir = f.dir / "cache";
  e.threads = 1;
  e.progress = false;
  EXPECT_THROW(run_eval(e), Error);
}

TEST(NetworkGoalSelector, MissingModelIsAOneLineErrorBeforeAnythingIsWritten) {
  const LearnFixture& f = fixture();
  const fs::path work = cli_work("beyond_learn_cli");
  const fs::path preset = work / "p.json";
  write_file_atomic(preset, R"({"agent": "beyond", "privileged": true,
      "params": {"goal_selector": {"type": "network", "model": "no-such-model"}}})");
  const CliResult r = run_beyond("eval --episodes " + (f.dir / "episodes" / "set0").string() +
                                     " --scenes-dir " + f.dir.string() + " --pipeline " +
                                     preset.string() + " --out " + (work / "run").string(),
                                 work);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-model"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(work / "run"));
}

// Augmentation: a sample under a symmetry of the map equals the sample of the same house turned
// or mirrored (a visited cell, its heading, the yaw input and the target all move alike).
TEST(GoalNetInput, SymmetriesMoveTheMapHeadingYawAndTargetAlike) {
  SemanticMapConfig mc;
  mc.grid = GridGeometry{64, 0.1};
  const double x = 0.7, z = -1.2, yaw = 0.6, tx = -0.4, tz = 2.0;  // cell centres
  auto sample_at = [&](double px, double pz, double pyaw, double gx, double gz) {
    SemanticMap map(mc);
    MapPose pose;
    pose.x = px;
    pose.z = pz;
    pose.yaw = pyaw;
    map.mark_visited(pose);
    MapInput in;
    pool_map(map, 16, in);
    GoalSample s;
    s.map = SparseMap::from_dense(in);
    s.yaw = static_cast<float>(pyaw / 3.14159265358979323846);
    const GridGeometry& g = map.geometry();
    s.u = static_cast<float>((gx / g.resolution + g.half() + 0.5) / g.size);
    s.v = static_cast<float>((gz / g.resolution + g.half() + 0.5) / g.size);
    return s;
  };
  const GoalSample base = sample_at(x, z, yaw, tx, tz);
  for (int t = 0; t < 8; ++t) {
    SCOPED_TRACE(t);
    // The same symmetry on the metric frame: transpose, flip x, flip z (cell centres: a flip maps
    // coordinate c to -c - resolution on this even-sized grid).
    auto move = [&](double& px, double& pz) {
      if (t & 1) std::swap(px, pz);
      if (t & 2) px = -px - 0.1;
      if (t & 4) pz = -pz - 0.1;
    };
    double px = x, pz = z, gx = tx, gz = tz;
    move(px, pz);
    move(gx, gz);
    const GoalSample want = sample_at(px, pz, transformed_yaw(yaw, t), gx, gz);
    const GoalSample got = transformed(base, t);
    EXPECT_EQ(got.map.index, want.map.index);
    ASSERT_EQ(got.map.value.size(), want.map.value.size());
    for (size_t i = 0; i < got.map.value.size(); ++i)
      EXPECT_NEAR(got.map.value[i], want.map.value[i], 1);
    EXPECT_NEAR(got.yaw, want.yaw, 1e-5);
    EXPECT_NEAR(got.u, want.u, 1e-5);
    EXPECT_NEAR(got.v, want.v, 1e-5);
  }
}
