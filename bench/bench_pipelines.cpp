// Steps per second of the modular pipelines (frontier, beyond-oracle, beyond) on a demo house, with
// the share of time per module: render (the evaluator's sensors), perception noise, localisation,
// mapping (projection + semantic and occupancy updates) and planning (goal selection and
// navigation), from the agents' own steady_clock accounting (modules.hpp). One thread.
//
// Then the evaluator's throughput: `beyond eval` (run_eval) of oracle, frontier and beyond-oracle
// over EVAL_EPISODES episodes of EPISODES_DIR (spread over its scenes, as --max-episodes does)
// with 1 and 2 threads: agent steps/s of the episode loops, the ratio to oracle's in the same run,
// and the 1 -> 2 thread scaling (steps/s(2) / steps/s(1)).
//
// Usage: bench_pipelines [EPISODES_DIR [SCENES_DIR [MAX_EPISODES [EVAL_EPISODES]]]]
//   defaults: <source>/episodes/demo/set0, <source>/datasets, 24, 64 (generate them with
//   `make demo`); EVAL_EPISODES 0 skips the evaluator part, MAX_EPISODES 0 the module part.
// Set BENCH_VERBOSE=1 to print each episode's outcome and the agent's stop reason, and
// BENCH_PIPELINES=a,b to choose the pipelines. The learned pipelines' network time is in
// "planning" (goal selection).
#include <beyond/agents/modular_agent.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/table.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/habitat_io.hpp>
#include <beyond/task/objectnav_task.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>

#include "bench_common.hpp"

using namespace beyond;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The evaluator part: steps/s of run_eval for each pipeline at 1 and 2 threads.
void eval_throughput(const fs::path& episodes, const fs::path& scenes_dir, int max_episodes) {
  const fs::path dir =
      fs::temp_directory_path() / ("beyond_bench_pipelines_" + std::to_string(::getpid()));
  TextTable t;
  t.header = {"pipeline",
              "episodes",
              "steps",
              "steps/s 1 thread",
              "steps/s 2 threads",
              "x oracle (2 threads)",
              "scaling 1->2",
              "success"};
  t.align = "lrrrrrrr";
  double oracle_rate = 0;
  for (const std::string name : {"oracle", "frontier", "beyond-oracle"}) {
    double rate[2] = {0, 0};
    EvalSummary last;
    for (int threads : {1, 2}) {
      last = bench::eval_run(episodes, scenes_dir, dir / (name + "_" + std::to_string(threads)),
                             dir / "cache", name, threads, max_episodes);
      rate[threads - 1] = bench::loop_steps_per_s(last);
    }
    if (name == "oracle") oracle_rate = rate[1];
    t.add_row({name, std::to_string(last.ran), std::to_string(last.steps), fmt(rate[0], 0),
               fmt(rate[1], 0), fmt(oracle_rate > 0 ? rate[1] / oracle_rate : 0.0, 2),
               fmt(rate[0] > 0 ? rate[1] / rate[0] : 0.0, 2),
               fmt(last.rows.empty() ? 0.0 : last.rows.back().success, 3)});
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::cout << "\nbeyond eval (run_eval) on " << episodes.string()
            << ", sensors fast (128x128), episode loops only\n"
            << t.markdown();
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path episodes =
      argc > 1 ? fs::path(argv[1]) : fs::path(BEYOND_SOURCE_DIR) / "episodes/demo/set0";
  const fs::path scenes_dir =
      argc > 2 ? fs::path(argv[2]) : fs::path(BEYOND_SOURCE_DIR) / "datasets";
  const int max_episodes = argc > 3 ? std::atoi(argv[3]) : 24;
  const int eval_episodes = argc > 4 ? std::atoi(argv[4]) : 64;
  const bool verbose = std::getenv("BENCH_VERBOSE") != nullptr;
  std::error_code ec;
  if (!fs::exists(episodes, ec)) {
    std::cout << "bench_pipelines: " << episodes.string()
              << " not found (run `make demo` first); skipped\n";
    return 0;
  }
  if (max_episodes <= 0) {  // the evaluator part only
    if (eval_episodes > 0) eval_throughput(episodes, scenes_dir, eval_episodes);
    return 0;
  }
  const EpisodeDataset dataset = read_dataset(episodes);
  // The first scene's episodes, stable order, at most max_episodes.
  std::vector<const Episode*> eps;
  for (const auto& e : dataset.episodes)
    if (e.scene_id == dataset.episodes.front().scene_id) eps.push_back(&e);
  if (static_cast<int>(eps.size()) > max_episodes) eps.resize(static_cast<size_t>(max_episodes));
  const std::string scene_id = eps.front()->scene_id;
  const Scene scene = load_scene(scenes_dir / scene_id);
  const NavMesh nav = NavMesh::build(scene, agent_preset("habitat-mp3d-2020").navmesh_settings());
  GoalFields fields(nav.walkable_mesh(), dataset, scene_id);
  std::set<std::string> keys;
  for (const Episode* e : eps) keys.insert(goals_key(e->scene_id, e->object_category));
  fields.build({keys.begin(), keys.end()});
  const RayScene rays(scene);
  const SceneAppearance look(scene);
  const CategoryTable table = CategoryTable::thesis_default();
  std::vector<const GoalCategory*> goal_of;
  for (const auto& c : look.categories()) goal_of.push_back(table.goal_of_scene_category(c));
  const SensorSpec sensor = sensor_preset("fast");
  const Camera camera(sensor);
  const TaskConfig config = TaskConfig::objectnav();
  ObjectNavTask task(nav, fields, config, object_boxes(scene));

  TextTable t;
  t.header = {"pipeline",   "episodes",     "steps",   "steps/s",  "render",
              "perception", "localisation", "mapping", "planning", "success"};
  t.align = "lrrrrrrrrr";
  // BENCH_PIPELINES="a,b,...": the pipelines to run (default frontier, beyond-oracle, and the
  // learned beyond when its model is there).
  std::vector<std::string> names = {"frontier", "beyond-oracle"};
  if (const char* env = std::getenv("BENCH_PIPELINES"); env != nullptr && *env != '\0') {
    names.clear();
    std::string cur;
    for (const char* p = env;; ++p) {
      if (*p == ',' || *p == '\0') {
        if (!cur.empty()) names.push_back(cur);
        cur.clear();
        if (*p == '\0') break;
      } else {
        cur += *p;
      }
    }
  } else if (fs::exists(fs::path(BEYOND_SOURCE_DIR) / "models/goalnet-small/model.pt.json", ec)) {
    names.push_back("beyond");
  }
  for (const std::string& name : names) {
    std::unique_ptr<Agent> made = make_agent(resolve_pipeline(name));
    auto* agent = dynamic_cast<ModularAgent*>(made.get());
    if (agent == nullptr) continue;
    double render_s = 0, act_s = 0, success = 0;
    long steps = 0;
    std::map<std::string, int> reasons;
    for (const Episode* ep : eps) {
      std::vector<char> is_target(goal_of.size(), 0);
      const GoalCategory* target = table.find(ep->object_category);
      for (size_t c = 0; c < is_target.size(); ++c)
        is_target[c] =
            target != nullptr ? goal_of[c] == target : look.categories()[c] == ep->object_category;
      if (!task.reset(*ep)) continue;
      EpisodeInfo info;
      info.target_category = ep->object_category;
      info.sensor = sensor;
      info.actions = config.actions;
      info.success_distance = task.success_distance();
      info.semantic_labels = &look.categories();
      info.target_labels = is_target;
      agent->reset(info, derive_seed(1, ep->scene_id + "/" + ep->episode_id));
      const PrivilegedHandle handle(task);
      Frame frame;
      while (!task.done()) {
        const AgentState& s = task.state();
        const CameraPose pose = camera_pose(s);
        const double t0 = now_s();
        render(rays, look, camera, pose, kSensorDepth | kSensorSemantic, frame);
        const double t1 = now_s();
        Observation obs;
        obs.frame = &frame;
        obs.step = task.steps();
        obs.gps_compass = episodic_pose(task.start_state(), s);
        obs.privileged = agent->needs_privileged() ? &handle : nullptr;
        const Action a = agent->act(obs);
        act_s += now_s() - t1;
        render_s += t1 - t0;
        ++steps;
        task.step(a, false);
      }
      const EpisodeMeasures m = task.measures();
      success += m.success;
      const std::string reason = to_string(agent->stop_reason());
      reasons[reason.empty() ? "(max steps)" : reason]++;
      if (verbose)
        std::printf("%s %s %-12s success %.0f dtg %.2f steps %d reason %s\n", name.c_str(),
                    ep->episode_id.c_str(), ep->object_category.c_str(), m.success,
                    m.distance_to_goal, m.steps, reason.c_str());
    }
    const ModuleTimes& mt = agent->module_times();
    const double total = render_s + act_s;
    auto pct = [&](double v) { return fmt(100.0 * v / total, 1) + "%"; };
    t.add_row({name, std::to_string(eps.size()), std::to_string(steps), fmt(steps / total, 1),
               pct(render_s), pct(mt.perception), pct(mt.localisation), pct(mt.mapping),
               pct(mt.planning), fmt(success / static_cast<double>(eps.size()), 3)});
    std::string rs;
    for (const auto& [r, n] : reasons) rs += " " + r + "=" + std::to_string(n);
    std::cout << name << " stop reasons:" << rs << "\n";
  }
  std::cout << "scene " << scene_id << ", sensor fast (" << sensor.width << "x" << sensor.height
            << "), map 512x512 at 0.1 m, one thread\n"
            << t.markdown();
  if (eval_episodes > 0) eval_throughput(episodes, scenes_dir, eval_episodes);
  return 0;
}
