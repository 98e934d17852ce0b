// `beyond info` end to end: the real fixtures, JSON output, and a corrupt file.
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>

using namespace beyond;

namespace {

const fs::path kHabitat = fs::path(BEYOND_FIXTURES) / "habitat";

struct Result {
  int code = -1;
  std::string out, err;
};

/// Runs `beyond <args>` and captures its exit code, stdout and stderr.
Result run_beyond(const std::string& args) {
  const fs::path err_file =
      fs::temp_directory_path() / ("beyond_test_cli_info_" + std::to_string(::getpid()) + ".err");
  const std::string cmd =
      std::string("'") + BEYOND_BIN + "' " + args + " 2>'" + err_file.string() + "'";
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_file(err_file);
  fs::remove(err_file);
  return r;
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

}  // namespace

TEST(CliInfo, Mp3dJsonCounts) {
  const Result r = run_beyond(
      "info " + quoted(kHabitat / "objectnav_mp3d_2020_val_mini" / "val_mini.json.gz") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["task"], "ObjectNav");
  EXPECT_EQ(j["episodes"], 30);
  EXPECT_EQ(j["scenes"], 1);
  EXPECT_EQ(j["categories"].size(), 8u);
  EXPECT_EQ(j["categories"]["towel"]["episodes"], 10);
  EXPECT_EQ(j["categories"]["chair"]["goals"], 8);
  EXPECT_EQ(j["categories"]["bed"]["view_points"], 307);
  EXPECT_EQ(j["geodesic_bins"][0]["name"], "set0");
  EXPECT_EQ(j["geodesic_bins"][3]["episodes"], 30);
  EXPECT_EQ(j["unknown_distance"], 0);
}

TEST(CliInfo, GibsonFolderTextAndJson) {
  const fs::path dir = kHabitat / "pointnav_gibson_v2_val_mini";
  const Result j = run_beyond("info " + quoted(dir) + " --json");
  ASSERT_EQ(j.code, 0) << j.err;
  const json doc = json::parse(j.out);
  EXPECT_EQ(doc["task"], "PointNav");
  EXPECT_EQ(doc["episodes"], 30);
  EXPECT_EQ(doc["episodes_per_scene"]["gibson/Pablo.glb"], 30);
  EXPECT_EQ(doc["geodesic_bins"][1]["episodes"], 12);

  const Result t = run_beyond("info " + quoted(dir / "val_mini.json.gz"));
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("PointNav"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("gibson/Pablo.glb"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("set3"), std::string::npos) << t.out;
}

TEST(CliInfo, CorruptFileExitsTwoNamingFileAndField) {
  const fs::path dir =
      fs::temp_directory_path() / ("beyond_test_cli_info_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // Truncated gzip.
  const std::string bytes =
      read_file(kHabitat / "objectnav_mp3d_2020_val_mini" / "val_mini.json.gz");
  const fs::path truncated = dir / "truncated.json.gz";
  write_file_atomic(truncated, bytes.substr(0, bytes.size() / 3));
  const Result r = run_beyond("info " + quoted(truncated) + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(truncated.string()), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  // A NaN coordinate (nlohmann writes it as null).
  ordered_json doc =
      read_ordered_json(kHabitat / "objectnav_mp3d_2020_val_mini" / "val_mini.json.gz");
  doc["episodes"][3]["start_position"][0] = nullptr;
  const fs::path nan_file = dir / "nan.json.gz";
  write_json(nan_file, doc, -1);
  const Result n = run_beyond("info " + quoted(nan_file));
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.err.find(nan_file.string()), std::string::npos) << n.err;
  EXPECT_NE(n.err.find("episodes[3].start_position"), std::string::npos) << n.err;

  const Result missing = run_beyond("info " + quoted(dir / "nope.json.gz"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.json.gz"), std::string::npos) << missing.err;
  fs::remove_all(dir);
}
