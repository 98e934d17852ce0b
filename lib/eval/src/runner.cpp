#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/parallel.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/table.hpp>
#include <beyond/core/text.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/eval/stages.hpp>
#include <beyond/task/habitat_io.hpp>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <mutex>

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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The progress line and the counters of the episodes run now, shared by the workers.
struct RunProgress {
  RunProgress(const EvalOptions& o, int todo)
      : show(o.progress), bar("eval", static_cast<uint64_t>(std::max(todo, 0))) {}
  bool show;
  Progress bar;
  std::mutex mutex;
  int valid = 0;
  double success = 0, spl = 0;
  long long steps = 0;
  double episode_seconds = 0;

  std::string line() const {
    return "success " + fmt(valid ? success / valid : 0.0, 3) + "  SPL " +
           fmt(valid ? spl / valid : 0.0, 3);
  }
  void add(const EpisodeMeasures& m) {
    std::lock_guard<std::mutex> lock(mutex);
    steps += m.steps;
    if (m.valid) {
      ++valid;
      success += m.success;
      spl += m.spl;
    }
    if (show) bar.add(1, line());
  }
};

/// Agents kept from scene to scene: a scene's worker takes one (or makes one) and gives it back
/// after the scene, so an agent's buffers (a modular agent's maps: tens of MB) are allocated
/// once per thread, not once per scene and thread. Every episode starts with the agent's reset().
class AgentPool {
 public:
  explicit AgentPool(const EvalOptions& o) : options_(o) {}
  std::unique_ptr<Agent> take() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<Agent> a = std::move(free_.back());
        free_.pop_back();
        return a;
      }
    }
    return make_eval_agent(options_);
  }
  void give(std::unique_ptr<Agent> a) {
    if (!a) return;
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(a));
  }

 private:
  const EvalOptions& options_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Agent>> free_;
};

/// Runs the job's episodes that are not in `store` yet, one per task on `arena`'s threads, each
/// worker with its own task and an agent of `agents`; appends each record to `store`.
void run_scene(SceneJob& job, const EpisodeDataset& dataset, const EvalContext& ctx,
               tbb::task_arena& arena, ResultStore& store, RunProgress& progress,
               AgentPool& agents) {
  const std::unique_ptr<EvalScene> scene = load_eval_scene(job, dataset, ctx);
  tbb::enumerable_thread_specific<EvalWorker> workers(
      [&] { return make_worker(*scene, ctx, agents.take()); });
  const auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] {
    // Grain 1 with the simple partitioner: one episode per task, so both workers stay busy on
    // the scene's last few (long) episodes.
    beyond::parallel_for(
        tbb::blocked_range<size_t>(0, job.episodes.size(), 1),
        [&](const tbb::blocked_range<size_t>& range) {
          for (size_t i = range.begin(); i != range.end(); ++i) {
            ResultRecord r = run_episode(workers.local(), *scene, ctx, *job.episodes[i]);
            progress.add(r.measures);
            store.append(std::move(r));
          }
        },
        tbb::simple_partitioner());
  });
  progress.episode_seconds += seconds_since(t0);
  for (EvalWorker& w : workers) agents.give(std::move(w.agent));
}

/// Removes the episodes `store` already has from the jobs; returns how many.
int skip_done(std::vector<SceneJob>& jobs, const ResultStore& store) {
  int skipped = 0;
  for (auto& job : jobs) {
    auto& eps = job.episodes;
    const size_t before = eps.size();
    eps.erase(
        std::remove_if(eps.begin(), eps.end(), [&](const Episode* e) { return store.has(*e); }),
        eps.end());
    skipped += static_cast<int>(before - eps.size());
  }
  return skipped;
}

}  // namespace

std::vector<ordered_json> read_results(const fs::path& file) {
  std::vector<ordered_json> out;
  read_result_lines(file, PartialLastLine::Drop, true, [&](ResultLine& line) {
    if (!line.problem.empty())
      throw InputError(file.string(), "line " + std::to_string(line.number), line.problem);
    out.push_back(ordered_json::parse(line.text.begin(), line.text.end()));
  });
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
  return hex_digits(h);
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
              {"task", to_string(task)},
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

EvalSummary run_eval(const EvalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out_dir.empty()) throw UsageError("--out is required");
  if (o.max_episodes < 0) throw UsageError("--max-episodes must be >= 0");
  o.sensor.validate("--sensor");
  // The pipeline first: an agent that needs privileged information must be granted it (an
  // external agent is started and says hello here, and may name the run).
  AgentPool agents(o);
  std::unique_ptr<Agent> first = make_eval_agent(o);
  const std::string agent_name = run_agent_name(*first);
  agents.give(std::move(first));
  const EpisodeDataset dataset = read_dataset(o.episodes);
  const std::vector<const Episode*> selected =
      select_episodes(dataset, o.classes, o.shard, o.max_episodes);
  // Scenes must exist before anything is written.
  std::vector<SceneJob> jobs = plan_scenes(selected, o.episodes, o.scenes_dir);
  const EvalContext ctx(o, dataset.task, &dataset.category_to_task_category_id);
  const std::unique_ptr<ResultStore> store =
      open_run_folder(o, eval_fingerprint(o, dataset_hash(o.episodes)), agent_name);
  const int skipped = skip_done(jobs, *store);
  const int todo = static_cast<int>(selected.size()) - skipped;

  RunProgress progress(o, todo);
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  for (auto& job : jobs)
    if (!job.episodes.empty()) run_scene(job, dataset, ctx, arena, *store, progress, agents);
  if (o.progress) progress.bar.finish(progress.line());
  store->finish();

  EvalSummary s = summarise(store->records(), selected);
  s.skipped = skipped;
  s.ran = todo;
  s.task = dataset.task;
  s.steps = progress.steps;
  s.episode_seconds = progress.episode_seconds;
  s.seconds = seconds_since(t0);
  return s;
}

}  // namespace beyond
