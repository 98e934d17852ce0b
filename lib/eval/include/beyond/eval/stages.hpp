#pragma once
/// @file The stages of run_eval (runner.hpp), each usable and testable on its own:
///
///   select_episodes    classes, stable (scene_id, episode_id) order, shard, --max-episodes
///   plan_scenes        the selection grouped by scene; a missing scene is an InputError
///   open_run_folder    refusals, fingerprint check, manifest, rewriting the complete lines
///   load_eval_scene    navmesh, goal fields, ray scene, appearance, object boxes of one scene
///   make_worker        a task and an agent for one worker thread
///   run_episode        one episode on one worker: a ResultRecord
///   summarise          the means per (bin, category) over the records of the selection
///
/// run_eval runs them in this order, the episodes of a scene in parallel (one worker per thread).
#include <beyond/agents/agent.hpp>
#include <beyond/eval/result_record.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/name_patterns.hpp>
#include <beyond/task/objectnav_task.hpp>

#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace beyond {

/// The episodes of a run: those of `classes` (all when empty; a class no episode has is warned
/// about), in the stable (scene_id, episode_id) order, the shard's (index % n == k), and then at
/// most `max_episodes` of them (0 = all), spread evenly over that order (index floor(i * n / M)),
/// so that a small run still covers every scene and class.
std::vector<const Episode*> select_episodes(const EpisodeDataset& dataset,
                                            const std::vector<std::string>& classes,
                                            const Shard& shard, int max_episodes);

/// The episodes of one scene.
struct SceneJob {
  std::string scene_id;
  fs::path path;                         ///< scenes_dir / scene_id
  std::vector<const Episode*> episodes;  ///< in selection order
};

/// Groups `selected` by scene (sorted by scene_id). Checks that every scene file exists.
/// @throws InputError naming the episode file (content/<scene>.json.gz when the dataset has that
///         layout, else `episodes`) and the scene's path.
std::vector<SceneJob> plan_scenes(const std::vector<const Episode*>& selected,
                                  const fs::path& episodes, const fs::path& scenes_dir);

/// What must match for --resume (not the host, the tool version or the paths).
json eval_fingerprint(const EvalOptions& options, const std::string& episodes_hash);

/// RUN_DIR/results.jsonl while a run appends to it, and the records it holds.
class ResultStore {
 public:
  /// Appends to `results_file` (which must exist); `records`: the lines already in it.
  ResultStore(const fs::path& results_file, std::vector<ResultRecord> records);
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// True when the file holds a line of `episode`.
  bool has(const Episode& episode) const;
  /// Writes r's line and flushes it; keeps r in records() without its trajectory (which stays on
  /// disk only). Thread-safe. @throws Error at once when the write failed (a full disk): the
  /// lines written before stay, for --resume.
  void append(ResultRecord r);
  /// The records so far, without trajectories. Not while another thread appends.
  const std::vector<ResultRecord>& records() const { return records_; }
  /// @throws Error when a write failed.
  void finish();

 private:
  [[noreturn]] void fail_write(int err) const;
  fs::path file_;
  std::ofstream out_;
  std::mutex mutex_;
  std::vector<ResultRecord> records_;
  std::set<std::string> keys_;
};

/// Opens options.out_dir for a run with `fingerprint`. Without options.resume, a folder that holds
/// results.jsonl or manifest.json is refused (UsageError). With it, a manifest with another
/// fingerprint is refused (UsageError), and the complete lines of results.jsonl are kept (a
/// partial last line is dropped; another bad line throws InputError naming the file and line).
/// Then writes the manifest and rewrites results.jsonl with the kept lines (their bytes as they
/// were), and returns the store that appends to it. Nothing is written when it throws.
/// The manifest's pipeline_name (what reports group by) is a preset file's stem, else the
/// built-in preset's name; `agent_name` (the name an external agent announced, see
/// run_agent_name) replaces the built-in name when not empty.
std::unique_ptr<ResultStore> open_run_folder(const EvalOptions& options, const json& fingerprint,
                                             const std::string& agent_name = "");

/// The name an agent gives its run: "external:<name>" for an external agent (external.hpp) that
/// announced a name, "" otherwise.
std::string run_agent_name(const Agent& agent);

/// What every episode of a run shares, read-only.
struct EvalContext {
  /// `category_ids`: the dataset's category_to_task_category_id (must outlive the context), for
  /// EpisodeInfo::target_category_id; nullptr = the category table's task ids only.
  EvalContext(const EvalOptions& options, EpisodeDataset::Task task,
              const OrderedMap<int64_t>* category_ids = nullptr);
  const EvalOptions& options;  ///< must outlive the context
  EpisodeDataset::Task task;
  /// The dataset's category map (see the constructor).
  const OrderedMap<int64_t>* category_ids = nullptr;
  TaskConfig config;  ///< TaskConfig::objectnav() or ::pointnav()
  Camera camera;      ///< of options.sensor
  CategoryTable table = CategoryTable::thesis_default();
  /// Made from options.scene_load.name_patterns (NamePatternTable::user_then_builtin): throws
  /// InputError for a bad file (or a bad options.scene_load.dataset_config), so a context is
  /// made before anything is written.
  NamePatternTable patterns;
};

/// The scene-wide, read-only state all workers of one scene share.
struct EvalScene {
  explicit EvalScene(NavMesh navmesh) : nav(std::move(navmesh)) {}
  NavMesh nav;
  std::unique_ptr<GoalFields> fields;       ///< ObjectNav
  std::unique_ptr<PointGoalFields> points;  ///< PointNav (fields built on first use)
  std::unique_ptr<RayScene> rays;
  std::unique_ptr<SceneAppearance> look;
  ObjectBoxes boxes;
  std::vector<const GoalCategory*> goal_of_category;  ///< per SceneAppearance category index
};

/// Loads job.path: its navmesh (for options.agent, through options.cache_dir when set), ray scene,
/// appearance and object boxes. ObjectNav: the goal fields of the job's episodes, built now on
/// options.threads threads. PointNav: an empty field cache, and the job's episodes reordered so
/// that those sharing a goal point run one after the other (each field is then built about once
/// per worker; results do not depend on the order).
std::unique_ptr<EvalScene> load_eval_scene(SceneJob& job, const EpisodeDataset& dataset,
                                           const EvalContext& context);

/// A new agent of options.pipeline (options.agent_factory when set, else make_agent).
/// @throws UsageError when the agent needs the privileged handle (AgentNeeds::privileged) and the
///         preset does not grant it, or the factory made no agent.
std::unique_ptr<Agent> make_eval_agent(const EvalOptions& options);

/// One worker thread's state: its task on the scene, its agent and its frame buffers.
struct EvalWorker {
  std::unique_ptr<NavTask> task;
  std::unique_ptr<Agent> agent;
  SensorMask sensors = kSensorNone;  ///< what the agent asks for (AgentNeeds::sensors)
  Frame frame;
};
/// A worker for `scene`: an ObjectNavTask or a PointNavTask (context.task) and `agent`.
EvalWorker make_worker(const EvalScene& scene, const EvalContext& context,
                       std::unique_ptr<Agent> agent);

/// Runs `episode` on `worker` and returns its record. The episode's agent seed is
/// derive_seed(seed, key) and its actuation seed derive_seed(seed, key + "/actuation"), key =
/// scene_id/episode_id. Each step renders what the agent asks for, plus the semantic image on
/// ObjectNav episodes (First Target Observation is measured on it).
/// An AgentFailure thrown by the agent's reset() or act() (and only that type) ends the episode:
/// it is invalid (InvalidReason::AgentFailed; success, SPL, SoftSPL, distance_to_goal and d_init
/// 0; steps, path length, collisions and FTO as far as it went) with the failure's message in
/// ResultRecord::agent_error. The agent restarts itself at its next reset().
ResultRecord run_episode(EvalWorker& worker, const EvalScene& scene, const EvalContext& context,
                         const Episode& episode);

/// The summary rows over the records of `selection` (others are ignored): sorted by (bin,
/// category), each bin's "all" row after its categories, all/all last; a record without bin
/// counts under "-". Sets EvalSummary::selected to the selection's size; the other counters are
/// the caller's.
EvalSummary summarise(const std::vector<ResultRecord>& records,
                      const std::vector<const Episode*>& selection);

}  // namespace beyond
