#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/table.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/habitat_io.hpp>
#include <beyond/task/objectnav_task.hpp>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

namespace beyond {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    s.k = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("k");
    const std::string n = text.substr(slash + 1);
    s.n = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument("n");
  } catch (const std::exception&) {
    throw UsageError("--shard must be K/N with integers, not \"" + text + "\"");
  }
  if (s.n < 1 || s.k < 0 || s.k >= s.n)
    throw UsageError("--shard K/N needs 0 <= K < N, not \"" + text + "\"");
  return s;
}

namespace {

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string episode_key(const std::string& scene_id, const std::string& episode_id) {
  return scene_id + "/" + episode_id;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Everything that must match for --resume (not the host, the tool version or the paths).
json fingerprint(const EvalOptions& o, const std::string& hash) {
  json classes = o.classes;
  json fp{{"pipeline", to_json(o.pipeline)},
          {"sensor", to_json(o.sensor)},
          {"agent", to_json(o.agent)},
          {"episodes_hash", hash},
          {"seed", o.seed},
          {"shard", std::to_string(o.shard.k) + "/" + std::to_string(o.shard.n)},
          {"max_episodes", o.max_episodes},
          {"classes", classes}};
  // Only when set, so the runs written before the option existed still resume.
  if (o.record_trajectories) fp["record"] = json::array({"trajectories"});
  return fp;
}

struct SceneJob {
  std::string scene_id;
  fs::path path;
  std::vector<const Episode*> episodes;
};

/// The scene-wide, read-only state shared by all workers.
struct LoadedScene {
  NavMesh nav;
  std::unique_ptr<GoalFields> fields;       ///< ObjectNav
  std::unique_ptr<PointGoalFields> points;  ///< PointNav
  std::unique_ptr<RayScene> rays;
  std::unique_ptr<SceneAppearance> look;
  ObjectBoxes boxes;
  std::vector<const GoalCategory*> goal_of_category;  ///< per SceneAppearance category index
};

struct Worker {
  std::unique_ptr<NavTask> task;
  std::unique_ptr<Agent> agent;
  Frame frame;
};

struct Running {
  std::mutex mutex;
  int valid = 0;
  double success = 0, spl = 0;
  std::string line() const {
    return "success " + fmt(valid ? success / valid : 0.0, 3) + "  SPL " +
           fmt(valid ? spl / valid : 0.0, 3);
  }
};

/// v rounded to 1e-4 (no negative zero).
double round4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0.0 ? 0.0 : r;
}

/// The trajectory record of one episode (see runner.hpp).
struct Trajectory {
  ordered_json positions = ordered_json::array();
  ordered_json yaws = ordered_json::array();
  ordered_json actions = ordered_json::array();
  void add_state(const AgentState& s) {
    positions.push_back(ordered_json::array(
        {round4(s.position.x()), round4(s.position.y()), round4(s.position.z())}));
    yaws.push_back(round4(s.yaw));
  }
  ordered_json to_json() const {
    ordered_json j;
    j["positions"] = positions;
    j["yaws"] = yaws;
    j["actions"] = actions;
    return j;
  }
};

std::string text_of(const ordered_json& j, const char* key) {
  auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

std::vector<ordered_json> read_results(const fs::path& file) {
  std::vector<ordered_json> out;
  std::error_code ec;
  if (!fs::exists(file, ec)) return out;
  const std::string bytes = read_file(file);
  size_t pos = 0;
  int line_no = 0;
  while (pos < bytes.size()) {
    const size_t nl = bytes.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) break;  // truncated last line: ignored
    const std::string line = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.empty()) continue;
    ordered_json j = ordered_json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || text_of(j, "scene_id").empty())
      throw InputError(file.string(), "line " + std::to_string(line_no), "not a result record");
    out.push_back(std::move(j));
  }
  return out;
}

std::string dataset_hash(const fs::path& episodes) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(episodes, ec)) {
    for (const auto& e : fs::recursive_directory_iterator(episodes))
      if (e.is_regular_file()) files.push_back(fs::relative(e.path(), episodes));
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(episodes.filename());
  }
  const fs::path base = fs::is_directory(episodes, ec) ? episodes : episodes.parent_path();
  uint64_t h = fnv1a64("beyond-episodes");
  for (const auto& f : files) {
    h = fnv1a64(f.generic_string(), h);
    h = fnv1a64(read_file(base / f), h);
  }
  return hex64(h);
}

json EvalSummary::to_json() const {
  json rows_j = json::array();
  for (const auto& r : rows)
    rows_j.push_back(json{{"bin", r.bin},
                          {"category", r.category},
                          {"episodes", r.episodes},
                          {"valid", r.valid},
                          {"success", r.success},
                          {"spl", r.spl},
                          {"softspl", r.softspl}});
  return json{{"selected", selected},
              {"skipped", skipped},
              {"ran", ran},
              {"task", task},
              {"steps", steps},
              {"seconds", seconds},
              {"episode_seconds", episode_seconds},
              {"rows", rows_j}};
}

std::string EvalSummary::table() const {
  TextTable t;
  t.header = {"bin", "class", "episodes", "valid", "success", "SPL", "SoftSPL"};
  t.align = "llrrrrr";
  for (const auto& r : rows)
    t.add_row({r.bin, r.category, std::to_string(r.episodes), std::to_string(r.valid),
               fmt(r.success, 3), fmt(r.spl, 3), fmt(r.softspl, 3)});
  return t.markdown();
}

namespace {

EvalSummary summarise(const std::vector<ordered_json>& records) {
  struct Acc {
    int n = 0, valid = 0;
    double s = 0, spl = 0, soft = 0;
  };
  std::map<std::pair<std::string, std::string>, Acc> cells;
  auto num = [](const ordered_json& j, const char* k) {
    auto it = j.find(k);
    return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
  };
  for (const auto& r : records) {
    const std::string bin = text_of(r, "bin").empty() ? "-" : text_of(r, "bin");
    const std::string cat = text_of(r, "category");
    const bool valid = r.value("valid", false);
    for (const auto& key : {std::make_pair(bin, cat), std::make_pair(bin, std::string("~all")),
                            std::make_pair(std::string("~all"), std::string("~all"))}) {
      Acc& a = cells[key];
      ++a.n;
      if (!valid) continue;
      ++a.valid;
      a.s += num(r, "success");
      a.spl += num(r, "spl");
      a.soft += num(r, "softspl");
    }
  }
  EvalSummary s;
  for (const auto& [key, a] : cells) {
    SummaryRow row;
    row.bin = key.first == "~all" ? "all" : key.first;
    row.category = key.second == "~all" ? "all" : key.second;
    row.episodes = a.n;
    row.valid = a.valid;
    if (a.valid > 0) {
      row.success = a.s / a.valid;
      row.spl = a.spl / a.valid;
      row.softspl = a.soft / a.valid;
    }
    s.rows.push_back(row);
  }
  return s;
}

}  // namespace

EvalSummary run_eval(const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out_dir.empty()) throw UsageError("--out is required");
  if (o.max_episodes < 0) throw UsageError("--max-episodes must be >= 0");
  o.sensor.validate("--sensor");
  // The pipeline first: an agent that needs privileged information must be granted it.
  auto new_agent = [&o] {
    std::unique_ptr<Agent> a =
        o.agent_factory ? o.agent_factory(o.pipeline) : make_agent(o.pipeline);
    if (!a) throw UsageError("eval: the agent factory made no agent");
    if (a->needs_privileged() && !o.pipeline.privileged)
      throw UsageError("pipeline " + o.pipeline.source +
                       ": the agent needs the privileged handle, which the preset does not grant");
    return a;
  };
  (void)new_agent();

  const EpisodeDataset dataset = read_dataset(o.episodes);
  const std::string hash = dataset_hash(o.episodes);

  // Selection: classes, stable sorted order, shard, max.
  std::set<std::string> classes(o.classes.begin(), o.classes.end());
  std::vector<const Episode*> selected;
  for (const auto& e : dataset.episodes)
    if (classes.empty() || classes.count(e.object_category)) selected.push_back(&e);
  for (const auto& c : classes)
    if (std::none_of(selected.begin(), selected.end(),
                     [&](const Episode* e) { return e->object_category == c; }))
      log_warn("eval: no episode has category \"" + c + "\" (--classes)");
  std::stable_sort(selected.begin(), selected.end(), [](const Episode* a, const Episode* b) {
    return std::tie(a->scene_id, a->episode_id) < std::tie(b->scene_id, b->episode_id);
  });
  {
    std::vector<const Episode*> mine;
    for (size_t i = 0; i < selected.size(); ++i)
      if (static_cast<int>(i % static_cast<size_t>(o.shard.n)) == o.shard.k)
        mine.push_back(selected[i]);
    // --max-episodes M: M episodes spread evenly over the sorted order (index floor(i * n / M)),
    // so a small run still covers every scene and class instead of the first scene only.
    if (o.max_episodes > 0 && mine.size() > static_cast<size_t>(o.max_episodes)) {
      const size_t n = mine.size();
      const size_t m = static_cast<size_t>(o.max_episodes);
      std::vector<const Episode*> spread;
      spread.reserve(m);
      for (size_t i = 0; i < m; ++i) spread.push_back(mine[i * n / m]);
      mine.swap(spread);
    }
    selected.swap(mine);
  }

  // Scenes must exist before anything is written.
  const std::string episodes_name = o.episodes.string();
  std::map<std::string, SceneJob> jobs;
  for (const Episode* e : selected) {
    SceneJob& job = jobs[e->scene_id];
    if (job.scene_id.empty()) {
      job.scene_id = e->scene_id;
      job.path = o.scenes_dir / e->scene_id;
      std::error_code ec;
      if (!fs::exists(job.path, ec)) {
        // Name the file the episode came from where the layout tells it (content/<scene>).
        std::string file = episodes_name;
        const fs::path content = o.episodes / "content" / (scene_name(e->scene_id) + ".json.gz");
        if (fs::is_regular_file(content, ec)) file = content.string();
        throw InputError(file, "scene_id",
                         "scene \"" + e->scene_id + "\" of episode " + e->episode_id +
                             " not found at " + job.path.string() + " (see --scenes-dir)");
      }
    }
    job.episodes.push_back(e);
  }

  // The run directory: manifest and resume state.
  const fs::path results_file = o.out_dir / "results.jsonl";
  const fs::path manifest_file = o.out_dir / "manifest.json";
  const json fp = fingerprint(o, hash);
  std::vector<ordered_json> records;
  std::error_code ec;
  if (o.resume) {
    if (fs::exists(manifest_file, ec)) {
      const json old = read_json(manifest_file);
      if (!old.contains("fingerprint") || old["fingerprint"] != fp)
        throw UsageError("--resume: " + manifest_file.string() +
                         " was written for other episodes, pipeline or options; use a new --out");
    }
    records = read_results(results_file);
  } else if (fs::exists(results_file, ec) || fs::exists(manifest_file, ec)) {
    throw UsageError(o.out_dir.string() +
                     " already holds a run; pass --resume to continue it or use a new --out");
  }
  std::set<std::string> done;
  for (const auto& r : records)
    done.insert(episode_key(text_of(r, "scene_id"), text_of(r, "episode_id")));

  ordered_json manifest;
  manifest["tool"] = "beyond eval";
  manifest["tool_version"] = o.tool_version;
  manifest["host"] = host_name();
  // The name reports group by: a built-in preset's name, or a preset file's stem.
  {
    std::error_code name_ec;
    const fs::path src(o.pipeline.source);
    manifest["pipeline_name"] =
        fs::is_regular_file(src, name_ec) ? src.stem().string() : o.pipeline.source;
  }
  manifest["episodes"] = o.episodes.string();
  manifest["scenes_dir"] = o.scenes_dir.string();
  manifest["fingerprint"] = fp;
  write_json(manifest_file, manifest);
  {
    // Rewrite the complete lines only (drops a truncated tail) before appending.
    std::string bytes;
    for (const auto& r : records) bytes += r.dump() + "\n";
    write_file_atomic(results_file, bytes);
  }
  // Kept in memory for the summary only: trajectories (tens of kB per episode) stay on disk.
  for (auto& r : records) r.erase("trajectory");
  std::ofstream out(results_file, std::ios::app | std::ios::binary);
  if (!out) throw Error("cannot open " + results_file.string() + " for appending");

  EvalSummary summary;
  summary.selected = static_cast<int>(selected.size());
  for (auto& [id, job] : jobs) {
    auto& eps = job.episodes;
    const size_t before = eps.size();
    eps.erase(std::remove_if(eps.begin(), eps.end(),
                             [&](const Episode* e) {
                               return done.count(episode_key(e->scene_id, e->episode_id)) != 0;
                             }),
              eps.end());
    summary.skipped += static_cast<int>(before - eps.size());
  }
  const int todo = summary.selected - summary.skipped;

  const bool pointnav = dataset.task == EpisodeDataset::Task::PointNav;
  const std::string task_name = pointnav ? "pointnav" : "objectnav";
  const CategoryTable table = CategoryTable::thesis_default();
  const Camera camera(o.sensor);
  const TaskConfig config = pointnav ? TaskConfig::pointnav() : TaskConfig::objectnav();
  std::mutex write_mutex;
  Running running;
  long long total_steps = 0;
  double episode_seconds = 0.0;
  Progress progress("eval", static_cast<uint64_t>(std::max(todo, 0)));
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);

  for (auto& [id, job] : jobs) {
    if (job.episodes.empty()) continue;
    const Scene scene = load_scene(job.path);
    LoadedScene ls{o.cache_dir.empty()
                       ? NavMesh::build(scene, o.agent.navmesh_settings())
                       : NavMesh::build_cached(scene, o.agent.navmesh_settings(), o.cache_dir),
                   nullptr,
                   nullptr,
                   nullptr,
                   nullptr,
                   {},
                   {}};
    ls.rays = std::make_unique<RayScene>(scene);
    ls.look = std::make_unique<SceneAppearance>(scene);
    ls.boxes = object_boxes(scene);
    for (const auto& c : ls.look->categories())
      ls.goal_of_category.push_back(table.goal_of_scene_category(c));
    if (pointnav) {
      ls.points = std::make_unique<PointGoalFields>(ls.nav.walkable_mesh());
      // Episodes that share a goal point one after the other: each field is built about once
      // per worker and freed when its last episode is done (results do not depend on the order).
      auto goal_of = [](const Episode* e) {
        return e->goals.empty()
                   ? std::make_tuple(false, 0.0, 0.0, 0.0)
                   : std::make_tuple(true, e->goals[0].position.x(), e->goals[0].position.y(),
                                     e->goals[0].position.z());
      };
      std::stable_sort(job.episodes.begin(), job.episodes.end(),
                       [&](const Episode* a, const Episode* b) { return goal_of(a) < goal_of(b); });
    } else {
      ls.fields = std::make_unique<GoalFields>(ls.nav.walkable_mesh(), dataset, job.scene_id);
      std::set<std::string> keys;
      for (const Episode* e : job.episodes) keys.insert(goals_key(e->scene_id, e->object_category));
      arena.execute([&] { ls.fields->build({keys.begin(), keys.end()}); });
    }

    tbb::enumerable_thread_specific<Worker> workers([&] {
      Worker w;
      if (pointnav)
        w.task = std::make_unique<PointNavTask>(ls.nav, *ls.points, config);
      else
        w.task = std::make_unique<ObjectNavTask>(ls.nav, *ls.fields, config, ls.boxes);
      w.agent = new_agent();
      return w;
    });
    const auto loop_t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
      // Grain 1 with the simple partitioner: one episode per task, so both workers stay busy on
      // the scene's last few (long) episodes.
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, job.episodes.size(), 1),
          [&](const tbb::blocked_range<size_t>& range) {
            for (size_t i = range.begin(); i != range.end(); ++i) {
              const Episode& ep = *job.episodes[i];
              Worker& w = workers.local();
              NavTask& task = *w.task;
              const std::string key = episode_key(ep.scene_id, ep.episode_id);
              std::vector<char> is_target(ls.goal_of_category.size(), 0);
              if (!pointnav) {
                const GoalCategory* target = table.find(ep.object_category);
                for (size_t c = 0; c < is_target.size(); ++c)
                  is_target[c] = target != nullptr ? ls.goal_of_category[c] == target
                                                   : ls.look->categories()[c] == ep.object_category;
              }
              const PrivilegedHandle handle(task);
              const bool granted = o.pipeline.privileged;
              task.set_actuation_noise(o.pipeline.actuation,
                                       derive_seed(o.seed, key + "/actuation"));
              Trajectory traj;
              const bool valid = task.reset(ep);
              if (o.record_trajectories) traj.add_state(task.state());
              if (valid) {
                EpisodeInfo info;
                info.target_category = ep.object_category;
                info.sensor = o.sensor;
                info.actions = config.actions;
                info.task = task_name;
                info.success_distance = task.success_distance();
                info.semantic_labels = &ls.look->categories();
                info.target_labels = is_target;
                w.agent->reset(info, derive_seed(o.seed, key));
                std::optional<Vec3d> point_goal;
                if (pointnav) point_goal = to_start_frame(task.start_state(), ep.goals[0].position);
                while (!task.done()) {
                  const AgentState& s = task.state();
                  render(*ls.rays, *ls.look, camera, camera_pose(s), kSensorDepth | kSensorSemantic,
                         w.frame);
                  bool visible = false;
                  if (!pointnav)
                    for (int32_t c : w.frame.category)
                      if (c >= 0 && is_target[static_cast<size_t>(c)]) {
                        visible = true;
                        break;
                      }
                  Observation obs;
                  obs.frame = &w.frame;
                  obs.step = task.steps();
                  obs.gps_compass = episodic_pose(task.start_state(), s);
                  obs.point_goal = point_goal;
                  obs.privileged = granted ? &handle : nullptr;
                  const Action action = w.agent->act(obs);
                  task.step(action, visible);
                  if (o.record_trajectories) {
                    traj.actions.push_back(static_cast<int>(action));
                    traj.add_state(task.state());
                  }
                }
              }
              const EpisodeMeasures m = task.measures();
              ordered_json rec;
              rec["scene_id"] = ep.scene_id;
              rec["episode_id"] = ep.episode_id;
              rec["task"] = task_name;
              rec["category"] = ep.object_category;
              std::string bin;
              if (ep.info.is_object() && ep.info.contains("bin") && ep.info["bin"].is_string())
                bin = ep.info["bin"].get<std::string>();
              rec["bin"] = bin;
              // The spec's bin group (bins of one group partition a distance range; the decay
              // with distance compares consecutive bins of one group only).
              if (ep.info.is_object() && ep.info.contains("bin_group") &&
                  ep.info["bin_group"].is_string())
                rec["bin_group"] = ep.info["bin_group"];
              const ordered_json mj = measures_to_json(m);
              for (auto it = mj.begin(); it != mj.end(); ++it) rec[it.key()] = it.value();
              if (o.record_trajectories) rec["trajectory"] = traj.to_json();
              std::lock_guard<std::mutex> lock(write_mutex);
              out << rec.dump() << "\n";
              out.flush();
              rec.erase("trajectory");  // written above; the summary does not need it
              records.push_back(std::move(rec));
              total_steps += m.steps;
              if (m.valid) {
                ++running.valid;
                running.success += m.success;
                running.spl += m.spl;
              }
              if (o.progress) progress.add(1, running.line());
            }
          },
          tbb::simple_partitioner());
    });
    episode_seconds += seconds_since(loop_t0);
  }
  if (o.progress) progress.finish(running.line());
  if (!out) throw Error("writing " + results_file.string() + " failed");

  // Only the records of this selection count in the summary.
  std::set<std::string> mine;
  for (const Episode* e : selected) mine.insert(episode_key(e->scene_id, e->episode_id));
  std::vector<ordered_json> kept;
  for (const auto& r : records)
    if (mine.count(episode_key(text_of(r, "scene_id"), text_of(r, "episode_id"))))
      kept.push_back(r);
  EvalSummary s = summarise(kept);
  s.selected = summary.selected;
  s.skipped = summary.skipped;
  s.ran = todo;
  s.task = task_name;
  s.steps = total_steps;
  s.episode_seconds = episode_seconds;
  s.seconds = seconds_since(t0);
  return s;
}

}  // namespace beyond
