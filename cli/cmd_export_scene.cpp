// beyond export-scene --scene FILE --layout beyond|hm3d|mp3d|replica --out DIR: writes a scene (any
// that load_scene reads) in another layout, for Habitat users and for round-trip checks.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/scene/hm3d.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/mp3d.hpp>
#include <beyond/scene/name_patterns.hpp>
#include <beyond/scene/replica.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace beyond::cli {
namespace {

struct Options {
  std::string scene;
  std::string layout;
  std::string out;
  SceneLoadArgs load;
};

int run(const Options& o) {
  const SceneLoadChoice choice = o.load.choice();
  const Scene scene = load_scene(o.scene, choice);
  fs::path written;
  if (o.layout == "hm3d") {
    save_hm3d(scene, o.out);
    written = fs::path(o.out) / (scene.id + ".semantic.txt");
  } else if (o.layout == "mp3d") {
    save_mp3d(scene, o.out);
    written = fs::path(o.out) / (scene.id + ".house");
  } else if (o.layout == "replica") {
    save_replica(scene, o.out);
    written = fs::path(o.out) / scene.id / "habitat/info_semantic.json";
  } else {
    save_scene(scene, o.out);
    written = sidecar_path_for(fs::path(o.out) / (scene.id + ".glb"));
  }
  std::cout << "exported " << scene.id << " (" << scene.objects.size() << " objects, "
            << scene.num_triangles() << " triangles) as " << o.layout << " -> " << written.string()
            << "\n";
  return kExitOk;
}

}  // namespace
}  // namespace beyond::cli

BEYOND_COMMAND(
    export_scene, "export-scene",
    "Write a scene in another layout: beyond (glb + semantic sidecar), hm3d, mp3d or replica",
    [](CLI::App& sub) {
      auto o = std::make_shared<beyond::cli::Options>();
      sub.add_option("--scene,scene", o->scene, "Scene file or Replica-layout folder")->required();
      sub.add_option("--layout", o->layout,
                     "beyond: <id>.glb + <id>.semantic.json; hm3d: <id>.glb + "
                     "<id>.semantic.glb + <id>.semantic.txt; mp3d: <id>.glb + "
                     "<id>_semantic.ply + <id>.house; replica: <id>/habitat/mesh_semantic.ply + "
                     "info_semantic.json")
          ->required()
          ->check(CLI::IsMember({"beyond", "hm3d", "mp3d", "replica"}));
      sub.add_option("--out", o->out, "Output folder")->required();
      add_scene_load_options(sub, o->load);
      return [=] { return beyond::cli::run(*o); };
    });
