#pragma once
/// @file `beyond eval`: runs a pipeline over an episode dataset, in parallel, writing one JSON
/// line per finished episode to RUN_DIR/results.jsonl and a manifest RUN_DIR/manifest.json.
///
/// Determinism: each episode's agent seed is derive_seed(seed, scene_id + "/" + episode_id), and
/// everything else an episode does depends only on the scene and the episode, so the set of
/// result lines is the same for any thread count (their order in the file may differ).
/// Tasks: an ObjectNav dataset runs ObjectNavTask (TaskConfig::objectnav()); a PointNav dataset
/// (goals[0].position, no object_category) runs PointNavTask (TaskConfig::pointnav()) with one
/// PointGoalFields cache per scene, the observation's point_goal filled and FTO -1. Every result
/// line names its "task". Actuation noise (PipelinePreset::actuation) is seeded per episode with
/// derive_seed(seed, scene_id + "/" + episode_id + "/actuation").
/// Trajectories (record_trajectories): each line gets "trajectory": {"positions": [[x,y,z],..],
/// "yaws": [..], "actions": [..]}: positions[0] / yaws[0] the state right after reset,
/// positions[i+1] / yaws[i+1] the state after actions[i] (Habitat action ids); positions and
/// yaws rounded to 1e-4 (m, rad).
/// Resume: finished episodes (key scene_id + "/" + episode_id) are skipped; a truncated last
/// line is dropped; a run directory whose manifest fingerprint differs is refused.
/// Sensors: each step renders what the agent asks for (Agent::needs().sensors), plus the semantic
/// image on ObjectNav episodes (First Target Observation is measured on it).
/// Agent failures: an agent that throws AgentFailure (an external agent that crashed, hung or
/// answered garbage) makes its episode invalid ("agent_failed", the reason in "agent_error") and
/// the run goes on (stages.hpp, run_episode).
/// The line format is ResultRecord's (result_record.hpp); the stages of run_eval, each usable on
/// its own, are in stages.hpp.
#include <beyond/agents/agent.hpp>
#include <beyond/core/io.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/task/episode.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace beyond {

/// --shard K/N: episodes whose index in the stable sorted order % N == K.
struct Shard {
  int k = 0;
  int n = 1;
};
/// Parses "K/N" (0 <= K < N); throws UsageError otherwise.
Shard parse_shard(const std::string& text);

struct EvalOptions {
  fs::path episodes;                 ///< dataset folder or file (read_dataset)
  fs::path scenes_dir = "datasets";  ///< scene path = scenes_dir / scene_id
  fs::path out_dir;                  ///< RUN_DIR
  PipelinePreset pipeline;
  SensorSpec sensor = sensor_preset("fast");
  AgentSpec agent = agent_preset("habitat-mp3d-2020");  ///< body the navmesh is built for
  fs::path cache_dir = ".cache/navmesh";                ///< navmesh cache; empty = none
  int threads = 0;                                      ///< 0 = all cores
  bool resume = false;
  Shard shard;
  int max_episodes = 0;  ///< 0 = all (of the shard); else this many, spread evenly over the order
  std::vector<std::string> classes;  ///< only these categories; empty = all
  uint64_t seed = 1;
  bool record_trajectories = false;  ///< --record trajectories (part of the fingerprint)
  /// --doors, --name-patterns: as the episodes were generated (part of the fingerprint).
  SceneLoadChoice scene_load;
  std::string tool_version = "unknown";
  bool progress = true;
  /// Makes each worker's agent; empty = make_agent(pipeline). For embedding and tests (an agent
  /// of one's own under the pipeline's name, privileges and actuation).
  std::function<std::unique_ptr<Agent>(const PipelinePreset&)> agent_factory;
};

/// One summary cell: the means over valid episodes.
struct SummaryRow {
  std::string bin, category;  ///< "all" for the totals
  int episodes = 0;
  int valid = 0;
  double success = 0, spl = 0, softspl = 0;
};

struct EvalSummary {
  /// Sorted by (bin, category), each bin's "all" row after its categories, all/all last.
  std::vector<SummaryRow> rows;
  int selected = 0;  ///< episodes of this run (after classes, shard, max)
  int skipped = 0;   ///< already in results.jsonl (resume)
  int ran = 0;       ///< run now
  EpisodeDataset::Task task = EpisodeDataset::Task::ObjectNav;  ///< to_json: "objectnav"/"pointnav"
  long long steps = 0;  ///< agent steps (actions) of the episodes run now
  double seconds = 0;   ///< wall time of run_eval
  /// Wall time in the episode loops: no scene loading and no ObjectNav fields (built before), but
  /// the PointNav fields (built on first use inside them).
  double episode_seconds = 0;
  json to_json() const;
  std::string table() const;  ///< Markdown
};

/// Runs the evaluation. Every input is checked before RUN_DIR is touched.
/// @throws InputError / UsageError for bad inputs (unknown pipeline, missing scene, ...).
EvalSummary run_eval(const EvalOptions& options);

/// Reads RUN_DIR/results.jsonl as eval --resume does (read_result_records: a truncated last line
/// is ignored, another bad line throws InputError naming the file and line), each line's JSON as
/// written. Empty when missing.
std::vector<ordered_json> read_results(const fs::path& results_file);

/// The fnv1a64 hash of a dataset's files (relative path and bytes, in path order), as hex.
std::string dataset_hash(const fs::path& episodes);

}  // namespace beyond
