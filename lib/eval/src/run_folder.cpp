// The run folder: fingerprint, resume, manifest and the appended results (stages.hpp).
#include <beyond/agents/external.hpp>
#include <beyond/core/error.hpp>
#include <beyond/eval/stages.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace beyond {

namespace {

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

/// The complete lines a resume keeps: their records (without trajectories) and their bytes.
struct KeptLines {
  std::vector<ResultRecord> records;
  std::string bytes;
};

/// The refusals, and what a resume keeps. Writes nothing.
KeptLines check_run_folder(const EvalOptions& o, const json& fingerprint) {
  const fs::path results_file = o.out_dir / "results.jsonl";
  const fs::path manifest_file = o.out_dir / "manifest.json";
  std::error_code ec;
  KeptLines kept;
  if (!o.resume) {
    if (fs::exists(results_file, ec) || fs::exists(manifest_file, ec))
      throw UsageError(o.out_dir.string() +
                       " already holds a run; pass --resume to continue it or use a new --out");
    return kept;
  }
  if (fs::exists(manifest_file, ec)) {
    const json old = read_json(manifest_file);
    if (!old.contains("fingerprint") || old["fingerprint"] != fingerprint)
      throw UsageError("--resume: " + manifest_file.string() +
                       " was written for other episodes, pipeline or options; use a new --out");
  }
  // Trajectories (tens of kB per episode) stay on disk: the records only feed the summary.
  read_result_lines(results_file, PartialLastLine::Drop, false, [&](ResultLine& line) {
    if (!line.problem.empty())
      throw InputError(results_file.string(), "line " + std::to_string(line.number), line.problem);
    kept.bytes.append(line.text.data(), line.text.size());
    kept.bytes += '\n';
    kept.records.push_back(std::move(line.record));
  });
  return kept;
}

ordered_json manifest_of(const EvalOptions& o, const json& fingerprint,
                         const std::string& agent_name) {
  ordered_json manifest;
  manifest["tool"] = "beyond eval";
  manifest["tool_version"] = o.tool_version;
  manifest["host"] = host_name();
  // The name reports group by: a preset file's stem, else the name an external agent announced
  // ("external:<name>"), else the built-in preset's name.
  std::error_code ec;
  const fs::path src(o.pipeline.source);
  manifest["pipeline_name"] = fs::is_regular_file(src, ec) ? src.stem().string()
                              : !agent_name.empty()        ? agent_name
                                                           : o.pipeline.source;
  manifest["episodes"] = o.episodes.string();
  manifest["scenes_dir"] = o.scenes_dir.string();
  manifest["fingerprint"] = fingerprint;
  return manifest;
}

}  // namespace

json eval_fingerprint(const EvalOptions& o, const std::string& episodes_hash) {
  json classes = o.classes;
  json fp{{"pipeline", to_json(o.pipeline)},
          {"sensor", to_json(o.sensor)},
          {"agent", to_json(o.agent)},
          {"episodes_hash", episodes_hash},
          {"seed", o.seed},
          {"shard", std::to_string(o.shard.k) + "/" + std::to_string(o.shard.n)},
          {"max_episodes", o.max_episodes},
          {"classes", classes}};
  // Only when set, so the runs written before the option existed still resume.
  if (o.record_trajectories) fp["record"] = json::array({"trajectories"});
  if (json load = o.scene_load.to_json(); !load.is_null()) fp["scene_load"] = std::move(load);
  return fp;
}

ResultStore::ResultStore(const fs::path& results_file, std::vector<ResultRecord> records)
    : file_(results_file),
      out_(results_file, std::ios::app | std::ios::binary),
      records_(std::move(records)) {
  if (!out_) throw Error("cannot open " + file_.string() + " for appending");
  for (const auto& r : records_) keys_.insert(r.key());
}

bool ResultStore::has(const Episode& episode) const {
  return keys_.count(episode.scene_id + "/" + episode.episode_id) != 0;
}

void ResultStore::append(ResultRecord r) {
  const std::string line = r.to_json().dump();
  r.trajectory.reset();
  std::lock_guard<std::mutex> lock(mutex_);
  out_ << line << "\n";
  out_.flush();
  // Stop at the first failed write (a full disk, a file-size limit): the episodes after it would
  // be computed for nothing. The lines written so far stay, and --resume continues from them.
  if (!out_) fail_write(errno);
  keys_.insert(r.key());
  records_.push_back(std::move(r));
}

void ResultStore::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!out_) fail_write(errno);
}

void ResultStore::fail_write(int err) const {
  throw Error("writing " + file_.string() + " failed" +
              (err != 0 ? " (" + std::string(std::strerror(err)) + ")" : std::string()) +
              "; the results written so far are kept: free space, then run again with --resume");
}

std::unique_ptr<ResultStore> open_run_folder(const EvalOptions& o, const json& fingerprint,
                                             const std::string& agent_name) {
  KeptLines kept = check_run_folder(o, fingerprint);
  const fs::path results_file = o.out_dir / "results.jsonl";
  write_json(o.out_dir / "manifest.json", manifest_of(o, fingerprint, agent_name));
  // Only the complete lines (drops a truncated tail) before appending.
  write_file_atomic(results_file, kept.bytes);
  return std::make_unique<ResultStore>(results_file, std::move(kept.records));
}

std::string run_agent_name(const Agent& agent) {
  const auto* external = dynamic_cast<const ExternalAgent*>(&agent);
  if (external == nullptr || external->announced_name().empty()) return "";
  return "external:" + external->announced_name();
}

}  // namespace beyond
