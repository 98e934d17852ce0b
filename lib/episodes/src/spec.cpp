#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/episodes/spec.hpp>

#include <algorithm>
#include <set>

namespace beyond {

namespace {

void reject_unknown_keys(const JsonField& f, const std::set<std::string>& known) {
  if (!f.value().is_object()) f.fail("expected an object");
  for (auto it = f.value().begin(); it != f.value().end(); ++it)
    if (!known.count(it.key()))
      throw InputError(f.file(), f.path().empty() ? it.key() : f.path() + "." + it.key(),
                       "unknown key");
}

}  // namespace

EpisodeSpec EpisodeSpec::from_json_file(const fs::path& path) {
  return from_json(read_json(path), path.string());
}

EpisodeSpec EpisodeSpec::from_json(const json& j, const std::string& source) {
  JsonField root(j, source);
  reject_unknown_keys(
      root, {"format", "description", "task", "agent", "classes", "episodes_per_class",
             "success_distance", "same_floor_max_dy", "min_island_radius", "max_retries",
             "episodes_per_set", "starts_per_goal", "max_goal_retries", "view_points", "bins"});
  EpisodeSpec s;
  if (root.has("format") && root["format"].as_string() != "beyond-episode-spec/1")
    root["format"].fail("unsupported format (expected beyond-episode-spec/1)");
  s.task = root.get_or<std::string>("task", s.task);
  s.agent = root.get_or<std::string>("agent", s.agent);
  if (root.has("classes") || s.task == "objectnav") {  // PointNav specs may leave them out
    const JsonField classes = root["classes"];
    if (!classes.value().is_array()) classes.fail("expected an array of class names");
    for (size_t i = 0; i < classes.size(); ++i) s.classes.push_back(classes[i].as_string());
  }
  s.episodes_per_class = root.get_or<int>("episodes_per_class", s.episodes_per_class);
  s.success_distance = root.get_or<double>("success_distance", s.success_distance);
  s.same_floor_max_dy = root.get_or<double>("same_floor_max_dy", s.same_floor_max_dy);
  s.min_island_radius = root.get_or<double>("min_island_radius", s.min_island_radius);
  s.max_retries = root.get_or<int>("max_retries", s.max_retries);
  s.episodes_per_set = root.get_or<int>("episodes_per_set", s.episodes_per_set);
  s.starts_per_goal = root.get_or<int>("starts_per_goal", s.starts_per_goal);
  s.max_goal_retries = root.get_or<int>("max_goal_retries", s.max_goal_retries);
  if (root.has("view_points")) {
    const JsonField v = root["view_points"];
    reject_unknown_keys(v, {"grid", "max_distance", "visibility_samples", "min_iou"});
    s.view_points.grid = v.get_or<double>("grid", s.view_points.grid);
    s.view_points.max_distance = v.get_or<double>("max_distance", s.view_points.max_distance);
    s.view_points.visibility_samples =
        v.get_or<int>("visibility_samples", s.view_points.visibility_samples);
    s.view_points.min_iou = v.get_or<double>("min_iou", s.view_points.min_iou);
  }
  const JsonField bins = root["bins"];
  if (!bins.value().is_array()) bins.fail("expected an array of bins");
  for (size_t i = 0; i < bins.size(); ++i) {
    const JsonField b = bins[i];
    reject_unknown_keys(b, {"name", "description", "geodesic_min", "geodesic_max", "min_ratio",
                            "stop_must_fail", "group"});
    EpisodeBin bin;
    bin.name = b["name"].as_string();
    bin.geodesic_min = b["geodesic_min"].as_double();
    bin.geodesic_max = b["geodesic_max"].as_double();
    if (b.has("min_ratio") && !b.value()["min_ratio"].is_null())
      bin.min_ratio = b["min_ratio"].as_double();
    bin.stop_must_fail = b.get_or<bool>("stop_must_fail", false);
    bin.group = b.get_or<std::string>("group", bin.group);
    s.bins.push_back(bin);
  }
  s.validate(source);
  return s;
}

void EpisodeSpec::validate(const std::string& source) const {
  if (task != "objectnav" && task != "pointnav")
    throw InputError(source, "task", "must be \"objectnav\" or \"pointnav\", not \"" + task + "\"");
  if (classes.empty() && task == "objectnav") throw InputError(source, "classes", "is empty");
  for (size_t i = 0; i < classes.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (classes[i] == classes[k])
        throw InputError(source, "classes[" + std::to_string(i) + "]",
                         "duplicate class \"" + classes[i] + "\"");
  if (episodes_per_class < 1 || episodes_per_class > 1000000)
    throw InputError(source, "episodes_per_class", "must be in [1, 1000000]");
  if (!(success_distance > 0)) throw InputError(source, "success_distance", "must be > 0");
  if (!(same_floor_max_dy > 0)) throw InputError(source, "same_floor_max_dy", "must be > 0");
  if (!(min_island_radius >= 0)) throw InputError(source, "min_island_radius", "must be >= 0");
  if (max_retries < 1) throw InputError(source, "max_retries", "must be >= 1");
  if (episodes_per_set < 0 || episodes_per_set > 100000000)
    throw InputError(source, "episodes_per_set", "must be in [0, 100000000] (0 = derived)");
  if (starts_per_goal < 1 || starts_per_goal > 100000)
    throw InputError(source, "starts_per_goal", "must be in [1, 100000]");
  if (max_goal_retries < 1) throw InputError(source, "max_goal_retries", "must be >= 1");
  if (!(view_points.grid >= 0.01 && view_points.grid <= 1.0))
    throw InputError(source, "view_points.grid", "must be in [0.01, 1] m");
  if (!(view_points.max_distance > 0))
    throw InputError(source, "view_points.max_distance", "must be > 0");
  if (view_points.visibility_samples < 1)
    throw InputError(source, "view_points.visibility_samples", "must be >= 1");
  if (!(view_points.min_iou >= 0 && view_points.min_iou < 1))
    throw InputError(source, "view_points.min_iou", "must be in [0, 1)");
  if (bins.empty()) throw InputError(source, "bins", "is empty");
  for (size_t i = 0; i < bins.size(); ++i) {
    const EpisodeBin& b = bins[i];
    const std::string f = "bins[" + std::to_string(i) + "]";
    if (b.name.empty() || b.name.find_first_of("/\\ ") != std::string::npos)
      throw InputError(source, f + ".name", "must be a non-empty folder name");
    if (!(b.geodesic_min >= 0)) throw InputError(source, f + ".geodesic_min", "must be >= 0");
    if (!(b.geodesic_max > b.geodesic_min))
      throw InputError(source, f, "is empty: geodesic_max must be greater than geodesic_min");
    if (b.min_ratio && !(*b.min_ratio >= 1.0))
      throw InputError(source, f + ".min_ratio",
                       "must be >= 1 (geodesic is never shorter than euclidean)");
    for (size_t k = 0; k < i; ++k) {
      const EpisodeBin& o = bins[k];
      if (o.name == b.name)
        throw InputError(source, f + ".name", "duplicate bin name \"" + b.name + "\"");
      if (o.group == b.group && b.geodesic_min < o.geodesic_max && o.geodesic_min < b.geodesic_max)
        throw InputError(source, f,
                         "overlaps bin \"" + o.name + "\" of group \"" + b.group +
                             "\" (put deliberately overlapping sets in different groups)");
    }
  }
}

int EpisodeSpec::pointnav_episodes_per_set() const {
  if (episodes_per_set > 0) return episodes_per_set;
  const long long n =
      static_cast<long long>(episodes_per_class) * std::max<long long>(1, classes.size());
  return static_cast<int>(std::min<long long>(n, 100000000));
}

json EpisodeSpec::to_json() const {
  json jb = json::array();
  for (const auto& b : bins) {
    json x = {{"name", b.name},
              {"geodesic_min", b.geodesic_min},
              {"geodesic_max", b.geodesic_max},
              {"min_ratio", b.min_ratio ? json(*b.min_ratio) : json(nullptr)},
              {"stop_must_fail", b.stop_must_fail},
              {"group", b.group}};
    jb.push_back(x);
  }
  return {{"format", "beyond-episode-spec/1"},
          {"task", task},
          {"agent", agent},
          {"classes", classes},
          {"episodes_per_class", episodes_per_class},
          {"success_distance", success_distance},
          {"same_floor_max_dy", same_floor_max_dy},
          {"min_island_radius", min_island_radius},
          {"max_retries", max_retries},
          {"episodes_per_set", episodes_per_set},
          {"starts_per_goal", starts_per_goal},
          {"max_goal_retries", max_goal_retries},
          {"view_points",
           {{"grid", view_points.grid},
            {"max_distance", view_points.max_distance},
            {"visibility_samples", view_points.visibility_samples},
            {"min_iou", view_points.min_iou}}},
          {"bins", jb}};
}

}  // namespace beyond
