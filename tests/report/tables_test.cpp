// Table formats against golden files in tests/fixtures/report/ (checked by hand against the
// hand-made runs of report_fixture.hpp). BEYOND_UPDATE_GOLDEN=1 rewrites them.
#include "report_fixture.hpp"

#include <beyond/report/aggregate.hpp>
#include <beyond/report/tables.hpp>

#include <gtest/gtest.h>

#include <cstdlib>

using namespace beyond;
using namespace beyond::test;

namespace {

const fs::path kGolden = fs::path(BEYOND_FIXTURES) / "report";

const Aggregate& tables_golden_aggregate() {
  static const Aggregate a = [] {
    const fs::path root = scratch("tables");
    write_golden_runs(root);
    return aggregate(load_runs(expand_run_dirs({root})).records);
  }();
  return a;
}

void expect_golden(const std::string& name, const std::string& text) {
  const fs::path file = kGolden / name;
  if (std::getenv("BEYOND_UPDATE_GOLDEN") != nullptr) {
    write_file_atomic(file, text);
    return;
  }
  ASSERT_TRUE(fs::exists(file)) << file << " missing (BEYOND_UPDATE_GOLDEN=1 writes it)";
  EXPECT_EQ(read_file(file), text) << "differs from " << file;
}

}  // namespace

TEST(ReportTables, SceneSummaryAllFormats) {
  const TableDoc d = scene_summary_tables(tables_golden_aggregate());
  expect_golden("scene_summary.md", to_markdown(d));
  expect_golden("scene_summary.csv", to_csv(d));
  expect_golden("scene_summary.json", to_json(d).dump(2) + "\n");
  expect_golden("scene_summary.tex", to_latex(d));
}

TEST(ReportTables, PipelineComparisonBestInBold) {
  const TableDoc d = pipeline_comparison_tables(tables_golden_aggregate());
  expect_golden("pipeline_comparison.md", to_markdown(d));
  expect_golden("pipeline_comparison.tex", to_latex(d));
  expect_golden("pipeline_comparison.csv", to_csv(d));
  const ordered_json j = to_json(d);
  // all scenes, set0: oracle has the best success, SPL, SoftSPL and DTG.
  bool seen = false;
  for (const auto& row : j["rows"])
    if (row["scene"] == "all" && row["set"] == "set0" && row["pipeline"] == "oracle") {
      seen = true;
      EXPECT_EQ(row["best"].dump(), R"(["success","spl","softspl","distance_to_goal"])");
    }
  EXPECT_TRUE(seen);
}

TEST(ReportTables, ClassAndDecayTables) {
  const Aggregate& a = tables_golden_aggregate();
  expect_golden("class_summary.csv", to_csv(class_tables(a)));
  expect_golden("class_summary.md", to_markdown(class_tables(a)));
  const TableDoc decay = decay_tables(a);
  expect_golden("decay.md", to_markdown(decay));
  expect_golden("decay.json", to_json(decay).dump(2) + "\n");
  // JSON never holds NaN; inf factors are null.
  EXPECT_EQ(to_json(decay).dump().find("NaN"), std::string::npos);
}

TEST(ReportTables, MetricsTableShowsSuccessfulBesideAll) {
  const TableDoc d = metric_tables(tables_golden_aggregate());
  ASSERT_FALSE(d.tables.empty());
  const Table& t = d.tables.front();  // oracle, set0
  EXPECT_EQ(t.context.front().second, "oracle");
  EXPECT_EQ(t.context.back().second, "set0");
  const auto& success = t.rows.front();
  EXPECT_EQ(success[0].text, "success");
  EXPECT_EQ(success[1].text, "3");
  EXPECT_EQ(success[2].text, "0.667");
  EXPECT_EQ(success[4].text, "[0.208, 0.939]");  // Wilson, 2 of 3
  EXPECT_EQ(success[5].text, "wilson");
  EXPECT_EQ(success[6].text, "2");
  EXPECT_EQ(success[7].text, "1.000");
  const auto& spl = t.rows[1];
  EXPECT_EQ(spl[5].text, "bootstrap");
  EXPECT_EQ(spl[7].text, "0.700");
  const std::string md = to_markdown(d);
  EXPECT_EQ(md.find("nan"), std::string::npos);
  EXPECT_EQ(md.find("NaN"), std::string::npos);
}

TEST(ReportTables, SceneStatsTable) {
  const json stats = json::parse(R"({"scenes": [
    {"scene": "sa", "rooms": 5, "floors": 1, "floor_area_m2": 80.26, "ssa": 0.8123,
     "goal_counts": {"bed": 1, "chair": 4}, "goal_objects": 5, "objects": 30,
     "navigation_complexity": {"max_ratio": 2.345}},
    {"scene": "sb", "rooms": 9, "floors": 2, "floor_area_m2": 150.0, "ssa": 1.5,
     "goal_counts": {"bed": 2, "chair": 6}, "goal_objects": 8, "objects": 51},
    {"scene": "other", "rooms": 1}]})");
  const TableDoc d = scene_stats_table(stats, {"sa", "sb"});
  expect_golden("scene_stats.md", to_markdown(d));
  expect_golden("scene_stats.tex", to_latex(d));
}

TEST(ReportTables, LatexEscapes) {
  EXPECT_EQ(latex_escape("a_b & 50% #1 {x}"), "a\\_b \\& 50\\% \\#1 \\{x\\}");
  EXPECT_EQ(latex_escape("area m\xC2\xB2"), "area m$^2$");
  EXPECT_EQ(html_escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
}
