// Threshold verdicts (library) and `beyond report` end to end through the CLI binary: exit codes,
// outputs per --format, bad input, plots.
#include "report_fixture.hpp"

#include <beyond/core/error.hpp>
#include <beyond/report/aggregate.hpp>
#include <beyond/report/plots.hpp>
#include <beyond/report/thresholds.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>

using namespace beyond;
using namespace beyond::test;

namespace {

const Aggregate& thresholds_golden_aggregate() {
  static const Aggregate a = [] {
    const fs::path root = scratch("thr");
    write_golden_runs(root);
    return aggregate(load_runs(expand_run_dirs({root})).records);
  }();
  return a;
}

ThresholdReport check(const std::string& text, std::vector<Threshold>& keep) {
  keep = thresholds_from_json(json::parse(text), "t.json");
  return check_thresholds(thresholds_golden_aggregate(), keep);
}

struct CliResult {
  int rc;
  std::string out, err;
};

CliResult cli(const std::string& args) {
  const fs::path dir = scratch("cli_io");
  const std::string cmd = std::string(BEYOND_BIN) + " " + args + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir / "out"),
          read_file(dir / "err")};
}

}  // namespace

TEST(ReportThresholds, PassAndFailVerdicts) {
  std::vector<Threshold> t;
  const ThresholdReport pass = check(R"([
    {"pipeline": "oracle", "set": "set0", "class": "all", "metric": "success", "min": 0.6},
    {"pipeline": "*", "set": "*", "class": "all", "metric": "dtg", "max": 3.5}])",
                                     t);
  EXPECT_TRUE(pass.ok());
  ASSERT_EQ(pass.results.size(), 1u + 4u);  // "*" expands to 2 pipelines x 2 sets
  EXPECT_NEAR(*pass.results[0].value, 2.0 / 3.0, 1e-12);

  const ThresholdReport fail = check(R"([
    {"pipeline": "*", "set": "set0", "class": "all", "metric": "success", "min": 0.5},
    {"pipeline": "random", "set": "all", "class": "all", "metric": "steps", "max": 100}])",
                                     t);
  EXPECT_FALSE(fail.ok());
  EXPECT_EQ(fail.failed, 2);  // random set0 success 1/3; random steps
  ASSERT_EQ(fail.results.size(), 3u);
  EXPECT_TRUE(fail.results[0].pass);  // oracle
  EXPECT_FALSE(fail.results[1].pass);
  EXPECT_EQ(fail.results[1].note, "below min");
  EXPECT_EQ(fail.results[2].note, "above max");
  const std::string md = to_markdown(fail.table());
  EXPECT_NE(md.find("FAIL (below min)"), std::string::npos);
  EXPECT_NE(md.find("pass"), std::string::npos);
}

TEST(ReportThresholds, BoundsAreInclusiveAndSubsetsWork) {
  std::vector<Threshold> t;
  const ThresholdReport r = check(R"([
    {"pipeline": "oracle", "set": "set1", "class": "all", "metric": "success", "min": 0.5, "max": 0.5},
    {"pipeline": "oracle", "set": "set0", "class": "all", "metric": "spl", "subset": "successful", "min": 0.69},
    {"pipeline": "oracle", "set": "set0", "class": "all", "metric": "invalid", "max": 1},
    {"pipeline": "oracle", "scene": "sa", "set": "set0", "class": "chair", "metric": "fto", "max": 2}])",
                                  t);
  EXPECT_TRUE(r.ok()) << to_markdown(r.table());
}

TEST(ReportThresholds, NoDataAndBadEntriesAreErrors) {
  std::vector<Threshold> t;
  EXPECT_THROW(
      check(R"([{"pipeline": "ppo", "set": "*", "class": "*", "metric": "success", "min": 0.1}])",
            t),
      InputError);
  EXPECT_THROW(
      check(R"([{"pipeline": "oracle", "set": "set9", "metric": "success", "min": 0.1}])", t),
      InputError);
  EXPECT_THROW(check(R"([{"pipeline": "oracle", "metric": "accuracy", "min": 0.1}])", t),
               InputError);
  EXPECT_THROW(check(R"([{"pipeline": "oracle", "metric": "success"}])", t), InputError);
  EXPECT_THROW(check(R"([{"pipeline": "oracle", "metric": "success", "min": 0.9, "max": 0.1}])", t),
               InputError);
  EXPECT_THROW(
      check(R"([{"pipeline": "oracle", "metric": "success", "min": 0.1, "tolerance": 1}])", t),
      InputError);
  EXPECT_THROW(check(R"({"pipeline": "oracle"})", t), InputError);
  // A matched group without a value fails (never passes silently): random never succeeds in set1.
  const ThresholdReport r = check(
      R"([{"pipeline": "random", "set": "set1", "class": "all", "metric": "spl", "subset": "successful", "min": 0}])",
      t);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_FALSE(r.results[0].pass);
  EXPECT_EQ(r.results[0].note, "no valid episodes");
}

TEST(ReportCli, ThresholdExitCodes) {
  const fs::path root = scratch("cli_thr");
  write_golden_runs(root / "runs");
  write_file_atomic(
      root / "pass.json",
      R"([{"pipeline": "oracle", "set": "*", "class": "all", "metric": "success", "min": 0.5}])");
  write_file_atomic(
      root / "fail.json",
      R"([{"pipeline": "*", "set": "*", "class": "all", "metric": "success", "min": 0.5}])");
  write_file_atomic(
      root / "nodata.json",
      R"([{"pipeline": "ppo", "set": "*", "class": "all", "metric": "success", "min": 0.5}])");
  const std::string base =
      "report --no-plots --runs " + (root / "runs").string() + " --format md --out ";
  const CliResult pass =
      cli(base + (root / "r1").string() + " --thresholds " + (root / "pass.json").string());
  EXPECT_EQ(pass.rc, 0) << pass.err;
  EXPECT_NE(pass.out.find("thresholds: PASS"), std::string::npos) << pass.out;
  const CliResult fail =
      cli(base + (root / "r2").string() + " --thresholds " + (root / "fail.json").string());
  EXPECT_EQ(fail.rc, 1) << fail.err;
  EXPECT_NE(fail.out.find("FAIL (below min)"), std::string::npos) << fail.out;
  EXPECT_TRUE(fs::exists(root / "r2" / "tables" / "thresholds.md"));  // the report is still written
  const CliResult nodata =
      cli(base + (root / "r3").string() + " --thresholds " + (root / "nodata.json").string());
  EXPECT_EQ(nodata.rc, 2);
  EXPECT_NE(nodata.err.find("matches no data"), std::string::npos) << nodata.err;
  EXPECT_FALSE(fs::exists(root / "r3"));  // nothing written
}

TEST(ReportCli, BadInputExitCodes) {
  const fs::path root = scratch("cli_bad");
  const CliResult none =
      cli("report --runs " + (root / "nothing").string() + " --out " + (root / "o").string());
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.err.find("no such run folder"), std::string::npos) << none.err;
  write_run(root / "run", "oracle", "h0", oracle_set0(), "0/1", "not json\n");
  const CliResult corrupt = cli("report --no-plots --runs " + (root / "run").string() + " --out " +
                                (root / "o").string());
  EXPECT_EQ(corrupt.rc, 2);
  EXPECT_NE(corrupt.err.find((root / "run" / "results.jsonl").string() + ":5"), std::string::npos)
      << corrupt.err;
  EXPECT_FALSE(fs::exists(root / "o"));
  const CliResult skipped =
      cli("report --no-plots --skip-bad-lines --runs " + (root / "run").string() +
          " --format csv --out " + (root / "o").string());
  EXPECT_EQ(skipped.rc, 0) << skipped.err;
  EXPECT_NE(skipped.out.find("1 bad line(s) skipped"), std::string::npos) << skipped.out;
  const CliResult format = cli("report --runs " + (root / "run").string() + " --format pdf --out " +
                               (root / "o").string());
  EXPECT_EQ(format.rc, 2);
  fs::remove(root / "run" / "manifest.json");
  const CliResult nomanifest =
      cli("report --runs " + (root / "run").string() + " --out " + (root / "o2").string());
  EXPECT_EQ(nomanifest.rc, 2);
  EXPECT_NE(nomanifest.err.find("manifest.json"), std::string::npos) << nomanifest.err;
}

TEST(ReportCli, FormatsSelectOutputs) {
  const fs::path root = scratch("cli_formats");
  write_golden_runs(root / "runs");
  const CliResult md = cli("report --no-plots --runs " + (root / "runs").string() +
                           " --format md --out " + (root / "md").string());
  ASSERT_EQ(md.rc, 0) << md.err;
  EXPECT_TRUE(fs::exists(root / "md" / "tables" / "scene_summary.md"));
  EXPECT_TRUE(fs::exists(root / "md" / "report.md"));
  EXPECT_FALSE(fs::exists(root / "md" / "tables" / "scene_summary.csv"));
  EXPECT_FALSE(fs::exists(root / "md" / "index.html"));
  EXPECT_FALSE(fs::exists(root / "md" / "aggregate.json"));
  const CliResult all = cli("report --no-plots --runs " + (root / "runs").string() + " --out " +
                            (root / "all").string());
  ASSERT_EQ(all.rc, 0) << all.err;
  for (const char* f :
       {"tables/scene_summary.md", "tables/scene_summary.csv", "tables/scene_summary.json",
        "tables/scene_summary.tex", "tables/pipeline_comparison.tex", "tables/class_summary.csv",
        "tables/decay.json", "tables/metrics.md", "aggregate.json", "groups.csv", "index.html"})
    EXPECT_TRUE(fs::exists(root / "all" / f)) << f;
  const std::string html = read_file(root / "all" / "index.html");
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("Pipeline comparison"), std::string::npos);
  EXPECT_NE(html.find("tables/scene_summary.csv"), std::string::npos);
  EXPECT_EQ(html.find("nan"), std::string::npos);
  const json agg = read_json(root / "all" / "aggregate.json");
  EXPECT_EQ(agg["groups"].size(), read_json(root / "all" / "aggregate.json")["groups"].size());
  EXPECT_EQ(read_file(root / "all" / "aggregate.json").find("NaN"), std::string::npos);
  // The terminal summary: the comparison over all scenes.
  EXPECT_NE(all.out.find("all scenes, set0"), std::string::npos) << all.out;
}

TEST(ReportCli, PlotsAreWrittenAndEmbedded) {
  ASSERT_TRUE(gnuplot_available()) << "gnuplot is not installed (make deps installs gnuplot-nox)";
  const fs::path root = scratch("cli_plots");
  write_golden_runs(root / "runs");
  const CliResult r =
      cli("report --runs " + (root / "runs").string() + " --out " + (root / "o").string());
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* stem : {"lines_success", "lines_spl", "lines_softspl", "grid_oracle",
                           "bars_oracle_set0_spl", "bars_random_all_fto"}) {
    const fs::path png = root / "o" / "plots" / (std::string(stem) + ".png");
    const fs::path svg = root / "o" / "plots" / (std::string(stem) + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_EQ(read_file(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_NE(read_file(svg).find("<svg"), std::string::npos);
  }
  const std::string html = read_file(root / "o" / "index.html");
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("plots/lines_success.svg"), std::string::npos);
}

TEST(ReportCli, MissingGnuplotWarnsAndWritesTables) {
  const fs::path root = scratch("cli_nognuplot");
  write_golden_runs(root / "runs");
  const std::string env_cmd = "BEYOND_GNUPLOT=/nonexistent/gnuplot ";
  const fs::path dir = scratch("cli_nognuplot_io");
  const int status = std::system((env_cmd + BEYOND_BIN + " report --runs " +
                                  (root / "runs").string() + " --out " + (root / "o2").string() +
                                  " --format md,html 2>" + (dir / "err").string() + " >/dev/null")
                                     .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(read_file(dir / "err").find("gnuplot not found"), std::string::npos)
      << read_file(dir / "err");
  EXPECT_TRUE(fs::exists(root / "o2" / "tables" / "scene_summary.md"));
  EXPECT_TRUE(fs::exists(root / "o2" / "index.html"));
  EXPECT_FALSE(fs::exists(root / "o2" / "plots"));
}
