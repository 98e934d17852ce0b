#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/report/results.hpp>
#include <beyond/task/episode.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace beyond {

std::string pipeline_name_of(const json& manifest) {
  if (manifest.contains("pipeline_name") && manifest["pipeline_name"].is_string() &&
      !manifest["pipeline_name"].get<std::string>().empty())
    return manifest["pipeline_name"].get<std::string>();
  const json& fp = manifest.contains("fingerprint") ? manifest["fingerprint"] : manifest;
  if (fp.is_object() && fp.contains("pipeline") && fp["pipeline"].is_object()) {
    const json& p = fp["pipeline"];
    for (const char* key : {"name", "agent"})
      if (p.contains(key) && p[key].is_string() && !p[key].get<std::string>().empty())
        return p[key].get<std::string>();
  }
  return "";
}

namespace {

bool is_run_dir(const fs::path& d) {
  std::error_code ec;
  return fs::is_regular_file(d / "manifest.json", ec) ||
         fs::is_regular_file(d / "results.jsonl", ec);
}

/// The measures that must agree for two lines of one episode to be duplicates.
bool same_measures(const EpisodeRecord& a, const EpisodeRecord& b) {
  return a.measures == b.measures && a.category == b.category;
}

json without_shard(json fp) {
  if (fp.is_object()) fp.erase("shard");
  return fp;
}

json config_of(const json& fp) {
  json c = json::object();
  for (const char* key : {"pipeline", "sensor", "agent"})
    if (fp.is_object() && fp.contains(key)) c[key] = fp[key];
  return c;
}

std::string text_or(const json& j, const char* key, const std::string& fallback) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>()
                                                                : fallback;
}

}  // namespace

std::vector<fs::path> expand_run_dirs(const std::vector<fs::path>& args) {
  if (args.empty()) throw InputError("--runs", "", "no run folders given");
  std::set<fs::path> out;
  for (const auto& a : args) {
    std::error_code ec;
    if (!fs::exists(a, ec)) throw InputError(a.string(), "", "no such run folder");
    if (!fs::is_directory(a, ec))
      throw InputError(a.string(), "", "not a folder (pass the run folder, not a file in it)");
    if (is_run_dir(a)) {
      out.insert(a.lexically_normal());
      continue;
    }
    size_t found = 0;
    for (const auto& e : fs::directory_iterator(a))
      if (e.is_directory() && is_run_dir(e.path())) {
        out.insert(e.path().lexically_normal());
        ++found;
      }
    if (found == 0)
      throw InputError(a.string(), "",
                       "no run here (no manifest.json or results.jsonl, nor run folders below)");
  }
  return {out.begin(), out.end()};
}

namespace {

/// A run folder's manifest.
RunInfo read_manifest(const fs::path& dir) {
  const fs::path manifest_file = dir / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(manifest_file, ec))
    throw InputError(manifest_file.string(), "",
                     "missing: every run folder needs the manifest beyond eval writes");
  const json manifest = read_json(manifest_file);
  if (!manifest.is_object() || !manifest.contains("fingerprint") ||
      !manifest["fingerprint"].is_object())
    throw InputError(manifest_file.string(), "fingerprint", "missing or not an object");
  RunInfo run;
  run.dir = dir;
  run.fingerprint = manifest["fingerprint"];
  run.pipeline = pipeline_name_of(manifest);
  if (run.pipeline.empty())
    throw InputError(manifest_file.string(), "fingerprint.pipeline",
                     "no pipeline name (pipeline_name, pipeline.name or pipeline.agent)");
  run.episodes = text_or(manifest, "episodes", "");
  run.scenes_dir = text_or(manifest, "scenes_dir", "");
  run.shard = text_or(run.fingerprint, "shard", "0/1");
  return run;
}

/// The report's record of a good line of `run` (index run_index).
EpisodeRecord episode_record(ResultLine& line, const RunInfo& run, int run_index,
                             const std::string& fallback_set) {
  EpisodeRecord r;
  static_cast<ResultRecord&>(r) = std::move(line.record);
  if (r.category.empty()) r.category = "-";
  r.scene = scene_name(r.scene_id);
  // PointNav results never share a table row with ObjectNav ones of the same name.
  r.pipeline =
      r.task == EpisodeDataset::Task::PointNav ? run.pipeline + " (PointNav)" : run.pipeline;
  r.set = !r.bin.empty() ? r.bin : fallback_set;
  r.run = run_index;
  r.line = line.number;
  return r;
}

/// Reads the results of `run` (the next of loaded.runs) into loaded.records.
void read_lines(RunInfo& run, const RunLoadOptions& options, LoadedRuns& loaded) {
  const fs::path results_file = run.dir / "results.jsonl";
  std::error_code ec;
  if (!fs::is_regular_file(results_file, ec))
    throw InputError(results_file.string(), "", "missing (the run wrote no results)");
  std::string fallback_set =
      run.episodes.empty() ? "-" : fs::path(run.episodes).lexically_normal().filename().string();
  if (fallback_set.empty()) fallback_set = "-";
  const int run_index = static_cast<int>(loaded.runs.size());
  // Every line, a last one without '\n' too: a damaged line is reported, not hidden.
  read_result_lines(
      results_file, PartialLastLine::Read, options.keep_trajectories, [&](ResultLine& line) {
        if (line.problem.empty()) {
          loaded.records.push_back(episode_record(line, run, run_index, fallback_set));
          ++run.records;
          return;
        }
        const std::string where = results_file.string() + ":" + std::to_string(line.number);
        if (!options.skip_bad_lines)
          throw InputError(where, "", line.problem + " (--skip-bad-lines skips such lines)");
        log_warn("report: skipping " + where + ": " + line.problem);
        ++run.skipped_lines;
        ++loaded.skipped_lines;
      });
}

/// One configuration per pipeline name.
void check_configurations(const LoadedRuns& loaded) {
  std::map<std::string, int> first_of_pipeline;
  for (size_t i = 0; i < loaded.runs.size(); ++i) {
    const RunInfo& run = loaded.runs[i];
    auto [it, fresh] = first_of_pipeline.emplace(run.pipeline, static_cast<int>(i));
    if (fresh) continue;
    const RunInfo& other = loaded.runs[static_cast<size_t>(it->second)];
    if (config_of(other.fingerprint) != config_of(run.fingerprint))
      throw InputError((run.dir / "manifest.json").string(), "fingerprint",
                       "pipeline \"" + run.pipeline + "\" has another configuration (pipeline, " +
                           "sensor or agent) in " + other.dir.string() +
                           "; one name must mean one configuration");
  }
}

/// One episode dataset per (pipeline, set).
void check_sources(const LoadedRuns& loaded) {
  std::map<std::pair<std::string, std::string>, int> source_of;
  for (const auto& r : loaded.records) {
    auto [it, fresh] = source_of.emplace(std::make_pair(r.pipeline, r.set), r.run);
    if (fresh || it->second == r.run) continue;
    const RunInfo& a = loaded.runs[static_cast<size_t>(it->second)];
    const RunInfo& b = loaded.runs[static_cast<size_t>(r.run)];
    if (text_or(a.fingerprint, "episodes_hash", "") != text_or(b.fingerprint, "episodes_hash", ""))
      throw InputError(b.dir.string(), "episodes_hash",
                       "mixed runs: pipeline \"" + r.pipeline + "\" set \"" + r.set +
                           "\" comes from different episode files here (" + b.episodes +
                           ") and in " + a.dir.string() + " (" + a.episodes + ")");
  }
}

/// Sorts the records; the same episode twice is an error (duplicate or conflicting).
void sort_and_check_duplicates(LoadedRuns& loaded) {
  std::sort(loaded.records.begin(), loaded.records.end(),
            [](const EpisodeRecord& a, const EpisodeRecord& b) {
              return std::tie(a.pipeline, a.set, a.scene_id, a.episode_id, a.run, a.line) <
                     std::tie(b.pipeline, b.set, b.scene_id, b.episode_id, b.run, b.line);
            });
  for (size_t i = 1; i < loaded.records.size(); ++i) {
    const EpisodeRecord& a = loaded.records[i - 1];
    const EpisodeRecord& b = loaded.records[i];
    if (std::tie(a.pipeline, a.set, a.scene_id, a.episode_id) !=
        std::tie(b.pipeline, b.set, b.scene_id, b.episode_id))
      continue;
    const std::string where_a =
        (loaded.runs[static_cast<size_t>(a.run)].dir / "results.jsonl").string() + ":" +
        std::to_string(a.line);
    const std::string where_b =
        (loaded.runs[static_cast<size_t>(b.run)].dir / "results.jsonl").string() + ":" +
        std::to_string(b.line);
    const std::string what = "pipeline \"" + a.pipeline + "\" set \"" + a.set + "\" episode " +
                             a.scene_id + "/" + a.episode_id;
    if (same_measures(a, b))
      throw InputError(where_b, "", "duplicate episode: " + what + " is also at " + where_a);
    throw InputError(where_b, "", "conflicting results: " + what + " differs from " + where_a);
  }
}

/// Warns when a run misses some of its shards.
void warn_missing_shards(const LoadedRuns& loaded) {
  std::map<std::string, std::set<std::string>> shards;
  std::map<std::string, std::string> label;
  for (const auto& run : loaded.runs) {
    const std::string key = without_shard(run.fingerprint).dump() + "\n" + run.pipeline;
    shards[key].insert(run.shard);
    label[key] = run.pipeline + " (" + run.episodes + ")";
  }
  for (const auto& [key, have] : shards) {
    const std::string any = *have.begin();
    const auto slash = any.find('/');
    int n = 1;
    try {
      n = slash == std::string::npos ? 1 : std::stoi(any.substr(slash + 1));
    } catch (const std::exception&) {
      n = 1;
    }
    if (static_cast<int>(have.size()) < n)
      log_warn("report: " + label[key] + " has " + std::to_string(have.size()) + " of " +
               std::to_string(n) + " shards; the tables cover only those");
  }
}

}  // namespace

LoadedRuns load_runs(const std::vector<fs::path>& run_dirs, const RunLoadOptions& options) {
  if (run_dirs.empty()) throw InputError("--runs", "", "no runs");
  LoadedRuns loaded;
  for (const auto& dir : run_dirs) {
    RunInfo run = read_manifest(dir);
    read_lines(run, options, loaded);
    loaded.runs.push_back(std::move(run));
  }
  check_configurations(loaded);
  check_sources(loaded);
  sort_and_check_duplicates(loaded);
  warn_missing_shards(loaded);
  log_info("report: " + std::to_string(loaded.records.size()) + " episode(s) from " +
           std::to_string(loaded.runs.size()) + " run folder(s)");
  return loaded;
}

}  // namespace beyond
