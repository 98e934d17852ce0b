// Golden results: every built-in pipeline (and preset files that exercise the other module
// options) on a small fixed episode set of a generated house gives the result lines committed in
// tests/fixtures/golden/ (recorded before the pipelines were redesigned into role modules), byte
// for byte. Trajectories are compared through their hash. To record new golden files after an
// intended change of results: BEYOND_UPDATE_GOLDEN=1 build/tests/test_cli --gtest_filter=Golden*
// (and say in the commit why the results changed).
#include <beyond/core/io.hpp>
#include <beyond/core/rng.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

using namespace beyond;

namespace {

const fs::path kGolden = fs::path(BEYOND_FIXTURES) / "golden";

int sh(const std::string& args) {
  const std::string cmd = std::string(BEYOND_BIN) + " -q " + args;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const fs::path& work() {
  static const fs::path w = [] {
    const fs::path p = fs::temp_directory_path() / ("beyond_golden_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    const std::string spec = (kGolden / "spec.json").string();
    const std::string cache = " --cache " + (p / "cache").string();
    EXPECT_EQ(
        sh("gen-scenes --out " + (p / "datasets/demo").string() + " --count 2 --train 1 --seed 1"),
        0);
    EXPECT_EQ(
        sh("gen-episodes --scenes " + (p / "datasets/demo").string() + " --split test --spec " +
           spec + " --out " + (p / "objectnav").string() + " --seed 1" + cache),
        0);
    EXPECT_EQ(sh("gen-episodes --task pointnav --per-set 4 --scenes " +
                 (p / "datasets/demo").string() + " --split test --spec " + spec + " --out " +
                 (p / "pointnav").string() + " --seed 1" + cache),
              0);
    return p;
  }();
  return w;
}

/// The sorted result lines of `pipeline` over Sets 0-2, each trajectory replaced by its hash.
std::string results_of(const std::string& pipeline, const std::string& task) {
  const fs::path& w = work();
  std::vector<std::string> lines;
  for (const char* set : {"set0", "set1", "set2"}) {
    const fs::path run = w / "runs" / (fs::path(pipeline).stem().string() + "-" + set);
    const int rc = sh("eval --episodes " + (w / task / set).string() + " --pipeline " + pipeline +
                      " --out " + run.string() + " --scenes-dir " + (w / "datasets").string() +
                      " --seed 1 --threads 2 --record trajectories --cache " +
                      (w / "cache").string() + " >/dev/null");
    EXPECT_EQ(rc, 0) << pipeline << " " << set;
    std::istringstream in(read_file(run / "results.jsonl"));
    for (std::string line; std::getline(in, line);) {
      ordered_json j = ordered_json::parse(line);
      if (j.contains("trajectory")) {
        char hex[17];
        std::snprintf(hex, sizeof hex, "%016llx",
                      static_cast<unsigned long long>(fnv1a64(j["trajectory"].dump())));
        j["trajectory"] = hex;
      }
      lines.push_back(j.dump());
    }
  }
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

void check(const std::string& pipeline, const std::string& task = "objectnav") {
  const std::string got = results_of(pipeline, task);
  const fs::path file = kGolden / (fs::path(pipeline).stem().string() + ".jsonl");
  if (std::getenv("BEYOND_UPDATE_GOLDEN") != nullptr) {
    write_file_atomic(file, got);
    GTEST_FAIL() << "recorded " << file << " (BEYOND_UPDATE_GOLDEN is set): rerun without it";
  }
  ASSERT_TRUE(fs::exists(file)) << file;
  const std::string want = read_file(file);
  ASSERT_FALSE(want.empty());
  EXPECT_EQ(got, want) << pipeline << ": results differ from " << file;
}

std::string golden_preset(const char* name) {
  return (kGolden / name).string();
}

}  // namespace

TEST(GoldenResults, Oracle) {
  check("oracle");
}
TEST(GoldenResults, Random) {
  check("random");
}
TEST(GoldenResults, ForwardOnly) {
  check("forward-only");
}
TEST(GoldenResults, BeyondOracle) {
  check("beyond-oracle");
}
TEST(GoldenResults, Frontier) {
  check("frontier");
}
TEST(GoldenResults, Exchangeable) {
  check("exchangeable", "pointnav");
}
TEST(GoldenResults, FrontierWithEveryNoiseModule) {
  check(golden_preset("frontier-noisy.json"));
}
TEST(GoldenResults, FrontierWithAStarAndTemporalConsistency) {
  check(golden_preset("frontier-astar.json"));
}
TEST(GoldenResults, BeyondOracleLargestFrontier) {
  check(golden_preset("beyond-oracle-astar.json"));
}
