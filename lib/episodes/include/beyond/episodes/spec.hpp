#pragma once
/// @file EpisodeSpec: what `beyond gen-episodes` generates — distance bins, classes, counts and the
/// acceptance rules (thesis Sets 0–3, Habitat's PointNav generator rules).
#include <beyond/core/io.hpp>

#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// One distance bin (an episode set), e.g. the thesis' Set 1: geodesic in [2, 4] m, ratio > 1.1.
struct EpisodeBin {
  std::string name;                 ///< output folder name, e.g. "set1"
  double geodesic_min = 0;          ///< metres, inclusive
  double geodesic_max = 0;          ///< metres, inclusive
  std::optional<double> min_ratio;  ///< geodesic / euclidean must be > this (strict), if set
  bool stop_must_fail = false;      ///< STOP as the first action must not succeed
  /// Bins of one group must not overlap; bins in different groups may (the thesis' Set 3 spans
  /// Sets 0–2 on purpose and sits in its own group).
  std::string group = "distance";
};

struct ViewPointSpec {
  double grid = 0.1;            ///< spacing of candidate points around each object, metres
  double max_distance = 1.0;    ///< max horizontal distance from the object's box, metres
  int visibility_samples = 64;  ///< points sampled on the object for the visible fraction (iou)
  double min_iou = 0.0;         ///< a view point must see more than this fraction of the object
};

struct EpisodeSpec {
  std::string task = "objectnav";           ///< "objectnav" or "pointnav"
  std::string agent = "habitat-mp3d-2020";  ///< agent preset (navmesh + camera height)
  std::vector<std::string> classes;         ///< goal classes (CategoryTable names)
  int episodes_per_class = 1024;            ///< per bin, per class, per scene
  double success_distance = 0.1;            ///< metres (ObjectNav: 0.1)
  double same_floor_max_dy = 0.5;           ///< |start.y - goal.y| limit, metres
  double min_island_radius = 1.5;           ///< start island radius lower bound, metres
  int max_retries = 2000;                   ///< candidate starts drawn per episode before giving up
  /// PointNav: episodes per bin per scene; 0 = episodes_per_class x max(1, classes.size()) (the
  /// size of the matching ObjectNav set).
  int episodes_per_set = 0;
  /// PointNav: episodes drawn around one goal point (one geodesic field each); the evaluator
  /// caches one field per goal point, so sharing goals makes evaluation cheaper too.
  int starts_per_goal = 8;
  /// PointNav: goal points tried per group of starts_per_goal episodes before giving up.
  int max_goal_retries = 100;
  ViewPointSpec view_points;
  std::vector<EpisodeBin> bins;

  /// Reads and validates a spec file; InputError names the file and field (empty or inverted
  /// bins, overlapping bins of one group, unknown keys, counts out of range).
  /// PointNav: the episodes per bin per scene this spec asks for (see episodes_per_set).
  int pointnav_episodes_per_set() const;

  static EpisodeSpec from_json_file(const fs::path& path);
  static EpisodeSpec from_json(const json& j, const std::string& source);
  json to_json() const;
  /// Validation only (throws InputError naming `source`).
  void validate(const std::string& source) const;
};

}  // namespace beyond
