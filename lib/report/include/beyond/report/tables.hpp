#pragma once
/// @file Report tables: a small table model with Markdown, CSV, JSON, LaTeX (booktabs) and HTML
/// renderers, and the builders of the thesis' tables from an Aggregate.
///
/// A TableDoc is one kind of table (one output file per format) made of sections (Table), each
/// with a context (e.g. pipeline = oracle, scene = all) that CSV and JSON turn into leading
/// columns, so those two formats are one flat table per document.
#include <beyond/core/io.hpp>
#include <beyond/report/aggregate.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace beyond {

/// One table cell: the text every text format prints and the value JSON holds.
struct TableCell {
  std::string text;
  ordered_json value;  ///< a number, a string, an array or null
  bool bold = false;   ///< the best value of its column (Markdown **, LaTeX \textbf, HTML <b>)

  static TableCell str(const std::string& s);
  static TableCell integer(long long v);
  /// A number with `digits` decimals; "n/a" and JSON null when absent.
  static TableCell num(const std::optional<double>& v, int digits);
  /// Text with a JSON null (e.g. "inf" for a factor with a zero denominator).
  static TableCell null(const std::string& text);
};

struct Table {
  std::string title;                                         ///< section heading / caption
  std::vector<std::pair<std::string, std::string>> context;  ///< leading CSV/JSON columns
  std::vector<std::string> header;
  std::vector<std::string> keys;  ///< JSON keys, one per header column
  std::string align;              ///< 'l' / 'r' per column
  std::vector<std::vector<TableCell>> rows;
};

struct TableDoc {
  std::string name;   ///< file stem, e.g. "scene_summary"
  std::string title;  ///< e.g. "Per-scene summary (thesis Tables 6.6-6.9)"
  std::string note;   ///< a paragraph under the title (method notes)
  std::vector<Table> tables;
  /// The CSV columns when there is no table (e.g. no two consecutive sets to decay between): the
  /// CSV is then this header alone rather than an empty file.
  std::vector<std::string> empty_csv_header;
};

std::string to_markdown(const TableDoc& d);
/// One section's table alone (no heading).
std::string to_markdown(const Table& t);
/// One flat CSV: context columns then the table columns (every section must share a header);
/// with no table, the empty_csv_header line (or nothing when that is empty).
std::string to_csv(const TableDoc& d);
/// {"title", "note", "rows": [{context..., key: value...}]}
ordered_json to_json(const TableDoc& d);
/// One booktabs table environment per section (needs \usepackage{booktabs}).
std::string to_latex(const TableDoc& d);
/// An HTML fragment (<section> with a heading and one <table> per section).
std::string to_html(const TableDoc& d);

/// Escapes LaTeX specials and maps the few non-ASCII symbols tables use.
std::string latex_escape(const std::string& s);
/// Escapes &, <, >, ".
std::string html_escape(const std::string& s);

/// Per (pipeline, scene incl. "all"): rows = sets then "all"; episodes, invalid, d_init range,
/// DTG, success, successes, SPL, SoftSPL (thesis Tables 6.6-6.9).
TableDoc scene_summary_tables(const Aggregate& a);
/// Per (scene, set), both incl. "all": rows = pipelines, best success/SPL/SoftSPL/DTG in bold
/// (thesis Tables 6.10-6.13).
TableDoc pipeline_comparison_tables(const Aggregate& a);
/// Per (pipeline, set incl. "all") over all scenes: rows = classes then "all".
TableDoc class_tables(const Aggregate& a);
/// Per pipeline: success and SPL decay between consecutive sets, per scene, class "all".
TableDoc decay_tables(const Aggregate& a);
/// Per (pipeline, set incl. "all") over all scenes and classes: every metric's n, mean, std and
/// CI over All and over Successful.
TableDoc metric_tables(const Aggregate& a);
/// Every group x subset x metric, long format (CSV/JSON only: too long to read).
TableDoc all_groups_table(const Aggregate& a);
/// The thesis' Table 6.5 from `beyond scene-stats --json` output ({"scenes": [...]}), only the
/// scenes in `only` when it is not empty.
TableDoc scene_stats_table(const json& scene_stats, const std::vector<std::string>& only = {});

}  // namespace beyond
