#include <beyond/core/error.hpp>
#include <beyond/core/parallel.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/table.hpp>
#include <beyond/report/aggregate.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <tuple>

namespace beyond {

const std::vector<MetricInfo>& metric_infos() {
  static const std::vector<MetricInfo> m = {
      {"success", "success", true, true, 3},
      {"spl", "SPL", false, true, 3},
      {"softspl", "SoftSPL", false, true, 3},
      {"distance_to_goal", "DTG (m)", false, false, 2},
      {"steps", "steps", false, false, 1},
      {"collisions", "collisions", false, false, 1},
      {"path_length", "path (m)", false, false, 2},
      {"d_init", "d_init (m)", false, false, 2},
      {"fto", "FTO (step)", false, false, 1},
      {"fto_seen", "seen", true, true, 3},
  };
  return m;
}

const MetricInfo* find_metric(const std::string& name) {
  const std::string n = name == "dtg" ? "distance_to_goal" : name;
  for (const auto& m : metric_infos())
    if (m.name == n) return &m;
  return nullptr;
}

const Stat& SubsetStats::at(const std::string& metric) const {
  static const Stat empty;
  auto it = stats.find(metric);
  return it == stats.end() ? empty : it->second;
}

bool GroupKey::operator<(const GroupKey& o) const {
  return std::tie(pipeline, scene, set, category) <
         std::tie(o.pipeline, o.scene, o.set, o.category);
}
bool GroupKey::operator==(const GroupKey& o) const {
  return std::tie(pipeline, scene, set, category) ==
         std::tie(o.pipeline, o.scene, o.set, o.category);
}
std::string GroupKey::str() const {
  return pipeline + "/" + scene + "/" + set + "/" + category;
}

const Group* Aggregate::find(const std::string& pipeline, const std::string& scene,
                             const std::string& set, const std::string& category) const {
  auto it = groups.find(GroupKey{pipeline, scene, set, category});
  return it == groups.end() ? nullptr : &it->second;
}

bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

double z_of_confidence(double confidence) {
  if (std::fabs(confidence - 0.90) < 1e-9) return 1.6448536269514722;
  if (std::fabs(confidence - 0.95) < 1e-9) return 1.959963984540054;
  if (std::fabs(confidence - 0.99) < 1e-9) return 2.5758293035489004;
  throw UsageError("confidence must be 0.90, 0.95 or 0.99");
}

std::pair<double, double> wilson_interval(int k, int n, double z) {
  const double nn = n, p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

/// Type-7 quantile of sorted values.
double quantile(const std::vector<double>& sorted, double q) {
  const double h = (static_cast<double>(sorted.size()) - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

namespace {

/// Mean and sample std of one column; the CI is left to the caller.
Stat moments(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  s.mean = mean;
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return s;
}

/// Statistics of columns of equal length (the metrics of the same episodes). The bootstrap
/// resamples episodes, so one draw of indices serves every column.
std::vector<Stat> column_stats(const std::vector<std::vector<double>>& cols,
                               const AggregateOptions& o, uint64_t seed) {
  std::vector<Stat> out;
  for (const auto& c : cols) out.push_back(moments(c));
  if (cols.empty() || cols.front().empty()) return out;
  const size_t n = cols.front().size(), nc = cols.size();
  const double z = z_of_confidence(o.confidence);
  if (o.bootstrap > 0 && n <= static_cast<size_t>(o.bootstrap_max_n)) {
    std::vector<double> rows(n * nc);  // row-major: episode i, column c
    for (size_t c = 0; c < nc; ++c)
      for (size_t i = 0; i < n; ++i) rows[i * nc + c] = cols[c][i];
    const size_t b_count = static_cast<size_t>(o.bootstrap);
    std::vector<std::vector<double>> means(nc, std::vector<double>(b_count));
    std::vector<double> sums(nc);
    Rng rng(seed);
    for (size_t b = 0; b < b_count; ++b) {
      std::fill(sums.begin(), sums.end(), 0.0);
      for (size_t i = 0; i < n; ++i) {
        const double* row = &rows[rng.below(n) * nc];
        for (size_t c = 0; c < nc; ++c) sums[c] += row[c];
      }
      for (size_t c = 0; c < nc; ++c) means[c][b] = sums[c] / static_cast<double>(n);
    }
    const double alpha = 1.0 - o.confidence;
    for (size_t c = 0; c < nc; ++c) {
      std::sort(means[c].begin(), means[c].end());
      out[c].ci_lo = quantile(means[c], alpha / 2);
      out[c].ci_hi = quantile(means[c], 1 - alpha / 2);
      out[c].ci_method = "bootstrap";
    }
  } else {
    for (auto& s : out) {
      const double half = z * *s.std / std::sqrt(static_cast<double>(s.n));
      s.ci_lo = *s.mean - half;
      s.ci_hi = *s.mean + half;
      s.ci_method = "normal";
    }
  }
  return out;
}

}  // namespace

Stat compute_stat(const std::vector<double>& v, bool rate, const AggregateOptions& o,
                  uint64_t seed) {
  if (!rate) return column_stats({v}, o, seed).front();
  Stat s = moments(v);
  if (v.empty()) return s;
  int k = 0;
  for (double x : v) k += x > 0.5 ? 1 : 0;
  const auto [lo, hi] = wilson_interval(k, s.n, z_of_confidence(o.confidence));
  s.ci_lo = lo;
  s.ci_hi = hi;
  s.ci_method = "wilson";
  return s;
}

namespace {

double metric_value(const EpisodeRecord& r, const std::string& m) {
  if (m == "success") return r.measures.success;
  if (m == "spl") return r.measures.spl;
  if (m == "softspl") return r.measures.softspl;
  if (m == "distance_to_goal") return r.measures.distance_to_goal;
  if (m == "steps") return r.measures.steps;
  if (m == "collisions") return r.measures.collisions;
  if (m == "path_length") return r.measures.path_length;
  if (m == "d_init") return r.measures.d_init;
  if (m == "fto") return r.measures.fto;
  if (m == "fto_seen") return r.measures.fto >= 0 ? 1.0 : 0.0;
  return 0.0;
}

SubsetStats subset_stats(const std::vector<const EpisodeRecord*>& rs, const GroupKey& key,
                         const std::string& subset, const AggregateOptions& o) {
  SubsetStats out;
  out.episodes = static_cast<int>(rs.size());
  // Rates: Wilson. FTO: over the episodes where the target was seen. The rest share one
  // bootstrap over the subset's episodes.
  std::vector<std::string> shared;
  std::vector<std::vector<double>> cols;
  for (const auto& m : metric_infos()) {
    std::vector<double> values;
    values.reserve(rs.size());
    for (const EpisodeRecord* r : rs) {
      if (m.name == "fto" && r->measures.fto < 0) continue;
      values.push_back(metric_value(*r, m.name));
    }
    if (m.rate || m.name == "fto") {
      const uint64_t seed = derive_seed(o.seed, key.str() + "|" + subset + "|" + m.name);
      out.stats[m.name] = compute_stat(values, m.rate, o, seed);
    } else {
      shared.push_back(m.name);
      cols.push_back(std::move(values));
    }
  }
  const std::vector<Stat> st =
      column_stats(cols, o, derive_seed(o.seed, key.str() + "|" + subset + "|episodes"));
  for (size_t c = 0; c < shared.size(); ++c) out.stats[shared[c]] = st[c];
  return out;
}

std::optional<double> mean_of(const Group* g, const char* metric) {
  if (g == nullptr) return std::nullopt;
  return g->all.at(metric).mean;
}

void decay_factor(const std::optional<double>& from, const std::optional<double>& to,
                  std::optional<double>& factor, std::string& text) {
  if (!from || !to) {
    text = "n/a";
  } else if (*to > 0) {
    factor = *from / *to;
    text = fmt(*factor, 2);
  } else {
    text = *from > 0 ? "inf" : "n/a";
  }
}

}  // namespace

Aggregate aggregate(const std::vector<EpisodeRecord>& records, const AggregateOptions& o) {
  (void)z_of_confidence(o.confidence);
  if (o.bootstrap < 0) throw UsageError("--bootstrap must be >= 0");
  Aggregate a;
  a.options = o;
  std::set<std::string> pipelines, scenes, sets, categories;
  std::map<std::string, std::string> group_of_set;  ///< the first bin_group seen per set
  std::map<GroupKey, std::vector<const EpisodeRecord*>> members;
  for (const auto& r : records) {
    pipelines.insert(r.pipeline);
    scenes.insert(r.scene);
    sets.insert(r.set);
    group_of_set.emplace(r.set, r.bin_group.value_or(""));
    categories.insert(r.category);
    for (int mask = 0; mask < 16; ++mask) {
      GroupKey k{(mask & 1) ? kAll : r.pipeline, (mask & 2) ? kAll : r.scene,
                 (mask & 4) ? kAll : r.set, (mask & 8) ? kAll : r.category};
      members[k].push_back(&r);
    }
  }
  a.pipelines.assign(pipelines.begin(), pipelines.end());
  a.scenes.assign(scenes.begin(), scenes.end());
  a.sets.assign(sets.begin(), sets.end());
  std::sort(a.sets.begin(), a.sets.end(), natural_less);
  a.categories.assign(categories.begin(), categories.end());

  // Groups are independent (each bootstrap has its own seed): compute them in parallel.
  std::vector<std::pair<const GroupKey*, const std::vector<const EpisodeRecord*>*>> todo;
  for (const auto& [key, rs] : members) todo.emplace_back(&key, &rs);
  std::vector<Group> groups(todo.size());
  beyond::parallel_for_each_index(size_t(0), todo.size(), [&](size_t i) {
    const GroupKey& key = *todo[i].first;
    Group& g = groups[i];
    g.key = key;
    g.episodes = static_cast<int>(todo[i].second->size());
    std::vector<const EpisodeRecord*> valid, successful;
    for (const EpisodeRecord* r : *todo[i].second) {
      const EpisodeMeasures& m = r->measures;
      if (!m.valid) {
        ++g.invalid;
        ++g.invalid_reasons[m.invalid_reason == InvalidReason::None ? "unknown"
                                                                    : to_string(m.invalid_reason)];
        continue;
      }
      valid.push_back(r);
      if (m.success > 0.5) successful.push_back(r);
      g.d_init_min = g.d_init_min ? std::min(*g.d_init_min, m.d_init) : m.d_init;
      g.d_init_max = g.d_init_max ? std::max(*g.d_init_max, m.d_init) : m.d_init;
    }
    g.valid = static_cast<int>(valid.size());
    g.successes = static_cast<int>(successful.size());
    g.all = subset_stats(valid, key, "all", o);
    g.successful = subset_stats(successful, key, "successful", o);
  });
  for (auto& g : groups) {
    const GroupKey key = g.key;
    a.groups.emplace(key, std::move(g));
  }

  std::vector<std::string> ps = a.pipelines, ss = a.scenes, cs = a.categories;
  ps.push_back(kAll);
  ss.push_back(kAll);
  cs.push_back(kAll);
  // Consecutive sets (natural order) of one bin group: Set 3 of the thesis spans Sets 0-2 in its
  // own group, so a "decay" from Set 2 to Set 3 would mean nothing.
  std::vector<std::pair<std::string, std::string>> steps;
  for (size_t i = 0; i < a.sets.size(); ++i)
    for (size_t j = i + 1; j < a.sets.size(); ++j)
      if (group_of_set[a.sets[j]] == group_of_set[a.sets[i]]) {
        steps.emplace_back(a.sets[i], a.sets[j]);
        break;
      }
  for (const auto& p : ps)
    for (const auto& s : ss)
      for (const auto& c : cs)
        for (const auto& [set_from, set_to] : steps) {
          const Group* from = a.find(p, s, set_from, c);
          const Group* to = a.find(p, s, set_to, c);
          if (from == nullptr && to == nullptr) continue;
          DecayRow d;
          d.pipeline = p;
          d.scene = s;
          d.category = c;
          d.from = set_from;
          d.to = set_to;
          d.success_from = mean_of(from, "success");
          d.success_to = mean_of(to, "success");
          d.spl_from = mean_of(from, "spl");
          d.spl_to = mean_of(to, "spl");
          decay_factor(d.success_from, d.success_to, d.success_factor, d.success_text);
          decay_factor(d.spl_from, d.spl_to, d.spl_factor, d.spl_text);
          a.decay.push_back(std::move(d));
        }
  return a;
}

namespace {
ordered_json opt(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? ordered_json(*v) : ordered_json(nullptr);
}
ordered_json subset_json(const SubsetStats& s) {
  ordered_json j;
  j["episodes"] = s.episodes;
  ordered_json m = ordered_json::object();
  for (const auto& info : metric_infos()) m[info.name] = to_json(s.at(info.name));
  j["metrics"] = m;
  return j;
}
}  // namespace

ordered_json to_json(const Stat& s) {
  ordered_json j;
  j["n"] = s.n;
  j["mean"] = opt(s.mean);
  j["std"] = opt(s.std);
  j["ci95"] =
      s.ci_lo && s.ci_hi ? ordered_json::array({*s.ci_lo, *s.ci_hi}) : ordered_json(nullptr);
  j["ci_method"] = s.ci_method.empty() ? ordered_json(nullptr) : ordered_json(s.ci_method);
  return j;
}

ordered_json to_json(const Aggregate& a) {
  ordered_json j;
  j["confidence"] = a.options.confidence;
  j["ci_methods"] = {{"rates", "wilson"},
                     {"others", a.options.bootstrap > 0 ? "bootstrap (percentile)" : "normal"},
                     {"bootstrap_resamples", a.options.bootstrap},
                     {"bootstrap_max_n", a.options.bootstrap_max_n},
                     {"bootstrap_seed", a.options.seed}};
  j["pipelines"] = a.pipelines;
  j["scenes"] = a.scenes;
  j["sets"] = a.sets;
  j["classes"] = a.categories;
  ordered_json groups = ordered_json::array();
  for (const auto& [key, g] : a.groups) {
    ordered_json gj;
    gj["pipeline"] = key.pipeline;
    gj["scene"] = key.scene;
    gj["set"] = key.set;
    gj["class"] = key.category;
    gj["episodes"] = g.episodes;
    gj["valid"] = g.valid;
    gj["invalid"] = g.invalid;
    gj["invalid_reasons"] = g.invalid_reasons;
    gj["successes"] = g.successes;
    gj["d_init_range"] =
        g.d_init_min ? ordered_json::array({*g.d_init_min, *g.d_init_max}) : ordered_json(nullptr);
    gj["all"] = subset_json(g.all);
    gj["successful"] = subset_json(g.successful);
    groups.push_back(gj);
  }
  j["groups"] = groups;
  ordered_json decay = ordered_json::array();
  for (const auto& d : a.decay) {
    ordered_json dj;
    dj["pipeline"] = d.pipeline;
    dj["scene"] = d.scene;
    dj["class"] = d.category;
    dj["from"] = d.from;
    dj["to"] = d.to;
    dj["success_from"] = opt(d.success_from);
    dj["success_to"] = opt(d.success_to);
    dj["success_factor"] = opt(d.success_factor);
    dj["spl_from"] = opt(d.spl_from);
    dj["spl_to"] = opt(d.spl_to);
    dj["spl_factor"] = opt(d.spl_factor);
    decay.push_back(dj);
  }
  j["decay"] = decay;
  return j;
}

}  // namespace beyond
