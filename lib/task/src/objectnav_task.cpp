#include <beyond/core/error.hpp>
#include <beyond/core/parallel.hpp>
#include <beyond/task/objectnav_task.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

namespace beyond {

GoalSet make_goal_set(const std::string& key, const std::vector<ObjectGoal>& goals) {
  GoalSet s;
  s.key = key;
  for (const ObjectGoal& g : goals) {
    const int index = static_cast<int>(s.object_ids.size());
    s.object_ids.push_back(g.object_id);
    s.object_centres.push_back(g.position.cast<float>());
    for (const ViewPoint& vp : g.view_points) {
      s.view_points.push_back(vp.position.cast<float>());
      s.view_point_object.push_back(index);
    }
  }
  return s;
}

GoalField::GoalField(const TriMesh& walkable, GoalSet goal_set, const GeodesicOptions& options)
    : goals(std::move(goal_set)), field(walkable, goals.view_points, options) {}

struct GoalFields::Entry {
  GoalSet goals;
  mutable std::mutex mutex;
  mutable std::shared_ptr<const GoalField> field;
};

GoalFields::GoalFields(const TriMesh& walkable, const EpisodeDataset& dataset,
                       const std::string& scene_id, const GeodesicOptions& options)
    : mesh_(walkable), options_(options) {
  const std::string prefix = scene_id.empty() ? "" : scene_basename(scene_id) + "_";
  for (const auto& [key, goals] : dataset.goals_by_category) {
    if (!prefix.empty() && key.compare(0, prefix.size(), prefix) != 0) continue;
    auto e = std::make_unique<Entry>();
    e->goals = make_goal_set(key, goals);
    entries_.emplace(key, std::move(e));
  }
}

GoalFields::~GoalFields() = default;

std::shared_ptr<const GoalField> GoalFields::get(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  const Entry& e = *it->second;
  std::lock_guard<std::mutex> lock(e.mutex);
  if (!e.field) e.field = std::make_shared<const GoalField>(mesh_, e.goals, options_);
  return e.field;
}

std::shared_ptr<const GoalField> GoalFields::for_episode(const Episode& episode) const {
  return get(goals_key(episode.scene_id, episode.object_category));
}

void GoalFields::build(const std::vector<std::string>& keys) const {
  const std::vector<std::string> todo = keys.empty() ? this->keys() : keys;
  beyond::parallel_for_each_index(size_t{0}, todo.size(), [&](size_t i) { get(todo[i]); });
}

std::vector<std::string> GoalFields::keys() const {
  std::vector<std::string> k;
  k.reserve(entries_.size());
  for (const auto& [key, e] : entries_) k.push_back(key);
  return k;
}

std::size_t GoalFields::built() const {
  std::size_t n = 0;
  for (const auto& [key, e] : entries_) {
    std::lock_guard<std::mutex> lock(e->mutex);
    if (e->field) ++n;
  }
  return n;
}

ObjectBoxes object_boxes(const Scene& scene) {
  ObjectBoxes boxes;
  for (const SceneObject& o : scene.objects) boxes[o.id] = o.box;
  return boxes;
}

// ---------------------------------------------------------------------------------------------

NavTask::NavTask(const NavMesh& navmesh, const TaskConfig& config)
    : config_(config), sim_(navmesh, config.actions) {
  config_.validate();
}

NavTask::~NavTask() = default;

void NavTask::track_distance() {
  current_ = goal_distance(sim_.state().position);
  if (current_.ok() && std::isfinite(current_.distance)) last_ok_distance_ = current_.distance;
}

bool NavTask::reset(const Episode& episode) {
  reset_ = true;
  done_ = false;
  stop_called_ = false;
  visible_at_stop_ = false;
  steps_ = 0;
  collisions_ = 0;
  fto_ = -1;
  path_length_ = 0.0;
  last_ = StepResult{};
  d_init_ = 0.0;
  last_ok_distance_ = 0.0;
  current_ = GeodesicResult{};

  const ResetResult placed =
      sim_.reset(episode.start_position.cast<float>(), yaw_from_quat_xyzw(episode.start_rotation));
  start_ = sim_.state();
  InvalidReason reason = prepare(episode);
  track_distance();
  if (reason == InvalidReason::None && !placed.on_navmesh) reason = InvalidReason::StartOffNavmesh;
  if (reason == InvalidReason::None) {
    if (current_.status == GeodesicResult::Status::OffMesh)
      reason = InvalidReason::StartOffGoalMesh;
    else if (current_.status == GeodesicResult::Status::Unreachable)
      reason = InvalidReason::GoalUnreachable;
    else if (!std::isfinite(current_.distance))
      reason = InvalidReason::DInitNotFinite;
    else if (!(current_.distance > 0.0))
      reason = InvalidReason::DInitZero;
  }
  if (reason == InvalidReason::None) d_init_ = current_.distance;
  last_ok_distance_ = d_init_;
  invalid_reason_ = reason;
  return reason == InvalidReason::None;
}

void NavTask::observe(bool target_visible) {
  if (!reset_) throw Error("navigation task: observe() before reset()");
  if (target_visible && fto_ < 0) fto_ = steps_;
}

bool NavTask::step(Action action, bool target_visible) {
  if (!reset_) throw Error("navigation task: step() before reset()");
  if (done_) throw Error("navigation task: step() after the end of the episode");
  observe(target_visible);
  if (action == Action::Stop) {
    stop_called_ = true;
    visible_at_stop_ = target_visible;
    last_ = StepResult{};
  } else {
    last_ = sim_.step(action);
    path_length_ += last_.moved;
    if (last_.collided) ++collisions_;
    if (last_.moved > 0.0) track_distance();
  }
  ++steps_;
  if (stop_called_ || steps_ >= config_.max_episode_steps) done_ = true;
  return done_;
}

GeodesicResult NavTask::distance_to_goal() const {
  return current_;
}

bool NavTask::stop_success() const {
  if (config_.success_criterion == SuccessCriterion::ViewPoints)
    return current_.ok() && current_.distance < episode_success_distance();
  if (!sim_.on_navmesh()) return false;
  if (config_.object_radius_requires_visible && !visible_at_stop_) return false;
  const std::optional<double> d = object_distance(sim_.state().position);
  return d && *d < config_.object_radius;
}

EpisodeMeasures NavTask::measures() const {
  EpisodeMeasures m;
  m.valid = reset_ && invalid_reason_ == InvalidReason::None;
  m.invalid_reason = invalid_reason_;
  m.stop_called = stop_called_;
  m.steps = steps_;
  m.collisions = collisions_;
  m.path_length = std::isfinite(path_length_) ? path_length_ : 0.0;
  m.fto = fto_;
  m.distance_to_goal_status = current_.status;
  if (!m.valid) return m;
  m.d_init = d_init_;
  m.distance_to_goal = current_.ok() ? current_.distance : last_ok_distance_;
  const bool success = stop_called_ && stop_success();
  m.success = success ? 1.0 : 0.0;
  m.spl = spl_value(success, m.d_init, m.path_length);
  m.softspl = softspl_value(m.distance_to_goal, m.d_init, m.path_length);
  return m;
}

// ---------------------------------------------------------------------------------------------

ObjectNavTask::ObjectNavTask(const NavMesh& navmesh, const GoalFields& fields,
                             const TaskConfig& config, ObjectBoxes boxes)
    : NavTask(navmesh, config), fields_(&fields), boxes_(std::move(boxes)) {}

InvalidReason ObjectNavTask::prepare(const Episode& episode) {
  goal_ = fields_->for_episode(episode);
  goal_boxes_.clear();
  if (!goal_ || goal_->goals.view_points.empty()) return InvalidReason::NoGoal;
  for (size_t i = 0; i < goal_->goals.object_ids.size(); ++i) {
    const auto it = boxes_.find(goal_->goals.object_ids[i]);
    if (it != boxes_.end() && !it->second.empty()) {
      goal_boxes_.push_back(it->second);
    } else {
      const Vec3f& c = goal_->goals.object_centres[i];
      goal_boxes_.emplace_back(c, c);
    }
  }
  return InvalidReason::None;
}

GeodesicResult ObjectNavTask::goal_distance(const Vec3f& p) const {
  if (!goal_) {
    GeodesicResult r;
    r.status = GeodesicResult::Status::Unreachable;
    return r;
  }
  return goal_->field.distance(p);
}

std::optional<Vec3d> ObjectNavTask::goal_source_point(int source) const {
  if (!goal_) return std::nullopt;
  return goal_->field.source_point(source);
}

std::optional<double> ObjectNavTask::object_distance(const Vec3f& p) const {
  std::optional<double> best;
  for (const Aabb& b : goal_boxes_) {
    const double d = body_to_box_distance(p, config().agent_height, b);
    if (std::isfinite(d) && (!best || d < *best)) best = d;
  }
  return best;
}

// ---------------------------------------------------------------------------------------------

struct PointGoalFields::Entry {
  std::mutex mutex;
  std::weak_ptr<const GeodesicField> field;
};

PointGoalFields::PointGoalFields(const TriMesh& walkable, const GeodesicOptions& options)
    : mesh_(walkable), options_(options) {}

PointGoalFields::~PointGoalFields() = default;

std::shared_ptr<const GeodesicField> PointGoalFields::get(const Vec3f& goal) const {
  std::array<uint32_t, 3> key{};
  for (int i = 0; i < 3; ++i) {
    const float v = goal[i] == 0.0f ? 0.0f : goal[i];  // -0 and +0 are one point
    std::memcpy(&key[static_cast<size_t>(i)], &v, sizeof v);
  }
  std::shared_ptr<Entry> e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<Entry>& slot = entries_[key];
    if (!slot) slot = std::make_shared<Entry>();
    e = slot;
  }
  std::lock_guard<std::mutex> lock(e->mutex);
  if (std::shared_ptr<const GeodesicField> f = e->field.lock()) return f;
  auto f = std::make_shared<const GeodesicField>(mesh_, std::vector<Vec3f>{goal}, options_);
  e->field = f;
  std::lock_guard<std::mutex> count(mutex_);
  ++builds_;
  return f;
}

std::size_t PointGoalFields::builds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return builds_;
}

PointNavTask::PointNavTask(const NavMesh& navmesh, const TriMesh& walkable,
                           const TaskConfig& config)
    : NavTask(navmesh, config),
      own_fields_(std::make_unique<PointGoalFields>(walkable)),
      fields_(own_fields_.get()) {}

PointNavTask::PointNavTask(const NavMesh& navmesh, const PointGoalFields& fields,
                           const TaskConfig& config)
    : NavTask(navmesh, config), fields_(&fields) {}

InvalidReason PointNavTask::prepare(const Episode& episode) {
  goal_point_.reset();
  goal_radius_.reset();
  // The previous field is let go only after the new one is taken: an episode with the same goal
  // point reuses it from the cache.
  std::shared_ptr<const GeodesicField> previous = std::move(field_);
  field_.reset();
  if (episode.goals.empty()) return InvalidReason::NoGoal;
  const Vec3f goal = episode.goals.front().position.cast<float>();
  goal_point_ = goal;
  goal_radius_ = episode.goals.front().radius;
  // Habitat measures to the goal snapped onto the navmesh (its path queries snap both ends).
  const std::optional<Vec3f> snapped = simulator().query().snap(goal);
  if (!snapped) return InvalidReason::GoalOffMesh;
  field_ = fields_->get(*snapped);
  if (field_->sources_located() == 0) return InvalidReason::GoalOffMesh;
  return InvalidReason::None;
}

GeodesicResult PointNavTask::goal_distance(const Vec3f& p) const {
  if (!field_) {
    GeodesicResult r;
    r.status = GeodesicResult::Status::Unreachable;
    return r;
  }
  return field_->distance(p);
}

std::optional<Vec3d> PointNavTask::goal_source_point(int source) const {
  if (!field_) return std::nullopt;
  return field_->source_point(source);
}

std::optional<double> PointNavTask::object_distance(const Vec3f& p) const {
  if (!goal_point_) return std::nullopt;
  return body_to_box_distance(p, config().agent_height, Aabb(*goal_point_, *goal_point_));
}

double PointNavTask::episode_success_distance() const {
  if (config().use_episode_radius && goal_radius_ && std::isfinite(*goal_radius_) &&
      *goal_radius_ > 0.0)
    return *goal_radius_;
  return config().success_distance;
}

}  // namespace beyond
