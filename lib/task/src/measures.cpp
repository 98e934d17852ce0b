#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/params.hpp>
#include <beyond/task/measures.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace beyond {

namespace {

double finite_or_zero(double v) {
  return std::isfinite(v) ? v : 0.0;
}

struct ReasonName {
  InvalidReason reason;
  const char* name;
};
const ReasonName kReasonNames[] = {
    {InvalidReason::None, ""},
    {InvalidReason::NotReset, "not_reset"},
    {InvalidReason::NoGoal, "no_goal"},
    {InvalidReason::GoalOffMesh, "goal_off_mesh"},
    {InvalidReason::StartOffNavmesh, "start_off_navmesh"},
    {InvalidReason::StartOffGoalMesh, "start_off_goal_mesh"},
    {InvalidReason::GoalUnreachable, "goal_unreachable"},
    {InvalidReason::DInitZero, "d_init_zero"},
    {InvalidReason::DInitNotFinite, "d_init_not_finite"},
    {InvalidReason::AgentFailed, "agent_failed"},
};

std::string quoted(const char* key) {
  return std::string("\"") + key + "\"";
}

/// A finite number field; "" when fine, else the problem.
std::string get_number(const ordered_json& j, const char* key, double& out) {
  const auto it = j.find(key);
  if (it == j.end()) return "missing " + quoted(key);
  if (!it->is_number()) return quoted(key) + " is not a number";
  out = it->get<double>();
  if (!std::isfinite(out)) return quoted(key) + " is not finite";
  return "";
}

std::string get_int(const ordered_json& j, const char* key, int& out) {
  double v = 0;
  const std::string e = get_number(j, key, v);
  if (!e.empty()) return e;
  if (v != std::floor(v) || std::fabs(v) > 2e9) return quoted(key) + " is not an integer";
  out = static_cast<int>(v);
  return "";
}

/// An optional string field: `out` is left alone when the key is absent or null.
std::string get_optional_text(const ordered_json& j, const char* key, std::string& out) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return "";
  if (!it->is_string()) return quoted(key) + " is not a string";
  out = it->get<std::string>();
  return "";
}

}  // namespace

const char* to_string(InvalidReason reason) {
  for (const ReasonName& r : kReasonNames)
    if (r.reason == reason) return r.name;
  return "";
}

std::optional<InvalidReason> parse_invalid_reason(std::string_view text) {
  for (const ReasonName& r : kReasonNames)
    if (text == r.name) return r.reason;
  return std::nullopt;
}

const char* to_string(SuccessCriterion c) {
  switch (c) {
    case SuccessCriterion::ViewPoints:
      return "view_points";
    case SuccessCriterion::ObjectRadius:
      return "object_radius";
  }
  return "view_points";
}

SuccessCriterion success_criterion_from_string(const std::string& name) {
  if (name == "view_points") return SuccessCriterion::ViewPoints;
  if (name == "object_radius") return SuccessCriterion::ObjectRadius;
  throw UsageError("unknown success criterion \"" + name +
                   "\" (valid: view_points, object_radius)");
}

TaskConfig TaskConfig::objectnav() {
  return TaskConfig{};
}

TaskConfig TaskConfig::pointnav() {
  TaskConfig c;
  c.success_distance = 0.2;
  return c;
}

const ParamTable<TaskConfig>& task_config_params() {
  using C = TaskConfig;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const ParamTable<C> t =
      ParamTable<C>()
          .integer("max_episode_steps", &C::max_episode_steps, 1, 1000000000, "actions",
                   "the episode ends after this many actions (STOP counts)")
          .number("success_distance", &C::success_distance, 0, kInf, "m",
                  "success: STOP within this distance (ObjectNav 0.1, PointNav 0.2)", true, true)
          .number("object_radius", &C::object_radius, 0, kInf, "m",
                  "the object_radius criterion's r", true, true)
          .number("agent_height", &C::agent_height, 0, kInf, "m",
                  "body segment height for object_radius", false, true)
          .boolean("object_radius_requires_visible", &C::object_radius_requires_visible,
                   "object_radius: the target must be seen at the STOP step")
          .boolean("use_episode_radius", &C::use_episode_radius,
                   "PointNav: the goal's radius as the success distance when set");
  return t;
}

void TaskConfig::validate(const std::string& source) const {
  task_config_params().validate(*this, source, "");
  actions.validate(source + ": actions");
}

bool TaskConfig::operator==(const TaskConfig& o) const {
  return max_episode_steps == o.max_episode_steps && success_distance == o.success_distance &&
         success_criterion == o.success_criterion && object_radius == o.object_radius &&
         agent_height == o.agent_height &&
         object_radius_requires_visible == o.object_radius_requires_visible &&
         use_episode_radius == o.use_episode_radius && actions == o.actions;
}

json to_json(const TaskConfig& c) {
  return {{"max_episode_steps", c.max_episode_steps},
          {"success_distance", c.success_distance},
          {"success_criterion", to_string(c.success_criterion)},
          {"object_radius", c.object_radius},
          {"agent_height", c.agent_height},
          {"object_radius_requires_visible", c.object_radius_requires_visible},
          {"use_episode_radius", c.use_episode_radius},
          {"actions", to_json(c.actions)}};
}

TaskConfig task_config_from_json(const json& j, const std::string& source) {
  const json scalars =
      task_config_params().table_part(j, source, "", {"success_criterion", "actions"});
  TaskConfig c = task_config_params().parse(scalars, source, "");
  if (j.contains("success_criterion")) {
    const std::string name = params_detail::read_choice(
        j["success_criterion"], source, "success_criterion", {"view_points", "object_radius"});
    c.success_criterion = success_criterion_from_string(name);
  }
  if (j.contains("actions")) c.actions = action_spec_from_json(j["actions"], source + ": actions");
  c.validate(source);
  return c;
}

const char* to_string(GeodesicResult::Status s) {
  switch (s) {
    case GeodesicResult::Status::Ok:
      return "ok";
    case GeodesicResult::Status::Unreachable:
      return "unreachable";
    case GeodesicResult::Status::OffMesh:
      return "off_mesh";
  }
  return "off_mesh";
}

std::optional<GeodesicResult::Status> parse_geodesic_status(std::string_view text) {
  for (const auto s : {GeodesicResult::Status::Ok, GeodesicResult::Status::Unreachable,
                       GeodesicResult::Status::OffMesh})
    if (text == to_string(s)) return s;
  return std::nullopt;
}

bool EpisodeMeasures::operator==(const EpisodeMeasures& o) const {
  return valid == o.valid && invalid_reason == o.invalid_reason && stop_called == o.stop_called &&
         success == o.success && spl == o.spl && softspl == o.softspl &&
         distance_to_goal == o.distance_to_goal &&
         distance_to_goal_status == o.distance_to_goal_status && path_length == o.path_length &&
         steps == o.steps && collisions == o.collisions && d_init == o.d_init && fto == o.fto;
}

ordered_json measures_to_json(const EpisodeMeasures& m) {
  ordered_json j = ordered_json::object();
  j["valid"] = m.valid;
  j["invalid_reason"] = to_string(m.invalid_reason);
  j["stop_called"] = m.stop_called;
  j["success"] = finite_or_zero(m.success);
  j["spl"] = finite_or_zero(m.spl);
  j["softspl"] = finite_or_zero(m.softspl);
  j["distance_to_goal"] = finite_or_zero(m.distance_to_goal);
  j["distance_to_goal_status"] = to_string(m.distance_to_goal_status);
  j["path_length"] = finite_or_zero(m.path_length);
  j["steps"] = m.steps;
  j["collisions"] = m.collisions;
  j["d_init"] = finite_or_zero(m.d_init);
  j["fto"] = m.fto;
  return j;
}

std::string measures_from_json(const ordered_json& j, EpisodeMeasures& m) {
  if (!j.is_object()) return "not a JSON object";
  const auto valid = j.find("valid");
  if (valid == j.end() || !valid->is_boolean()) return "missing or non-boolean \"valid\"";
  m.valid = valid->get<bool>();
  std::string e, text;
  if (!(e = get_optional_text(j, "invalid_reason", text)).empty()) return e;
  const std::optional<InvalidReason> reason = parse_invalid_reason(text);
  if (!reason) return "\"invalid_reason\" is not a known reason (\"" + text + "\")";
  m.invalid_reason = *reason;
  const auto stop = j.find("stop_called");
  m.stop_called = false;
  if (stop != j.end() && !stop->is_null()) {
    if (!stop->is_boolean()) return "\"stop_called\" is not a boolean";
    m.stop_called = stop->get<bool>();
  }
  text = to_string(GeodesicResult::Status::Ok);
  if (!(e = get_optional_text(j, "distance_to_goal_status", text)).empty()) return e;
  const auto status = parse_geodesic_status(text);
  if (!status) return "\"distance_to_goal_status\" is not ok, unreachable or off_mesh";
  m.distance_to_goal_status = *status;
  for (const auto& [key, out] :
       {std::make_pair("success", &m.success), std::make_pair("spl", &m.spl),
        std::make_pair("softspl", &m.softspl),
        std::make_pair("distance_to_goal", &m.distance_to_goal),
        std::make_pair("path_length", &m.path_length), std::make_pair("d_init", &m.d_init)})
    if (!(e = get_number(j, key, *out)).empty()) return e;
  for (const auto& [key, out] :
       {std::make_pair("steps", &m.steps), std::make_pair("collisions", &m.collisions),
        std::make_pair("fto", &m.fto)})
    if (!(e = get_int(j, key, *out)).empty()) return e;
  if (m.success != 0.0 && m.success != 1.0) return "\"success\" is neither 0 nor 1";
  return "";
}

double spl_value(bool success, double d_init, double path_length) {
  if (!success || !(std::isfinite(d_init) && d_init > 0.0) || !std::isfinite(path_length))
    return 0.0;
  return d_init / std::max(d_init, path_length);
}

double softspl_value(double d_final, double d_init, double path_length) {
  if (!(std::isfinite(d_init) && d_init > 0.0) || !std::isfinite(path_length) ||
      !std::isfinite(d_final))
    return 0.0;
  const double progress = std::max(0.0, 1.0 - d_final / d_init);
  return progress * (d_init / std::max(d_init, path_length));
}

double body_to_box_distance(const Vec3f& position, double agent_height, const Aabb& box) {
  if (box.empty()) return std::numeric_limits<double>::infinity();
  const Vec3d p = position.cast<double>();
  const Vec3d lo = box.lo.cast<double>(), hi = box.hi.cast<double>();
  const double dx = std::max({lo.x() - p.x(), p.x() - hi.x(), 0.0});
  const double dz = std::max({lo.z() - p.z(), p.z() - hi.z(), 0.0});
  // Vertical gap between the body segment [y, y + h] and the box's [lo.y, hi.y].
  const double dy = std::max({lo.y() - (p.y() + agent_height), p.y() - hi.y(), 0.0});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace beyond
