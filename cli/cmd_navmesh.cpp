// beyond navmesh: builds (or loads from the cache) a scene's navmesh for a body and prints its
// area, polygon count, islands and build time; optionally exports the walkable surface as OBJ.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/table.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>

namespace {

struct Options {
  std::string scene;
  std::string body = "habitat-mp3d-2020";
  std::string agent;  ///< deprecated name of --body
  bool body_given = false, agent_given = false;
  std::string export_obj;
  std::string cache;
  bool json_out = false;
  int top = 5;
  beyond::cli::SceneLoadArgs load;
};

/// The body preset: --body, or the deprecated --agent (with a warning).
std::string body_preset(const Options& o) {
  if (!o.agent_given) return o.body;
  if (o.body_given) throw beyond::UsageError("--agent is the old name of --body: give only --body");
  beyond::log_warn("--agent is deprecated; use --body");
  return o.agent;
}

int run(const Options& o) {
  using namespace beyond;
  const AgentSpec agent = agent_preset(body_preset(o));
  if (o.top < 0) throw UsageError("--top must be >= 0");
  const SceneLoadChoice choice = o.load.choice();
  const Scene scene = load_scene(o.scene, choice);
  const NavMeshSettings settings = agent.navmesh_settings();
  const auto t0 = std::chrono::steady_clock::now();
  const NavMesh nav = o.cache.empty() ? NavMesh::build(scene, settings)
                                      : NavMesh::build_cached(scene, settings, o.cache);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.export_obj.empty()) nav.export_obj(o.export_obj);

  std::vector<NavIsland> islands = nav.islands();
  std::stable_sort(islands.begin(), islands.end(),
                   [](const NavIsland& a, const NavIsland& b) { return a.area > b.area; });
  const NavMeshBuildInfo& info = nav.build_info();

  if (o.json_out) {
    json isl = json::array();
    for (const auto& i : islands)
      isl.push_back({{"index", i.index},
                     {"area_m2", i.area},
                     {"radius_m", i.radius},
                     {"centroid", {i.centroid.x(), i.centroid.y(), i.centroid.z()}},
                     {"polygons", i.polygons}});
    json j = {{"scene", scene.id},
              {"agent", to_json(agent)},
              {"settings", to_json(settings)},
              {"from_cache", info.from_cache},
              {"seconds", seconds},
              {"build_seconds", info.build_seconds},
              {"grid", {info.grid_width, info.grid_height}},
              {"polygons", nav.num_polygons()},
              {"vertices", info.vertices},
              {"detail_triangles", info.detail_triangles},
              {"area_m2", nav.area()},
              {"islands", isl}};
    if (!o.export_obj.empty()) j["export"] = o.export_obj;
    j["doors"] = o.load.doors;
    j["open_sky_walkable"] = scene.open_sky_walkable;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }

  std::cout << "scene     " << scene.id << "\n"
            << "agent     " << agent.name << " (radius " << fmt(agent.radius, 2) << " m, height "
            << fmt(agent.height, 2) << " m)\n"
            << "navmesh   "
            << (info.from_cache ? "loaded from cache in " + fmt(seconds, 3) + " s"
                                : "built in " + fmt(info.build_seconds, 3) + " s")
            << " (grid " << info.grid_width << "x" << info.grid_height << " cells)\n"
            << "polygons  " << nav.num_polygons() << "\n"
            << "area      " << fmt(nav.area(), 2) << " m²\n"
            << "islands   " << islands.size() << "\n";
  if (!islands.empty() && o.top > 0) {
    TextTable t;
    t.header = {"island", "area m²", "radius m", "polygons"};
    for (size_t k = 0; k < islands.size() && k < static_cast<size_t>(o.top); ++k)
      t.add_row({std::to_string(islands[k].index), fmt(islands[k].area, 2),
                 fmt(islands[k].radius, 2), std::to_string(islands[k].polygons)});
    std::cout << "\n" << t.markdown();
  }
  if (!o.export_obj.empty()) std::cout << "\nexported  " << o.export_obj << "\n";
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(
    navmesh, "navmesh", "Build a scene's navmesh for a body; print area, polygons, islands",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--scene,scene", o->scene, "Scene file or Replica-layout folder")->required();
      CLI::Option* body = sub.add_option("--body", o->body,
                                         "Body preset: default, habitat-mp3d-2020, locobot, vribot")
                              ->capture_default_str();
      CLI::Option* agent = sub.add_option("--agent", o->agent, "Deprecated: use --body");
      sub.add_option("--export", o->export_obj, "Write the walkable surface as OBJ to this path");
      sub.add_option("--cache", o->cache,
                     "Cache folder: load the navmesh from it, or build and store it");
      sub.add_option("--top", o->top, "Islands to list, largest first")->capture_default_str();
      sub.add_flag("--json", o->json_out, "Print JSON instead of text");
      beyond::cli::add_scene_load_options(sub, o->load);
      return [=] {
        o->body_given = body->count() > 0;
        o->agent_given = agent->count() > 0;
        return run(*o);
      };
    });
