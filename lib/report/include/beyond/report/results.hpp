#pragma once
/// @file Reading the run folders `beyond eval` writes (RUN_DIR/manifest.json and
/// RUN_DIR/results.jsonl) for `beyond report`, merging the shards of a run and refusing
/// inputs that cannot be combined.
///
/// Rules (every violation is an InputError naming the files):
/// - A run folder must hold manifest.json; a folder with neither manifest nor results but with
///   run folders below it (one level) stands for those runs; no run at all is an error.
/// - Every results line must be a ResultRecord (lib/eval/result_record.hpp: scene_id,
///   episode_id and the measures of measures_to_json at least), read by read_result_lines as
///   eval --resume reads it, except that a last line without '\n' is read too; a corrupt line is
///   an error naming file:line, or is skipped with a warning when RunLoadOptions::skip_bad_lines
///   is set.
/// - Runs whose fingerprints are equal except for "shard" are one run; their episodes merge.
/// - An episode is keyed by (pipeline, set, scene_id, episode_id). The same key twice is an
///   error: "duplicate" when the measures agree, "conflicting" when they differ.
/// - One pipeline name stands for one configuration (fingerprint pipeline, sensor, agent), and
///   within one (pipeline, set) all runs must come from the same episode files (episodes_hash).
#include <beyond/core/io.hpp>
#include <beyond/eval/result_record.hpp>

#include <string>
#include <vector>

namespace beyond {

/// One run folder (a shard or a whole run).
struct RunInfo {
  fs::path dir;
  std::string pipeline;    ///< the name tables use (see pipeline_name_of)
  json fingerprint;        ///< as in the manifest
  std::string episodes;    ///< manifest "episodes" (dataset path as given to eval)
  std::string scenes_dir;  ///< manifest "scenes_dir"
  std::string shard;       ///< fingerprint "shard", e.g. "0/1"
  int records = 0;         ///< result lines read
  int skipped_lines = 0;   ///< bad lines skipped (--skip-bad-lines)
};

/// One result line (the ResultRecord, with category "-" where the line's is empty, as for
/// PointNav) and where the report puts it. The line's bin_group (the episode spec's bin group,
/// e.g. "distance" for Sets 0-2 and "full-range" for Set 3): decay factors compare sets of one
/// group only.
struct EpisodeRecord : ResultRecord {
  std::string pipeline;  ///< the run's pipeline name; " (PointNav)" appended for PointNav lines
  std::string set;       ///< the line's "bin"; else the dataset folder name; else "-"
  std::string scene;     ///< scene_name(scene_id): the file stem, used in tables
  int run = -1;          ///< index into LoadedRuns::runs
  int line = 0;          ///< 1-based line number in that run's results.jsonl
};

struct RunLoadOptions {
  bool skip_bad_lines = false;  ///< warn and go on instead of failing on a corrupt line
  bool keep_trajectories = true;
};

struct LoadedRuns {
  std::vector<RunInfo> runs;
  std::vector<EpisodeRecord> records;  ///< sorted by (pipeline, set, scene_id, episode_id)
  int skipped_lines = 0;
};

/// The pipeline name of a manifest: "pipeline_name" at the top level, else the fingerprint
/// pipeline's "name", else its "agent" (the preset name for the built-in pipelines).
std::string pipeline_name_of(const json& manifest);

/// Expands run arguments (see the rules above) into run folders, sorted and unique.
/// @throws InputError when an argument is missing or holds no run.
std::vector<fs::path> expand_run_dirs(const std::vector<fs::path>& args);

/// Reads and merges the runs. @throws InputError (see the rules above).
LoadedRuns load_runs(const std::vector<fs::path>& run_dirs, const RunLoadOptions& options = {});

}  // namespace beyond
