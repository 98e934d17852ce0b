#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/table.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/report/episode_map.hpp>
#include <beyond/report/plots.hpp>
#include <beyond/report/report.hpp>
#include <beyond/report/tables.hpp>
#include <beyond/report/thresholds.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>
#include <beyond/scene/stats.hpp>
#include <beyond/task/scene_path.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace beyond {

std::vector<std::string> parse_formats(const std::string& text) {
  static const std::vector<std::string> known = {"md", "csv", "json", "tex", "html"};
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string f; std::getline(ss, f, ',');) {
    f.erase(0, f.find_first_not_of(' '));
    f.erase(f.find_last_not_of(' ') + 1);
    if (f.empty()) continue;
    if (f == "markdown") f = "md";
    if (f == "latex") f = "tex";
    if (std::find(known.begin(), known.end(), f) == known.end())
      throw UsageError("--format: unknown format \"" + f + "\" (md, csv, json, tex, html)");
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  if (out.empty()) throw UsageError("--format: no format given (md, csv, json, tex, html)");
  return out;
}

std::string base64_encode(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint32_t(uint8_t(bytes[i])) << 16) |
                       (uint32_t(uint8_t(bytes[i + 1])) << 8) | uint32_t(uint8_t(bytes[i + 2]));
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += abc[(v >> 6) & 63];
    out += abc[v & 63];
  }
  if (i < bytes.size()) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

bool wants(const ReportOptions& o, const char* f) {
  return std::find(o.formats.begin(), o.formats.end(), f) != o.formats.end();
}

std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : s)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return out.empty() ? "_" : out;
}

struct Figure {
  std::string title;
  std::string section;  ///< "bars", "lines", "grids", "maps"
  std::vector<fs::path> files;
};

/// How the run loaded its scenes (eval --doors, --name-patterns), from its fingerprint.
SceneLoadChoice run_scene_load(const RunInfo& run) {
  return SceneLoadChoice::from_json(
      run.fingerprint.contains("scene_load") ? run.fingerprint.at("scene_load") : json(),
      (run.dir / "manifest.json").string());
}

/// Scene statistics: from the file, or computed from the scenes the manifests name (each loaded
/// as the first run that names it loaded it).
std::optional<json> scene_stats(const ReportOptions& o, const LoadedRuns& runs) {
  if (!o.scene_stats.empty()) return read_json(o.scene_stats);
  if (!o.compute_scene_stats) return std::nullopt;
  std::map<std::string, std::pair<fs::path, SceneLoadChoice>> paths;  // scene label -> file
  for (const auto& r : runs.records) {
    if (paths.count(r.scene)) continue;
    const RunInfo& run = runs.runs[static_cast<size_t>(r.run)];
    paths[r.scene] = {scene_path(run.scenes_dir, r.scene_id), run_scene_load(run)};
  }
  json arr = json::array();
  const CategoryTable cats = CategoryTable::thesis_default();
  for (const auto& [label, scene] : paths) {
    const auto& [path, load] = scene;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec) && !fs::is_directory(path, ec)) {
      log_warn("report: scene " + path.string() +
               " not found; no scene statistics (pass --scene-stats FILE)");
      return std::nullopt;
    }
    try {
      json j = to_json(compute_stats(load_scene(path, load), cats));
      j["scene"] = label;
      arr.push_back(j);
    } catch (const Error& e) {
      log_warn(std::string("report: no scene statistics: ") + e.what());
      return std::nullopt;
    }
  }
  return json{{"scenes", arr}};
}

std::string stat_title(const std::string& p, const std::string& set, const std::string& m) {
  return p + ", " + (set == kAll ? std::string("all sets") : set) + ": " + m;
}

void make_plots(const ReportOptions& o, const Aggregate& a, const LoadedRuns& runs,
                std::vector<Figure>& figures) {
  const fs::path dir = o.out_dir / "plots";
  std::vector<std::string> sets = a.sets;
  sets.push_back(kAll);
  std::vector<std::string> classes = a.categories;
  classes.push_back(kAll);
  const std::vector<std::string> bar_metrics = {"d_init", "steps", "softspl", "spl", "fto"};
  // Charts are collected first so that the progress line knows the total.
  struct Job {
    std::string title, section;
    std::function<std::vector<fs::path>()> draw;
  };
  std::vector<Job> jobs;

  // Bars: per (pipeline, set), classes as groups, Successful beside All.
  for (const auto& p : a.pipelines)
    for (const auto& set : sets)
      for (const auto& m : bar_metrics) {
        const MetricInfo* info = find_metric(m);
        BarChart c;
        c.title = stat_title(p, set, info->label);
        c.ylabel = info->label;
        BarSeries all{"All", {}, {}}, succ{"Successful", {}, {}};
        for (const auto& cls : classes) {
          const Group* g = a.find(p, kAll, set, cls);
          if (g == nullptr) continue;
          c.groups.push_back(cls);
          const Stat& s = g->all.at(m);
          const Stat& ss = g->successful.at(m);
          all.values.push_back(s.mean.value_or(std::numeric_limits<double>::quiet_NaN()));
          all.errors.push_back(s.ci_half_width());
          succ.values.push_back(ss.mean.value_or(std::numeric_limits<double>::quiet_NaN()));
          succ.errors.push_back(ss.ci_half_width());
        }
        if (c.groups.empty()) continue;
        c.series = {all, succ};
        const fs::path stem = dir / ("bars_" + safe_name(p) + "_" + safe_name(set) + "_" + m);
        jobs.push_back({c.title, "bars", [c, stem] { return plot_bars(c, stem); }});
      }

  // Lines: success, SPL, SoftSPL against the set, one line per pipeline.
  for (const char* m : {"success", "spl", "softspl"}) {
    const MetricInfo* info = find_metric(m);
    LineChart c;
    c.title = info->label + " by episode set";
    c.xlabel = "episode set";
    c.ylabel = info->label;
    c.x_labels = a.sets;
    for (const auto& p : a.pipelines) {
      LineSeries s{p, {}, {}};
      for (const auto& set : a.sets) {
        const Group* g = a.find(p, kAll, set, kAll);
        const Stat* st = g ? &g->all.at(m) : nullptr;
        s.y.push_back(st && st->mean ? *st->mean : std::numeric_limits<double>::quiet_NaN());
        s.errors.push_back(st ? st->ci_half_width() : 0.0);
      }
      c.series.push_back(s);
    }
    const fs::path stem = dir / (std::string("lines_") + m);
    jobs.push_back({c.title, "lines", [c, stem] { return plot_lines(c, stem); }});
  }

  // Count grids: geodesic distance (rows) x SPL (columns), per pipeline.
  double dmax = 0;
  for (const auto& r : runs.records)
    if (r.measures.valid) dmax = std::max(dmax, r.measures.d_init);
  std::vector<double> edges = {0};
  if (dmax <= 12) {
    for (int e = 1; e < dmax + 1e-9 || edges.size() < 2; ++e) edges.push_back(e);
    if (edges.back() < dmax) edges.push_back(std::ceil(dmax));
  } else {
    for (double e = 1; edges.back() < dmax; e *= 2) edges.push_back(e);
  }
  for (const auto& p : a.pipelines) {
    CountGrid g;
    g.title = p + ": episodes by distance and SPL";
    g.row_label = "geodesic distance d_init (m)";
    g.col_label = "SPL";
    for (size_t i = 0; i + 1 < edges.size(); ++i)
      g.rows.push_back(fmt(edges[i], 0) + "-" + fmt(edges[i + 1], 0));
    g.cols.push_back("0");
    for (int k = 0; k < 10; ++k)
      g.cols.push_back("(" + fmt(k / 10.0, 1) + "," + fmt((k + 1) / 10.0, 1) + "]");
    g.counts.assign(g.rows.size(), std::vector<int>(g.cols.size(), 0));
    for (const auto& r : runs.records) {
      const EpisodeMeasures& m = r.measures;
      if (!m.valid || r.pipeline != p) continue;
      size_t row = 0;
      while (row + 2 < edges.size() && m.d_init >= edges[row + 1]) ++row;
      const size_t col =
          m.spl <= 0 ? 0 : static_cast<size_t>(std::clamp(std::ceil(m.spl * 10 - 1e-9), 1.0, 10.0));
      ++g.counts[row][col];
    }
    const fs::path stem = dir / ("grid_" + safe_name(p));
    jobs.push_back({g.title, "grids", [g, stem] { return plot_grid(g, stem); }});
  }

  Progress progress("plots", jobs.size());
  for (const auto& job : jobs) {
    try {
      figures.push_back({job.title, job.section, job.draw()});
    } catch (const Error& e) {
      log_warn("report: plot \"" + job.title + "\" failed: " + e.what());
    }
    progress.add(1);
  }
  progress.finish();
}

void make_maps(const ReportOptions& o, const LoadedRuns& runs, std::vector<Figure>& figures) {
  // Best and worst episode per (pipeline, set) among the valid ones with a trajectory.
  std::map<std::pair<std::string, std::string>,
           std::pair<const EpisodeRecord*, const EpisodeRecord*>>
      picks;
  auto better = [](const EpisodeRecord& x, const EpisodeRecord& y) {
    const EpisodeMeasures &a = x.measures, &b = y.measures;
    return std::make_tuple(a.spl, a.softspl, -a.steps) >
           std::make_tuple(b.spl, b.softspl, -b.steps);
  };
  auto worse = [](const EpisodeRecord& x, const EpisodeRecord& y) {
    const EpisodeMeasures &a = x.measures, &b = y.measures;
    return std::make_tuple(a.softspl, a.spl, -a.d_init) <
           std::make_tuple(b.softspl, b.spl, -b.d_init);
  };
  for (const auto& r : runs.records) {
    if (!r.measures.valid || !r.trajectory) continue;
    auto& [best, worst] = picks[{r.pipeline, r.set}];
    if (best == nullptr || better(r, *best)) best = &r;
    if (worst == nullptr || worse(r, *worst)) worst = &r;
  }
  if (picks.empty()) {
    log_info(
        "report: no trajectories in the results (beyond eval --record trajectories); no "
        "episode maps");
    return;
  }
  std::vector<EpisodeMapRequest> requests;
  std::vector<std::string> titles;
  for (const auto& [key, pick] : picks) {
    for (int which = 0; which < 2; ++which) {
      const EpisodeRecord* r = which == 0 ? pick.first : pick.second;
      if (which == 1 && r == pick.first) continue;  // a single episode
      const RunInfo& run = runs.runs[static_cast<size_t>(r->run)];
      EpisodeMapRequest q;
      q.scene_file = scene_path(run.scenes_dir, r->scene_id);
      q.episodes = run.episodes;
      q.scene_id = r->scene_id;
      q.episode_id = r->episode_id;
      q.trajectory = to_json(*r->trajectory);
      q.agent =
          run.fingerprint.contains("agent")
              ? agent_spec_from_json(run.fingerprint["agent"], (run.dir / "manifest.json").string())
              : agent_preset("habitat-mp3d-2020");
      q.scene_load = run_scene_load(run);
      q.cache_dir = o.cache_dir;
      q.title = key.first + " " + key.second + (which == 0 ? " best: " : " worst: ") + r->scene +
                " ep " + r->episode_id + " (" + r->category + "), " +
                (r->measures.success > 0.5 ? "success" : "failure") + ", SPL " +
                fmt(r->measures.spl, 2) + ", SoftSPL " + fmt(r->measures.softspl, 2);
      q.out_png = o.out_dir / "maps" /
                  (safe_name(key.first) + "_" + safe_name(key.second) +
                   (which == 0 ? "_best.png" : "_worst.png"));
      titles.push_back(q.title);
      requests.push_back(std::move(q));
    }
  }
  try {
    const std::vector<fs::path> files = draw_episode_maps(requests);
    for (size_t i = 0; i < requests.size(); ++i) {
      std::vector<fs::path> mine;
      for (const auto& f : files)
        if (f == requests[i].out_png) mine.push_back(f);
      if (!mine.empty()) figures.push_back({titles[i], "maps", mine});
    }
  } catch (const Error& e) {
    log_warn(std::string("report: episode maps skipped: ") + e.what());
  }
}

const char* kCss =
    "body{font-family:sans-serif;margin:2em;max-width:1400px}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em}"
    "th,td{border:1px solid #ccc;padding:2px 8px}th{background:#eee}td.r{text-align:right}"
    "figure{display:inline-block;margin:0.5em;vertical-align:top}"
    "figure img{max-width:640px;border:1px solid #ddd}figcaption{font-size:90%}"
    "nav a{margin-right:1em}.fail{color:#b00;font-weight:bold}.pass{color:#070}";

std::string html_page(const ReportOptions& o, const LoadedRuns& runs,
                      const std::vector<TableDoc>& docs, const std::vector<Figure>& figures,
                      const std::string& threshold_line) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  html_escape(o.title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
  h += "<h1>" + html_escape(o.title) + "</h1>\n<nav>";
  h += "<a href=\"#runs\">runs</a>";
  for (const auto& d : docs)
    h += "<a href=\"#" + html_escape(d.name) + "\">" + html_escape(d.name) + "</a>";
  if (!figures.empty()) h += "<a href=\"#figures\">figures</a>";
  h += "</nav>\n";
  if (!threshold_line.empty()) h += "<p>" + threshold_line + "</p>\n";
  h += "<section id=\"runs\">\n<h2>Runs</h2>\n<table>\n<tr><th>folder</th><th>pipeline</th>"
       "<th>episodes</th><th>shard</th><th>results</th><th>bad lines skipped</th></tr>\n";
  for (const auto& r : runs.runs)
    h += "<tr><td>" + html_escape(r.dir.string()) + "</td><td>" + html_escape(r.pipeline) +
         "</td><td>" + html_escape(r.episodes) + "</td><td>" + html_escape(r.shard) +
         "</td><td class=\"r\">" + std::to_string(r.records) + "</td><td class=\"r\">" +
         std::to_string(r.skipped_lines) + "</td></tr>\n";
  h += "</table>\n</section>\n";
  for (const auto& d : docs) {
    std::string links;
    for (const char* f : {"md", "csv", "json", "tex"})
      if (wants(o, f))
        links += " <a href=\"tables/" + html_escape(d.name) + "." + f + "\">" + f + "</a>";
    h += to_html(d);
    if (!links.empty()) h += "<p>files:" + links + "</p>\n";
  }
  for (const auto& [name, file] :
       {std::make_pair("groups", "groups.csv"), std::make_pair("aggregate", "aggregate.json")})
    if (wants(o, std::string(file).find(".csv") != std::string::npos ? "csv" : "json"))
      h += "<p>All groups and statistics (" + std::string(name) + "): <a href=\"" + file + "\">" +
           file + "</a></p>\n";
  if (!figures.empty()) {
    h += "<section id=\"figures\">\n<h2>Figures</h2>\n";
    const std::pair<const char*, const char*> sections[] = {
        {"lines", "Success, SPL and SoftSPL by episode set"},
        {"grids", "Episodes by distance and SPL"},
        {"bars", "Per class: Successful beside All (error bars: 95% CI)"},
        {"maps", "Episode maps (best and worst per pipeline and set)"}};
    for (const auto& [sec, heading] : sections) {
      bool any = false;
      for (const auto& f : figures) {
        if (f.section != sec) continue;
        if (!any) h += "<h3>" + std::string(heading) + "</h3>\n";
        any = true;
        std::string img, links;
        for (const auto& file : f.files) {
          const std::string rel = fs::relative(file, o.out_dir).generic_string();
          const std::string ext = file.extension().string();
          if (ext == ".png" && img.empty())
            img = "<img alt=\"" + html_escape(f.title) + "\" src=\"data:image/png;base64," +
                  base64_encode(read_file(file)) + "\">";
          links += " <a href=\"" + html_escape(rel) + "\">" + ext.substr(1) + "</a>";
        }
        h += "<figure>" + img + "<figcaption>" + html_escape(f.title) + links +
             "</figcaption></figure>\n";
      }
    }
    h += "</section>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace

ReportResult run_report(const ReportOptions& o) {
  if (o.out_dir.empty()) throw UsageError("--out is required");
  if (o.formats.empty()) throw UsageError("--format: no format given");
  for (const auto& f : o.formats) (void)parse_formats(f);
  // Inputs first: nothing is written when any of them is bad.
  const std::vector<Threshold> thresholds =
      o.thresholds.empty() ? std::vector<Threshold>() : read_thresholds(o.thresholds);
  RunLoadOptions lo;
  lo.skip_bad_lines = o.skip_bad_lines;
  lo.keep_trajectories = o.maps;
  const LoadedRuns runs = load_runs(expand_run_dirs(o.runs), lo);
  if (runs.records.empty())
    throw InputError(o.runs.front().string(), "", "the runs hold no results");
  const Aggregate agg = aggregate(runs.records, o.aggregate);
  std::optional<ThresholdReport> verdict;
  if (!o.thresholds.empty()) verdict = check_thresholds(agg, thresholds);

  ReportResult res;
  res.runs = static_cast<int>(runs.runs.size());
  res.episodes = static_cast<int>(runs.records.size());
  res.skipped_lines = runs.skipped_lines;
  for (const auto& r : runs.records) res.invalid += r.measures.valid ? 0 : 1;

  std::vector<TableDoc> docs = {scene_summary_tables(agg), pipeline_comparison_tables(agg),
                                class_tables(agg), decay_tables(agg), metric_tables(agg)};
  if (const auto stats = scene_stats(o, runs)) {
    // The scenes of the runs; every scene of the file when its names match none of them.
    TableDoc t = scene_stats_table(*stats, agg.scenes);
    if (t.tables.front().rows.empty()) t = scene_stats_table(*stats);
    docs.push_back(std::move(t));
  }
  if (verdict) docs.insert(docs.begin(), verdict->table());

  auto write = [&](const fs::path& path, const std::string& bytes) {
    write_file_atomic(path, bytes);
    res.files.push_back(path);
  };
  const fs::path tables = o.out_dir / "tables";
  std::string all_md = "# " + o.title + "\n\n";
  for (const auto& d : docs) {
    if (wants(o, "md")) {
      const std::string md = to_markdown(d);
      write(tables / (d.name + ".md"), md);
      all_md += "#" + md + "\n";
    }
    if (wants(o, "csv")) write(tables / (d.name + ".csv"), to_csv(d));
    if (wants(o, "json")) write(tables / (d.name + ".json"), to_json(d).dump(2) + "\n");
    if (wants(o, "tex")) write(tables / (d.name + ".tex"), to_latex(d));
  }
  if (wants(o, "md")) write(o.out_dir / "report.md", all_md);
  if (wants(o, "json")) {
    ordered_json j = to_json(agg);
    ordered_json rj = ordered_json::array();
    for (const auto& r : runs.runs)
      rj.push_back({{"dir", r.dir.string()},
                    {"pipeline", r.pipeline},
                    {"episodes", r.episodes},
                    {"shard", r.shard},
                    {"results", r.records},
                    {"skipped_lines", r.skipped_lines}});
    j["runs"] = rj;
    write(o.out_dir / "aggregate.json", j.dump(1) + "\n");
  }
  if (wants(o, "csv")) write(o.out_dir / "groups.csv", to_csv(all_groups_table(agg)));

  std::vector<Figure> figures;
  if (o.plots) {
    if (!gnuplot_available()) {
      log_warn("report: gnuplot not found; no plots (the tables are written)");
    } else {
      make_plots(o, agg, runs, figures);
    }
  }
  if (o.maps) make_maps(o, runs, figures);
  for (const auto& f : figures) {
    (f.section == "maps" ? res.maps : res.plots) += 1;
    res.files.insert(res.files.end(), f.files.begin(), f.files.end());
  }

  std::string threshold_line;
  if (verdict) {
    res.has_thresholds = true;
    res.thresholds_checked = static_cast<int>(verdict->results.size());
    res.thresholds_failed = verdict->failed;
    threshold_line = verdict->ok()
                         ? "<span class=\"pass\">All " + std::to_string(verdict->results.size()) +
                               " threshold checks passed.</span>"
                         : "<span class=\"fail\">" + std::to_string(verdict->failed) + " of " +
                               std::to_string(verdict->results.size()) +
                               " threshold checks failed.</span>";
  }
  if (wants(o, "html"))
    write(o.out_dir / "index.html", html_page(o, runs, docs, figures, threshold_line));

  // Terminal summary: the comparison over all scenes per set, then the verdicts.
  std::string summary;
  for (const auto& t : pipeline_comparison_tables(agg).tables)
    if (t.context.front().second == kAll)
      summary += "## " + t.title + "\n\n" + to_markdown(t) + "\n";
  if (verdict)
    summary += "## Thresholds: " + verdict->table().note + "\n\n" +
               to_markdown(verdict->table().tables.front());
  res.summary = summary;
  log_info("report: " + std::to_string(res.files.size()) + " file(s) in " + o.out_dir.string() +
           " (" + std::to_string(res.plots) + " plot(s), " + std::to_string(res.maps) + " map(s))");
  return res;
}

}  // namespace beyond
