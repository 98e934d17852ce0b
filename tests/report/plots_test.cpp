#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/report/plots.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using namespace beyond;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("beyond_plots_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// gnuplot is a declared dependency (make deps installs gnuplot-nox): its absence is a failure.
#define REQUIRE_GNUPLOT() \
  ASSERT_TRUE(gnuplot_available()) << "gnuplot is not installed (make deps installs gnuplot-nox)"

/// A minimal XML well-formedness check: every element closed in order, one root element,
/// quoted attributes, comments / CDATA / processing instructions skipped. Returns "" when well
/// formed, else what is wrong.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> stack;
  int roots = 0;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[i])))
        return "text outside the root at " + std::to_string(i);
      ++i;
      continue;
    }
    auto skip_to = [&](const std::string& end) {
      const size_t e = s.find(end, i);
      if (e == std::string::npos) return false;
      i = e + end.size();
      return true;
    };
    if (s.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) return "unterminated comment";
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) return "unterminated CDATA";
    } else if (s.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) return "unterminated processing instruction";
    } else if (s.compare(i, 2, "<!") == 0) {
      if (!skip_to(">")) return "unterminated declaration";
    } else {
      // A tag; attribute values may contain '>' inside quotes.
      size_t j = i + 1;
      char quote = 0;
      for (; j < s.size(); ++j) {
        if (quote) {
          if (s[j] == quote) quote = 0;
        } else if (s[j] == '"' || s[j] == '\'') {
          quote = s[j];
        } else if (s[j] == '>') {
          break;
        } else if (s[j] == '<') {
          return "'<' inside a tag at " + std::to_string(j);
        }
      }
      if (j >= s.size()) return "unterminated tag";
      const std::string tag = s.substr(i + 1, j - i - 1);
      i = j + 1;
      if (!tag.empty() && tag[0] == '/') {
        const std::string name = tag.substr(1, tag.find_first_of(" \t\r\n", 1) - 1);
        if (stack.empty() || stack.back() != name)
          return "mismatched </" + name + ">" +
                 (stack.empty() ? "" : " for <" + stack.back() + ">");
        stack.pop_back();
      } else {
        const std::string name = tag.substr(0, tag.find_first_of(" \t\r\n/"));
        if (name.empty()) return "empty tag name";
        if (stack.empty()) ++roots;
        if (tag.back() != '/') stack.push_back(name);
      }
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

/// The contents of every <text>...</text> element (nested <tspan>s stripped).
std::vector<std::string> svg_texts(const std::string& svg) {
  std::vector<std::string> out;
  size_t at = 0;
  while ((at = svg.find("<text", at)) != std::string::npos) {
    const size_t open_end = svg.find('>', at);
    const size_t close = svg.find("</text>", open_end);
    if (open_end == std::string::npos || close == std::string::npos) break;
    std::string inner = svg.substr(open_end + 1, close - open_end - 1), text;
    bool in_tag = false;
    for (char c : inner) {
      if (c == '<') in_tag = true;
      if (!in_tag) text += c;
      if (c == '>') in_tag = false;
    }
    out.push_back(text);
    at = close;
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Checks the files of one plot: png + svg (+ pdf), existing, non-empty, valid magic / XML.
void expect_valid_outputs(const std::vector<fs::path>& files, const fs::path& stem) {
  ASSERT_GE(files.size(), 2u);
  EXPECT_EQ(files[0], fs::path(stem.string() + ".png"));
  EXPECT_EQ(files[1], fs::path(stem.string() + ".svg"));
  for (const auto& f : files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_GT(fs::file_size(f), 100u) << f;
  }
  const std::string png = read_file(files[0]);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string svg = read_file(files[1]);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_EQ(xml_problem(svg), "") << files[1];
  if (files.size() > 2) {
    EXPECT_EQ(files[2], fs::path(stem.string() + ".pdf"));
    EXPECT_EQ(read_file(files[2]).substr(0, 5), "%PDF-");
  }
  // Only the final files remain: no scripts, logs or temp outputs.
  for (const auto& e : fs::directory_iterator(stem.parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

BarChart sample_bars() {
  BarChart c;
  c.title = "d_init per class: 50% \"All\" vs 'Successful' & <more> @x `echo no` $data";
  c.ylabel = "d_init (m)";
  c.groups = {"chair", "potted_plant", "tv_monitor", "bed"};
  c.series = {{"All", {3.2, 4.1, kNaN, 2.0}, {0.3, 0.5, 0.1, kInf}},
              {"Successful_only", {2.1, 3.0, 1.0, 1.5}, {0.2, 0.4, 0.1, 0.2}}};
  return c;
}

/// Restores the default gnuplot when a test that overrides it ends.
struct CommandGuard {
  ~CommandGuard() { set_gnuplot_command(""); }
};

}  // namespace

TEST(XmlCheck, DetectsBrokenDocuments) {
  EXPECT_EQ(xml_problem("<?xml version='1.0'?><svg a='>'><g/><text>x</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg></svg><svg></svg>"), "");
  EXPECT_NE(xml_problem("<svg>"), "");
}

TEST(Plots, BarsWriteValidPngSvgAndPdf) {
  REQUIRE_GNUPLOT();
  const fs::path dir = temp_dir("bars");
  const auto files = plot_bars(sample_bars(), dir / "sub" / "bars");
  expect_valid_outputs(files, dir / "sub" / "bars");
  fs::remove_all(dir);
}

TEST(Plots, WeirdLabelsArePrintedLiterally) {
  REQUIRE_GNUPLOT();
  const fs::path dir = temp_dir("labels");
  BarChart c = sample_bars();
  c.groups[0] = "it's a_b%c \"q\"";
  const auto files = plot_bars(c, dir / "labels");
  expect_valid_outputs(files, dir / "labels");
  const std::string svg = read_file(files[1]);
  const auto texts = svg_texts(svg);
  auto has = [&](const std::string& s) {
    return std::any_of(texts.begin(), texts.end(),
                       [&](const std::string& t) { return t.find(s) != std::string::npos; });
  };
  // noenhanced: underscores stay underscores (not subscripts), no shell or macro expansion.
  EXPECT_TRUE(has("d_init per class: 50% \"All\" vs 'Successful' &amp; &lt;more&gt; @x `echo no` "
                  "$data") ||
              has("d_init per class: 50% \"All\" vs 'Successful' &amp; &lt;more> @x `echo no` "
                  "$data"))
      << svg;
  EXPECT_TRUE(has("it's a_b%c \"q\""));
  EXPECT_TRUE(has("potted_plant"));
  EXPECT_TRUE(has("Successful_only"));
  fs::remove_all(dir);
}

TEST(Plots, NonFiniteValuesAreSkipped) {
  REQUIRE_GNUPLOT();
  const fs::path dir = temp_dir("nan");
  BarChart c = sample_bars();
  c.series[1].values[3] = -kInf;
  LineChart l;
  l.title = "success";
  l.x_labels = {"set0", "set1", "set2", "set3"};
  l.series = {{"oracle", {1.0, kNaN, 0.8, 0.7}, {0.0, 0.1, kNaN, 0.05}},
              {"random", {kNaN, kNaN, kNaN, kNaN}, {}}};
  BarChart all_nan;
  all_nan.title = "nothing";
  all_nan.groups = {"a", "b"};
  all_nan.series = {{"All", {kNaN, kInf}, {}}};
  for (const auto& files : {plot_bars(c, dir / "bars"), plot_lines(l, dir / "lines"),
                            plot_bars(all_nan, dir / "none")}) {
    ASSERT_GE(files.size(), 2u);
    for (const auto& t : svg_texts(read_file(files[1]))) {
      EXPECT_EQ(lower(t).find("nan"), std::string::npos) << t;
      EXPECT_EQ(lower(t).find("inf"), std::string::npos) << t;
    }
  }
  expect_valid_outputs(plot_bars(all_nan, dir / "none"), dir / "none");
  fs::remove_all(dir);
}

TEST(Plots, LinesAndGridWriteValidFiles) {
  REQUIRE_GNUPLOT();
  const fs::path dir = temp_dir("lines");
  LineChart l;
  l.title = "SPL vs distance_bin";
  l.xlabel = "distance bin";
  l.ylabel = "SPL";
  l.x_labels = {"set0 [1, 3)", "set1 [3, 5)", "set2 [5, 8)"};
  l.series = {{"oracle", {0.9, 0.8, 0.6}, {0.05, 0.05, 0.1}}, {"random_walk", {0.3, 0.1, 0.0}, {}}};
  expect_valid_outputs(plot_lines(l, dir / "lines"), dir / "lines");

  CountGrid g;
  g.title = "episodes by geodesic distance and SPL";
  g.row_label = "geodesic distance (m)";
  g.col_label = "SPL";
  g.rows = {"0-2", "2-4", "4-6"};
  g.cols = {"0-0.25", "0.25-0.5", "0.5-0.75", "0.75-1"};
  g.counts = {{1, 2, 3, 10}, {0, 5, 4, 2}, {7, 1, 0, 0}};
  const auto files = plot_grid(g, dir / "grid");
  expect_valid_outputs(files, dir / "grid");
  // The counts are written in the cells.
  const auto texts = svg_texts(read_file(files[1]));
  EXPECT_NE(std::find(texts.begin(), texts.end(), "10"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "7"), texts.end());
  fs::remove_all(dir);
}

TEST(Plots, OutputIsDeterministic) {
  REQUIRE_GNUPLOT();
  const fs::path dir = temp_dir("determinism");
  const auto a = plot_bars(sample_bars(), dir / "a");
  const auto b = plot_bars(sample_bars(), dir / "b");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(read_file(a[i]), read_file(b[i])) << a[i];
  fs::remove_all(dir);
}

TEST(Plots, InconsistentSizesAreUsageErrors) {
  BarChart c = sample_bars();
  c.series[0].values.pop_back();
  EXPECT_THROW(plot_bars(c, temp_dir("sizes") / "x"), UsageError);
  c = sample_bars();
  c.series[0].errors = {1.0};
  EXPECT_THROW(plot_bars(c, temp_dir("sizes") / "x"), UsageError);
  LineChart l;
  l.x_labels = {"a", "b"};
  l.series = {{"s", {1.0}, {}}};
  EXPECT_THROW(plot_lines(l, temp_dir("sizes") / "x"), UsageError);
  CountGrid g;
  g.rows = {"r"};
  g.cols = {"a", "b"};
  g.counts = {{1}};
  EXPECT_THROW(plot_grid(g, temp_dir("sizes") / "x"), UsageError);
  fs::remove_all(temp_dir("sizes"));
}

TEST(Plots, MissingGnuplotThrowsErrorAndWritesNothing) {
  CommandGuard guard;
  const fs::path dir = temp_dir("missing");
  set_gnuplot_command((dir / "no-such-gnuplot").string());
  EXPECT_FALSE(gnuplot_available());
  try {
    plot_bars(sample_bars(), dir / "bars");
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Plots, MissingGnuplotOnPathThrowsError) {
  CommandGuard guard;
  const fs::path dir = temp_dir("path");
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  set_gnuplot_command("gnuplot");  // looked up on PATH; forces a fresh detection
  ::setenv("PATH", dir.c_str(), 1);
  const bool available = gnuplot_available();
  bool threw = false;
  try {
    plot_grid(CountGrid{"t", "r", "c", {"a"}, {"b"}, {{1}}}, dir / "grid");
  } catch (const Error&) {
    threw = true;
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(available);
  EXPECT_TRUE(threw);
  EXPECT_FALSE(fs::exists(dir / "grid.png"));
  fs::remove_all(dir);
}

TEST(Plots, FailingGnuplotThrowsErrorWithItsMessage) {
  CommandGuard guard;
  const fs::path dir = temp_dir("failing");
  const fs::path fake = dir / "fake-gnuplot";
  {
    std::ofstream out(fake);
    out << "#!/bin/sh\n"
           "case \"$2\" in *detect*) echo 'png svg'; exit 0;; esac\n"
           "echo 'line 3: boom' >&2\nexit 3\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  set_gnuplot_command(fake.string());
  EXPECT_TRUE(gnuplot_available());
  try {
    plot_bars(sample_bars(), dir / "out" / "bars");
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boom"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "bars.png"));
  EXPECT_TRUE(fs::is_empty(dir / "out"));
  fs::remove_all(dir);
}
