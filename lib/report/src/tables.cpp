#include <beyond/core/error.hpp>
#include <beyond/core/table.hpp>
#include <beyond/report/tables.hpp>

#include <cmath>
#include <set>

namespace beyond {

TableCell TableCell::str(const std::string& s) {
  return TableCell{s, ordered_json(s), false};
}

TableCell TableCell::integer(long long v) {
  return TableCell{std::to_string(v), ordered_json(v), false};
}

TableCell TableCell::num(const std::optional<double>& v, int digits) {
  if (!v || !std::isfinite(*v)) return TableCell{"n/a", ordered_json(nullptr), false};
  return TableCell{fmt(*v, digits), ordered_json(*v), false};
}

TableCell TableCell::null(const std::string& text) {
  return TableCell{text, ordered_json(nullptr), false};
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    switch (c) {
      case '&':
        out += "\\&";
        break;
      case '%':
        out += "\\%";
        break;
      case '$':
        out += "\\$";
        break;
      case '#':
        out += "\\#";
        break;
      case '_':
        out += "\\_";
        break;
      case '{':
        out += "\\{";
        break;
      case '}':
        out += "\\}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  // The few non-ASCII symbols the tables use.
  const std::pair<const char*, const char*> symbols[] = {{"\xC2\xB2", "$^2$"},
                                                         {"\xC2\xB1", "$\\pm$"},
                                                         {"\xE2\x80\x93", "--"},
                                                         {"\xE2\x86\x92", "$\\to$"},
                                                         {"\xC3\x97", "$\\times$"}};
  for (const auto& [from, to] : symbols) {
    for (size_t p = out.find(from); p != std::string::npos; p = out.find(from, p)) {
      out.replace(p, std::string(from).size(), to);
      p += std::string(to).size();
    }
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

void check_shape(const Table& t) {
  if (t.keys.size() != t.header.size())
    throw Error("table \"" + t.title + "\": keys and header differ in size");
  for (const auto& r : t.rows)
    if (r.size() != t.header.size())
      throw Error("table \"" + t.title + "\": a row has the wrong number of cells");
}

}  // namespace

std::string to_markdown(const Table& t) {
  check_shape(t);
  TextTable tt;
  tt.header = t.header;
  tt.align = t.align;
  for (const auto& r : t.rows) {
    std::vector<std::string> cells;
    for (const auto& c : r) cells.push_back(c.bold ? "**" + c.text + "**" : c.text);
    tt.add_row(cells);
  }
  return tt.markdown();
}

std::string to_markdown(const TableDoc& d) {
  std::string out = "# " + d.title + "\n\n";
  if (!d.note.empty()) out += d.note + "\n\n";
  for (const auto& t : d.tables) {
    if (!t.title.empty()) out += "## " + t.title + "\n\n";
    out += to_markdown(t) + "\n";
  }
  return out;
}

std::string to_csv(const TableDoc& d) {
  TextTable tt;
  bool first = true;
  for (const auto& t : d.tables) {
    check_shape(t);
    std::vector<std::string> header;
    for (const auto& kv : t.context) header.push_back(kv.first);
    for (const auto& k : t.keys) header.push_back(k);
    if (first) {
      tt.header = header;
      first = false;
    } else if (header != tt.header) {
      throw Error("table document \"" + d.name + "\": sections differ in columns");
    }
    for (const auto& r : t.rows) {
      std::vector<std::string> cells;
      for (const auto& kv : t.context) cells.push_back(kv.second);
      for (const auto& c : r) cells.push_back(c.text);
      tt.add_row(cells);
    }
  }
  if (tt.header.empty() && !d.empty_csv_header.empty()) tt.header = d.empty_csv_header;
  return tt.header.empty() ? std::string() : tt.csv();
}

ordered_json to_json(const TableDoc& d) {
  ordered_json j;
  j["title"] = d.title;
  if (!d.note.empty()) j["note"] = d.note;
  ordered_json rows = ordered_json::array();
  for (const auto& t : d.tables) {
    check_shape(t);
    for (const auto& r : t.rows) {
      ordered_json row = ordered_json::object();
      for (const auto& [k, v] : t.context) row[k] = v;
      for (size_t c = 0; c < r.size(); ++c) row[t.keys[c]] = r[c].value;
      std::vector<std::string> best;
      for (size_t c = 0; c < r.size(); ++c)
        if (r[c].bold) best.push_back(t.keys[c]);
      if (!best.empty()) row["best"] = best;
      rows.push_back(row);
    }
  }
  j["rows"] = rows;
  return j;
}

std::string to_latex(const TableDoc& d) {
  std::string out =
      "% " + d.title + " (generated by beyond report; needs \\usepackage{booktabs})\n";
  for (const auto& t : d.tables) {
    check_shape(t);
    std::string align;
    for (size_t c = 0; c < t.header.size(); ++c)
      align += c < t.align.size() ? t.align[c] : (c == 0 ? 'l' : 'r');
    out += "\\begin{table}[htbp]\n  \\centering\n";
    out += "  \\caption{" + latex_escape(t.title.empty() ? d.title : t.title) + "}\n";
    out += "  \\begin{tabular}{" + align + "}\n    \\toprule\n    ";
    for (size_t c = 0; c < t.header.size(); ++c)
      out += (c ? " & " : "") + latex_escape(t.header[c]);
    out += " \\\\\n    \\midrule\n";
    for (const auto& r : t.rows) {
      out += "    ";
      for (size_t c = 0; c < r.size(); ++c) {
        const std::string text = latex_escape(r[c].text);
        out += (c ? " & " : "") + (r[c].bold ? "\\textbf{" + text + "}" : text);
      }
      out += " \\\\\n";
    }
    out += "    \\bottomrule\n  \\end{tabular}\n\\end{table}\n\n";
  }
  return out;
}

std::string to_html(const TableDoc& d) {
  std::string out =
      "<section id=\"" + html_escape(d.name) + "\">\n<h2>" + html_escape(d.title) + "</h2>\n";
  if (!d.note.empty()) out += "<p>" + html_escape(d.note) + "</p>\n";
  for (const auto& t : d.tables) {
    check_shape(t);
    if (!t.title.empty()) out += "<h3>" + html_escape(t.title) + "</h3>\n";
    out += "<table>\n<tr>";
    for (size_t c = 0; c < t.header.size(); ++c) out += "<th>" + html_escape(t.header[c]) + "</th>";
    out += "</tr>\n";
    for (const auto& r : t.rows) {
      out += "<tr>";
      for (size_t c = 0; c < r.size(); ++c) {
        const bool right = c < t.align.size() ? t.align[c] == 'r' : c > 0;
        const std::string text = html_escape(r[c].text);
        out += std::string(right ? "<td class=\"r\">" : "<td>") +
               (r[c].bold ? "<b>" + text + "</b>" : text) + "</td>";
      }
      out += "</tr>\n";
    }
    out += "</table>\n";
  }
  out += "</section>\n";
  return out;
}

namespace {

TableCell mean_cell(const Group& g, const std::string& metric, bool successful = false) {
  const MetricInfo* m = find_metric(metric);
  return TableCell::num((successful ? g.successful : g.all).at(metric).mean, m ? m->digits : 3);
}

std::string d_init_range_text(const Group& g) {
  if (!g.d_init_min) return "n/a";
  return fmt(*g.d_init_min, 2) + "-" + fmt(*g.d_init_max, 2);
}

TableCell d_init_range(const Group& g) {
  if (!g.d_init_min) return TableCell::null("n/a");
  return TableCell{d_init_range_text(g), ordered_json::array({*g.d_init_min, *g.d_init_max}),
                   false};
}

std::vector<std::string> with_all(std::vector<std::string> v) {
  v.push_back(kAll);
  return v;
}

/// "scene sa", "all scenes"; sets by their own name ("set0", "all sets").
std::string label(const std::string& what, const std::string& v) {
  if (v == kAll) return "all " + what + "s";
  return what == "set" ? v : what + " " + v;
}

/// Marks the best value per column among rows (compared as shown, rounded; ties all bold,
/// unless every row ties).
void mark_best(Table& t, size_t column, bool higher_is_better) {
  if (t.rows.size() < 2) return;
  std::optional<double> best;
  for (const auto& r : t.rows) {
    if (!r[column].value.is_number()) continue;
    const double v = std::stod(r[column].text);
    if (!best || (higher_is_better ? v > *best : v < *best)) best = v;
  }
  if (!best) return;
  // No bold when every row ties: nothing is best.
  bool all_tie = true;
  for (const auto& r : t.rows)
    if (!r[column].value.is_number() || std::stod(r[column].text) != *best) all_tie = false;
  if (all_tie) return;
  for (auto& r : t.rows)
    if (r[column].value.is_number() && std::stod(r[column].text) == *best) r[column].bold = true;
}

}  // namespace

TableDoc scene_summary_tables(const Aggregate& a) {
  TableDoc d;
  d.name = "scene_summary";
  d.title = "Per-scene summary by episode set (thesis Tables 6.6-6.9)";
  d.note =
      "Means over valid episodes; invalid episodes are excluded and counted. d_init range is the "
      "smallest and largest initial geodesic distance (m) of the set's valid episodes.";
  for (const auto& p : a.pipelines)
    for (const auto& s : with_all(a.scenes)) {
      Table t;
      t.title = "pipeline " + p + ", " + label("scene", s);
      t.context = {{"pipeline", p}, {"scene", s}};
      t.header = {"set",     "episodes",  "invalid", "d_init range (m)", "DTG (m)",
                  "success", "successes", "SPL",     "SoftSPL"};
      t.keys = {"set",     "episodes",  "invalid", "d_init_range", "distance_to_goal",
                "success", "successes", "spl",     "softspl"};
      t.align = "lrrrrrrrr";
      for (const auto& set : with_all(a.sets)) {
        const Group* g = a.find(p, s, set, kAll);
        if (g == nullptr) continue;
        t.rows.push_back(
            {TableCell::str(set), TableCell::integer(g->episodes), TableCell::integer(g->invalid),
             d_init_range(*g), mean_cell(*g, "distance_to_goal"), mean_cell(*g, "success"),
             TableCell::integer(g->successes), mean_cell(*g, "spl"), mean_cell(*g, "softspl")});
      }
      if (!t.rows.empty()) d.tables.push_back(std::move(t));
    }
  return d;
}

TableDoc pipeline_comparison_tables(const Aggregate& a) {
  TableDoc d;
  d.name = "pipeline_comparison";
  d.title = "Pipeline comparison (thesis Tables 6.10-6.13)";
  d.note =
      "Means over valid episodes; the best success, SPL, SoftSPL (highest) and DTG (lowest) "
      "of each table in bold.";
  for (const auto& s : with_all(a.scenes))
    for (const auto& set : with_all(a.sets)) {
      Table t;
      t.title = label("scene", s) + ", " + label("set", set);
      t.context = {{"scene", s}, {"set", set}};
      t.header = {"pipeline",  "episodes", "invalid", "success",
                  "successes", "SPL",      "SoftSPL", "DTG (m)"};
      t.keys = {"pipeline",  "episodes", "invalid", "success",
                "successes", "spl",      "softspl", "distance_to_goal"};
      t.align = "lrrrrrrr";
      for (const auto& p : a.pipelines) {
        const Group* g = a.find(p, s, set, kAll);
        if (g == nullptr) continue;
        t.rows.push_back({TableCell::str(p), TableCell::integer(g->episodes),
                          TableCell::integer(g->invalid), mean_cell(*g, "success"),
                          TableCell::integer(g->successes), mean_cell(*g, "spl"),
                          mean_cell(*g, "softspl"), mean_cell(*g, "distance_to_goal")});
      }
      mark_best(t, 3, true);
      mark_best(t, 5, true);
      mark_best(t, 6, true);
      mark_best(t, 7, false);
      if (!t.rows.empty()) d.tables.push_back(std::move(t));
    }
  return d;
}

TableDoc class_tables(const Aggregate& a) {
  TableDoc d;
  d.name = "class_summary";
  d.title = "Per-class summary over all scenes";
  d.note =
      "Means over valid episodes. FTO: mean first step with the target in view, over the "
      "episodes where it was seen; seen: the fraction of episodes where it was.";
  for (const auto& p : a.pipelines)
    for (const auto& set : with_all(a.sets)) {
      Table t;
      t.title = "pipeline " + p + ", " + label("set", set);
      t.context = {{"pipeline", p}, {"set", set}};
      t.header = {"class",   "episodes", "invalid",    "success", "successes",  "SPL",
                  "SoftSPL", "DTG (m)",  "d_init (m)", "steps",   "FTO (step)", "seen"};
      t.keys = {"class",   "episodes",         "invalid", "success", "successes", "spl",
                "softspl", "distance_to_goal", "d_init",  "steps",   "fto",       "fto_seen"};
      t.align = "lrrrrrrrrrrr";
      for (const auto& c : with_all(a.categories)) {
        const Group* g = a.find(p, kAll, set, c);
        if (g == nullptr) continue;
        t.rows.push_back(
            {TableCell::str(c), TableCell::integer(g->episodes), TableCell::integer(g->invalid),
             mean_cell(*g, "success"), TableCell::integer(g->successes), mean_cell(*g, "spl"),
             mean_cell(*g, "softspl"), mean_cell(*g, "distance_to_goal"), mean_cell(*g, "d_init"),
             mean_cell(*g, "steps"), mean_cell(*g, "fto"), mean_cell(*g, "fto_seen")});
      }
      if (!t.rows.empty()) d.tables.push_back(std::move(t));
    }
  return d;
}

TableDoc decay_tables(const Aggregate& a) {
  TableDoc d;
  d.name = "decay";
  d.title = "Decay with distance between consecutive sets";
  d.note =
      "factor = value in the first set / value in the next set; inf when the next set has "
      "none (JSON null), n/a when neither has any or a set has no valid episode.";
  // Per pipeline only: pooling pipelines that cover different sets would make a false decay.
  for (const auto& p : a.pipelines) {
    Table t;
    t.title = "pipeline " + p;
    t.context = {{"pipeline", p}};
    t.header = {"scene",          "from",     "to",     "success from", "success to",
                "success factor", "SPL from", "SPL to", "SPL factor"};
    t.keys = {"scene",          "from",     "to",     "success_from", "success_to",
              "success_factor", "spl_from", "spl_to", "spl_factor"};
    t.align = "lllrrrrrr";
    for (const auto& s : with_all(a.scenes))
      for (const auto& r : a.decay) {
        if (r.pipeline != p || r.scene != s || r.category != kAll) continue;
        t.rows.push_back(
            {TableCell::str(s), TableCell::str(r.from), TableCell::str(r.to),
             TableCell::num(r.success_from, 3), TableCell::num(r.success_to, 3),
             r.success_factor ? TableCell::num(r.success_factor, 2)
                              : TableCell::null(r.success_text),
             TableCell::num(r.spl_from, 3), TableCell::num(r.spl_to, 3),
             r.spl_factor ? TableCell::num(r.spl_factor, 2) : TableCell::null(r.spl_text)});
      }
    if (!t.rows.empty()) d.tables.push_back(std::move(t));
  }
  d.empty_csv_header = {"pipeline",   "scene",          "from",     "to",     "success_from",
                        "success_to", "success_factor", "spl_from", "spl_to", "spl_factor"};
  return d;
}

namespace {

TableCell ci_cell(const Stat& s, int digits) {
  if (!s.ci_lo) return TableCell::null("n/a");
  return TableCell{"[" + fmt(*s.ci_lo, digits) + ", " + fmt(*s.ci_hi, digits) + "]",
                   ordered_json::array({*s.ci_lo, *s.ci_hi}), false};
}

TableCell method_cell(const Stat& s) {
  return s.ci_method.empty() ? TableCell::null("-") : TableCell::str(s.ci_method);
}

}  // namespace

TableDoc metric_tables(const Aggregate& a) {
  TableDoc d;
  d.name = "metrics";
  d.title = "Every metric over All and over Successful episodes";
  d.note =
      "n: values the statistics are over (valid episodes; for FTO those where the target "
      "was seen). std: sample standard deviation. 95% CI: Wilson score interval for rates "
      "(success, seen), percentile bootstrap (" +
      std::to_string(a.options.bootstrap) + " resamples, seed " + std::to_string(a.options.seed) +
      ") for the others; normal approximation above " + std::to_string(a.options.bootstrap_max_n) +
      " values.";
  for (const auto& p : a.pipelines)
    for (const auto& set : with_all(a.sets)) {
      const Group* g = a.find(p, kAll, set, kAll);
      if (g == nullptr) continue;
      Table t;
      t.title = "pipeline " + p + ", " + label("set", set) + " (" + std::to_string(g->valid) +
                " valid, " + std::to_string(g->invalid) + " invalid, " +
                std::to_string(g->successes) + " successful)";
      t.context = {{"pipeline", p}, {"set", set}};
      t.header = {"metric",  "n",          "mean",      "std",          "95% CI",      "method",
                  "n succ.", "mean succ.", "std succ.", "95% CI succ.", "method succ."};
      t.keys = {"metric",
                "n",
                "mean",
                "std",
                "ci95",
                "ci_method",
                "successful_n",
                "successful_mean",
                "successful_std",
                "successful_ci95",
                "successful_ci_method"};
      t.align = "lrrrrlrrrrl";
      for (const auto& m : metric_infos()) {
        const Stat& s = g->all.at(m.name);
        const Stat& ss = g->successful.at(m.name);
        t.rows.push_back({TableCell::str(m.name), TableCell::integer(s.n),
                          TableCell::num(s.mean, m.digits), TableCell::num(s.std, m.digits),
                          ci_cell(s, m.digits), method_cell(s), TableCell::integer(ss.n),
                          TableCell::num(ss.mean, m.digits), TableCell::num(ss.std, m.digits),
                          ci_cell(ss, m.digits), method_cell(ss)});
      }
      d.tables.push_back(std::move(t));
    }
  return d;
}

TableDoc all_groups_table(const Aggregate& a) {
  TableDoc d;
  d.name = "groups";
  d.title = "Every group (pipeline x scene x set x class and margins), subset and metric";
  Table t;
  t.header = {"pipeline", "scene",  "set", "class", "episodes", "valid", "invalid", "successes",
              "subset",   "metric", "n",   "mean",  "std",      "ci_lo", "ci_hi",   "ci_method"};
  t.keys = t.header;
  t.align = "llllrrrrllrrrrrl";
  for (const auto& [key, g] : a.groups)
    for (const char* subset : {"all", "successful"}) {
      const SubsetStats& st = std::string(subset) == "all" ? g.all : g.successful;
      for (const auto& m : metric_infos()) {
        const Stat& s = st.at(m.name);
        t.rows.push_back({TableCell::str(key.pipeline), TableCell::str(key.scene),
                          TableCell::str(key.set), TableCell::str(key.category),
                          TableCell::integer(g.episodes), TableCell::integer(g.valid),
                          TableCell::integer(g.invalid), TableCell::integer(g.successes),
                          TableCell::str(subset), TableCell::str(m.name), TableCell::integer(s.n),
                          TableCell::num(s.mean, 6), TableCell::num(s.std, 6),
                          TableCell::num(s.ci_lo, 6), TableCell::num(s.ci_hi, 6), method_cell(s)});
      }
    }
  d.tables.push_back(std::move(t));
  return d;
}

TableDoc scene_stats_table(const json& stats, const std::vector<std::string>& only) {
  TableDoc d;
  d.name = "scene_stats";
  d.title = "Scene statistics (thesis Table 6.5)";
  d.note =
      "SSA: inner mesh surface / convex-hull volume; navigation complexity: max geodesic / "
      "straight-line distance over point pairs.";
  const json* list = &stats;
  if (stats.is_object() && stats.contains("scenes")) list = &stats["scenes"];
  if (!list->is_array()) throw InputError("scene stats", "scenes", "not a list");
  std::set<std::string> classes;
  for (const auto& s : *list)
    if (s.is_object() && s.contains("goal_counts") && s["goal_counts"].is_object())
      for (auto it = s["goal_counts"].begin(); it != s["goal_counts"].end(); ++it)
        classes.insert(it.key());
  Table t;
  t.header = {"scene", "rooms",           "floors",  "area (m2)",
              "SSA",   "nav. complexity", "objects", "goal objects"};
  t.keys = {"scene",   "rooms",       "floors", "floor_area_m2", "ssa", "navigation_complexity",
            "objects", "goal_objects"};
  t.align = "lrrrrrrr";
  for (const auto& c : classes) {
    t.header.push_back(c);
    t.keys.push_back("goal_" + c);
    t.align += 'r';
  }
  std::set<std::string> wanted(only.begin(), only.end());
  for (size_t i = 0; i < list->size(); ++i) {
    const json& s = (*list)[i];
    const std::string field = "scenes[" + std::to_string(i) + "]";
    if (!s.is_object() || !s.contains("scene") || !s["scene"].is_string())
      throw InputError("scene stats", field + ".scene", "missing or not a string");
    const std::string id = s["scene"].get<std::string>();
    if (!wanted.empty() && !wanted.count(id)) continue;
    auto number = [&](const char* key) -> std::optional<double> {
      if (!s.contains(key) || !s[key].is_number()) return std::nullopt;
      return s[key].get<double>();
    };
    auto count = [&](const char* key) {
      const auto v = number(key);
      return v ? TableCell::integer(static_cast<long long>(std::llround(*v)))
               : TableCell::null("-");
    };
    std::optional<double> nav;
    if (s.contains("navigation_complexity") && s["navigation_complexity"].is_object() &&
        s["navigation_complexity"].contains("max_ratio") &&
        s["navigation_complexity"]["max_ratio"].is_number())
      nav = s["navigation_complexity"]["max_ratio"].get<double>();
    std::vector<TableCell> row = {TableCell::str(id),
                                  count("rooms"),
                                  count("floors"),
                                  TableCell::num(number("floor_area_m2"), 1),
                                  TableCell::num(number("ssa"), 3),
                                  nav ? TableCell::num(nav, 2) : TableCell::null("-"),
                                  count("objects"),
                                  count("goal_objects")};
    for (const auto& c : classes) {
      if (s.contains("goal_counts") && s["goal_counts"].contains(c) &&
          s["goal_counts"][c].is_number())
        row.push_back(TableCell::integer(s["goal_counts"][c].get<long long>()));
      else
        row.push_back(TableCell::integer(0));
    }
    t.rows.push_back(std::move(row));
  }
  d.tables.push_back(std::move(t));
  return d;
}

}  // namespace beyond
