#include <beyond/core/error.hpp>
#include <beyond/eval/result_record.hpp>
#include <beyond/task/habitat_io.hpp>

#include <cmath>

namespace beyond {

namespace {

/// v rounded to 1e-4 (no negative zero).
double round4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0.0 ? 0.0 : r;
}

std::string quoted(const char* key) {
  return std::string("\"") + key + "\"";
}

/// A string field; absent or null leaves `out` alone unless required.
std::string get_text(const ordered_json& j, const char* key, std::string& out, bool required) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return required ? "missing " + quoted(key) : "";
  if (!it->is_string()) return quoted(key) + " is not a string";
  out = it->get<std::string>();
  if (required && out.empty()) return quoted(key) + " is empty";
  return "";
}

/// A finite number, for the trajectory arrays.
bool finite_number(const ordered_json& v, double& out) {
  if (!v.is_number()) return false;
  out = v.get<double>();
  return std::isfinite(out);
}

std::string trajectory_from_json(const ordered_json& j, TrajectoryRecord& t) {
  for (const char* key : {"positions", "yaws", "actions"})
    if (!j.contains(key) || !j[key].is_array()) return "\"trajectory\" has no array " + quoted(key);
  for (const ordered_json& p : j["positions"]) {
    std::array<double, 3> xyz{};
    if (!p.is_array() || p.size() != 3 || !finite_number(p[0], xyz[0]) ||
        !finite_number(p[1], xyz[1]) || !finite_number(p[2], xyz[2]))
      return "\"trajectory\" position is not an [x, y, z] array of finite numbers";
    t.positions.push_back(xyz);
  }
  for (const ordered_json& y : j["yaws"]) {
    double v = 0;
    if (!finite_number(y, v)) return "\"trajectory\" yaw is not a finite number";
    t.yaws.push_back(v);
  }
  for (const ordered_json& a : j["actions"]) {
    if (!a.is_number_integer()) return "\"trajectory\" action is not an integer";
    t.actions.push_back(a.get<int>());
  }
  return "";
}

/// The record's own fields (not the measures or the trajectory).
std::string header_from_json(const ordered_json& j, ResultRecord& r) {
  std::string e, task = to_string(EpisodeDataset::Task::ObjectNav), group;
  if (!(e = get_text(j, "scene_id", r.scene_id, true)).empty()) return e;
  if (!(e = get_text(j, "episode_id", r.episode_id, true)).empty()) return e;
  if (!(e = get_text(j, "category", r.category, false)).empty()) return e;
  if (!(e = get_text(j, "bin", r.bin, false)).empty()) return e;
  if (!(e = get_text(j, "task", task, false)).empty()) return e;
  const std::optional<EpisodeDataset::Task> kind = parse_task(task);
  if (!kind) return "\"task\" is neither objectnav nor pointnav (\"" + task + "\")";
  r.task = *kind;
  const auto it = j.find("bin_group");
  if (it != j.end() && !it->is_null()) {
    if (!(e = get_text(j, "bin_group", group, false)).empty()) return e;
    r.bin_group = group;
  }
  const auto err = j.find("agent_error");
  if (err != j.end() && !err->is_null()) {
    std::string text;
    if (!(e = get_text(j, "agent_error", text, false)).empty()) return e;
    r.agent_error = text;
  }
  return "";
}

}  // namespace

void TrajectoryRecord::add_state(const AgentState& s) {
  positions.push_back({round4(s.position.x()), round4(s.position.y()), round4(s.position.z())});
  yaws.push_back(round4(s.yaw));
}

bool TrajectoryRecord::operator==(const TrajectoryRecord& o) const {
  return positions == o.positions && yaws == o.yaws && actions == o.actions;
}

ordered_json to_json(const TrajectoryRecord& t) {
  ordered_json positions = ordered_json::array();
  for (const auto& p : t.positions) positions.push_back(ordered_json::array({p[0], p[1], p[2]}));
  ordered_json j;
  j["positions"] = std::move(positions);
  j["yaws"] = t.yaws;
  j["actions"] = t.actions;
  return j;
}

ordered_json ResultRecord::to_json() const {
  ordered_json j;
  j["scene_id"] = scene_id;
  j["episode_id"] = episode_id;
  j["task"] = to_string(task);
  j["category"] = category;
  j["bin"] = bin;
  // The spec's bin group: bins of one group partition a distance range, and the decay with
  // distance compares consecutive bins of one group only.
  if (bin_group) j["bin_group"] = *bin_group;
  const ordered_json m = measures_to_json(measures);
  for (auto it = m.begin(); it != m.end(); ++it) {
    j[it.key()] = it.value();
    if (agent_error && it.key() == "invalid_reason") j["agent_error"] = *agent_error;
  }
  if (trajectory) j["trajectory"] = beyond::to_json(*trajectory);
  return j;
}

std::string ResultRecord::from_json(const ordered_json& j, ResultRecord& out,
                                    bool keep_trajectory) {
  if (!j.is_object()) return "not a JSON object";
  ResultRecord r;
  std::string e;
  if (!(e = header_from_json(j, r)).empty()) return e;
  if (!(e = measures_from_json(j, r.measures)).empty()) return e;
  const auto traj = j.find("trajectory");
  if (traj != j.end() && !traj->is_null()) {
    if (!traj->is_object()) return "\"trajectory\" is not an object";
    if (keep_trajectory) {
      r.trajectory.emplace();
      if (!(e = trajectory_from_json(*traj, *r.trajectory)).empty()) return e;
    }
  }
  out = std::move(r);
  return "";
}

ResultRecord ResultRecord::from_json(const ordered_json& j, const std::string& file, int line) {
  ResultRecord r;
  const std::string problem = from_json(j, r);
  if (!problem.empty()) throw InputError(file, "line " + std::to_string(line), problem);
  return r;
}

bool ResultRecord::operator==(const ResultRecord& o) const {
  return scene_id == o.scene_id && episode_id == o.episode_id && task == o.task &&
         category == o.category && bin == o.bin && bin_group == o.bin_group &&
         measures == o.measures && agent_error == o.agent_error && trajectory == o.trajectory;
}

std::string parse_result_line(std::string_view text, ResultRecord& out, bool keep_trajectory) {
  const ordered_json j = ordered_json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return "not valid JSON";
  return ResultRecord::from_json(j, out, keep_trajectory);
}

bool read_result_lines(const fs::path& file, PartialLastLine partial, bool keep_trajectories,
                       const std::function<void(ResultLine&)>& visit) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  const std::string bytes = read_file(file);
  const std::string_view all(bytes);
  size_t pos = 0;
  int number = 0;
  while (pos < all.size()) {
    size_t nl = all.find('\n', pos);
    ++number;
    if (nl == std::string_view::npos) {
      if (partial == PartialLastLine::Drop) return true;
      nl = all.size();
    }
    std::string_view text = all.substr(pos, nl - pos);
    pos = nl + 1;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (text.find_first_not_of(" \t") == std::string_view::npos) continue;
    ResultLine line;
    line.number = number;
    line.text = text;
    line.problem = parse_result_line(text, line.record, keep_trajectories);
    visit(line);
  }
  return false;
}

std::vector<ResultRecord> read_result_records(const fs::path& file, bool keep_trajectories) {
  std::vector<ResultRecord> out;
  read_result_lines(file, PartialLastLine::Drop, keep_trajectories, [&](ResultLine& line) {
    if (!line.problem.empty())
      throw InputError(file.string(), "line " + std::to_string(line.number), line.problem);
    out.push_back(std::move(line.record));
  });
  return out;
}

}  // namespace beyond
