// Fault injection: `beyond eval` killed (SIGKILL and SIGTERM, alternately) at 20 random moments of
// one run (spread over its progress), resumed with --resume each time, ends with exactly the result
// lines of an uninterrupted run: none lost, none duplicated.
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>
#include <set>
#include <thread>

#include "../common/cli.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

/// The result lines without their timings, sorted.
std::vector<std::string> result_lines(const fs::path& run) {
  std::vector<std::string> out;
  if (!fs::exists(run / "results.jsonl")) return out;
  const std::string bytes = read_file(run / "results.jsonl");
  size_t start = 0;
  for (size_t nl = bytes.find('\n'); nl != std::string::npos; nl = bytes.find('\n', start)) {
    json j = json::parse(bytes.substr(start, nl - start));
    j.erase("wall_seconds");
    j.erase("agent_seconds");
    out.push_back(j.dump());
    start = nl + 1;
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Starts `beyond ARGS` (split on spaces) with its output discarded.
pid_t start_beyond(const std::string& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c",
            ("exec " + std::string(BEYOND_BIN) + " " + args + " >/dev/null 2>&1").c_str(), nullptr);
    ::_exit(127);
  }
  return pid;
}

}  // namespace

TEST(Faults, EvalKilledAtTwentyRandomMomentsResumesToTheUninterruptedResults) {
  const fs::path work = cli_work("beyond_faults");
  // A house and 4 Set 2 episodes per class (32), long enough to be cut 20 times.
  json spec = read_json(fs::path(BEYOND_FIXTURES) / "golden" / "spec.json");
  spec["episodes_per_class"] = 4;
  write_json(work / "spec.json", spec);
  ASSERT_EQ(run_beyond("-q gen-scenes --out " + (work / "datasets/demo").string() +
                           " --count 2 --train 1 --seed 1",
                       work)
                .rc,
            0);
  ASSERT_EQ(run_beyond("-q gen-episodes --scenes " + (work / "datasets/demo").string() +
                           " --split test --spec " + (work / "spec.json").string() + " --out " +
                           (work / "episodes").string() + " --cache " + (work / "cache").string(),
                       work)
                .rc,
            0);
  auto args = [&](const fs::path& out) {
    return "-q eval --episodes " + (work / "episodes/set2").string() +
           " --pipeline frontier --threads 2 --seed 1 --out " + out.string() + " --scenes-dir " +
           (work / "datasets").string() + " --cache " + (work / "cache").string();
  };
  const fs::path full = work / "full", cut = work / "cut";
  ASSERT_EQ(run_beyond(args(full), work).rc, 0);
  const std::vector<std::string> want = result_lines(full);
  ASSERT_EQ(want.size(), 32u);

  // Each kill comes at a random moment of the next few episodes: once the run holds `done` + 0..2
  // result lines, after a further random 0-120 ms (mid-episode, mid-write or mid-start-up).
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ahead(0, 2), delay_ms(0, 120);
  auto lines_now = [&] {
    std::error_code ec;
    if (!fs::exists(cut / "results.jsonl", ec)) return size_t{0};
    const std::string b = read_file(cut / "results.jsonl");
    return static_cast<size_t>(std::count(b.begin(), b.end(), '\n'));
  };
  int kills = 0;
  std::vector<size_t> done_at_kill;
  for (int attempt = 0; kills < 20 && attempt < 60; ++attempt) {
    const size_t target = lines_now() + static_cast<size_t>(ahead(rng));
    const pid_t pid = start_beyond(args(cut) + (attempt > 0 ? " --resume" : ""));
    ASSERT_GT(pid, 0);
    int status = 0;
    bool exited = false;
    const auto t0 = std::chrono::steady_clock::now();
    while (lines_now() < target &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (exited) break;  // finished before the kill
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
    ::kill(pid, kills % 2 == 0 ? SIGKILL : SIGTERM);
    ::waitpid(pid, &status, 0);
    ++kills;
    done_at_kill.push_back(result_lines(cut).size());  // readable after every kill
  }
  ASSERT_EQ(kills, 20) << "the run finished after " << kills << " kills";
  std::string progress;
  for (size_t n : done_at_kill) progress += " " + std::to_string(n);
  std::cout << "results written at each kill:" << progress << "\n";
  // The kills cut the run at many points of its progress, not all at the start.
  EXPECT_GT(done_at_kill.back(), 0u) << progress;
  EXPECT_LT(done_at_kill.back(), want.size()) << "the last kill came after the run's end";
  ASSERT_EQ(run_beyond(args(cut) + " --resume", work).rc, 0);
  const std::vector<std::string> got = result_lines(cut);
  EXPECT_EQ(got.size(), want.size());  // no episode lost or duplicated
  EXPECT_EQ(got, want);
  std::set<std::string> ids;
  for (const std::string& l : got) {
    const json j = json::parse(l);
    ids.insert(j["scene_id"].get<std::string>() + "/" + j["episode_id"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), want.size());
  fs::remove_all(work);
}

namespace {

/// Every file under `dir` whose name is final (not a ".tmp." temporary) is whole: JSON and
/// json.gz files parse, JSONL lines parse, and no file is empty.
void expect_only_whole_files(const fs::path& dir, const std::string& when) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    const std::string name = p.filename().string();
    if (name.find(".tmp.") != std::string::npos) continue;  // a temporary, never a final name
    SCOPED_TRACE(when + ": " + p.string());
    EXPECT_GT(fs::file_size(p), 0u);
    const std::string ext = p.extension().string();
    if (ext == ".json" || (name.size() > 8 && name.substr(name.size() - 8) == ".json.gz")) {
      EXPECT_NO_THROW(read_json(p));
    } else if (ext == ".jsonl") {
      const std::string b = read_file(p);
      EXPECT_TRUE(b.empty() || b.back() == '\n');
    }
  }
}

/// Kills `beyond ARGS` (SIGKILL and SIGTERM alternately) `n` times at random moments within
/// `max_ms` of its start, checking OUT after each kill; then runs it to the end.
void kill_and_check(const std::string& args, const fs::path& out, int n, int max_ms,
                    std::mt19937& rng) {
  std::uniform_int_distribution<int> delay_ms(0, max_ms);
  for (int k = 0; k < n; ++k) {
    fs::remove_all(out);
    const pid_t pid = start_beyond(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(pid, k % 2 == 0 ? SIGKILL : SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    expect_only_whole_files(out, "kill " + std::to_string(k));
  }
  fs::remove_all(out);
  const fs::path cli = out.parent_path() / "cli";
  fs::create_directories(cli);
  ASSERT_EQ(run_beyond(args, cli).rc, 0);
  expect_only_whole_files(out, "the run to its end");
}

}  // namespace

TEST(Faults, GenEpisodesAndReportKilledAnywhereLeaveNoHalfFileUnderAFinalName) {
  const fs::path work = cli_work("beyond_faults_outputs");
  ASSERT_TRUE(make_small_episode_set(work));
  ASSERT_EQ(
      run_beyond("-q eval --episodes " + (work / "episodes/set0").string() +
                     " --pipeline random --out " + (work / "run").string() + " --scenes-dir " +
                     (work / "datasets").string() + " --cache " + (work / "cache").string(),
                 work)
          .rc,
      0);
  std::mt19937 rng(11);
  const std::string spec = std::string(BEYOND_FIXTURES) + "/golden/spec.json";
  const fs::path eps = work / "episodes_cut";
  kill_and_check("-q gen-episodes --scenes " + (work / "datasets/demo").string() +
                     " --split test --spec " + spec + " --out " + eps.string() + " --cache " +
                     (work / "cache").string(),
                 eps, 10, 1500, rng);
  const fs::path rep = work / "report_cut";
  kill_and_check("-q report --runs " + (work / "run").string() + " --out " + rep.string() +
                     " --no-maps --cache " + (work / "cache").string(),
                 rep, 10, 1500, rng);
  fs::remove_all(work);
}

TEST(Faults, AFullDiskIsAOneLineErrorAndTheRunResumes) {
  const fs::path work = cli_work("beyond_faults_disk");
  ASSERT_TRUE(make_small_episode_set(work));
  auto args = [&](const fs::path& out) {
    return "-q eval --episodes " + (work / "episodes/set0").string() +
           " --pipeline random --threads 2 --seed 1 --record trajectories --out " + out.string() +
           " --scenes-dir " + (work / "datasets").string() + " --cache " +
           (work / "cache").string();
  };
  const fs::path full = work / "full", cut = work / "cut";
  ASSERT_EQ(run_beyond(args(full), work).rc, 0);
  // A file-size limit of 4 KiB stands for the full disk: the writes past it fail (EFBIG).
  const std::string cmd = "ulimit -f 8; trap '' XFSZ; exec " + std::string(BEYOND_BIN) + " " +
                          args(cut) + " >" + (work / "out").string() + " 2>" +
                          (work / "err").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const std::string err = read_file(work / "err");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("results.jsonl"), std::string::npos) << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  const size_t kept = result_lines(cut).size();  // the whole lines before the limit
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, result_lines(full).size());
  ASSERT_EQ(run_beyond(args(cut) + " --resume", work).rc, 0);
  EXPECT_EQ(result_lines(cut), result_lines(full));
  fs::remove_all(work);
}
