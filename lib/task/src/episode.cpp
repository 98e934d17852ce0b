#include <beyond/task/episode.hpp>
#include <beyond/task/scene_path.hpp>

#include <cmath>

namespace beyond {

namespace {
std::optional<double> info_number(const ordered_json& info, const char* key) {
  if (!info.is_object()) return std::nullopt;
  auto it = info.find(key);
  if (it == info.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}
}  // namespace

bool ViewPoint::operator==(const ViewPoint& o) const {
  return position == o.position && rotation == o.rotation && iou == o.iou &&
         agent_state_extra == o.agent_state_extra && extra == o.extra;
}

bool ObjectGoal::operator==(const ObjectGoal& o) const {
  return position == o.position && radius == o.radius && object_id == o.object_id &&
         object_name == o.object_name && object_category == o.object_category &&
         room_id == o.room_id && room_name == o.room_name && view_points == o.view_points &&
         extra == o.extra;
}

bool PointGoal::operator==(const PointGoal& o) const {
  return position == o.position && radius == o.radius && extra == o.extra;
}

std::optional<double> Episode::geodesic_distance() const {
  return info_number(info, "geodesic_distance");
}

std::optional<double> Episode::euclidean_distance() const {
  return info_number(info, "euclidean_distance");
}

bool Episode::operator==(const Episode& o) const {
  return episode_id == o.episode_id && scene_id == o.scene_id &&
         start_position == o.start_position && start_rotation == o.start_rotation &&
         object_category == o.object_category && goals == o.goals && info == o.info &&
         start_room == o.start_room && shortest_paths == o.shortest_paths && extra == o.extra;
}

const std::vector<ObjectGoal>* EpisodeDataset::goals_for(const Episode& episode) const {
  return goals_by_category.find(goals_key(episode.scene_id, episode.object_category));
}

bool EpisodeDataset::operator==(const EpisodeDataset& o) const {
  return task == o.task && episodes == o.episodes && goals_by_category == o.goals_by_category &&
         category_to_task_category_id == o.category_to_task_category_id &&
         category_to_scene_annotation_category_id == o.category_to_scene_annotation_category_id &&
         legacy_mp3d_key == o.legacy_mp3d_key && extra == o.extra;
}

const char* task_name(EpisodeDataset::Task task) {
  return task == EpisodeDataset::Task::ObjectNav ? "ObjectNav" : "PointNav";
}

std::string scene_basename(const std::string& scene_id) {
  const size_t slash = scene_id.find_last_of("/\\");
  return slash == std::string::npos ? scene_id : scene_id.substr(slash + 1);
}

std::string scene_name(const std::string& scene_id) {
  const std::string base = scene_basename(scene_id);
  const size_t dot = base.find('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

fs::path scene_path(const fs::path& scenes_dir, const std::string& scene_id) {
  static const std::string prefix = "data/scene_datasets/";
  const bool strip = scene_id.compare(0, prefix.size(), prefix) == 0;
  return scenes_dir / (strip ? scene_id.substr(prefix.size()) : scene_id);
}

std::string goals_key(const std::string& scene_id, const std::string& category) {
  return scene_basename(scene_id) + "_" + category;
}

}  // namespace beyond
