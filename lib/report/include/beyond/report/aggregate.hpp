#pragma once
/// @file Aggregation of episode records for `beyond report`: groups pipeline × scene × set ×
/// class and every margin of them ("all"), and for each group the mean, standard deviation and
/// a 95 % confidence interval of every metric, over All valid episodes and over the Successful
/// subset (the thesis' "Successful vs All").
///
/// - Invalid episodes are excluded from every mean and counted (per reason).
/// - Standard deviation: the sample one (n - 1); 0 for a single value.
/// - Confidence intervals: rates (success, fto_seen) use the Wilson score interval; the other
///   metrics the percentile bootstrap with AggregateOptions::bootstrap resamples of the group's
///   episodes (one draw of episodes serves every metric; FTO has its own over the episodes
///   where the target was seen), drawn from beyond::Rng seeded by derive_seed(seed, group key
///   + subset), so reports are reproducible and independent of the thread count; above
///   bootstrap_max_n values (or with bootstrap = 0) the normal approximation mean ± z·s/√n.
///   Each Stat says which method it used.
/// - FTO is the mean over the episodes where the target was seen (fto >= 0); fto_seen is the
///   fraction of episodes where it was.
/// - Decay: for consecutive sets (in natural order: "set2" before "set10") the factors
///   success(set i) / success(set i+1) and the same for SPL; absent (JSON null) when the next
///   set has a zero value ("inf" in text) or either set has no valid episode ("n/a").
#include <beyond/core/io.hpp>
#include <beyond/report/results.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// The margin label.
inline constexpr const char* kAll = "all";

/// One metric as reports show it.
struct MetricInfo {
  std::string name;   ///< key in JSON and thresholds, e.g. "softspl"
  std::string label;  ///< column label, e.g. "SoftSPL"
  bool rate = false;  ///< a 0/1 value per episode: Wilson interval
  bool higher_is_better = true;
  int digits = 3;  ///< decimals in tables
};

/// success, spl, softspl, distance_to_goal, steps, collisions, path_length, d_init, fto,
/// fto_seen, in this order.
const std::vector<MetricInfo>& metric_infos();
/// The metric called `name` (aliases: "dtg" for distance_to_goal); nullptr when unknown.
const MetricInfo* find_metric(const std::string& name);

/// Statistics of one metric over one subset of one group. Every field is absent when n == 0.
struct Stat {
  int n = 0;  ///< values the statistics are over
  std::optional<double> mean, std, ci_lo, ci_hi;
  std::string ci_method;  ///< "wilson", "bootstrap", "normal"; "" when n == 0
  /// Half the CI width (for error bars); 0 when absent.
  double ci_half_width() const { return ci_lo && ci_hi ? 0.5 * (*ci_hi - *ci_lo) : 0.0; }
};

struct SubsetStats {
  int episodes = 0;                   ///< valid episodes in the subset
  std::map<std::string, Stat> stats;  ///< by metric name (every metric_infos() entry)
  const Stat& at(const std::string& metric) const;
};

struct GroupKey {
  std::string pipeline, scene, set, category;  ///< kAll for a margin
  bool operator<(const GroupKey& o) const;
  bool operator==(const GroupKey& o) const;
  std::string str() const;  ///< "pipeline/scene/set/category"
};

struct Group {
  GroupKey key;
  int episodes = 0;  ///< lines, valid or not
  int valid = 0;
  int invalid = 0;
  int successes = 0;
  std::map<std::string, int> invalid_reasons;
  std::optional<double> d_init_min, d_init_max;  ///< over valid episodes
  SubsetStats all;                               ///< every valid episode
  SubsetStats successful;                        ///< valid episodes with success
};

struct DecayRow {
  std::string pipeline, scene, category;
  std::string from, to;  ///< consecutive sets
  std::optional<double> success_from, success_to, spl_from, spl_to;
  std::optional<double> success_factor, spl_factor;  ///< from / to; absent: see text
  std::string success_text, spl_text;                ///< "6.50", "inf" or "n/a"
};

struct AggregateOptions {
  int bootstrap = 1000;        ///< resamples; 0 = normal approximation everywhere
  int bootstrap_max_n = 2000;  ///< above this many values, the normal approximation
  uint64_t seed = 1;           ///< bootstrap seed
  double confidence = 0.95;    ///< 0.90, 0.95 or 0.99
};

struct Aggregate {
  std::vector<std::string> pipelines, scenes, sets, categories;  ///< sorted (sets naturally)
  std::map<GroupKey, Group> groups;
  std::vector<DecayRow> decay;
  AggregateOptions options;
  /// The group or nullptr (a combination without episodes has no group).
  const Group* find(const std::string& pipeline, const std::string& scene, const std::string& set,
                    const std::string& category) const;
};

Aggregate aggregate(const std::vector<EpisodeRecord>& records,
                    const AggregateOptions& options = {});

/// Natural order: digit runs compare by value ("set2" < "set10").
bool natural_less(const std::string& a, const std::string& b);

/// Wilson score interval for k successes out of n (n > 0) at the normal quantile z.
std::pair<double, double> wilson_interval(int k, int n, double z);
/// The normal quantile for a two-sided confidence level (0.90, 0.95, 0.99).
double z_of_confidence(double confidence);
/// Statistics of `values` (see the file comment); `rate` selects the Wilson interval.
Stat compute_stat(const std::vector<double>& values, bool rate, const AggregateOptions& options,
                  uint64_t seed);

/// JSON of a Stat: {"n", "mean", "std", "ci95": [lo, hi], "ci_method"}; nulls when n == 0.
ordered_json to_json(const Stat& s);
/// The whole aggregate: options, dimensions, every group, decay rows.
ordered_json to_json(const Aggregate& a);

}  // namespace beyond
