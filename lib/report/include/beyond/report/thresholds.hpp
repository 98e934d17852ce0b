#pragma once
/// @file Threshold checks for CI: a JSON list of
/// {"pipeline": P, "set": S, "class": C, "metric": M, "min": x} (or "max", or both), with
/// optional "scene" (default "all") and "subset" ("all" or "successful", default "all").
/// "*" in pipeline, scene, set or class matches every value present in the data (not the "all"
/// margin, which is named "all"); a missing pipeline, set or class means "*".
/// Metrics: every metric_infos() name ("dtg" = distance_to_goal) and the counts "episodes",
/// "valid", "invalid", "successes". Bounds are inclusive: value >= min, value <= max.
/// A threshold that matches no group is an error, not a pass; a matched group without a value
/// (no valid episodes) fails.
#include <beyond/core/io.hpp>
#include <beyond/report/aggregate.hpp>
#include <beyond/report/tables.hpp>

#include <optional>
#include <string>
#include <vector>

namespace beyond {

struct Threshold {
  std::string pipeline = "*", scene = kAll, set = "*", category = "*";
  std::string metric;
  std::string subset = "all";
  std::optional<double> min, max;
  std::string source;  ///< "<file>: [i]" for messages
};

/// Parses a thresholds file. @throws InputError naming the entry and field.
std::vector<Threshold> read_thresholds(const fs::path& file);
std::vector<Threshold> thresholds_from_json(const json& j, const std::string& source);

struct ThresholdResult {
  const Threshold* threshold = nullptr;
  GroupKey group;
  std::optional<double> value;
  bool pass = false;
  std::string note;  ///< why it failed, e.g. "below min" or "no valid episodes"
};

struct ThresholdReport {
  std::vector<ThresholdResult> results;
  int failed = 0;
  bool ok() const { return failed == 0; }
  /// pipeline, scene, set, class, metric, bound, value, verdict.
  TableDoc table() const;
};

/// Checks every threshold against every matching group.
/// @throws InputError when a threshold matches no group.
ThresholdReport check_thresholds(const Aggregate& a, const std::vector<Threshold>& thresholds);

}  // namespace beyond
