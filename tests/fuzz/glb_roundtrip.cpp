/// Fuzz target: the glb writer→reader round trip. The input drives a scene (vertices, optional
/// normals/colours/uvs, triangles, objects with arbitrary names and categories, per-triangle
/// object ids); one that validates is saved (glb + sidecar) and must load back through assimp
/// with as many triangles, each of the same object, and the same object table, and so again after
/// a second save. Corner positions are not compared: assimp's JoinIdenticalVertices merges
/// vertices closer than its epsilon (each reload can merge more), so a scene with near-duplicate
/// vertices comes back slightly moved, and so do its objects' boxes. For real scenes the exact
/// bytes are checked in tests/scene.
#include "fuzz_common.hpp"

#include <beyond/scene/io.hpp>

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <tuple>

using namespace beyond;

namespace {

Vec3f consume_vec3(FuzzedDataProvider& in, float lo, float hi) {
  const float x = in.ConsumeFloatingPointInRange(lo, hi);
  const float y = in.ConsumeFloatingPointInRange(lo, hi);
  const float z = in.ConsumeFloatingPointInRange(lo, hi);
  return {x, y, z};
}

Scene consume_scene(FuzzedDataProvider& in) {
  Scene s;
  s.id = "fz";
  const int vertices = in.ConsumeIntegralInRange(3, 48);
  const bool normals = in.ConsumeBool(), colors = in.ConsumeBool(), uvs = in.ConsumeBool();
  for (int v = 0; v < vertices; ++v) {
    s.positions.push_back(consume_vec3(in, -100.f, 100.f));
    if (normals) s.normals.push_back(consume_vec3(in, -1.f, 1.f).normalized());
    if (colors) s.colors.push_back(consume_vec3(in, 0.f, 1.f));
    if (uvs)
      s.uvs.emplace_back(in.ConsumeFloatingPointInRange(0.f, 1.f),
                         in.ConsumeFloatingPointInRange(0.f, 1.f));
  }
  const int objects = in.ConsumeIntegralInRange(0, 5);
  int id = 0;
  for (int o = 0; o < objects; ++o) {
    SceneObject obj;
    id += in.ConsumeIntegralInRange(1, 9);
    obj.id = id;
    obj.category = in.ConsumeRandomLengthString(12);
    obj.name = in.ConsumeRandomLengthString(12);
    s.objects.push_back(obj);
  }
  const int triangles = in.ConsumeIntegralInRange(1, 64);
  for (int t = 0; t < triangles && in.remaining_bytes() > 0; ++t) {
    Vec3i tri;
    for (int k = 0; k < 3; ++k) tri[k] = in.ConsumeIntegralInRange(0, vertices - 1);
    s.triangles.push_back(tri);
    const int pick = in.ConsumeIntegralInRange(0, objects);
    s.triangle_object.push_back(pick == 0 ? 0 : s.objects[static_cast<size_t>(pick - 1)].id);
  }
  s.floors.push_back(Floor{0, 0.f});
  s.recompute_object_boxes();
  return s;
}

/// The object id of every triangle, sorted: which object each triangle belongs to, in any order.
std::vector<int32_t> triangle_objects(const Scene& s) {
  std::vector<int32_t> out = s.triangle_object;
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const Scene scene = consume_scene(in);
  if (!fuzz::accepts([&] { scene.validate("fuzz"); })) return 0;
  const fs::path a = fuzz::work_dir() / "a", b = fuzz::work_dir() / "b";
  fs::remove_all(a);
  fs::remove_all(b);
  try {
    save_scene(scene, a);
  } catch (const Error&) {
    return 0;  // refused on purpose (one line, nothing written: tests/scene)
  }
  Scene loaded;
  fuzz::require(fuzz::accepts([&] { loaded = load_scene(a / "fz.glb"); }),
                "a saved scene loads back");
  fuzz::require(loaded.num_triangles() == scene.num_triangles(), "same triangle count");
  fuzz::require(triangle_objects(loaded) == triangle_objects(scene), "same objects per triangle");
  fuzz::require(loaded.objects.size() == scene.objects.size(), "same object count");
  for (size_t i = 0; i < scene.objects.size(); ++i)
    fuzz::require(loaded.objects[i].id == scene.objects[i].id &&
                      loaded.objects[i].category == scene.objects[i].category &&
                      loaded.objects[i].name == scene.objects[i].name,
                  "same object table");
  save_scene(loaded, b);
  const Scene again = load_scene(b / "fz.glb");
  fuzz::require(again.num_triangles() == loaded.num_triangles() &&
                    again.triangle_object == loaded.triangle_object,
                "a reloaded scene saves and loads back with the same triangles and objects");
  return 0;
}
