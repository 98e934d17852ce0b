// Stages before and after the episodes: selection, scene plan, summary (stages.hpp).
#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/eval/stages.hpp>
#include <beyond/task/scene_path.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace beyond {

namespace {

/// M of `episodes` spread evenly over their order: index floor(i * n / M).
std::vector<const Episode*> spread(const std::vector<const Episode*>& episodes, size_t m) {
  const size_t n = episodes.size();
  std::vector<const Episode*> out;
  out.reserve(m);
  for (size_t i = 0; i < m; ++i) out.push_back(episodes[i * n / m]);
  return out;
}

}  // namespace

std::vector<const Episode*> select_episodes(const EpisodeDataset& dataset,
                                            const std::vector<std::string>& classes,
                                            const Shard& shard, int max_episodes) {
  const std::set<std::string> wanted(classes.begin(), classes.end());
  std::vector<const Episode*> all;
  for (const auto& e : dataset.episodes)
    if (wanted.empty() || wanted.count(e.object_category)) all.push_back(&e);
  for (const auto& c : wanted)
    if (std::none_of(all.begin(), all.end(),
                     [&](const Episode* e) { return e->object_category == c; }))
      log_warn("eval: no episode has category \"" + c + "\" (--classes)");
  std::stable_sort(all.begin(), all.end(), [](const Episode* a, const Episode* b) {
    return std::tie(a->scene_id, a->episode_id) < std::tie(b->scene_id, b->episode_id);
  });
  std::vector<const Episode*> mine;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<size_t>(shard.n)) == shard.k) mine.push_back(all[i]);
  if (max_episodes > 0 && mine.size() > static_cast<size_t>(max_episodes))
    return spread(mine, static_cast<size_t>(max_episodes));
  return mine;
}

std::vector<SceneJob> plan_scenes(const std::vector<const Episode*>& selected,
                                  const fs::path& episodes, const fs::path& scenes_dir) {
  std::map<std::string, SceneJob> jobs;
  for (const Episode* e : selected) {
    SceneJob& job = jobs[e->scene_id];
    if (job.scene_id.empty()) {
      job.scene_id = e->scene_id;
      job.path = scene_path(scenes_dir, e->scene_id);
      std::error_code ec;
      if (!fs::exists(job.path, ec)) {
        // Name the file the episode came from where the layout tells it (content/<scene>).
        std::string file = episodes.string();
        const fs::path content = episodes / "content" / (scene_name(e->scene_id) + ".json.gz");
        if (fs::is_regular_file(content, ec)) file = content.string();
        throw InputError(file, "scene_id",
                         "scene \"" + e->scene_id + "\" of episode " + e->episode_id +
                             " not found at " + job.path.string() + " (see --scenes-dir)");
      }
    }
    job.episodes.push_back(e);
  }
  std::vector<SceneJob> out;
  out.reserve(jobs.size());
  for (auto& [id, job] : jobs) out.push_back(std::move(job));
  return out;
}

EvalSummary summarise(const std::vector<ResultRecord>& records,
                      const std::vector<const Episode*>& selection) {
  struct Acc {
    int n = 0, valid = 0;
    double s = 0, spl = 0, soft = 0;
  };
  std::set<std::string> mine;
  for (const Episode* e : selection) mine.insert(e->scene_id + "/" + e->episode_id);
  // "~all" sorts after every bin and category name.
  const std::string all = "~all";
  std::map<std::pair<std::string, std::string>, Acc> cells;
  for (const auto& r : records) {
    if (!mine.count(r.key())) continue;
    const std::string bin = r.bin.empty() ? "-" : r.bin;
    for (const auto& key :
         {std::make_pair(bin, r.category), std::make_pair(bin, all), std::make_pair(all, all)}) {
      Acc& a = cells[key];
      ++a.n;
      if (!r.measures.valid) continue;
      ++a.valid;
      a.s += r.measures.success;
      a.spl += r.measures.spl;
      a.soft += r.measures.softspl;
    }
  }
  EvalSummary s;
  s.selected = static_cast<int>(selection.size());
  for (const auto& [key, a] : cells) {
    SummaryRow row;
    row.bin = key.first == all ? "all" : key.first;
    row.category = key.second == all ? "all" : key.second;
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

}  // namespace beyond
