// beyond report: tables (md, csv, json, tex), plots, episode maps and index.html from the run
// folders beyond eval writes; --thresholds turns it into a CI gate (exit 1 on a violation).
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/report/report.hpp>

#include <iostream>

namespace {

struct Options {
  std::vector<std::string> runs;
  std::string out, formats = "md,csv,json,tex,html", thresholds, scene_stats,
                   title = "beyond report", cache = ".cache/navmesh";
  bool skip_bad_lines = false, no_plots = false, no_maps = false, no_scene_stats = false;
  int bootstrap = 1000;
  uint64_t seed = 1;
};

int run(const Options& a) {
  using namespace beyond;
  ReportOptions o;
  for (const auto& r : a.runs) o.runs.emplace_back(r);
  o.out_dir = a.out;
  o.formats = parse_formats(a.formats);
  o.thresholds = a.thresholds;
  o.scene_stats = a.scene_stats;
  o.compute_scene_stats = !a.no_scene_stats;
  o.skip_bad_lines = a.skip_bad_lines;
  o.plots = !a.no_plots;
  o.maps = !a.no_maps;
  o.cache_dir = a.cache;
  o.aggregate.bootstrap = a.bootstrap;
  o.aggregate.seed = a.seed;
  o.title = a.title;
  const ReportResult r = run_report(o);
  std::cout << r.summary;
  std::cout << r.episodes << " episode(s) (" << r.invalid << " invalid) from " << r.runs
            << " run folder(s)";
  if (r.skipped_lines > 0) std::cout << ", " << r.skipped_lines << " bad line(s) skipped";
  std::cout << " -> " << a.out << " (" << r.files.size() << " files, " << r.plots << " plots, "
            << r.maps << " maps)\n";
  if (r.has_thresholds) {
    std::cout << (r.thresholds_failed == 0 ? "thresholds: PASS (" : "thresholds: FAIL (")
              << r.thresholds_failed << " of " << r.thresholds_checked << " checks failed)\n";
    if (r.thresholds_failed > 0) return kExitVerdictFailed;
  }
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(report, "report", "Tables, plots and threshold checks from beyond eval runs",
               [](CLI::App& sub) {
                 auto o = std::make_shared<Options>();
                 sub.add_option("--runs", o->runs, "Run folders (or folders of run folders)")
                     ->required()
                     ->expected(1, -1);
                 sub.add_option("--out", o->out, "Report folder")->required();
                 sub.add_option("--format", o->formats, "Outputs: any of md,csv,json,tex,html")
                     ->capture_default_str();
                 sub.add_option(
                     "--thresholds", o->thresholds,
                     "JSON list of {pipeline,set,class,metric,min|max}; exit 1 on a violation");
                 sub.add_option(
                     "--scene-stats", o->scene_stats,
                     "beyond scene-stats --json output for the scene table (default: computed "
                     "from the scenes the manifests name)");
                 sub.add_flag("--no-scene-stats", o->no_scene_stats, "No scene statistics table");
                 sub.add_flag("--skip-bad-lines", o->skip_bad_lines,
                              "Warn about corrupt result lines and go on");
                 sub.add_flag("--no-plots", o->no_plots, "No gnuplot charts");
                 sub.add_flag("--no-maps", o->no_maps, "No episode maps");
                 sub.add_option("--bootstrap", o->bootstrap,
                                "Bootstrap resamples for CIs (0 = normal approx.)")
                     ->check(CLI::Range(0, 100000))
                     ->capture_default_str();
                 sub.add_option("--seed", o->seed, "Bootstrap seed")->capture_default_str();
                 sub.add_option("--cache", o->cache, "Navmesh cache folder (episode maps)")
                     ->capture_default_str();
                 sub.add_option("--title", o->title, "Report title")->capture_default_str();
                 sub.footer(
                     "Exit codes: 0 ok (thresholds pass); 1 a threshold is violated; 2 bad "
                     "input or usage, or a threshold that matches no data; 3 a runtime "
                     "failure.");
                 return [o] { return run(*o); };
               });
