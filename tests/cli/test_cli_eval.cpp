// Through the binary: the exit codes CI reads (0 ok, 1 a threshold verdict failed, 2 bad input
// or usage, 3 a runtime failure), --list-pipelines / --describe, and a user preset that
// composes the registered modules in a new way with no C++ (frontier exploration + the oracle
// follower).
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include <sstream>

#include "../common/cli.hpp"

using namespace beyond;

namespace {

using Outcome = test::CliResult;

const fs::path& work() {
  static const fs::path d = test::cli_work("beyond_cli_eval");
  return d;
}

Outcome cli(const std::string& args) {
  return test::run_beyond(args, work());
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// The generated house and its Sets 0-2 (1 episode per class and set: 8 per set).
const fs::path& episodes() {
  static const fs::path e = [] {
    EXPECT_TRUE(test::make_small_episode_set(work()));
    return work() / "episodes";
  }();
  return e;
}

std::string eval_args(const std::string& pipeline, const std::string& run,
                      const std::string& set = "set0") {
  const fs::path& w = work();
  return "-q eval --episodes " + (episodes() / set).string() + " --pipeline " + pipeline +
         " --out " + (w / "runs" / run).string() + " --scenes-dir " + (w / "datasets").string() +
         " --cache " + (w / "cache").string();
}

void write(const fs::path& p, const std::string& text) {
  write_file_atomic(p, text);
}

}  // namespace

TEST(CliEval, ListAndDescribePipelines) {
  const Outcome list = cli("eval --list-pipelines --json");
  ASSERT_EQ(list.rc, kExitOk) << list.err;
  const json j = json::parse(list.out);
  std::vector<std::string> names;
  for (const auto& p : j) names.push_back(p["name"].get<std::string>());
  // lib/agents' presets and lib/learn's learned pipelines (beyond, beyond-planner,
  // beyond-potential, beyond-potential-planner, beyond-snap).
  const std::vector<std::string> expected = {"beyond",
                                             "beyond-oracle",
                                             "beyond-planner",
                                             "beyond-potential",
                                             "beyond-potential-planner",
                                             "beyond-snap",
                                             "exchangeable",
                                             "external",
                                             "forward-only",
                                             "frontier",
                                             "oracle",
                                             "random"};
  EXPECT_EQ(names, expected);
  const Outcome d = cli("eval --describe exchangeable --json");
  ASSERT_EQ(d.rc, kExitOk) << d.err;
  const json dj = json::parse(d.out);
  EXPECT_EQ(dj["agent"], "modular");
  EXPECT_EQ(dj["needs"]["sensors"], json::array({"depth"}));
  bool recovery = false;
  for (const auto& p : dj["params"])
    if (p["key"] == "recovery") {
      recovery = true;
      EXPECT_EQ(p["default"]["type"], "thesis");
      EXPECT_EQ(p["default"]["params"][0]["key"], "max_collisions");
      EXPECT_EQ(p["default"]["params"][0]["range"], "[1, 100]");
      EXPECT_EQ(p["default"]["params"][0]["default"], 3);
    }
  EXPECT_TRUE(recovery) << d.out;
  // The text form names every role.
  const Outcome text = cli("eval --describe beyond-oracle");
  ASSERT_EQ(text.rc, kExitOk);
  for (const char* role : {"perception:", "depth:", "localisation:", "map:", "goal_selector:",
                           "navigation: oracle-follower", "recovery:", "temporal_consistency"})
    EXPECT_NE(text.out.find(role), std::string::npos) << role << "\n" << text.out;
}

TEST(CliEval, ExitCodes) {
  const fs::path& w = work();
  // 2: bad input and bad usage, one line naming the file and the field.
  const Outcome missing = cli("eval --episodes " + (w / "nope").string() +
                              " --pipeline random --out " + (w / "runs/x").string());
  EXPECT_EQ(missing.rc, kExitBadInput);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  const Outcome unknown = cli(eval_args("no-such-pipeline", "x"));
  EXPECT_EQ(unknown.rc, kExitBadInput);
  EXPECT_NE(unknown.err.find("no-such-pipeline"), std::string::npos);
  write(w / "bad.json", R"({"agent": "frontier", "params": {"navigation": {"inflation": 7}}})");
  const Outcome bad = cli(eval_args((w / "bad.json").string(), "bad"));
  EXPECT_EQ(bad.rc, kExitBadInput);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("bad.json: params.navigation.inflation: 7 is out of range (expected a "
                         "number in [0, 1])"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(w / "runs/bad"));
  EXPECT_EQ(cli("eval --describe " + (w / "bad.json").string()).rc, kExitBadInput);
  EXPECT_EQ(cli("eval --pipeline random").rc, kExitBadInput);  // no --episodes, --out
  EXPECT_EQ(cli("no-such-command").rc, kExitBadInput);
  // 0: a run, and a report whose thresholds hold.
  ASSERT_EQ(cli(eval_args("random", "random")).rc, kExitOk);
  const std::string report = "-q report --runs " + (w / "runs/random").string() + " --out " +
                             (w / "report").string() + " --no-plots --no-maps --no-scene-stats";
  write(w / "pass.json", R"([{"pipeline": "random", "set": "*", "class": "all",
                              "metric": "success", "max": 0.5}])");
  EXPECT_EQ(cli(report + " --thresholds " + (w / "pass.json").string()).rc, kExitOk);
  // 1: a threshold verdict failed.
  write(w / "fail.json", R"([{"pipeline": "random", "set": "*", "class": "all",
                              "metric": "success", "min": 0.5}])");
  EXPECT_EQ(cli(report + " --thresholds " + (w / "fail.json").string()).rc, kExitVerdictFailed);
  // 2: a threshold that matches no data is bad input, not a verdict.
  write(w / "none.json", R"([{"pipeline": "oracle", "set": "*", "class": "all",
                              "metric": "success", "min": 0.5}])");
  EXPECT_EQ(cli(report + " --thresholds " + (w / "none.json").string()).rc, kExitBadInput);
  // 3: a runtime failure (the report folder cannot be created: a file stands in the way).
  write(w / "a-file", "x");
  const Outcome blocked =
      cli("-q report --runs " + (w / "runs/random").string() + " --out " +
          (w / "a-file" / "report").string() + " --no-plots --no-maps --no-scene-stats");
  EXPECT_EQ(blocked.rc, kExitRuntime) << blocked.err;
  EXPECT_EQ(lines(blocked.err), 1) << blocked.err;
}

TEST(CliEval, UserPresetComposesFrontierExplorationWithTheOracleFollower) {
  // No C++: a preset file takes frontier's maps and goal selection (frontier exploration, the
  // STOP rule) and swaps in BEyond's privileged navmesh follower.
  const fs::path& w = work();
  write(w / "frontier-follower.json", R"({
    "description": "frontier exploration + the oracle follower",
    "agent": "modular",
    "privileged": true,
    "params": {
      "map": {"type": "semantic-occupancy", "band_below": 0.75, "band_above": 0.5},
      "goal_selector": {"type": "nearest-target", "stop_distance": 0.7},
      "navigation": {"type": "oracle-follower", "depth": 3},
      "look_around": true
    }
  })");
  const std::string preset = (w / "frontier-follower.json").string();
  const Outcome d = cli("eval --describe " + preset + " --json");
  ASSERT_EQ(d.rc, kExitOk) << d.err;
  EXPECT_TRUE(json::parse(d.out)["needs"]["privileged"].get<bool>());
  const Outcome r = cli(eval_args(preset, "frontier-follower"));
  ASSERT_EQ(r.rc, kExitOk) << r.err;
  const fs::path run = w / "runs/frontier-follower";
  const json manifest = read_json(run / "manifest.json");
  EXPECT_EQ(manifest["pipeline_name"], "frontier-follower");
  std::istringstream in(read_file(run / "results.jsonl"));
  int n = 0, valid = 0, successes = 0;
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line);
    ++n;
    valid += j["valid"].get<bool>();
    successes += j["success"].get<double>() > 0;
  }
  EXPECT_EQ(n, 8);
  EXPECT_EQ(valid, 8);
  EXPECT_GT(successes, 0);  // it works, not just runs
  // Without the grant it is refused before any episode, exit 2.
  write(w / "ungranted.json",
        R"({"agent": "modular", "params": {"navigation": "oracle-follower"}})");
  const Outcome refused = cli(eval_args((w / "ungranted.json").string(), "ungranted"));
  EXPECT_EQ(refused.rc, kExitBadInput);
  EXPECT_NE(refused.err.find("privileged"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(w / "runs/ungranted/results.jsonl"));
}

TEST(CliEval, NoArgumentsListsTheSubcommandsAndVersionNamesTheRevision) {
  const Outcome none = cli("");
  EXPECT_EQ(none.rc, kExitOk);
  for (const char* sub : {"eval", "gen-episodes", "gen-scenes", "report", "slurm"})
    EXPECT_NE(none.out.find(std::string("  ") + sub + " "), std::string::npos) << sub;
  EXPECT_NE(none.out.find("Exit codes"), std::string::npos);
  const Outcome v = cli("--version");
  EXPECT_EQ(v.rc, kExitOk);
  EXPECT_EQ(v.out.rfind("beyond 0.", 0), 0u) << v.out;
  EXPECT_NE(v.out.find("(git "), std::string::npos) << v.out;
}
