#pragma once
/// @file The result of one episode, as one line of RUN_DIR/results.jsonl: written by `beyond
/// eval`, read back by `eval --resume` and by `beyond report` (lib/report/results.hpp), all
/// through ResultRecord and read_result_lines.
///
/// A line is compact JSON with these keys, in this order:
///   scene_id, episode_id, task ("objectnav" | "pointnav"), category ("" for PointNav),
///   bin ("" when the episode has none), bin_group (only when the episode has one),
///   valid, invalid_reason, agent_error (only when set: what an agent that failed the episode
///   did, invalid_reason "agent_failed"), stop_called, success, spl, softspl, distance_to_goal,
///   distance_to_goal_status, path_length, steps, collisions, d_init, fto (measures_to_json),
///   trajectory (only when recorded): {"positions": [[x,y,z],..], "yaws": [..], "actions": [..]}.
/// Numbers are written as nlohmann::json writes a double (the shortest form that reads back to
/// the same double) or an int, so to_json of a line read back gives the same bytes.
#include <beyond/core/io.hpp>
#include <beyond/task/episode.hpp>
#include <beyond/task/measures.hpp>
#include <beyond/task/simulator.hpp>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace beyond {

/// The path of one episode (eval --record trajectories): positions[0] / yaws[0] the state right
/// after reset, positions[i+1] / yaws[i+1] the state after actions[i].
struct TrajectoryRecord {
  std::vector<std::array<double, 3>> positions;  ///< m, world frame, rounded to 1e-4
  std::vector<double> yaws;                      ///< rad, rounded to 1e-4
  std::vector<int> actions;                      ///< Habitat action ids (Action)

  /// Appends the position and yaw of `s`, rounded to 1e-4 (never a negative zero).
  void add_state(const AgentState& s);
  bool operator==(const TrajectoryRecord& o) const;
  bool operator!=(const TrajectoryRecord& o) const { return !(*this == o); }
};
/// {"positions": .., "yaws": .., "actions": ..}.
ordered_json to_json(const TrajectoryRecord& t);

/// One result line (see the file comment).
struct ResultRecord {
  std::string scene_id;
  std::string episode_id;
  EpisodeDataset::Task task = EpisodeDataset::Task::ObjectNav;
  std::string category;                  ///< the episode's object_category; "" for PointNav
  std::string bin;                       ///< the episode's info.bin; "" when it has none
  std::optional<std::string> bin_group;  ///< the episode's info.bin_group, when it has one
  EpisodeMeasures measures;
  /// Why the agent failed the episode (an AgentFailure's message; invalid_reason AgentFailed);
  /// absent otherwise, and then not in the line.
  std::optional<std::string> agent_error;
  std::optional<TrajectoryRecord> trajectory;  ///< only when recorded (and kept when read)

  /// scene_id + "/" + episode_id: what resume and summaries key an episode by.
  std::string key() const { return scene_id + "/" + episode_id; }

  /// The line's JSON object (keys in the order of the file comment).
  ordered_json to_json() const;
  /// Reads a line's JSON object into `out`. Required: scene_id and episode_id (non-empty
  /// strings) and the measures (see measures_from_json); optional: task ("objectnav" when
  /// absent), category, bin, bin_group, agent_error, trajectory (dropped unless keep_trajectory,
  /// but checked to be an object). Unknown keys are ignored. Returns "" when fine, else what is
  /// wrong, e.g. "missing \"episode_id\"".
  static std::string from_json(const ordered_json& j, ResultRecord& out,
                               bool keep_trajectory = true);
  /// The same, for a line `line` (1-based) of `file`.
  /// @throws InputError(file, "line N", what is wrong).
  static ResultRecord from_json(const ordered_json& j, const std::string& file, int line);

  bool operator==(const ResultRecord& o) const;
  bool operator!=(const ResultRecord& o) const { return !(*this == o); }
};

/// Parses the text of one line (JSON) into `out`; "" when fine, else what is wrong ("not valid
/// JSON", or ResultRecord::from_json's answer).
std::string parse_result_line(std::string_view text, ResultRecord& out,
                              bool keep_trajectory = true);

/// What read_result_lines does with a last line that does not end in '\n'.
enum class PartialLastLine {
  Drop,  ///< ignore it: the write a kill cut short (eval --resume redoes that episode)
  Read,  ///< read it like any other line (beyond report: a damaged line is reported, not hidden)
};

/// One line of a results file, as read_result_lines hands it over.
struct ResultLine {
  int number = 0;         ///< 1-based line number in the file
  std::string_view text;  ///< the line without its '\n' (and a trailing '\r'); valid in visit
  ResultRecord record;    ///< the parsed line (meaningful when problem is empty)
  std::string problem;    ///< "" when the line is a good record, else what is wrong
};

/// Reads a results file: skips blank lines, parses every other one (parse_result_line) and calls
/// visit(line) with it, in file order; `visit` may move the record out. A missing file reads as
/// empty. What to do with a bad line is the caller's choice (it gets the problem).
/// @return true when a partial last line was dropped (PartialLastLine::Drop only).
bool read_result_lines(const fs::path& file, PartialLastLine partial, bool keep_trajectories,
                       const std::function<void(ResultLine&)>& visit);

/// The records of a results file as eval --resume reads it: a partial last line is dropped, any
/// other bad line throws InputError(file, "line N", what is wrong). Empty when the file is missing.
std::vector<ResultRecord> read_result_records(const fs::path& file, bool keep_trajectories = true);

}  // namespace beyond
