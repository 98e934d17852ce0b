#pragma once
// Hand-made run folders for the report tests: manifests and results lines in the format
// beyond eval writes (ResultRecord, lib/eval/include/beyond/eval/result_record.hpp).
#include <beyond/core/io.hpp>

#include <unistd.h>

#include <string>
#include <vector>

namespace beyond::test {

/// One result line's fields (the rest are filled in).
struct Line {
  std::string scene, id, category, bin;
  bool valid = true;
  double success = 0, spl = 0, softspl = 0, dtg = 0, d_init = 0;
  int steps = 0, fto = -1;
  double path = 0;
  int collisions = 0;
  std::string reason;  ///< invalid_reason when !valid
};

inline ordered_json line_json(const Line& l) {
  ordered_json j;
  j["scene_id"] = "demo/" + l.scene + ".json";
  j["episode_id"] = l.id;
  j["category"] = l.category;
  j["bin"] = l.bin;
  j["valid"] = l.valid;
  j["invalid_reason"] = l.valid ? "" : (l.reason.empty() ? "d_init_zero" : l.reason);
  j["stop_called"] = l.success > 0;
  j["success"] = l.success;
  j["spl"] = l.spl;
  j["softspl"] = l.softspl;
  j["distance_to_goal"] = l.dtg;
  j["distance_to_goal_status"] = "ok";
  j["path_length"] = l.path;
  j["steps"] = l.steps;
  j["collisions"] = l.collisions;
  j["d_init"] = l.d_init;
  j["fto"] = l.fto;
  return j;
}

inline json fingerprint(const std::string& agent, const std::string& hash,
                        const std::string& shard = "0/1") {
  return json{{"pipeline",
               {{"agent", agent}, {"privileged", agent == "oracle"}, {"params", json::object()}}},
              {"sensor", {{"width", 128}, {"height", 128}}},
              {"agent",
               {{"name", "habitat-mp3d-2020"},
                {"radius", 0.18},
                {"height", 0.88},
                {"max_climb", 0.2},
                {"max_slope", 45.0},
                {"sensor_height", 0.88}}},
              {"episodes_hash", hash},
              {"seed", 1},
              {"shard", shard},
              {"max_episodes", 0},
              {"classes", json::array()}};
}

/// Writes dir/manifest.json and dir/results.jsonl.
inline void write_run(const fs::path& dir, const std::string& agent, const std::string& hash,
                      const std::vector<Line>& lines, const std::string& shard = "0/1",
                      const std::string& extra_lines = "") {
  fs::create_directories(dir);
  ordered_json m;
  m["tool"] = "beyond eval";
  m["tool_version"] = "test";
  m["host"] = "test";
  m["episodes"] = "episodes/test/" + hash;
  m["scenes_dir"] = "/nonexistent-scenes";
  m["fingerprint"] = fingerprint(agent, hash, shard);
  write_json(dir / "manifest.json", m);
  std::string bytes;
  for (const auto& l : lines) bytes += line_json(l).dump() + "\n";
  write_file_atomic(dir / "results.jsonl", bytes + extra_lines);
}

/// The hand-made data set of the golden tests: pipelines oracle and random, scenes sa and sb,
/// sets set0 and set1, classes bed and chair; one invalid episode per pipeline.
inline std::vector<Line> oracle_set0() {
  return {{"sa", "1", "chair", "set0", true, 1, 0.8, 0.9, 0.05, 1.5, 10, 2, 1.875, 0, ""},
          {"sa", "2", "bed", "set0", true, 1, 0.6, 0.7, 0.08, 1.2, 12, 0, 2.0, 1, ""},
          {"sb", "3", "chair", "set0", true, 0, 0.0, 0.5, 1.0, 2.0, 500, -1, 9.0, 40, ""},
          {"sb", "4", "bed", "set0", false, 0, 0, 0, 0, 0, 0, -1, 0, 0, "d_init_zero"}};
}
inline std::vector<Line> oracle_set1() {
  return {{"sa", "1", "chair", "set1", true, 1, 0.5, 0.6, 0.02, 3.0, 30, 5, 6.0, 2, ""},
          {"sb", "2", "bed", "set1", true, 0, 0.0, 0.2, 2.5, 3.5, 500, 10, 12.0, 30, ""}};
}
inline std::vector<Line> random_set0() {
  return {{"sa", "1", "chair", "set0", true, 0, 0.0, 0.1, 1.4, 1.5, 20, 3, 1.0, 5, ""},
          {"sa", "2", "bed", "set0", true, 1, 0.25, 0.3, 0.09, 1.2, 40, 1, 4.8, 9, ""},
          {"sb", "3", "chair", "set0", true, 0, 0.0, 0.0, 2.2, 2.0, 500, -1, 3.0, 60, ""},
          {"sb", "4", "bed", "set0", false, 0, 0, 0, 0, 0, 0, -1, 0, 0, "goal_unreachable"}};
}
inline std::vector<Line> random_set1() {
  return {{"sa", "1", "chair", "set1", true, 0, 0.0, 0.0, 3.1, 3.0, 500, -1, 2.5, 80, ""},
          {"sb", "2", "bed", "set1", true, 0, 0.0, 0.05, 3.4, 3.5, 500, 8, 3.5, 70, ""}};
}

/// A fresh folder under the temp dir, unique per process and name.
inline fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("beyond_report_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Writes the four golden runs under root: oracle-set0, oracle-set1, random-set0, random-set1.
inline void write_golden_runs(const fs::path& root) {
  write_run(root / "oracle-set0", "oracle", "h0", oracle_set0());
  write_run(root / "oracle-set1", "oracle", "h1", oracle_set1());
  write_run(root / "random-set0", "random", "h0", random_set0());
  write_run(root / "random-set1", "random", "h1", random_set1());
}

}  // namespace beyond::test
