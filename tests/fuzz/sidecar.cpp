/// Fuzz target: the scene sidecar (<stem>.semantic.json, beyond-semantic/1) applied to the
/// geometry of tests/fixtures/scenes/two_boxes.obj, as load_scene applies it; a sidecar that is
/// accepted gives a scene that validates or is refused as bad input.
#include "fuzz_common.hpp"

#include <beyond/scene/io.hpp>

using namespace beyond;

namespace {

struct Mesh {
  Scene scene;
  std::vector<std::string> names;
  std::vector<int32_t> triangle_name;
};

const Mesh& mesh() {
  static const Mesh m = [] {
    Mesh r;
    r.scene = load_mesh_assimp(fs::path(BEYOND_FIXTURES) / "scenes" / "two_boxes.obj", &r.names,
                               &r.triangle_name);
    return r;
  }();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const Mesh& m = mesh();
  const fs::path file = fuzz::write_input("two_boxes.semantic.json", fuzz::as_text(data, size));
  Scene scene = m.scene;
  fuzz::accepts([&] {
    apply_sidecar(scene, file, m.names, m.triangle_name);
    scene.validate(file.string());
  });
  return 0;
}
