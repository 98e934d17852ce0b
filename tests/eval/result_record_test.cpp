// ResultRecord: the one result line eval writes and resume and report read (round trip, byte
// identity of real lines, named problems), and read_result_lines' partial-last-line policies.
#include <beyond/core/error.hpp>
#include <beyond/eval/result_record.hpp>
#include <beyond/eval/runner.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <functional>

#include "eval_fixture.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

ResultRecord sample() {
  ResultRecord r;
  r.scene_id = "scenes/house_t.glb";
  r.episode_id = "7";
  r.category = "chair";
  r.bin = "set1";
  r.bin_group = "distance";
  EpisodeMeasures& m = r.measures;
  m.valid = true;
  m.invalid_reason = InvalidReason::None;
  m.stop_called = true;
  m.success = 1.0;
  m.spl = 0.8125;
  m.softspl = 0.9;
  m.distance_to_goal = 0.05;
  m.path_length = 3.25;
  m.steps = 40;
  m.collisions = 2;
  m.d_init = 2.6000000000000001;
  m.fto = 3;
  TrajectoryRecord t;
  t.positions = {{1.5, 0.1, -2.25}, {1.5, 0.1, -2.5}};
  t.yaws = {0.5236, -3.1416};
  t.actions = {1};
  r.trajectory = t;
  return r;
}

ResultRecord back_of(const ordered_json& j) {
  ResultRecord r;
  const std::string problem = ResultRecord::from_json(j, r);
  EXPECT_EQ(problem, "");
  return r;
}

std::string problem_of(const ordered_json& j) {
  ResultRecord r;
  return ResultRecord::from_json(j, r);
}

fs::path scratch_file(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::temp_directory_path() / ("beyond_records_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_file_atomic(dir / name, bytes);
  return dir / name;
}

struct Seen {
  std::vector<int> numbers;
  std::vector<std::string> problems;
};

Seen visit_all(const fs::path& file, PartialLastLine partial, bool* dropped = nullptr) {
  Seen s;
  const bool d = read_result_lines(file, partial, true, [&](ResultLine& line) {
    s.numbers.push_back(line.number);
    s.problems.push_back(line.problem);
  });
  if (dropped) *dropped = d;
  return s;
}

}  // namespace

TEST(ResultRecord, RoundTrip) {
  const ResultRecord r = sample();
  EXPECT_EQ(back_of(r.to_json()), r);
  // Without the optional parts, a PointNav record, an invalid one.
  ResultRecord p = r;
  p.task = EpisodeDataset::Task::PointNav;
  p.category.clear();
  p.bin.clear();
  p.bin_group.reset();
  p.trajectory.reset();
  p.measures = EpisodeMeasures{};
  p.measures.invalid_reason = InvalidReason::GoalOffMesh;
  p.measures.distance_to_goal_status = GeodesicResult::Status::OffMesh;
  const ResultRecord pb = back_of(p.to_json());
  EXPECT_EQ(pb, p);
  EXPECT_FALSE(pb.bin_group);
  EXPECT_FALSE(pb.trajectory);
  EXPECT_NE(pb, r);
  // An empty bin group is still a bin group.
  p.bin_group = "";
  EXPECT_EQ(back_of(p.to_json()), p);
}

TEST(ResultRecord, KeysInTheLineOrder) {
  const ordered_json j = sample().to_json();
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"scene_id",
                                            "episode_id",
                                            "task",
                                            "category",
                                            "bin",
                                            "bin_group",
                                            "valid",
                                            "invalid_reason",
                                            "stop_called",
                                            "success",
                                            "spl",
                                            "softspl",
                                            "distance_to_goal",
                                            "distance_to_goal_status",
                                            "path_length",
                                            "steps",
                                            "collisions",
                                            "d_init",
                                            "fto",
                                            "trajectory"}));
  EXPECT_EQ(j["task"], "objectnav");
  EXPECT_EQ(j["invalid_reason"], "");
  EXPECT_EQ(
      j["trajectory"].dump(),
      R"({"positions":[[1.5,0.1,-2.25],[1.5,0.1,-2.5]],"yaws":[0.5236,-3.1416],"actions":[1]})");
}

TEST(ResultRecord, RealLinesComeBackByteForByte) {
  EvalOptions o = options("record_bytes", "oracle", "set1");
  o.record_trajectories = true;
  o.max_episodes = 6;
  run_eval(o);
  const std::string bytes = read_file(o.out_dir / "results.jsonl");
  size_t lines = 0;
  for (size_t pos = 0; pos < bytes.size();) {
    const size_t nl = bytes.find('\n', pos);
    ASSERT_NE(nl, std::string::npos);
    const std::string text = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    ResultRecord r;
    ASSERT_EQ(parse_result_line(text, r), "") << text;
    ASSERT_TRUE(r.trajectory);
    EXPECT_EQ(r.to_json().dump(), text);
    ++lines;
  }
  EXPECT_EQ(lines, 6u);
  // The same through the reader, and without trajectories.
  const std::vector<ResultRecord> records = read_result_records(o.out_dir / "results.jsonl", false);
  ASSERT_EQ(records.size(), 6u);
  for (const auto& r : records) EXPECT_FALSE(r.trajectory);
}

TEST(ResultRecord, ProblemsAreNamed) {
  const ordered_json good = sample().to_json();
  auto without = [&](const char* key) {
    ordered_json j = good;
    j.erase(key);
    return j;
  };
  auto with = [&](const char* key, const ordered_json& v) {
    ordered_json j = good;
    j[key] = v;
    return j;
  };
  EXPECT_EQ(problem_of(without("episode_id")), "missing \"episode_id\"");
  EXPECT_EQ(problem_of(with("scene_id", "")), "\"scene_id\" is empty");
  EXPECT_EQ(problem_of(with("category", 3)), "\"category\" is not a string");
  EXPECT_NE(problem_of(with("task", "ObjectNav")).find("\"task\""), std::string::npos);
  EXPECT_EQ(problem_of(without("fto")), "missing \"fto\"");
  EXPECT_EQ(problem_of(with("trajectory", ordered_json::array())),
            "\"trajectory\" is not an object");
  ordered_json bad_traj = good;
  bad_traj["trajectory"]["positions"][1] = ordered_json::array({1.0, 2.0});
  EXPECT_NE(problem_of(bad_traj).find("position"), std::string::npos);
  EXPECT_EQ(problem_of(ordered_json::array()), "not a JSON object");
  ResultRecord r;
  EXPECT_EQ(parse_result_line("{\"scene_id\": ", r), "not valid JSON");
  // Unknown keys are ignored; absent optional keys take their defaults.
  ordered_json lean = with("extra", true);
  for (const char* key : {"task", "category", "bin", "bin_group", "trajectory"}) lean.erase(key);
  const ResultRecord l = back_of(lean);
  EXPECT_EQ(l.task, EpisodeDataset::Task::ObjectNav);
  EXPECT_EQ(l.category, "");
  EXPECT_FALSE(l.bin_group);
  EXPECT_EQ(l.measures, sample().measures);
  // The throwing form names the file and the line.
  try {
    ResultRecord::from_json(without("spl"), "run/results.jsonl", 12);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "run/results.jsonl");
    EXPECT_EQ(e.field(), "line 12");
    EXPECT_NE(std::string(e.what()).find("missing \"spl\""), std::string::npos) << e.what();
  }
  // keep_trajectory = false drops it, after checking it is an object.
  ASSERT_EQ(ResultRecord::from_json(good, r, false), "");
  EXPECT_FALSE(r.trajectory);
}

TEST(ResultLines, PartialLastLineIsDroppedForResumeAndReadForReport) {
  const std::string good = sample().to_json().dump();
  // A good line, a blank one, a good one with CRLF, and a last one cut short.
  const fs::path cut =
      scratch_file("cut.jsonl", good + "\n\n" + good + "\r\n" + good.substr(0, 40));
  bool dropped = false;
  Seen s = visit_all(cut, PartialLastLine::Drop, &dropped);
  EXPECT_TRUE(dropped);
  EXPECT_EQ(s.numbers, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.problems, (std::vector<std::string>{"", ""}));
  s = visit_all(cut, PartialLastLine::Read, &dropped);
  EXPECT_FALSE(dropped);
  EXPECT_EQ(s.numbers, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(s.problems.back(), "not valid JSON");
  EXPECT_EQ(read_result_records(cut).size(), 2u);  // eval --resume's reading
  EXPECT_EQ(read_results(cut).size(), 2u);

  // A complete last line without its '\n': resume redoes it, report reads it.
  const fs::path open_end = scratch_file("open_end.jsonl", good + "\n" + good);
  EXPECT_EQ(visit_all(open_end, PartialLastLine::Drop).numbers, (std::vector<int>{1}));
  s = visit_all(open_end, PartialLastLine::Read);
  EXPECT_EQ(s.numbers, (std::vector<int>{1, 2}));
  EXPECT_EQ(s.problems, (std::vector<std::string>{"", ""}));

  // A bad line inside the file is an error for resume, naming the file and the line.
  const fs::path bad = scratch_file("bad.jsonl", good + "\nnot json\n" + good + "\n");
  try {
    read_result_records(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_EQ(e.field(), "line 2");
  }
  // A missing file reads as empty.
  EXPECT_TRUE(read_result_records(bad.parent_path() / "none.jsonl").empty());
  EXPECT_FALSE(read_result_lines(bad.parent_path() / "none.jsonl", PartialLastLine::Read, true,
                                 [](ResultLine&) { ADD_FAILURE(); }));
  fs::remove_all(bad.parent_path());
}
