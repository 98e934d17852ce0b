/// Fuzz target: the MP3D <scan>.house reader, through load_scene's MP3D path: the input is the
/// house file beside a fixed <scan>_semantic.ply whose faces name objects -1 (none), 0, 1 and 2.
/// A house that is accepted gives a scene that validates, with rooms numbered from 1, every
/// object's room one of them (or -1) and a category that is not empty.
#include "fuzz_common.hpp"
#include "io_internal.hpp"  // lib/scene/src: io_detail::encode_zup_ply

#include <beyond/scene/mp3d.hpp>

using namespace beyond;

namespace {

/// Writes scan_semantic.ply once: four triangles of a 2 m x 2 m floor, objects -1, 0, 1, 2.
fs::path semantic_ply() {
  static const fs::path glb = [] {
    Scene s;
    s.id = "scan";
    s.positions = {{0, 0, 0}, {2, 0, 0}, {2, 0, 2}, {0, 0, 2}, {1, 0, 1}};
    s.triangles = {{0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}};
    fuzz::write_input("scan_semantic.ply", io_detail::encode_zup_ply(s, {-1, 0, 1, 2}));
    return fuzz::work_dir() / "scan.glb";  // never read: the render mesh
  }();
  return glb;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path glb = semantic_ply();
  const fs::path file = fuzz::write_input("scan.house", fuzz::as_text(data, size));
  fuzz::accepts([&] {
    const Scene scene = load_mp3d(glb);
    scene.validate(file.string());
    for (size_t i = 0; i < scene.rooms.size(); ++i)
      fuzz::require(scene.rooms[i].id == static_cast<int>(i) + 1, "rooms numbered from 1");
    for (const SceneObject& o : scene.objects) {
      fuzz::require(o.room_id >= -1 && o.room_id <= static_cast<int>(scene.rooms.size()),
                    "an object's room is -1 or one of the rooms");
      fuzz::require(!o.category.empty(), "an object's category is not empty");
    }
    fuzz::require(!scene.floors.empty(), "at least one floor");
  });
  return 0;
}
