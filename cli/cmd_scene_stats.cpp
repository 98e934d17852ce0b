// beyond scene-stats: per-scene statistics (rooms, floors, area, SSA, goal objects) as Markdown or
// JSON — the thesis' Table 6.5.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/table.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/complexity.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>
#include <beyond/scene/stats.hpp>

#include <algorithm>
#include <functional>
#include <iostream>

namespace {

/// The pair behind the max ratio, [[x, y, z], [x, y, z]] (source, target).
beyond::json worst_pair_json(const beyond::ComplexityResult& c) {
  auto v = [](const beyond::Vec3f& p) { return beyond::json::array({p.x(), p.y(), p.z()}); };
  return beyond::json::array({v(c.worst_from), v(c.worst_to)});
}

struct Options {
  std::string scenes;
  std::string categories;
  bool json_out = false;
  std::string out;
  std::string body = "habitat-mp3d-2020";
  std::string agent;  ///< deprecated name of --body
  bool body_given = false, agent_given = false;
  std::string cache = ".cache/navmesh";
  bool no_nav = false;
  bool explain = false;
  beyond::cli::SceneLoadArgs load;
};

/// scene-stats --explain: what each named element of each scene was taken for, and why.
std::string explain_text(
    const std::vector<std::pair<std::string, std::vector<beyond::NamedElement>>>& scenes,
    const beyond::CategoryTable& cats, bool as_json) {
  using namespace beyond;
  auto goal_of = [&](const NamedElement& e) -> std::string {
    if (e.match.kind != NameKind::Object) return "";
    const GoalCategory* g = cats.goal_of_scene_category(e.match.category);
    return g ? g->name : "";
  };
  if (as_json) {
    json arr = json::array();
    for (const auto& [id, elements] : scenes) {
      json els = json::array();
      for (const NamedElement& e : elements)
        els.push_back({{"node", e.node},
                       {"kind", to_string(e.match.kind)},
                       {"category", e.match.category},
                       {"goal", goal_of(e)},
                       {"from_ancestor", e.from_ancestor},
                       {"object_id", e.object_id},
                       {"triangles", e.triangles},
                       {"rule", e.match.rule}});
      arr.push_back({{"scene", id}, {"elements", els}});
    }
    return json({{"scenes", arr}}).dump(2) + "\n";
  }
  std::string text;
  for (const auto& [id, elements] : scenes) {
    text += "## " + id + "\n\n";
    if (elements.empty()) {
      text +=
          "Objects from its semantic annotation (sidecar or Replica folder), not from names.\n\n";
      continue;
    }
    TextTable t;
    t.header = {"node", "kind", "category", "goal class", "object id", "triangles", "rule"};
    for (const NamedElement& e : elements)
      t.add_row({e.node, to_string(e.match.kind), e.match.category, goal_of(e),
                 e.object_id ? std::to_string(e.object_id) : "-", std::to_string(e.triangles),
                 e.match.rule.empty()      ? "no rule matched: structure"
                 : e.from_ancestor.empty() ? e.match.rule
                                           : e.match.rule + ", from " + e.from_ancestor});
    text += t.markdown() + "\n";
  }
  return text;
}

/// The body preset: --body, or the deprecated --agent (with a warning).
std::string body_preset(const Options& o) {
  if (!o.agent_given) return o.body;
  if (o.body_given) throw beyond::UsageError("--agent is the old name of --body: give only --body");
  beyond::log_warn("--agent is deprecated; use --body");
  return o.agent;
}

int run(const Options& o) {
  using namespace beyond;
  const CategoryTable cats = o.categories.empty() ? CategoryTable::thesis_default()
                                                  : CategoryTable::from_json_file(o.categories);
  std::vector<SceneStats> all;
  std::vector<ComplexityResult> nav;
  std::vector<std::vector<double>> island_areas;  // per scene, largest first
  const std::string body = body_preset(o);
  const AgentSpec agent = agent_preset(body);
  const SceneLoadChoice choice = o.load.choice_for(o.scenes);
  const NamePatternTable patterns = NamePatternTable::user_then_builtin(choice.name_patterns);
  std::vector<std::pair<std::string, std::vector<NamedElement>>> explained;
  for (const auto& path : list_scenes(o.scenes)) {
    std::vector<NamedElement> elements;
    const Scene scene = load_scene(path, choice, patterns, &elements);
    if (o.explain) {
      explained.emplace_back(scene.id, std::move(elements));
      continue;
    }
    all.push_back(compute_stats(scene, cats));
    if (!o.no_nav) {
      const NavMesh mesh = NavMesh::build_cached(scene, agent.navmesh_settings(), o.cache);
      nav.push_back(navigation_complexity(mesh));
      std::vector<double> areas;
      for (const NavIsland& island : mesh.islands()) areas.push_back(island.area);
      std::sort(areas.begin(), areas.end(), std::greater<>());
      island_areas.push_back(std::move(areas));
    }
  }

  std::string text;
  if (o.explain) {
    text = explain_text(explained, cats, o.json_out);
  } else if (o.json_out) {
    json arr = json::array();
    for (size_t i = 0; i < all.size(); ++i) {
      json j = to_json(all[i]);
      if (!nav.empty())
        j["navigation_complexity"] = {{"max_ratio", nav[i].max_ratio},
                                      {"mean_ratio", nav[i].mean_ratio},
                                      {"pairs", nav[i].pairs},
                                      {"worst_pair", worst_pair_json(nav[i])},
                                      {"agent", body}};
      if (!nav.empty()) j["navmesh_island_areas_m2"] = island_areas[i];
      arr.push_back(j);
    }
    text = json({{"scenes", arr}}).dump(2) + "\n";
  } else {
    TextTable t;
    t.header = {"scene", "rooms",           "floors",  "area m²",
                "SSA",   "nav. complexity", "objects", "goal objects"};
    for (const auto& g : cats.goals()) t.header.push_back(g.name);
    for (size_t i = 0; i < all.size(); ++i) {
      const SceneStats& s = all[i];
      std::vector<std::string> row = {s.id,
                                      std::to_string(s.rooms),
                                      std::to_string(s.floors),
                                      fmt(s.floor_area_m2, 1),
                                      fmt(s.ssa, 3),
                                      nav.empty() ? "-" : fmt(nav[i].max_ratio, 2),
                                      std::to_string(s.objects),
                                      std::to_string(s.goal_objects)};
      for (const auto& g : cats.goals()) row.push_back(std::to_string(s.goal_counts.at(g.name)));
      t.add_row(row);
    }
    text = t.markdown();
    // Scenes without room outlines (real buildings, scans): the storeys found in the geometry.
    for (const SceneStats& s : all)
      for (size_t k = 0; k < s.storeys.size(); ++k) {
        const SceneStats::Storey& st = s.storeys[k];
        text += s.id + " storey " + std::to_string(k) +
                (st.name.empty() ? "" : " (" + st.name + ")") + ": floor at " + fmt(st.y, 2) +
                " m, indoor floor " + fmt(st.indoor_floor_area_m2, 1) + " m²\n";
      }
    // Islands: a storey a stair does not join, or a room behind a closed door, is one of its own.
    for (size_t i = 0; i < island_areas.size(); ++i) {
      const std::vector<double>& a = island_areas[i];
      std::string largest;
      for (size_t k = 0; k < a.size() && k < 3; ++k) largest += (k ? ", " : "") + fmt(a[k], 1);
      text += all[i].id + " navmesh (" + body + "): " + std::to_string(a.size()) +
              " island(s), the largest " + largest + " m²\n";
    }
  }
  if (o.out.empty())
    std::cout << text;
  else
    write_file_atomic(o.out, text);
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(
    scene_stats, "scene-stats",
    "Per-scene statistics (rooms, floors, area, SSA, goal objects; thesis Table 6.5)",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--scenes,scenes", o->scenes, "A scene file or a dataset folder")->required();
      sub.add_option("--categories", o->categories,
                     "Category table JSON (default: the thesis' 8 goal classes)");
      sub.add_flag("--json", o->json_out, "Print JSON instead of Markdown");
      CLI::Option* body = sub.add_option("--body", o->body,
                                         "Body preset for the navmesh behind navigation complexity")
                              ->capture_default_str();
      CLI::Option* agent = sub.add_option("--agent", o->agent, "Deprecated: use --body");
      sub.add_option("--cache", o->cache, "Navmesh cache folder")->capture_default_str();
      sub.add_flag("--no-nav", o->no_nav, "Skip the navmesh and the navigation complexity");
      sub.add_option("--out", o->out, "Write to this file instead of stdout");
      sub.add_flag("--explain", o->explain,
                   "List each named element of each scene: the object, category and goal class "
                   "it was taken for, and the rule that decided (instead of the statistics)");
      beyond::cli::add_scene_load_options(sub, o->load);
      return [=] {
        o->body_given = body->count() > 0;
        o->agent_given = agent->count() > 0;
        return run(*o);
      };
    });
