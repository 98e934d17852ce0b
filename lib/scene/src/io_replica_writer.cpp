// Writes a scene in the Replica layout that load_scene reads (datasets/README.md, Layout B):
// <dir>/<id>/habitat/mesh_semantic.ply (binary little-endian, Z-up, a per-face object_id) and
// <dir>/<id>/habitat/info_semantic.json (classes and objects with Replica's oriented boxes).
#include "io_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/scene/replica.hpp>

#include <map>

namespace beyond {

void save_replica(const Scene& scene, const fs::path& dir) {
  io_detail::check_scene_id(scene);
  const fs::path folder = dir / scene.id / "habitat";
  scene.validate((folder / "mesh_semantic.ply").string());
  for (const SceneObject& o : scene.objects)
    if (o.id > 10000)  // habitat-sim refuses Replica ids above 10,000
      throw Error("cannot save scene '" + scene.id + "' as Replica: object id " +
                  std::to_string(o.id) + " is above 10000");

  const std::string ply = io_detail::encode_zup_ply(scene, scene.triangle_object);

  // Classes: one per category, numbered from 1 in order of first appearance by object id.
  std::map<std::string, int> class_id;
  ordered_json classes = ordered_json::array(), objects = ordered_json::array();
  for (const SceneObject& o : scene.objects) {
    const auto [it, added] = class_id.emplace(o.category, static_cast<int>(class_id.size()) + 1);
    if (added) classes.push_back({{"id", it->second}, {"name", o.category}});
    const Vec3f lo = o.box.empty() ? Vec3f::Zero() : o.box.lo, hi = o.box.empty() ? lo : o.box.hi;
    const Vec3f centre = io_detail::to_zup(0.5f * (lo + hi));
    const Vec3f size = (hi - lo).cwiseAbs();
    const Vec3f sizes(size.x(), size.z(), size.y());  // the same box, axes in Replica's order
    objects.push_back(
        {{"id", o.id},
         {"class_id", it->second},
         {"class_name", o.category},
         {"oriented_bbox",
          {{"abb",
            {{"center", {centre.x(), centre.y(), centre.z()}},
             {"sizes", {sizes.x(), sizes.y(), sizes.z()}}}},
           {"orientation", {{"rotation", {0, 0, 0, 1}}, {"translation", {0, 0, 0}}}}}}});
  }
  const ordered_json info = {{"classes", classes}, {"objects", objects}};
  const std::string info_text = info.dump(2) + "\n";
  write_file_atomic(folder / "mesh_semantic.ply", ply);
  write_file_atomic(folder / "info_semantic.json", info_text);
}

}  // namespace beyond
