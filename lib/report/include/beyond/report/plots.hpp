#pragma once
/// @file Charts for `beyond report`, drawn by gnuplot run as a child process: clustered bars
/// with error bars, lines over categorical bins, and heat maps of counts. Each plot writes
/// <stem>.png and <stem>.svg (and <stem>.pdf when gnuplot has a pdf terminal), atomically.
/// Non-finite values (NaN, inf) are skipped, never drawn or printed.
#include <beyond/core/io.hpp>

#include <string>
#include <vector>

namespace beyond {

/// One coloured series of a clustered bar chart.
struct BarSeries {
  std::string name;            ///< legend entry, e.g. "All" or "Successful"
  std::vector<double> values;  ///< one value per group
  std::vector<double> errors;  ///< CI half-widths, same size as values; empty = no error bars
};

/// Groups on the x axis, one bar per series within each group.
struct BarChart {
  std::string title, ylabel;
  std::vector<std::string> groups;
  std::vector<BarSeries> series;
};

/// One line over the chart's categorical x values.
struct LineSeries {
  std::string name;
  std::vector<double> y;       ///< one value per x label
  std::vector<double> errors;  ///< CI half-widths, same size as y; empty = no error bars
};

struct LineChart {
  std::string title, xlabel, ylabel;
  std::vector<std::string> x_labels;  ///< categorical x (e.g. distance bins)
  std::vector<LineSeries> series;
};

/// A heat map of counts: counts[r][c] for rows[r] x cols[c]; the numbers are written in the
/// cells.
struct CountGrid {
  std::string title, row_label, col_label;
  std::vector<std::string> rows, cols;
  std::vector<std::vector<int>> counts;
};

/// The gnuplot executable used by the plot functions: $BEYOND_GNUPLOT if set, else "gnuplot"
/// (looked up on PATH).
std::string gnuplot_command();
/// Overrides the executable (tests use it to simulate a missing gnuplot); empty restores the
/// default. Resets the cached terminal detection.
void set_gnuplot_command(const std::string& command);
/// True when the gnuplot executable runs and has a png terminal (pngcairo or png) and svg.
bool gnuplot_available();

/// Each writes <stem>.png and <stem>.svg (+ <stem>.pdf when gnuplot has a pdf terminal),
/// creating the parent folder, and returns the files written; throws Error when gnuplot is
/// missing or fails, and UsageError when the chart's sizes are inconsistent.
std::vector<fs::path> plot_bars(const BarChart& c, const fs::path& stem);
std::vector<fs::path> plot_lines(const LineChart& c, const fs::path& stem);
std::vector<fs::path> plot_grid(const CountGrid& g, const fs::path& stem);

}  // namespace beyond
