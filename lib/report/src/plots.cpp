#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/log.hpp>
#include <beyond/report/plots.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <sstream>

extern char** environ;

namespace beyond {

namespace {

std::mutex g_mutex;
std::string g_override;  // set_gnuplot_command; empty = default

/// What the current gnuplot can draw (detected once per command).
struct Terminals {
  std::string command;  ///< the command this was detected for
  bool detected = false;
  bool runs = false;
  std::string png;  ///< "pngcairo", "png" or empty
  bool svg = false;
  bool pdf = false;  ///< pdfcairo
};
Terminals g_terms;

struct RunResult {
  int status = -1;     ///< exit status, or -1 when it did not start / was killed
  std::string output;  ///< stdout and stderr together
  std::string spawn_error;
};

std::atomic<unsigned> g_counter{0};

fs::path temp_name(const fs::path& base, const std::string& suffix) {
  return fs::path(base.string() + suffix + ".tmp." + std::to_string(::getpid()) + "." +
                  std::to_string(g_counter.fetch_add(1)));
}

/// Runs `<command> -d <script>` with stdout and stderr going to a temp file. The child gets the
/// parent's environment plus SOURCE_DATE_EPOCH=0 (cairo then writes no creation date).
RunResult run_gnuplot(const std::string& command, const fs::path& script) {
  RunResult r;
  const fs::path log_path = temp_name(script, ".log");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);

  std::vector<std::string> env_strings;
  for (char** e = environ; e && *e; ++e) {
    if (std::strncmp(*e, "SOURCE_DATE_EPOCH=", 18) == 0) continue;
    env_strings.emplace_back(*e);
  }
  env_strings.emplace_back("SOURCE_DATE_EPOCH=0");
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  std::string arg0 = command, arg1 = "-d", arg2 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, command.c_str(), &actions, nullptr, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.spawn_error = std::strerror(rc);
    std::error_code ec;
    fs::remove(log_path, ec);
    return r;
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0) {
    if (errno != EINTR) break;
  }
  if (WIFEXITED(wstatus)) r.status = WEXITSTATUS(wstatus);
  try {
    r.output = read_file(log_path);
  } catch (const Error&) {
  }
  std::error_code ec;
  fs::remove(log_path, ec);
  // posix_spawnp reports a missing program as exit status 127 on some libcs.
  if (r.status == 127 && r.output.empty()) r.spawn_error = "command not found";
  return r;
}

Terminals detect(const std::string& command) {
  Terminals t;
  t.command = command;
  t.detected = true;
  const fs::path script = temp_name(fs::temp_directory_path() / "beyond_gnuplot_detect", ".gp");
  try {
    write_file_atomic(script, "print GPVAL_TERMINALS\n");
  } catch (const std::exception&) {
    return t;
  }
  const RunResult r = run_gnuplot(command, script);
  std::error_code ec;
  fs::remove(script, ec);
  if (r.status != 0 || !r.spawn_error.empty()) return t;
  std::istringstream in(r.output);
  std::set<std::string> names;
  for (std::string w; in >> w;) names.insert(w);
  t.runs = true;
  if (names.count("pngcairo"))
    t.png = "pngcairo";
  else if (names.count("png"))
    t.png = "png";
  t.svg = names.count("svg") != 0;
  t.pdf = names.count("pdfcairo") != 0;
  return t;
}

Terminals terminals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  const std::string command = g_override.empty() ? gnuplot_command() : g_override;
  if (!g_terms.detected || g_terms.command != command) g_terms = detect(command);
  return g_terms;
}

/// A gnuplot single-quoted string: no escapes are processed inside except '' for a quote.
/// Control characters (newlines, tabs) become spaces; the terminals run `noenhanced`, so
/// underscores, carets and braces print as they are.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\'')
      out += "''";
    else if (c < 0x20 || c == 0x7f)
      out += ' ';
    else
      out += ch;
  }
  return out + "'";
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

bool finite(double v) {
  return std::isfinite(v);
}

/// A fixed colour per series index (colour-blind friendly, after Okabe and Ito).
const char* colour(size_t i) {
  static const char* kColours[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00",
                                   "#CC79A7", "#56B4E9", "#F0E442", "#000000"};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

/// `set xtics (...)` for categorical labels at 0..n-1 (or ytics). gnuplot reads explicit tic
/// labels as format strings, so '%' is doubled.
std::string category_tics(const char* axis, const std::vector<std::string>& labels) {
  std::string s = std::string("set ") + axis + " (";
  for (size_t i = 0; i < labels.size(); ++i) {
    if (i) s += ", ";
    std::string label;
    for (char ch : labels[i]) label += ch == '%' ? std::string("%%") : std::string(1, ch);
    s += quote(label) + " " + std::to_string(i);
  }
  return s + ")";
}

size_t longest(const std::vector<std::string>& labels) {
  size_t n = 0;
  for (const auto& l : labels) n = std::max(n, l.size());
  return n;
}

/// Header shared by the charts: title, labels, grid, key.
std::string common_header(const std::string& title) {
  std::string s;
  s += "set encoding utf8\n";
  s += "set termoption noenhanced\n";
  if (!title.empty()) s += "set title " + quote(title) + "\n";
  return s;
}

/// Cairo stamps PDFs with the current time; the date is set to 1970-01-01 in place (same length, so
/// the cross-reference offsets stay valid) to keep the output deterministic.
void clear_pdf_dates(const fs::path& pdf) {
  std::string bytes = read_file(pdf);
  bool changed = false;
  for (const char* key : {"/CreationDate (D:", "/ModDate (D:"}) {
    const size_t at = bytes.find(key);
    if (at == std::string::npos) continue;
    static const char kEpoch[] = "19700101000000";  // then zeros (time zone digits)
    size_t digit = 0;
    for (size_t i = at + std::strlen(key); i < bytes.size() && bytes[i] != ')'; ++i) {
      if (bytes[i] >= '0' && bytes[i] <= '9') {
        bytes[i] = digit < 14 ? kEpoch[digit] : '0';
        ++digit;
        changed = true;
      }
    }
  }
  if (changed) write_file_atomic(pdf, bytes);
}

/// Writes the script that draws `body` once per terminal into temp outputs, runs gnuplot and
/// renames the outputs onto <stem>.<ext>. `width`, `height` in pixels.
std::vector<fs::path> render(const std::string& data, const std::string& body, const fs::path& stem,
                             int width, int height) {
  const Terminals t = terminals();
  const std::string command = t.command;
  if (!t.runs)
    throw Error("gnuplot: cannot run '" + command +
                "' (install gnuplot, e.g. the Debian package gnuplot-nox)");
  if (t.png.empty() || !t.svg) throw Error("gnuplot: '" + command + "' has no png or svg terminal");
  if (stem.empty()) throw UsageError("plot: empty output path");
  if (stem.has_parent_path()) fs::create_directories(stem.parent_path());

  struct Out {
    std::string ext, terminal;
    fs::path tmp, final_path;
  };
  std::vector<Out> outs;
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  outs.push_back({"png", t.png + " size " + size + " noenhanced font ',10'", {}, {}});
  outs.push_back(
      {"svg", "svg size " + size + " noenhanced font 'Sans,10' background '#ffffff'", {}, {}});
  if (t.pdf) {
    char inches[64];
    std::snprintf(inches, sizeof inches, "%.2fin,%.2fin", width / 100.0, height / 100.0);
    outs.push_back(
        {"pdf", std::string("pdfcairo size ") + inches + " noenhanced font ',8'", {}, {}});
  }
  for (auto& o : outs) {
    o.final_path = fs::path(stem.string() + "." + o.ext);
    o.tmp = temp_name(stem, "." + o.ext);
  }

  std::string script = data;
  bool first = true;
  for (const auto& o : outs) {
    script += "set terminal " + o.terminal + "\n";
    script += "set output " + quote(o.tmp.string()) + "\n";
    if (first) {
      script += body;
      first = false;
    } else {
      script += "replot\n";
    }
  }
  script += "unset output\n";

  const fs::path script_path = temp_name(stem, ".gp");
  auto cleanup = [&] {
    std::error_code ec;
    fs::remove(script_path, ec);
    for (const auto& o : outs) fs::remove(o.tmp, ec);
  };
  write_file_atomic(script_path, script);
  const RunResult r = run_gnuplot(command, script_path);
  if (!r.spawn_error.empty()) {
    cleanup();
    throw Error("gnuplot: cannot run '" + command + "': " + r.spawn_error);
  }
  if (r.status != 0) {
    cleanup();
    std::string tail = r.output.size() > 600 ? r.output.substr(r.output.size() - 600) : r.output;
    while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
    throw Error("gnuplot failed (exit " + std::to_string(r.status) + ") drawing " + stem.string() +
                ": " + tail);
  }
  for (const auto& o : outs) {
    std::error_code ec;
    if (!fs::exists(o.tmp, ec) || fs::file_size(o.tmp, ec) == 0) {
      cleanup();
      throw Error("gnuplot wrote no " + o.ext + " output for " + stem.string());
    }
  }
  for (const auto& o : outs)
    if (o.ext == "pdf") clear_pdf_dates(o.tmp);
  std::vector<fs::path> written;
  for (const auto& o : outs) {
    fs::rename(o.tmp, o.final_path);
    written.push_back(o.final_path);
  }
  std::error_code ec;
  fs::remove(script_path, ec);
  return written;
}

/// Range [lo, hi] of the finite values v +- e (0 included when `with_zero`), padded by 5 % at the
/// top; nullopt-like flag `any` when there is no finite value.
struct Range {
  bool any = false;
  double lo = 0, hi = 0;
  void add(double v) {
    if (!finite(v)) return;
    if (!any) {
      lo = hi = v;
      any = true;
    } else {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
};

std::string yrange(const Range& r, bool with_zero) {
  double lo = r.lo, hi = r.hi;
  if (with_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  double span = hi - lo;
  if (!(span > 0)) span = std::max(std::abs(hi), 1.0);
  const double top = hi + 0.08 * span;
  const double bottom = (with_zero && lo >= 0) ? lo : lo - 0.05 * span;
  return "set yrange [" + num(bottom) + ":" + num(top) + "]\n";
}

std::string no_data_plot() {
  return "set yrange [0:1]\nunset ytics\n"
         "set label 1 'no data' at graph 0.5, graph 0.5 center\n"
         "plot 1/0 notitle\n";
}

std::string xtics_options(const std::vector<std::string>& labels) {
  // Long or many labels are rotated so that they do not overlap.
  if (longest(labels) * labels.size() > 90 || longest(labels) > 14)
    return " rotate by -30 left nomirror\n";
  return " nomirror\n";
}

void check_errors(const std::vector<double>& errors, size_t n, const std::string& what) {
  if (!errors.empty() && errors.size() != n)
    throw UsageError(what + ": " + std::to_string(errors.size()) + " errors for " +
                     std::to_string(n) + " values");
}

}  // namespace

std::string gnuplot_command() {
  const char* env = std::getenv("BEYOND_GNUPLOT");
  return (env && *env) ? env : "gnuplot";
}

void set_gnuplot_command(const std::string& command) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_override = command;
  g_terms = Terminals{};
}

bool gnuplot_available() {
  const Terminals t = terminals();
  return t.runs && !t.png.empty() && t.svg;
}

std::vector<fs::path> plot_bars(const BarChart& c, const fs::path& stem) {
  const size_t ng = c.groups.size();
  for (const auto& s : c.series) {
    if (s.values.size() != ng)
      throw UsageError("bar chart '" + c.title + "': series '" + s.name + "' has " +
                       std::to_string(s.values.size()) + " values for " + std::to_string(ng) +
                       " groups");
    check_errors(s.errors, ng, "bar chart '" + c.title + "': series '" + s.name + "'");
  }
  const size_t ns = std::max<size_t>(c.series.size(), 1);
  const double total = 0.8, w = total / static_cast<double>(ns);

  std::string data;
  std::string plot;
  Range range;
  for (size_t si = 0; si < c.series.size(); ++si) {
    const BarSeries& s = c.series[si];
    std::string bars, errs;
    size_t nbars = 0, nerrs = 0;
    for (size_t g = 0; g < ng; ++g) {
      const double v = s.values[g];
      if (!finite(v)) continue;
      const double x = static_cast<double>(g) - total / 2 + w * (static_cast<double>(si) + 0.5);
      bars += num(x) + " " + num(v) + "\n";
      ++nbars;
      range.add(v);
      if (!s.errors.empty() && finite(s.errors[g]) && s.errors[g] != 0) {
        const double e = std::abs(s.errors[g]);
        errs += num(x) + " " + num(v) + " " + num(e) + "\n";
        ++nerrs;
        range.add(v - e);
        range.add(v + e);
      }
    }
    const std::string b = "$bars" + std::to_string(si), e = "$errs" + std::to_string(si);
    if (nbars) {
      data += b + " << EOD\n" + bars + "EOD\n";
      if (!plot.empty()) plot += ", \\\n  ";
      plot += b + " using 1:2 with boxes lc rgb '" + colour(si) + "' title " + quote(s.name);
    }
    if (nerrs) {
      data += e + " << EOD\n" + errs + "EOD\n";
      // Vectors with flat heads: yerrorbars would leave a gap around the (invisible) point.
      plot += ", \\\n  " + e +
              " using 1:($2-$3):(0):(2*$3) with vectors heads size screen 0.006,90 "
              "lc rgb '#222222' lw 1 notitle";
    }
  }

  std::string body = common_header(c.title);
  if (!c.ylabel.empty()) body += "set ylabel " + quote(c.ylabel) + "\n";
  body += "set boxwidth " + num(w * 0.95) + " absolute\n";
  body += "set style fill solid 0.85 border rgb '#333333'\n";
  body += "set xrange [-0.6:" + num(std::max<double>(static_cast<double>(ng) - 0.4, 0.4)) + "]\n";
  body += category_tics("xtics", c.groups) + xtics_options(c.groups);
  body += "set grid ytics lc rgb '#dddddd'\nset key below center horizontal\n";
  body += "set bars small\n";
  if (plot.empty()) {
    body += no_data_plot();
  } else {
    body += yrange(range, true);
    body += "plot " + plot + "\n";
  }
  const int width = std::clamp(static_cast<int>(160 + ng * (40 + 22 * ns)), 640, 1600);
  return render(data, body, stem, width, 480);
}

std::vector<fs::path> plot_lines(const LineChart& c, const fs::path& stem) {
  const size_t nx = c.x_labels.size();
  for (const auto& s : c.series) {
    if (s.y.size() != nx)
      throw UsageError("line chart '" + c.title + "': series '" + s.name + "' has " +
                       std::to_string(s.y.size()) + " values for " + std::to_string(nx) +
                       " x labels");
    check_errors(s.errors, nx, "line chart '" + c.title + "': series '" + s.name + "'");
  }
  const size_t ns = c.series.size();
  // Series are dodged a little along x so that their error bars do not hide each other.
  const double dodge = ns > 1 ? std::min(0.2, 0.4 / static_cast<double>(ns)) : 0.0;

  std::string data, plot;
  Range range;
  for (size_t si = 0; si < ns; ++si) {
    const LineSeries& s = c.series[si];
    const bool with_errors = !s.errors.empty();
    std::string rows;
    size_t n = 0;
    bool gap = false;
    for (size_t i = 0; i < nx; ++i) {
      const double v = s.y[i];
      if (!finite(v)) {
        gap = true;  // a blank line breaks the line at a missing value
        continue;
      }
      if (gap && n) rows += "\n";
      gap = false;
      const double x = static_cast<double>(i) + dodge * (static_cast<double>(si) - (ns - 1) / 2.0);
      double e = 0;
      if (with_errors && finite(s.errors[i])) e = std::abs(s.errors[i]);
      rows += num(x) + " " + num(v) + " " + num(e) + "\n";
      range.add(v - e);
      range.add(v + e);
      ++n;
    }
    if (!n) continue;
    const std::string name = "$line" + std::to_string(si);
    data += name + " << EOD\n" + rows + "EOD\n";
    if (!plot.empty()) plot += ", \\\n  ";
    plot += name + (with_errors ? " using 1:2:3 with yerrorlines" : " using 1:2 with linespoints") +
            " lc rgb '" + colour(si) + "' lw 2 pt " + std::to_string(5 + 2 * (si % 4)) +
            " ps 1 title " + quote(s.name);
  }

  std::string body = common_header(c.title);
  if (!c.xlabel.empty()) body += "set xlabel " + quote(c.xlabel) + "\n";
  if (!c.ylabel.empty()) body += "set ylabel " + quote(c.ylabel) + "\n";
  body += "set xrange [-0.5:" + num(std::max<double>(static_cast<double>(nx) - 0.5, 0.5)) + "]\n";
  body += category_tics("xtics", c.x_labels) + xtics_options(c.x_labels);
  body += "set grid ytics lc rgb '#dddddd'\nset key below center horizontal\n";
  body += "set bars small\n";
  if (plot.empty()) {
    body += no_data_plot();
  } else {
    body += yrange(range, range.lo >= 0);
    body += "plot " + plot + "\n";
  }
  const int width = std::clamp(static_cast<int>(200 + nx * 90), 640, 1600);
  return render(data, body, stem, width, 480);
}

std::vector<fs::path> plot_grid(const CountGrid& g, const fs::path& stem) {
  const size_t nr = g.rows.size(), nc = g.cols.size();
  if (g.counts.size() != nr)
    throw UsageError("count grid '" + g.title + "': " + std::to_string(g.counts.size()) +
                     " count rows for " + std::to_string(nr) + " row labels");
  for (size_t r = 0; r < nr; ++r)
    if (g.counts[r].size() != nc)
      throw UsageError("count grid '" + g.title + "': row " + std::to_string(r) + " has " +
                       std::to_string(g.counts[r].size()) + " counts for " + std::to_string(nc) +
                       " columns");
  int max_count = 0;
  for (const auto& row : g.counts)
    for (int v : row) max_count = std::max(max_count, v);

  std::string body = common_header(g.title);
  if (!g.col_label.empty()) body += "set xlabel " + quote(g.col_label) + "\n";
  if (!g.row_label.empty()) body += "set ylabel " + quote(g.row_label) + "\n";
  std::string data;
  if (nr == 0 || nc == 0) {
    body += "set xrange [0:1]\nunset xtics\n" + no_data_plot();
  } else {
    // Rows top to bottom as in a table; labels in white on dark cells.
    std::string cells, dark, light;
    const double threshold = max_count * 0.55;
    for (size_t r = 0; r < nr; ++r) {
      for (size_t col = 0; col < nc; ++col) {
        const int v = g.counts[r][col];
        const std::string xy = std::to_string(col) + " " + std::to_string(r);
        cells += xy + " " + std::to_string(v) + "\n";
        (v > threshold && v > 0 ? dark : light) += xy + " " + std::to_string(v) + "\n";
      }
      cells += "\n";
    }
    data += "$cells << EOD\n" + cells + "EOD\n";
    if (!dark.empty()) data += "$dark << EOD\n" + dark + "EOD\n";
    if (!light.empty()) data += "$light << EOD\n" + light + "EOD\n";
    body += "set xrange [-0.5:" + num(nc - 0.5) + "]\n";
    body += "set yrange [" + num(nr - 0.5) + ":-0.5]\n";
    body += category_tics("xtics", g.cols) + xtics_options(g.cols);
    body += category_tics("ytics", g.rows) + " nomirror\n";
    body += "set palette defined (0 '#ffffff', 1 '#c6dbef', 2 '#6baed6', 3 '#08519c')\n";
    body += "set cbrange [0:" + std::to_string(std::max(max_count, 1)) + "]\n";
    body += "set cblabel 'episodes'\nset tics scale 0\nunset key\n";
    std::string plot = "$cells using 1:2:3 with image notitle";
    if (!dark.empty())
      plot += ", \\\n  $dark using 1:2:(sprintf('%d', $3)) with labels tc rgb '#ffffff' notitle";
    if (!light.empty())
      plot += ", \\\n  $light using 1:2:(sprintf('%d', $3)) with labels tc rgb '#000000' notitle";
    body += "plot " + plot + "\n";
  }
  const int width = std::clamp(static_cast<int>(220 + nc * 70 + longest(g.rows) * 7), 560, 1600);
  const int height = std::clamp(static_cast<int>(160 + nr * 50), 360, 1200);
  return render(data, body, stem, width, height);
}

}  // namespace beyond
