// Aggregation on hand-made results: means, std, CIs, Successful vs All, invalid episodes,
// decay factors; and the run loading rules (shards, duplicates, conflicts, mixed runs, bad lines).
#include "report_fixture.hpp"

#include <beyond/core/error.hpp>
#include <beyond/report/aggregate.hpp>
#include <beyond/report/results.hpp>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <functional>

using namespace beyond;
using namespace beyond::test;

namespace {

Aggregate golden_aggregate() {
  const fs::path root = scratch("agg");
  write_golden_runs(root);
  return aggregate(load_runs(expand_run_dirs({root})).records);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReportAggregate, MeansStdAndCountsOverAll) {
  const Aggregate a = golden_aggregate();
  EXPECT_EQ(a.pipelines, (std::vector<std::string>{"oracle", "random"}));
  EXPECT_EQ(a.scenes, (std::vector<std::string>{"sa", "sb"}));
  EXPECT_EQ(a.sets, (std::vector<std::string>{"set0", "set1"}));
  EXPECT_EQ(a.categories, (std::vector<std::string>{"bed", "chair"}));
  const Group* g = a.find("oracle", kAll, "set0", kAll);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->episodes, 4);
  EXPECT_EQ(g->valid, 3);
  EXPECT_EQ(g->invalid, 1);
  EXPECT_EQ(g->invalid_reasons.at("d_init_zero"), 1);
  EXPECT_EQ(g->successes, 2);
  const Stat& s = g->all.at("success");
  EXPECT_EQ(s.n, 3);
  EXPECT_NEAR(*s.mean, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(*s.std, std::sqrt(1.0 / 3.0), 1e-12);  // sample std of {1, 1, 0}
  EXPECT_EQ(s.ci_method, "wilson");
  const auto [lo, hi] = wilson_interval(2, 3, 1.959963984540054);
  EXPECT_DOUBLE_EQ(*s.ci_lo, lo);
  EXPECT_DOUBLE_EQ(*s.ci_hi, hi);
  EXPECT_NEAR(*g->all.at("spl").mean, (0.8 + 0.6 + 0.0) / 3, 1e-12);
  EXPECT_NEAR(*g->all.at("steps").mean, (10 + 12 + 500) / 3.0, 1e-9);
  EXPECT_NEAR(*g->all.at("distance_to_goal").mean, (0.05 + 0.08 + 1.0) / 3, 1e-12);
  EXPECT_NEAR(*g->d_init_min, 1.2, 1e-12);
  EXPECT_NEAR(*g->d_init_max, 2.0, 1e-12);
  // The invalid episode (d_init 0, steps 0) is in no mean.
  EXPECT_EQ(g->all.at("d_init").n, 3);
  EXPECT_NEAR(*g->all.at("d_init").mean, (1.5 + 1.2 + 2.0) / 3, 1e-12);
}

TEST(ReportAggregate, SuccessfulSubsetAndFto) {
  const Aggregate a = golden_aggregate();
  const Group* g = a.find("oracle", kAll, "set0", kAll);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->successful.episodes, 2);
  EXPECT_NEAR(*g->successful.at("spl").mean, 0.7, 1e-12);
  EXPECT_NEAR(*g->successful.at("spl").std, std::sqrt(0.02), 1e-12);  // {0.8, 0.6}
  EXPECT_NEAR(*g->successful.at("steps").mean, 11.0, 1e-12);
  EXPECT_DOUBLE_EQ(*g->successful.at("success").mean, 1.0);
  // FTO: mean over the seen episodes (2 and 0), fraction seen 2 of 3.
  EXPECT_EQ(g->all.at("fto").n, 2);
  EXPECT_NEAR(*g->all.at("fto").mean, 1.0, 1e-12);
  EXPECT_NEAR(*g->all.at("fto_seen").mean, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(g->all.at("fto_seen").ci_method, "wilson");
  // A group without successes has no Successful statistics (absent, never NaN).
  const Group* r = a.find("random", kAll, "set1", kAll);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->successful.episodes, 0);
  EXPECT_FALSE(r->successful.at("spl").mean.has_value());
  EXPECT_TRUE(r->successful.at("spl").ci_method.empty());
  const ordered_json j = to_json(r->successful.at("spl"));
  EXPECT_TRUE(j["mean"].is_null());
  EXPECT_TRUE(j["ci95"].is_null());
}

TEST(ReportAggregate, EveryMarginExists) {
  const Aggregate a = golden_aggregate();
  // pipeline x scene x set x class and all margins: (2+1) x (2+1) x (2+1) x (2+1) minus empty.
  EXPECT_NE(a.find(kAll, kAll, kAll, kAll), nullptr);
  EXPECT_EQ(a.find(kAll, kAll, kAll, kAll)->episodes, 12);
  EXPECT_EQ(a.find(kAll, kAll, kAll, kAll)->invalid, 2);
  EXPECT_EQ(a.find("oracle", "sa", "set0", "chair")->episodes, 1);
  EXPECT_EQ(a.find("oracle", "sb", kAll, "bed")->episodes, 2);
  EXPECT_EQ(a.find("oracle", "sb", kAll, "bed")->valid, 1);
  EXPECT_EQ(a.find("oracle", "sa", "set1", "bed"), nullptr);  // no such episode
  EXPECT_EQ(a.find(kAll, "sa", kAll, kAll)->successes, 4);
}

TEST(ReportAggregate, BootstrapIsSeededAndBracketsTheMean) {
  const std::vector<double> v = {0.1, 0.4, 0.35, 0.8, 0.9, 0.05, 0.6, 0.7};
  AggregateOptions o;
  const Stat a = compute_stat(v, false, o, 42);
  const Stat b = compute_stat(v, false, o, 42);
  EXPECT_EQ(a.ci_method, "bootstrap");
  EXPECT_DOUBLE_EQ(*a.ci_lo, *b.ci_lo);
  EXPECT_DOUBLE_EQ(*a.ci_hi, *b.ci_hi);
  EXPECT_LT(*a.ci_lo, *a.mean);
  EXPECT_GT(*a.ci_hi, *a.mean);
  EXPECT_GE(*a.ci_lo, 0.05);
  EXPECT_LE(*a.ci_hi, 0.9);
  // About mean ± 1.96 s / sqrt(n) for this sample (s = 0.31, n = 8: ± 0.21).
  EXPECT_NEAR(*a.ci_hi - *a.ci_lo, 2 * 1.96 * *a.std / std::sqrt(8.0), 0.12);
  // Constant values and a single value: a zero-width interval at the value.
  const Stat c = compute_stat({2.5, 2.5, 2.5}, false, o, 1);
  EXPECT_DOUBLE_EQ(*c.ci_lo, 2.5);
  EXPECT_DOUBLE_EQ(*c.ci_hi, 2.5);
  const Stat one = compute_stat({7}, false, o, 1);
  EXPECT_DOUBLE_EQ(*one.std, 0.0);
  EXPECT_DOUBLE_EQ(*one.ci_lo, 7.0);
  const Stat none = compute_stat({}, false, o, 1);
  EXPECT_EQ(none.n, 0);
  EXPECT_FALSE(none.mean || none.std || none.ci_lo || none.ci_hi);
  // Normal approximation when asked (bootstrap 0).
  o.bootstrap = 0;
  const Stat n = compute_stat(v, false, o, 1);
  EXPECT_EQ(n.ci_method, "normal");
  EXPECT_NEAR(*n.ci_hi - *n.mean, 1.959963984540054 * *n.std / std::sqrt(8.0), 1e-12);
}

TEST(ReportAggregate, WilsonKnownValues) {
  const double z = z_of_confidence(0.95);
  auto [lo0, hi0] = wilson_interval(0, 10, z);
  EXPECT_DOUBLE_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, 0.2775, 5e-5);
  auto [lo5, hi5] = wilson_interval(5, 10, z);
  EXPECT_NEAR(lo5, 0.2366, 5e-5);
  EXPECT_NEAR(hi5, 0.7634, 5e-5);
  auto [lo10, hi10] = wilson_interval(10, 10, z);
  EXPECT_NEAR(lo10, 0.7225, 5e-5);
  EXPECT_DOUBLE_EQ(hi10, 1.0);
}

TEST(ReportAggregate, DecayFactors) {
  const Aggregate a = golden_aggregate();
  const DecayRow* oracle = nullptr;
  const DecayRow* random = nullptr;
  for (const auto& d : a.decay) {
    if (d.scene != kAll || d.category != kAll) continue;
    if (d.pipeline == "oracle") oracle = &d;
    if (d.pipeline == "random") random = &d;
  }
  ASSERT_NE(oracle, nullptr);
  ASSERT_NE(random, nullptr);
  EXPECT_EQ(oracle->from, "set0");
  EXPECT_EQ(oracle->to, "set1");
  EXPECT_NEAR(*oracle->success_factor, (2.0 / 3.0) / 0.5, 1e-12);
  EXPECT_NEAR(*oracle->spl_factor, (1.4 / 3.0) / 0.25, 1e-12);
  EXPECT_EQ(oracle->success_text, "1.33");
  // random: 1/3 success in set0, none in set1 -> inf, null in JSON.
  EXPECT_FALSE(random->success_factor.has_value());
  EXPECT_EQ(random->success_text, "inf");
  // random, scene sb: no success in either set -> n/a.
  for (const auto& d : a.decay)
    if (d.pipeline == "random" && d.scene == "sb" && d.category == kAll) {
      EXPECT_FALSE(d.success_factor.has_value());
      EXPECT_EQ(d.success_text, "n/a");
    }
  const ordered_json j = to_json(a);
  for (const auto& d : j["decay"])
    if (d["pipeline"] == "random" && d["scene"] == kAll && d["class"] == kAll) {
      EXPECT_TRUE(d["success_factor"].is_null());
    }
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
}

TEST(ReportAggregate, NaturalSetOrder) {
  EXPECT_TRUE(natural_less("set2", "set10"));
  EXPECT_FALSE(natural_less("set10", "set2"));
  EXPECT_TRUE(natural_less("set0", "set1"));
  EXPECT_TRUE(natural_less("a", "b"));
  EXPECT_FALSE(natural_less("set1", "set1"));
}

TEST(ReportRuns, ShardsMergeIntoOneRun) {
  const fs::path root = scratch("shards");
  std::vector<Line> all = oracle_set0();
  write_run(root / "whole", "oracle", "h0", all);
  write_run(root / "shards" / "s0", "oracle", "h0", {all[0], all[2]}, "0/2");
  write_run(root / "shards" / "s1", "oracle", "h0", {all[1], all[3]}, "1/2");
  const Aggregate whole = aggregate(load_runs(expand_run_dirs({root / "whole"})).records);
  const LoadedRuns merged_runs = load_runs(expand_run_dirs({root / "shards"}));
  EXPECT_EQ(merged_runs.runs.size(), 2u);
  const Aggregate merged = aggregate(merged_runs.records);
  EXPECT_EQ(to_json(whole).dump(), to_json(merged).dump());
}

TEST(ReportRuns, DuplicateAndConflictingEpisodesAreErrors) {
  const fs::path root = scratch("dup");
  std::vector<Line> all = oracle_set0();
  write_run(root / "a", "oracle", "h0", {all[0], all[1]}, "0/2");
  write_run(root / "b", "oracle", "h0", {all[1], all[2]}, "1/2");
  const std::string dup = error_of([&] { load_runs({root / "a", root / "b"}); });
  EXPECT_NE(dup.find("duplicate episode"), std::string::npos) << dup;
  EXPECT_NE(dup.find("demo/sa.json/2"), std::string::npos) << dup;
  Line changed = all[1];
  changed.spl = 0.59;
  write_run(root / "c", "oracle", "h0", {changed}, "1/2");
  const std::string conflict = error_of([&] { load_runs({root / "a", root / "c"}); });
  EXPECT_NE(conflict.find("conflicting results"), std::string::npos) << conflict;
  EXPECT_NE(conflict.find("results.jsonl:"), std::string::npos) << conflict;
}

TEST(ReportRuns, MixedEpisodeFilesAndConfigurationsAreErrors) {
  const fs::path root = scratch("mixed");
  write_run(root / "a", "oracle", "h0", {oracle_set0()[0]});
  write_run(root / "b", "oracle", "OTHER", {oracle_set0()[1]});
  const std::string mixed = error_of([&] { load_runs({root / "a", root / "b"}); });
  EXPECT_NE(mixed.find("mixed runs"), std::string::npos) << mixed;
  // Different sets from different files are fine.
  write_run(root / "c", "oracle", "h1", oracle_set1());
  EXPECT_NO_THROW(load_runs({root / "a", root / "c"}));
  // One name, two configurations.
  write_run(root / "d", "oracle", "h1", oracle_set1());
  json m = read_json(root / "d" / "manifest.json");
  m["fingerprint"]["pipeline"]["params"] = {{"lookahead", 3}};
  write_json(root / "d" / "manifest.json", m);
  const std::string config = error_of([&] { load_runs({root / "a", root / "d"}); });
  EXPECT_NE(config.find("another configuration"), std::string::npos) << config;
}

TEST(ReportRuns, BadInput) {
  const fs::path root = scratch("bad");
  EXPECT_NE(error_of([&] { expand_run_dirs({}); }).find("no run"), std::string::npos);
  EXPECT_NE(error_of([&] { expand_run_dirs({root / "missing"}); }).find("no such run folder"),
            std::string::npos);
  fs::create_directories(root / "empty");
  EXPECT_NE(error_of([&] { expand_run_dirs({root / "empty"}); }).find("no run here"),
            std::string::npos);
  // A run without manifest.
  write_run(root / "nomanifest", "oracle", "h0", oracle_set0());
  fs::remove(root / "nomanifest" / "manifest.json");
  const std::string nm = error_of([&] { load_runs(expand_run_dirs({root / "nomanifest"})); });
  EXPECT_NE(nm.find("manifest.json: missing"), std::string::npos) << nm;
  // A corrupt line: file and line number; --skip-bad-lines goes on.
  const std::vector<Line> lines = oracle_set0();
  write_run(root / "corrupt", "oracle", "h0", {lines[0], lines[1]}, "0/1",
            "{\"scene_id\": \"demo/sa.json\", \"episode_id\": \"9\", \"valid\": tr\n" +
                line_json(lines[2]).dump() + "\n{\"scene_id\": \"x\", \"episode_id\": \"8\"}\n");
  const std::string corrupt = error_of([&] { load_runs({root / "corrupt"}); });
  EXPECT_NE(corrupt.find((root / "corrupt" / "results.jsonl").string() + ":3"), std::string::npos)
      << corrupt;
  RunLoadOptions skip;
  skip.skip_bad_lines = true;
  const LoadedRuns r = load_runs({root / "corrupt"}, skip);
  EXPECT_EQ(r.records.size(), 3u);
  EXPECT_EQ(r.skipped_lines, 2);
  EXPECT_EQ(r.runs[0].skipped_lines, 2);
}

TEST(ReportRuns, ALastLineWithoutNewlineIsReadNotDropped) {
  // The report reads results with the reader eval --resume uses (read_result_lines), but keeps
  // a last line without '\n': a complete one counts, a cut one is reported.
  const fs::path root = scratch("open_end");
  const std::vector<Line> lines = oracle_set0();
  write_run(root / "complete", "oracle", "h0", {lines[0], lines[1]}, "0/1",
            line_json(lines[2]).dump());
  EXPECT_EQ(load_runs({root / "complete"}).records.size(), 3u);
  write_run(root / "cut", "oracle", "h0", {lines[0], lines[1]}, "0/1",
            line_json(lines[2]).dump().substr(0, 50));
  const std::string cut = error_of([&] { load_runs({root / "cut"}); });
  EXPECT_NE(cut.find((root / "cut" / "results.jsonl").string() + ":3"), std::string::npos) << cut;
  RunLoadOptions skip;
  skip.skip_bad_lines = true;
  const LoadedRuns r = load_runs({root / "cut"}, skip);
  EXPECT_EQ(r.records.size(), 2u);
  EXPECT_EQ(r.skipped_lines, 1);
  // eval --resume's reading of the same file drops the cut line instead.
  EXPECT_EQ(read_result_records(root / "cut" / "results.jsonl").size(), 2u);
}

TEST(ReportRuns, RecordsAreTheLinesResultRecords) {
  const fs::path root = scratch("typed");
  const std::vector<Line> lines = oracle_set0();
  write_run(root / "r", "oracle", "h0", lines);
  const LoadedRuns runs = load_runs({root / "r"});
  ASSERT_EQ(runs.records.size(), lines.size());
  for (const EpisodeRecord& r : runs.records) {
    const auto it = std::find_if(lines.begin(), lines.end(), [&](const Line& l) {
      return l.id == r.episode_id && "demo/" + l.scene + ".json" == r.scene_id;
    });
    ASSERT_NE(it, lines.end());
    ResultRecord want;
    ASSERT_EQ(ResultRecord::from_json(line_json(*it), want), "");
    EXPECT_EQ(static_cast<const ResultRecord&>(r), want);
    EXPECT_EQ(r.scene, it->scene);
    EXPECT_EQ(r.set, "set0");
    EXPECT_GE(r.line, 1);
  }
  const auto invalid = std::find_if(runs.records.begin(), runs.records.end(),
                                    [](const EpisodeRecord& r) { return !r.measures.valid; });
  ASSERT_NE(invalid, runs.records.end());
  EXPECT_EQ(invalid->measures.invalid_reason, InvalidReason::DInitZero);
}

TEST(ReportRuns, PointNavLinesAndTrajectories) {
  const fs::path root = scratch("pointnav");
  ordered_json j = line_json({"sa", "1", "", "", true, 1, 0.9, 0.9, 0.1, 2.0, 12, -1, 2.2, 0, ""});
  j["task"] = "pointnav";
  j.erase("category");
  j["trajectory"] = {
      {"positions", {{0, 0, 0}, {0, 0, -0.25}}}, {"yaws", {0, 0}}, {"actions", {1, 0}}};
  write_run(root / "pn", "oracle", "h0", {}, "0/1", j.dump() + "\n");
  const LoadedRuns r = load_runs({root / "pn"});
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_EQ(r.records[0].task, EpisodeDataset::Task::PointNav);
  EXPECT_EQ(r.records[0].pipeline, "oracle (PointNav)");  // never mixed with ObjectNav rows
  EXPECT_EQ(r.records[0].category, "-");
  EXPECT_EQ(r.records[0].set, "h0");  // no bin: the dataset folder's name
  EXPECT_EQ(r.records[0].scene, "sa");
  ASSERT_TRUE(r.records[0].trajectory);
  EXPECT_EQ(r.records[0].trajectory->positions.size(), 2u);
  EXPECT_EQ(r.records[0].trajectory->actions, (std::vector<int>{1, 0}));
  const Aggregate a = aggregate(r.records);
  EXPECT_NEAR(*a.find("oracle (PointNav)", "sa", "h0", "-")->all.at("spl").mean, 0.9, 1e-12);
}

TEST(ReportAggregate, DecayOnlyWithinABinGroup) {
  // set0 and set1 partition one range ("distance"); set3 spans both in its own group: the decay
  // goes set0 -> set1 and never set1 -> set3.
  std::vector<EpisodeRecord> records;
  auto add = [&](const std::string& set, const std::string& group, double success) {
    EpisodeRecord r;
    r.pipeline = "p";
    r.scene = "s";
    r.scene_id = "s.glb";
    r.episode_id = set + std::to_string(records.size());
    r.category = "chair";
    r.set = set;
    r.bin_group = group;
    r.measures.valid = true;
    r.measures.invalid_reason = InvalidReason::None;
    r.measures.success = success;
    r.measures.spl = success;
    r.measures.d_init = 1.0;
    r.measures.path_length = 1.0;
    records.push_back(r);
  };
  add("set0", "distance", 1.0);
  add("set1", "distance", 0.0);
  add("set1", "distance", 1.0);
  add("set3", "full-range", 1.0);
  const Aggregate a = aggregate(records);
  bool saw = false;
  for (const auto& d : a.decay) {
    EXPECT_NE(d.to, "set3");
    EXPECT_NE(d.from, "set3");
    if (d.pipeline == "p" && d.scene == kAll && d.category == kAll) {
      saw = true;
      EXPECT_EQ(d.from, "set0");
      EXPECT_EQ(d.to, "set1");
      EXPECT_NEAR(*d.success_factor, 2.0, 1e-12);
    }
  }
  EXPECT_TRUE(saw);
}

TEST(ReportAggregate, SameResultOnOneThread) {
  const fs::path root = scratch("threads");
  write_golden_runs(root);
  const LoadedRuns runs = load_runs(expand_run_dirs({root}));
  const std::string many = to_json(aggregate(runs.records)).dump();
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(to_json(aggregate(runs.records)).dump(), many);
}
