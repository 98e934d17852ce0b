// beyond info PATH [--json]: validate a Habitat episode dataset and print what it holds.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/table.hpp>
#include <beyond/task/habitat_io.hpp>
#include <beyond/task/summary.hpp>

#include <algorithm>
#include <array>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond::cli {
namespace {

std::string num(uint64_t v) {
  return std::to_string(v);
}

/// What a PointNav set adds to the common summary: its goal points and distance ratios.
struct PointNavFacts {
  uint64_t goal_points = 0;          ///< distinct (scene, goal position) pairs
  uint64_t max_per_goal = 0;         ///< most episodes sharing one goal point
  uint64_t radius_null = 0;          ///< goals with radius null (the evaluator's success distance)
  std::map<double, uint64_t> radii;  ///< goals with a radius, by value
  uint64_t with_euclidean = 0;       ///< episodes with geodesic and euclidean in info
  double euclid_min = 0, euclid_sum = 0, euclid_max = 0;
  double ratio_min = 0, ratio_sum = 0, ratio_max = 0;  ///< geodesic / euclidean
  uint64_t ratio_above_1_1 = 0;                        ///< the thesis' Set 1-2 filter

  ordered_json to_json() const {
    ordered_json j;
    j["goal_points"] = goal_points;
    j["episodes_per_goal_mean"] = goal_points ? double(episodes) / double(goal_points) : 0.0;
    j["episodes_per_goal_max"] = max_per_goal;
    j["goal_radius_null"] = radius_null;
    ordered_json r = ordered_json::object();
    for (const auto& [v, n] : radii) r[fmt(v, 3)] = n;
    j["goal_radius_values"] = r;
    j["with_euclidean"] = with_euclidean;
    if (with_euclidean) {
      j["euclidean_m"] = {
          {"min", euclid_min}, {"mean", euclid_sum / double(with_euclidean)}, {"max", euclid_max}};
      j["geodesic_over_euclidean"] = {{"min", ratio_min},
                                      {"mean", ratio_sum / double(with_euclidean)},
                                      {"max", ratio_max},
                                      {"above_1_1", ratio_above_1_1}};
    }
    return j;
  }
  uint64_t episodes = 0;
};

PointNavFacts pointnav_facts(const EpisodeDataset& d) {
  PointNavFacts f;
  std::map<std::pair<std::string, std::array<double, 3>>, uint64_t> per_goal;
  for (const Episode& e : d.episodes) {
    ++f.episodes;
    for (const PointGoal& g : e.goals) {
      if (g.radius)
        ++f.radii[*g.radius];
      else
        ++f.radius_null;
    }
    if (!e.goals.empty()) {
      const Vec3d& p = e.goals.front().position;
      const uint64_t n = ++per_goal[{e.scene_id, {p.x(), p.y(), p.z()}}];
      f.max_per_goal = std::max(f.max_per_goal, n);
    }
    const auto geo = e.geodesic_distance();
    const auto euc = e.euclidean_distance();
    if (geo && euc && *euc > 0) {
      const double r = *geo / *euc;
      if (f.with_euclidean == 0) {
        f.euclid_min = f.euclid_max = *euc;
        f.ratio_min = f.ratio_max = r;
      }
      ++f.with_euclidean;
      f.euclid_min = std::min(f.euclid_min, *euc);
      f.euclid_max = std::max(f.euclid_max, *euc);
      f.euclid_sum += *euc;
      f.ratio_min = std::min(f.ratio_min, r);
      f.ratio_max = std::max(f.ratio_max, r);
      f.ratio_sum += r;
      if (r > 1.1) ++f.ratio_above_1_1;
    }
  }
  f.goal_points = per_goal.size();
  return f;
}

std::string print_text(const std::string& path, const DatasetSummary& s, const PointNavFacts* pn) {
  const bool object_nav = s.task == EpisodeDataset::Task::ObjectNav;
  std::string out = path + "\n\n";

  TextTable overview;
  overview.header = {"dataset", ""};
  overview.align = "ll";
  overview.add_row({"task", task_name(s.task)});
  overview.add_row({"episodes", num(s.episodes)});
  overview.add_row({"scenes", num(s.episodes_per_scene.size())});
  if (object_nav)
    overview.add_row({"goals_by_category keys", num(s.goal_keys)});
  else
    overview.add_row({"point goals", num(s.point_goals)});
  if (pn) {
    overview.add_row({"distinct goal points", num(pn->goal_points)});
    if (pn->goal_points)
      overview.add_row(
          {"episodes per goal point (mean / max)",
           fmt(double(pn->episodes) / double(pn->goal_points)) + " / " + num(pn->max_per_goal)});
    std::string radius = pn->radius_null ? num(pn->radius_null) + " null" : "";
    for (const auto& [v, n] : pn->radii)
      radius += (radius.empty() ? "" : ", ") + num(n) + " x " + fmt(v, 3) + " m";
    overview.add_row({"goal radius", radius.empty() ? "-" : radius});
  }
  if (s.geodesic_mean_m)
    overview.add_row({"geodesic m (min / mean / max)", fmt(*s.geodesic_min_m) + " / " +
                                                           fmt(*s.geodesic_mean_m) + " / " +
                                                           fmt(*s.geodesic_max_m)});
  if (pn && pn->with_euclidean) {
    const double n = double(pn->with_euclidean);
    overview.add_row(
        {"euclidean m (min / mean / max)",
         fmt(pn->euclid_min) + " / " + fmt(pn->euclid_sum / n) + " / " + fmt(pn->euclid_max)});
    overview.add_row({"geodesic/euclidean (min / mean / max)", fmt(pn->ratio_min, 3) + " / " +
                                                                   fmt(pn->ratio_sum / n, 3) +
                                                                   " / " + fmt(pn->ratio_max, 3)});
    overview.add_row({"ratio > 1.1", num(pn->ratio_above_1_1) + " of " + num(pn->with_euclidean)});
  }
  out += overview.markdown() + "\n";

  TextTable scenes;
  scenes.header = {"scene", "episodes"};
  for (const auto& [scene, n] : s.episodes_per_scene) scenes.add_row({scene, num(n)});
  out += scenes.markdown() + "\n";

  if (object_nav) {
    TextTable cats;
    cats.header = {"category", "episodes", "goals", "view points"};
    for (const auto& [name, c] : s.categories)
      cats.add_row({name, num(c.episodes), num(c.goals), num(c.view_points)});
    out += cats.markdown() + "\n";
  }

  TextTable bins;
  bins.header = {"geodesic bin", "range m", "episodes"};
  for (size_t i = 0; i < s.bins.size(); ++i)
    bins.add_row({s.bins[i].name,
                  "[" + fmt(s.bins[i].lo_m, 1) + ", " + fmt(s.bins[i].hi_m, 1) + "]",
                  num(s.episodes_per_bin[i])});
  bins.add_row({"unknown", "", num(s.unknown_distance)});
  out += bins.markdown();
  return out;
}

Runner setup(CLI::App& sub) {
  struct Options {
    std::string path;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  sub.add_option("path", o->path,
                 "Habitat dataset: a split file {split}.json.gz (its content/ is read when it has "
                 "no episodes) or a split folder")
      ->required();
  sub.add_flag("--json", o->json, "Print the summary as JSON on stdout");
  return [o]() {
    const EpisodeDataset dataset = read_dataset(o->path);
    const DatasetSummary summary = summarize(dataset);
    std::optional<PointNavFacts> pn;
    if (dataset.task == EpisodeDataset::Task::PointNav) pn = pointnav_facts(dataset);
    if (o->json) {
      ordered_json j = summary.to_json();
      if (pn) j["pointnav"] = pn->to_json();
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << print_text(o->path, summary, pn ? &*pn : nullptr);
    }
    return kExitOk;
  };
}

}  // namespace

BEYOND_COMMAND(info, "info", "Validate a Habitat episode dataset (json.gz) and summarise it",
               setup);

}  // namespace beyond::cli
