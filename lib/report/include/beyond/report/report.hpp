#pragma once
/// @file `beyond report`: reads run folders, aggregates, and writes tables (Markdown, CSV, JSON,
/// LaTeX), plots (gnuplot), episode maps and a self-contained index.html into one folder;
/// optionally checks thresholds.
///
/// Layout of the output folder:
///   tables/<name>.{md,csv,json,tex}   scene_summary, pipeline_comparison, class_summary, decay,
///                                     metrics, scene_stats (when known), thresholds (when given)
///   report.md                         every Markdown table in one file
///   aggregate.json, groups.csv        every group with every statistic (json / csv formats)
///   plots/*.{png,svg,pdf}             bars, lines, count grids (unless no plots)
///   maps/*.png                        best and worst episode per (pipeline, set), from
///                                     runs recorded with trajectories
///   index.html                        every table and plot, images embedded (html format)
/// Every file is written atomically. Nothing is written when the input is bad or a threshold
/// matches no data.
#include <beyond/core/io.hpp>
#include <beyond/report/aggregate.hpp>
#include <beyond/report/results.hpp>

#include <string>
#include <vector>

namespace beyond {

struct ReportOptions {
  std::vector<fs::path> runs;  ///< run folders (or folders of run folders)
  fs::path out_dir;
  std::vector<std::string> formats = {"md", "csv", "json", "tex", "html"};
  fs::path thresholds;   ///< thresholds JSON; empty = none
  fs::path scene_stats;  ///< `beyond scene-stats --json` output; empty = compute from scenes
  bool compute_scene_stats = true;  ///< load the scenes named by the manifests when needed
  bool skip_bad_lines = false;
  bool plots = true;
  bool maps = true;
  fs::path cache_dir = ".cache/navmesh";  ///< navmesh cache for the episode maps
  AggregateOptions aggregate;
  std::string title = "beyond report";
};

struct ReportResult {
  std::vector<fs::path> files;  ///< everything written
  int runs = 0, episodes = 0, invalid = 0, skipped_lines = 0, plots = 0, maps = 0;
  bool has_thresholds = false;
  int thresholds_checked = 0, thresholds_failed = 0;
  std::string summary;  ///< Markdown for the terminal: comparison + threshold verdicts
};

/// Parses "md,csv,json,tex,html" (any subset, any order). @throws UsageError otherwise.
std::vector<std::string> parse_formats(const std::string& text);

/// Runs the whole report. @throws InputError / UsageError for bad input (before writing).
ReportResult run_report(const ReportOptions& options);

/// Standard base64 (RFC 4648) of bytes, for images embedded in HTML.
std::string base64_encode(const std::string& bytes);

}  // namespace beyond
