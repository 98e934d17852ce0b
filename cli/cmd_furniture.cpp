// beyond furniture [--catalogue PATH]... [--entries] [--goal CLASS] [--load] [--json]: what the
// Sweet Home 3D furniture catalogues hold for the houses: per catalogue its licence and entries,
// per goal class how many models each has; --entries lists them (size, creator, the rule that
// classified each name); --load reads every listed model from its archive, as gen-scenes will.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/table.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/furniture.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace beyond::cli {
namespace {

struct Options {
  std::vector<std::string> catalogues;
  bool entries = false;
  std::string goal;
  bool load = false;
  bool json_out = false;
};

std::string two_decimals(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// --json: the catalogues and their listed entries, with the load figures of those read.
void print_json(const std::vector<FurnitureCatalog>& cats,
                const std::function<bool(const FurnitureEntry&)>& listed,
                const std::map<std::string, std::pair<size_t, double>>& loaded) {
  json out = json::array();
  for (const FurnitureCatalog& c : cats) {
    json es = json::array();
    for (const FurnitureEntry& e : c.entries) {
      if (!listed(e)) continue;
      json j = {{"index", e.index},
                {"id", e.id},
                {"name", e.name},
                {"catalog_category", e.catalog_category},
                {"tags", e.tags},
                {"creator", e.creator},
                {"model", e.model},
                {"size_m", {e.width, e.height, e.depth}},
                {"elevation_m", e.elevation},
                {"door_or_window", e.door_or_window},
                {"kind", to_string(e.kind)},
                {"category", e.category},
                {"goal", e.goal},
                {"rule", e.rule}};
      const auto it = loaded.find(c.path + "#" + std::to_string(e.index));
      if (it != loaded.end()) {
        j["triangles"] = it->second.first;
        j["load_seconds"] = it->second.second;
      }
      es.push_back(j);
    }
    out.push_back({{"path", c.path},
                   {"id", c.id},
                   {"name", c.name},
                   {"version", c.version},
                   {"license", c.license},
                   {"provider", c.provider},
                   {"content_hash", c.content_hash},
                   {"entries", es}});
  }
  std::cout << json({{"catalogues", out}}).dump(2) << "\n";
}

int run(const Options& o) {
  std::vector<fs::path> paths(o.catalogues.begin(), o.catalogues.end());
  if (paths.empty()) {
    paths.push_back(default_furniture_dir());
    if (paths.back().empty())
      throw UsageError(
          "no furniture catalogue: install Debian's sweethome3d-furniture (make deps) or give "
          "--catalogue FILE_OR_FOLDER");
  }
  const CategoryTable goals = CategoryTable::thesis_default();
  if (!o.goal.empty() && goals.find(o.goal) == nullptr)
    throw UsageError("--goal " + o.goal +
                     " is not a goal class (chair, potted plant, couch, bed, "
                     "dining table, toilet, tv, refrigerator)");
  const std::string goal = o.goal.empty() ? "" : goals.find(o.goal)->name;

  const FurnitureLibrary library = FurnitureLibrary::open(paths, {});
  const std::vector<FurnitureCatalog>& cats = library.catalogues();
  auto listed = [&](const FurnitureEntry& e) {
    return goal.empty() ? !o.load || !e.goal.empty() : e.goal == goal;
  };

  // --load: every listed model (with --load alone: every goal-class model), read and scaled.
  std::map<std::string, std::pair<size_t, double>> loaded;  // id -> triangles, seconds
  if (o.load) {
    uint64_t total = 0;
    for (const FurnitureCatalog& c : cats)
      for (const FurnitureEntry& e : c.entries) total += listed(e) ? 1 : 0;
    Progress progress("loading models", total);
    for (const FurnitureCatalog& c : cats)
      for (const FurnitureEntry& e : c.entries) {
        if (!listed(e)) continue;
        const auto t0 = std::chrono::steady_clock::now();
        const Scene s = c.load_model(e);
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        loaded[c.path + "#" + std::to_string(e.index)] = {s.triangles.size(), secs};
        progress.add();
      }
    progress.finish();
  }

  if (o.json_out) {
    print_json(cats, listed, loaded);
    return kExitOk;
  }

  TextTable summary;
  summary.header = {"catalogue", "licence", "models"};
  for (const GoalCategory& g : goals.goals()) summary.header.push_back(g.name);
  std::map<std::string, int> all;
  size_t models = 0;
  for (const FurnitureCatalog& c : cats) {
    std::map<std::string, int> n;
    for (const FurnitureEntry& e : c.entries)
      if (!e.goal.empty()) ++n[e.goal], ++all[e.goal];
    models += c.entries.size();
    std::vector<std::string> row = {c.name, c.license, std::to_string(c.entries.size())};
    for (const GoalCategory& g : goals.goals()) row.push_back(std::to_string(n[g.name]));
    summary.add_row(row);
  }
  std::vector<std::string> row = {"all", "", std::to_string(models)};
  for (const GoalCategory& g : goals.goals()) row.push_back(std::to_string(all[g.name]));
  summary.add_row(row);
  std::cout << summary.markdown();

  if (o.entries || o.load || !goal.empty()) {
    TextTable t;
    t.header = {"catalogue",     "#",      "name", "goal class", "category (rule)",
                "w x h x d (m)", "creator"};
    if (o.load) t.header.insert(t.header.end(), {"triangles", "load ms"});
    for (const FurnitureCatalog& c : cats)
      for (const FurnitureEntry& e : c.entries) {
        if (!listed(e)) continue;
        std::vector<std::string> r = {
            c.name,
            std::to_string(e.index),
            e.name,
            e.goal.empty() ? "-" : e.goal,
            std::string(to_string(e.kind)) + (e.category.empty() ? "" : " " + e.category) +
                (e.rule.empty() ? "" : " (" + e.rule + ")"),
            two_decimals(e.width) + " x " + two_decimals(e.height) + " x " + two_decimals(e.depth),
            e.creator};
        if (o.load) {
          const auto& [tris, secs] = loaded.at(c.path + "#" + std::to_string(e.index));
          r.push_back(std::to_string(tris));
          r.push_back(two_decimals(1000.0 * secs));
        }
        t.add_row(r);
      }
    std::cout << "\n" << t.markdown();
  }
  return kExitOk;
}

}  // namespace
}  // namespace beyond::cli

BEYOND_COMMAND(
    furniture, "furniture",
    "List the Sweet Home 3D furniture catalogues (.sh3f) the houses take real models from: "
    "licences, models per goal class, each model's size and creator",
    [](CLI::App& sub) {
      auto o = std::make_shared<beyond::cli::Options>();
      sub.add_option("--catalogue", o->catalogues,
                     "A catalogue (.sh3f) or a folder of them; repeatable (default: Debian's "
                     "sweethome3d-furniture, /usr/share/sweethome3d/furniture)");
      sub.add_flag("--entries", o->entries, "List every model");
      sub.add_option("--goal", o->goal, "List only the models of this goal class");
      sub.add_flag("--load", o->load,
                   "Read each listed model (default: every goal-class model) from its archive, "
                   "scaled to its catalogue size; prints triangles and load time");
      sub.add_flag("--json", o->json_out, "Machine-readable output");
      return [=] { return beyond::cli::run(*o); };
    });
