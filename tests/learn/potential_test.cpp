// lib/learn's potential head (potential_net.hpp): its input, labels, sample files, save/load, the
// tiny config's training, and the "potential" goal selector in pipelines.
#include <beyond/agents/agent.hpp>
#include <beyond/core/error.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "../common/cli.hpp"
#include "learn_fixture.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

OccupancyMap square_room(int n, double res) {
  OccupancyConfig oc;
  oc.grid = GridGeometry{n, res};
  OccupancyMap occ(oc);
  // A seen free square [20, 40)^2, an obstacle wall on its left; the rest unknown.
  for (int r = 20; r < 40; ++r)
    for (int c = 20; c < 40; ++c)
      occ.set(Cell{r, c}, c == 20 ? CellState::Obstacle : CellState::Free);
  return occ;
}

std::vector<std::string> result_lines(const fs::path& run) {
  std::vector<std::string> out;
  std::ifstream in(run / "results.jsonl");
  for (std::string line; std::getline(in, line);) {
    json j = json::parse(line);
    j.erase("wall_seconds");
    j.erase("agent_seconds");
    j.erase("pipeline");
    out.push_back(j.dump());
  }
  std::sort(out.begin(), out.end());
  return out;
}

EvalOptions eval_options(const json& preset, const std::string& name, int threads) {
  const LearnFixture& f = fixture();
  EvalOptions e;
  e.episodes = f.dir / "episodes" / "set1";
  e.scenes_dir = f.dir;
  e.out_dir = f.dir / "runs" / name;
  e.pipeline = pipeline_from_json(preset, "test-preset");
  e.cache_dir = f.dir / "cache";
  e.threads = threads;
  e.progress = false;
  return e;
}

}  // namespace

TEST(PotentialNet, ObjectPotentialIsTheClampedLinearRamp) {
  EXPECT_DOUBLE_EQ(object_potential(0.0, 7.5), 1.0);
  EXPECT_DOUBLE_EQ(object_potential(3.75, 7.5), 0.5);
  EXPECT_DOUBLE_EQ(object_potential(7.5, 7.5), 0.0);
  EXPECT_DOUBLE_EQ(object_potential(20.0, 7.5), 0.0);
  const PotentialNetConfig c = PotentialNetConfig::preset("potential");
  EXPECT_EQ(c.channels(), 33);
  EXPECT_EQ(c.output_size(), 64);
  const PotentialNetConfig back = PotentialNetConfig::from_json(c.to_json(), "test");
  EXPECT_EQ(back.to_json(), c.to_json());
  EXPECT_THROW(PotentialNetConfig::preset("nope"), UsageError);
  json bad = c.to_json();
  bad["input_size"] = 100;
  EXPECT_THROW(PotentialNetConfig::from_json(bad, "test"), InputError);
}

TEST(PotentialNet, InputPoolsClassesFreeObstacleAndTrail) {
  PotentialNetConfig c = PotentialNetConfig::preset("tiny-potential");  // 64 cells -> 16
  const OccupancyMap occ = square_room(64, 0.1);
  SemanticMapConfig mc;
  mc.grid = GridGeometry{64, 0.1};
  SemanticMap sem(mc);
  MapPose pose;  // the centre cell (32, 32)
  sem.mark_visited(pose);
  MapInput in;
  potential_input(sem, occ, c, in);
  ASSERT_EQ(in.channels, 33);
  ASSERT_EQ(in.size, 16);
  auto at = [&](int ch, int r, int col) {
    return in.values[(static_cast<size_t>(ch) * 16 + r) * 16 + col];
  };
  EXPECT_EQ(at(30, 5, 5), 1.f);  // free: fine cells 20..23 of block 5
  EXPECT_EQ(at(30, 4, 4), 0.f);  // unknown
  EXPECT_EQ(at(31, 6, 5), 1.f);  // the wall at column 20 (block 5)
  EXPECT_EQ(at(31, 6, 6), 0.f);
  EXPECT_EQ(at(32, 8, 8), 1.f);  // the trail at (32, 32)
  EXPECT_EQ(at(32, 5, 5), 0.f);
  for (int ch = 0; ch < 30; ++ch) EXPECT_EQ(at(ch, 8, 8), 0.f);
  // Maps of another size are refused.
  c.map_size = 128;
  c.input_size = 32;
  EXPECT_THROW(potential_input(sem, occ, c, in), UsageError);
}

TEST(PotentialNet, LabelsAreThePotentialAtTheFrontierCellNearestEachOutputCellCentre) {
  const PotentialNetConfig c = PotentialNetConfig::preset("tiny-potential");  // 8x8 output, f = 8
  const OccupancyMap occ = square_room(64, 0.1);
  std::vector<Cell> frontier;
  occ.frontier_cells(frontier);
  ASSERT_FALSE(frontier.empty());
  const GridGeometry& g = occ.geometry();
  const Vec2d goal(1.0, -0.5);
  std::vector<Vec2d> asked;
  auto distance = [&](const Vec2d& xz) -> std::optional<double> {
    asked.push_back(xz);
    if (xz.x() > 0.5) return std::nullopt;  // "off the mesh": left out
    return (xz - goal).norm();
  };
  PotentialSample s;
  label_frontier_potentials(occ, c, distance, s);
  ASSERT_EQ(s.cells.size(), s.target.size());
  ASSERT_FALSE(s.cells.empty());
  EXPECT_TRUE(std::is_sorted(s.cells.begin(), s.cells.end()));
  // Independently: per output cell, the frontier cell nearest its centre.
  size_t k = 0;
  for (uint32_t oc = 0; oc < 64; ++oc) {
    const int orow = static_cast<int>(oc) / 8, ocol = static_cast<int>(oc) % 8;
    double best = 1e9;
    std::optional<Cell> pick;
    for (const Cell& q : frontier) {
      if (q.row / 8 != orow || q.col / 8 != ocol) continue;
      const double d = std::hypot(q.row - (orow * 8 + 3.5), q.col - (ocol * 8 + 3.5));
      if (d < best) {
        best = d;
        pick = q;
      }
    }
    if (!pick) continue;
    const Vec2d xz = g.center_of(*pick);
    if (xz.x() > 0.5) continue;
    ASSERT_LT(k, s.cells.size());
    EXPECT_EQ(s.cells[k], oc);
    EXPECT_EQ(s.target[k], std::lround(255.0 * object_potential((xz - goal).norm(), c.cutoff)));
    ++k;
  }
  EXPECT_EQ(k, s.cells.size());
  EXPECT_GT(asked.size(), s.cells.size());  // some were off the mesh
}

TEST(PotentialNet, SampleFilesRoundTripSymmetriesAndRejectCorruption) {
  PotentialSample s;
  s.episode = 7;
  s.step = 3;
  s.class_index = 2;
  s.map.channels = 33;
  s.map.size = 16;
  s.map.index = {5, 300, 8000};
  s.map.value = {10, 200, 255};
  s.cells = {1, 9, 63};
  s.target = {0, 128, 255};
  const fs::path dir = cli_work("beyond_potential_samples");
  write_potential_samples(dir / "s.bin", {s, s});
  const auto back = read_potential_samples(dir / "s.bin");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].cells, s.cells);
  EXPECT_EQ(back[1].target, s.target);
  EXPECT_EQ(back[1].map.index, s.map.index);
  // The transpose moves output cell (0, 1) to (1, 0) and keeps its target.
  const PotentialSample t = transformed(s, 1, 8);
  EXPECT_EQ(t.cells, (std::vector<uint32_t>{8, 9, 63}));
  EXPECT_EQ(t.target, (std::vector<uint8_t>{0, 128, 255}));
  std::string bytes = read_file(dir / "s.bin");
  write_file_atomic(dir / "cut.bin", bytes.substr(0, bytes.size() - 3));
  EXPECT_THROW(read_potential_samples(dir / "cut.bin"), InputError);
  write_file_atomic(dir / "foreign.bin", "BGS1" + bytes.substr(4));
  EXPECT_THROW(read_potential_samples(dir / "foreign.bin"), InputError);
}

TEST(PotentialNetTraining, TinyConfigLearnsSaveLoadIsIdenticalAndCardsAreChecked) {
  const GoalNetTrainOptions o = overfit_options("potential_overfit", 200, "tiny-potential", 4);
  const GoalNetTrainResult r = train_potential_net(o);
  EXPECT_GT(r.train_samples, 10u);
  const auto log = read_log(o.out / "train_log.jsonl");
  ASSERT_GE(log.size(), 10u);
  const double first = log.front()["loss"].get<double>();
  // Stated value: in 200 steps the masked MSE falls below a third of the first interval's.
  EXPECT_LT(r.loss, first / 3.0) << "first " << first << ", last " << r.loss;
  const json card = read_json(o.out / kModelCardName);
  EXPECT_EQ(card["kind"], "potential-net");
  EXPECT_EQ(card["sha256"], sha256_file(o.out / "model.pt"));
  // Save -> load predicts identically.
  PotentialNet a = PotentialNet::load(o.out);
  a.save(fixture().dir / "models" / "potential_copy");
  const PotentialNet b = PotentialNet::load(fixture().dir / "models" / "potential_copy");
  EXPECT_EQ(a.flat_parameters(), b.flat_parameters());
  const auto samples = read_potential_samples(o.out / "rounds" / "0" / "samples.bin");
  MapInput in;
  in.channels = 33;
  in.size = 16;
  in.values.resize(33 * 16 * 16);
  samples.front().map.to_dense(in.values.data());
  std::vector<float> pa, pb;
  a.predict(in, pa);
  b.predict(in, pb);
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(pa.size(), 8u * 8 * 8);
  for (float v : pa) {
    EXPECT_GT(v, 0.f);
    EXPECT_LT(v, 1.f);
  }
  // A goal-net card is not a potential-net card; a goal-net cannot read it either.
  EXPECT_THROW(GoalNet::load(o.out), InputError);
  // One thread and the same seed: identical weights (the data rolled again give the same samples).
  GoalNetTrainOptions again = o;
  again.out = fixture().dir / "models" / "potential_again";
  train_potential_net(again);
  EXPECT_EQ(PotentialNet::load(again.out).flat_parameters(), a.flat_parameters());
  GoalNetTrainOptions two_rounds = o;
  two_rounds.rounds = 2;
  two_rounds.out = fixture().dir / "models" / "potential_rounds";
  EXPECT_THROW(train_potential_net(two_rounds), UsageError);
}

TEST(PotentialGoalSelector, AConstantPotentialExploresExactlyAsTheNearestFrontier) {
  const fs::path model = fixture().dir / "models" / "potential_constant";
  PotentialNet::constant(PotentialNetConfig::preset("tiny-potential"), 0.3).save(model);
  json potential = json::parse(R"({"agent": "beyond-potential-planner",
      "params": {"map": {"size": 64, "resolution": 0.1},
                 "goal_selector": {"type": "potential", "every": 1, "keep_plan": false,
                                   "min_frontier_size": 3, "approach_distance": 0.6,
                                   "goal_clearance": 0.0, "stop_distance": 0.7}}})");
  potential["params"]["goal_selector"]["model"] = model.string();
  const json frontier = json::parse(R"({"agent": "frontier",
      "params": {"map": {"size": 64, "resolution": 0.1, "channels": "fixed"},
                 "goal_selector": {"keep_plan": false}}})");
  const EvalSummary a = run_eval(eval_options(potential, "pot_const", 1));
  const EvalSummary b = run_eval(eval_options(frontier, "frontier_ref", 1));
  EXPECT_GT(a.ran, 0);
  EXPECT_EQ(result_lines(fixture().dir / "runs" / "pot_const"),
            result_lines(fixture().dir / "runs" / "frontier_ref"));
  // The same pipeline with 2 evaluation threads gives the same lines.
  run_eval(eval_options(potential, "pot_const2", 2));
  EXPECT_EQ(result_lines(fixture().dir / "runs" / "pot_const"),
            result_lines(fixture().dir / "runs" / "pot_const2"));
}

TEST(PotentialGoalSelector, MissingModelIsAOneLineErrorBeforeAnythingIsWritten) {
  const LearnFixture& f = fixture();
  const fs::path work = cli_work("beyond_potential_cli");
  const fs::path preset = work / "p.json";
  write_file_atomic(preset, R"({"agent": "beyond-potential",
      "params": {"goal_selector": {"type": "potential", "model": "no-such-potential"}}})");
  const CliResult r = run_beyond("eval --episodes " + (f.dir / "episodes" / "set0").string() +
                                     " --scenes-dir " + f.dir.string() + " --pipeline " +
                                     preset.string() + " --out " + (work / "run").string(),
                                 work);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-potential"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(work / "run"));
}
