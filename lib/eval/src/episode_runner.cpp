// One scene's shared state, the workers and one episode (stages.hpp).
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/eval/stages.hpp>
#include <beyond/scene/dataset_config.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/habitat_io.hpp>

#include <tbb/task_arena.h>

#include <algorithm>
#include <optional>
#include <set>
#include <tuple>

namespace beyond {

namespace {

/// The PointNav goal point of an episode, as a sortable key (no goal first).
std::tuple<bool, double, double, double> goal_point_key(const Episode* e) {
  if (e->goals.empty()) return {false, 0.0, 0.0, 0.0};
  const Vec3d& p = e->goals[0].position;
  return {true, p.x(), p.y(), p.z()};
}

/// Per semantic label of the scene: 1 when it counts as the episode's target category.
std::vector<char> target_labels(const EvalScene& scene, const EvalContext& ctx, const Episode& ep) {
  std::vector<char> is_target(scene.goal_of_category.size(), 0);
  if (ctx.task == EpisodeDataset::Task::PointNav) return is_target;
  const GoalCategory* target = ctx.table.find(ep.object_category);
  for (size_t c = 0; c < is_target.size(); ++c)
    is_target[c] = target != nullptr ? scene.goal_of_category[c] == target
                                     : scene.look->categories()[c] == ep.object_category;
  return is_target;
}

EpisodeInfo episode_info(const NavTask& task, const EvalScene& scene, const EvalContext& ctx,
                         const Episode& ep, std::vector<char> is_target) {
  EpisodeInfo info;
  info.target_category = ep.object_category;
  info.sensor = ctx.options.sensor;
  info.actions = ctx.config.actions;
  info.task = to_string(ctx.task);
  info.success_distance = task.success_distance();
  info.semantic_labels = &scene.look->categories();
  info.target_labels = std::move(is_target);
  if (ctx.task == EpisodeDataset::Task::ObjectNav) {
    const int64_t* id =
        ctx.category_ids != nullptr ? ctx.category_ids->find(ep.object_category) : nullptr;
    const GoalCategory* goal = ctx.table.find(ep.object_category);
    info.target_category_id = id != nullptr ? *id : goal != nullptr ? goal->task_id : -1;
  }
  return info;
}

bool target_in_view(const Frame& frame, const std::vector<char>& is_target) {
  for (int32_t c : frame.category)
    if (c >= 0 && is_target[static_cast<size_t>(c)]) return true;
  return false;
}

/// The record of a finished episode: its ids, task, category, bin and bin group, and `m`.
ResultRecord record_of(const Episode& ep, EpisodeDataset::Task task, const EpisodeMeasures& m) {
  ResultRecord r;
  r.scene_id = ep.scene_id;
  r.episode_id = ep.episode_id;
  r.task = task;
  r.category = ep.object_category;
  if (ep.info.is_object()) {
    const auto bin = ep.info.find("bin");
    if (bin != ep.info.end() && bin->is_string()) r.bin = bin->get<std::string>();
    const auto group = ep.info.find("bin_group");
    if (group != ep.info.end() && group->is_string()) r.bin_group = group->get<std::string>();
  }
  r.measures = m;
  return r;
}

/// An episode the agent failed (AgentFailure): invalid, with the failure's message.
void mark_agent_failed(ResultRecord& r, const std::string& what) {
  EpisodeMeasures& m = r.measures;
  m.valid = false;
  m.invalid_reason = InvalidReason::AgentFailed;
  m.success = m.spl = m.softspl = m.distance_to_goal = m.d_init = 0.0;
  r.agent_error = what;
}

/// Steps the agent until the episode ends (after a valid reset).
void run_steps(EvalWorker& w, const EvalScene& scene, const EvalContext& ctx, const Episode& ep,
               const std::vector<char>& is_target, std::optional<TrajectoryRecord>& traj) {
  NavTask& task = *w.task;
  const bool pointnav = ctx.task == EpisodeDataset::Task::PointNav;
  const PrivilegedHandle handle(task);
  const bool granted = ctx.options.pipeline.privileged;
  std::optional<Vec3d> point_goal;
  if (pointnav) point_goal = to_start_frame(task.start_state(), ep.goals[0].position);
  // The evaluator itself needs the semantic image on ObjectNav (First Target Observation).
  const SensorMask mask = pointnav ? w.sensors : w.sensors | kSensorSemantic;
  // The renderer is a function of the pose: when an action left the camera where it was (a
  // move into a wall, a baseline stuck in a corner), the frame in the buffer is this step's.
  std::optional<CameraPose> rendered;
  bool visible = false;
  while (!task.done()) {
    const AgentState& s = task.state();
    const CameraPose pose = camera_pose(s);
    if (!rendered || !(rendered->position == pose.position && rendered->yaw == pose.yaw &&
                       rendered->tilt == pose.tilt)) {
      render(*scene.rays, *scene.look, ctx.camera, pose, mask, w.frame);
      visible = !pointnav && target_in_view(w.frame, is_target);
      rendered = pose;
    }
    Observation obs;
    obs.frame = &w.frame;
    obs.step = task.steps();
    obs.gps_compass = episodic_pose(task.start_state(), s);
    obs.point_goal = point_goal;
    obs.privileged = granted ? &handle : nullptr;
    const Action action = w.agent->act(obs);
    task.step(action, visible);
    if (traj) {
      traj->actions.push_back(static_cast<int>(action));
      traj->add_state(task.state());
    }
  }
}

}  // namespace

EvalContext::EvalContext(const EvalOptions& o, EpisodeDataset::Task t,
                         const OrderedMap<int64_t>* ids)
    : options(o),
      task(t),
      category_ids(ids),
      config(t == EpisodeDataset::Task::PointNav ? TaskConfig::pointnav()
                                                 : TaskConfig::objectnav()),
      camera(o.sensor),
      patterns(NamePatternTable::user_then_builtin(o.scene_load.name_patterns)) {
  // A bad dataset config is an input error before anything is written (scenes load later).
  if (!o.scene_load.dataset_config.empty()) SceneDatasetConfig::read(o.scene_load.dataset_config);
}

std::unique_ptr<EvalScene> load_eval_scene(SceneJob& job, const EpisodeDataset& dataset,
                                           const EvalContext& ctx) {
  const EvalOptions& o = ctx.options;
  const Scene scene = load_scene(job.path, o.scene_load, ctx.patterns);
  auto ls = std::make_unique<EvalScene>(
      o.cache_dir.empty() ? NavMesh::build(scene, o.agent.navmesh_settings())
                          : NavMesh::build_cached(scene, o.agent.navmesh_settings(), o.cache_dir));
  ls->rays = std::make_unique<RayScene>(scene);
  ls->look = std::make_unique<SceneAppearance>(scene);
  ls->boxes = object_boxes(scene);
  for (const auto& c : ls->look->categories())
    ls->goal_of_category.push_back(ctx.table.goal_of_scene_category(c));
  if (ctx.task == EpisodeDataset::Task::PointNav) {
    ls->points = std::make_unique<PointGoalFields>(ls->nav.walkable_mesh());
    std::stable_sort(
        job.episodes.begin(), job.episodes.end(),
        [](const Episode* a, const Episode* b) { return goal_point_key(a) < goal_point_key(b); });
    return ls;
  }
  ls->fields = std::make_unique<GoalFields>(ls->nav.walkable_mesh(), dataset, job.scene_id);
  std::set<std::string> keys;
  for (const Episode* e : job.episodes) keys.insert(goals_key(e->scene_id, e->object_category));
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  arena.execute([&] { ls->fields->build({keys.begin(), keys.end()}); });
  return ls;
}

std::unique_ptr<Agent> make_eval_agent(const EvalOptions& o) {
  std::unique_ptr<Agent> a = o.agent_factory ? o.agent_factory(o.pipeline) : make_agent(o.pipeline);
  if (!a) throw UsageError("eval: the agent factory made no agent");
  if (a->needs().privileged && !o.pipeline.privileged)
    throw UsageError("pipeline " + o.pipeline.source +
                     ": the agent needs the privileged handle, which the preset does not grant");
  return a;
}

EvalWorker make_worker(const EvalScene& scene, const EvalContext& ctx,
                       std::unique_ptr<Agent> agent) {
  EvalWorker w;
  if (ctx.task == EpisodeDataset::Task::PointNav)
    w.task = std::make_unique<PointNavTask>(scene.nav, *scene.points, ctx.config);
  else
    w.task = std::make_unique<ObjectNavTask>(scene.nav, *scene.fields, ctx.config, scene.boxes);
  w.sensors = agent->needs().sensors;
  w.agent = std::move(agent);
  return w;
}

ResultRecord run_episode(EvalWorker& w, const EvalScene& scene, const EvalContext& ctx,
                         const Episode& ep) {
  const EvalOptions& o = ctx.options;
  NavTask& task = *w.task;
  const std::string key = ep.scene_id + "/" + ep.episode_id;
  std::vector<char> is_target = target_labels(scene, ctx, ep);
  task.set_actuation_noise(o.pipeline.actuation, derive_seed(o.seed, key + "/actuation"));
  std::optional<TrajectoryRecord> traj;
  if (o.record_trajectories) traj.emplace();
  const bool valid = task.reset(ep);
  if (traj) traj->add_state(task.state());
  std::optional<std::string> agent_error;
  if (valid) {
    try {
      w.agent->reset(episode_info(task, scene, ctx, ep, is_target), derive_seed(o.seed, key));
      run_steps(w, scene, ctx, ep, is_target, traj);
    } catch (const AgentFailure& e) {
      agent_error = e.what();
    }
  }
  ResultRecord r = record_of(ep, ctx.task, task.measures());
  if (agent_error) mark_agent_failed(r, *agent_error);
  r.trajectory = std::move(traj);
  return r;
}

}  // namespace beyond
