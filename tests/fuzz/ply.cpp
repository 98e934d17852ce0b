/// Fuzz target: our own PLY reader (Replica's mesh_semantic.ply: ascii and binary, per-face
/// object_id), then the scene validation load_scene runs on what it read.
#include "fuzz_common.hpp"
#include "io_internal.hpp"  // lib/scene/src: io_detail::read_ply

using namespace beyond;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path file = fuzz::write_input("mesh_semantic.ply", fuzz::as_text(data, size));
  fuzz::accepts([&] {
    io_detail::PlyMesh ply = io_detail::read_ply(file);
    fuzz::require(!ply.has_object_id || ply.face_object.size() == ply.scene.num_triangles(),
                  "one object id per triangle");
    ply.scene.validate(file.string());
  });
  return 0;
}
