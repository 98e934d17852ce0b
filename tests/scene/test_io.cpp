#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/scene/dataset.hpp>
#include <beyond/scene/dataset_config.hpp>
#include <beyond/scene/hm3d.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/mp3d.hpp>
#include <beyond/scene/procgen.hpp>
#include <beyond/scene/replica.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <tuple>

#include <unistd.h>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>

using namespace beyond;

namespace {

const fs::path kScenes = fs::path(BEYOND_FIXTURES) / "scenes";

fs::path temp_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("beyond_test_io_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  write_file_atomic(p, text);
}

/// Expects `fn` to throw InputError whose message names `file` (and `needle`, if given).
void expect_input_error(const std::function<void()>& fn, const fs::path& file,
                        const std::string& needle = "") {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown for " << file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    if (!needle.empty()) {
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }
}

void expect_box(const Aabb& b, const Vec3f& lo, const Vec3f& hi, float tol = 1e-5f) {
  EXPECT_TRUE(b.lo.isApprox(lo, tol) || (b.lo - lo).norm() < tol) << b.lo.transpose();
  EXPECT_TRUE((b.hi - hi).norm() < tol) << b.hi.transpose();
}

/// Appends an axis-aligned box (12 triangles, 8 vertices) owned by `oid`.
void add_box(Scene& s, const Vec3f& lo, const Vec3f& hi, int oid, const Vec3f& colour) {
  const int base = static_cast<int>(s.positions.size());
  for (int i = 0; i < 8; ++i) {
    const Vec3f p((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    s.positions.push_back(p);
    s.normals.push_back((p - 0.5f * (lo + hi)).normalized());
    s.colors.push_back(colour);
    s.uvs.emplace_back(static_cast<float>(i & 1), static_cast<float>((i >> 1) & 1));
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    s.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
    s.triangle_object.push_back(oid);
    s.triangle_object.push_back(oid);
  }
}

/// A small generated-house-like scene: a floor slab (structure), a bed and a chair, two rooms,
/// a door, one floor.
Scene sample_scene() {
  Scene s;
  s.id = "house_t";
  add_box(s, Vec3f(0, -0.1f, -4), Vec3f(5, 0, 0), 0, Vec3f(0.5f, 0.5f, 0.5f));
  add_box(s, Vec3f(0.3f, 0, -2.1f), Vec3f(1.7f, 0.55f, -0.1f), 7, Vec3f(0.8f, 0.1f, 0.1f));
  add_box(s, Vec3f(3.1f, 0, -3.3f), Vec3f(3.6f, 0.9f, -2.8f), 3, Vec3f(0.1f, 0.7f, 0.2f));
  s.objects.push_back({3, "chair", "chair_0", Aabb(), 2});
  s.objects.push_back({7, "bed", "bed_0", Aabb(), 1});
  s.objects.push_back({11, "plant", "plant_0", Aabb(Vec3f(1, 0, -1), Vec3f(1.2f, 0.5f, -0.8f)), 1});
  s.recompute_object_boxes();
  s.rooms.push_back({1, "bedroom", {{0, 0}, {2.5f, 0}, {2.5f, -4}, {0, -4}}, 0});
  s.rooms.push_back({2, "living room", {{2.5f, 0}, {5, 0}, {5, -4}, {2.5f, -4}}, 0});
  s.floors.push_back({0, 0.f});
  s.doors.push_back({1, 2, Vec3f(2.5f, 0, -2.f), 0.95f, false});
  return s;
}

// ---- Replica fixture, written by the test ----

void put_f32(std::string& out, float f) {
  char b[4];
  std::memcpy(b, &f, 4);  // the test host is little-endian (x86-64 / arm64)
  out.append(b, 4);
}
template <class T>
void put_int(std::string& out, T v) {
  for (size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}

/// A Replica-layout folder: Z-up binary little-endian PLY with two quads (object 4 and
/// structure) and one triangle (object 6), colours as uchar, object_id as ushort.
fs::path write_replica(const fs::path& root, const std::string& name, int bad_index = -1,
                       size_t truncate_by = 0, int extra_object = -1) {
  const fs::path dir = root / name;
  fs::create_directories(dir);
  std::string body;
  // 11 vertices, Z-up: quad A (z = 0 floor), quad B (vertical, object 4), triangle (object 6).
  const float v[11][3] = {{0, 0, 0},    {2, 0, 0},       {2, 2, 0},    {0, 2, 0},
                          {0, 1, 0},    {1, 1, 0},       {1, 1, 1.5f}, {0, 1, 1.5f},
                          {1, 0, 0.5f}, {1.5f, 0, 0.5f}, {1, 0.5f, 2}};
  for (int i = 0; i < 11; ++i) {
    for (int k = 0; k < 3; ++k) put_f32(body, v[i][k]);
    put_f32(body, 0.f);
    put_f32(body, 0.f);
    put_f32(body, 1.f);  // normal +Z
    body.push_back(static_cast<char>(255));
    body.push_back(static_cast<char>(i * 10));
    body.push_back(0);
  }
  auto face = [&](std::vector<int> idx, uint16_t oid) {
    body.push_back(static_cast<char>(idx.size()));
    for (int i : idx) put_int<int32_t>(body, i);
    put_int<uint16_t>(body, oid);
  };
  face({0, 1, 2, 3}, 0);
  face({4, 5, 6, bad_index >= 0 ? bad_index : 7}, 4);
  face({8, 9, 10}, static_cast<uint16_t>(extra_object >= 0 ? extra_object : 6));
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by test_io\n"
      "element vertex 11\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 3\nproperty list uchar int vertex_indices\nproperty ushort object_id\n"
      "end_header\n";
  std::string bytes = header + body;
  bytes.resize(bytes.size() - truncate_by);
  write_file_atomic(dir / "mesh_semantic.ply", bytes);
  write_text(dir / "info_semantic.json", R"({
    "classes": [{"id": 1, "name": "wall"}, {"id": 2, "name": "chair"}],
    "objects": [{"id": 4, "class_id": 1, "class_name": "wall"},
                {"id": 6, "class_id": 2},
                {"id": 8, "class_id": 2, "class_name": "chair"}]
  })");
  return dir;
}

}  // namespace

// ---------------------------------------------------------------- save_scene

TEST(SaveScene, WritesGlbAndSidecarThatLoadBackEqual) {
  const fs::path dir = temp_dir("roundtrip");
  const Scene s = sample_scene();
  save_scene(s, dir);
  ASSERT_TRUE(fs::exists(dir / "house_t.glb"));
  ASSERT_TRUE(fs::exists(dir / "house_t.semantic.json"));

  const Scene r = load_scene(dir / "house_t.glb");
  EXPECT_EQ(r.id, "house_t");
  ASSERT_EQ(r.num_triangles(), s.num_triangles());
  ASSERT_EQ(r.colors.size(), r.positions.size());
  ASSERT_EQ(r.normals.size(), r.positions.size());
  ASSERT_EQ(r.uvs.size(), r.positions.size());
  // Meshes are written structure first, then by object id; within a mesh, triangle order is
  // kept. Compare triangle by triangle in that order.
  std::vector<size_t> order;
  for (int oid : {0, 3, 7})
    for (size_t t = 0; t < s.num_triangles(); ++t)
      if (s.triangle_object[t] == oid) order.push_back(t);
  for (size_t i = 0; i < order.size(); ++i) {
    const size_t t = order[i];
    EXPECT_EQ(r.triangle_object[i], s.triangle_object[t]) << i;
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<size_t>(s.triangles[t][k]);
      const auto b = static_cast<size_t>(r.triangles[i][k]);
      EXPECT_EQ(r.positions[b], s.positions[a]) << i;  // float32 bytes survive exactly
      EXPECT_TRUE(r.colors[b].isApprox(s.colors[a], 1e-6f));
      EXPECT_TRUE(r.normals[b].isApprox(s.normals[a], 1e-5f));
      EXPECT_LT((r.uvs[b] - s.uvs[a]).norm(), 1e-6f);
    }
  }
  ASSERT_EQ(r.objects.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r.objects[i].id, s.objects[i].id);
    EXPECT_EQ(r.objects[i].category, s.objects[i].category);
    EXPECT_EQ(r.objects[i].name, s.objects[i].name);
    EXPECT_EQ(r.objects[i].room_id, s.objects[i].room_id);
    EXPECT_TRUE((r.objects[i].box.lo - s.objects[i].box.lo).norm() < 1e-6f);
    EXPECT_TRUE((r.objects[i].box.hi - s.objects[i].box.hi).norm() < 1e-6f);
  }
  ASSERT_EQ(r.rooms.size(), 2u);
  EXPECT_EQ(r.rooms[1].id, 2);
  EXPECT_EQ(r.rooms[1].type, "living room");
  ASSERT_EQ(r.rooms[1].footprint.size(), 4u);
  EXPECT_EQ(r.rooms[1].footprint[2], s.rooms[1].footprint[2]);
  ASSERT_EQ(r.floors.size(), 1u);
  ASSERT_EQ(r.doors.size(), 1u);
  EXPECT_EQ(r.doors[0].room_a, 1);
  EXPECT_EQ(r.doors[0].room_b, 2);
  EXPECT_EQ(r.doors[0].center, s.doors[0].center);
  EXPECT_EQ(r.doors[0].width, 0.95f);
  EXPECT_FALSE(r.doors[0].along_x);
}

TEST(SaveScene, GlbIsWellFormedAndSidecarUsesMeshObjects) {
  const fs::path dir = temp_dir("layout");
  save_scene(sample_scene(), dir);
  const std::string glb = read_file(dir / "house_t.glb");
  ASSERT_GE(glb.size(), 20u);
  auto u32 = [&](size_t at) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(glb[at + static_cast<size_t>(i)]);
    return v;
  };
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), glb.size());
  const uint32_t json_len = u32(12);
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_EQ(glb.substr(16, 4), "JSON");
  const size_t bin_at = 20 + json_len;
  EXPECT_EQ(u32(bin_at) % 4, 0u);
  EXPECT_EQ(glb.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin_at + 8 + u32(bin_at), glb.size());
  const json doc = json::parse(glb.substr(20, json_len));
  ASSERT_EQ(doc["meshes"].size(), 3u);
  EXPECT_EQ(doc["meshes"][0]["name"], "structure");
  EXPECT_EQ(doc["meshes"][1]["name"], "object_3");
  EXPECT_EQ(doc["nodes"][2]["name"], "object_7");
  const json& prim = doc["meshes"][1]["primitives"][0];
  const json& pos = doc["accessors"][prim["attributes"]["POSITION"].get<size_t>()];
  EXPECT_EQ(pos["count"], 8);
  EXPECT_NEAR(pos["min"][1].get<double>(), 0.0, 1e-7);
  EXPECT_NEAR(pos["max"][1].get<double>(), 0.9, 1e-7);
  EXPECT_TRUE(prim["attributes"].contains("COLOR_0"));
  EXPECT_EQ(doc["accessors"][prim["indices"].get<size_t>()]["componentType"], 5125);

  const json side = read_json(dir / "house_t.semantic.json");
  EXPECT_EQ(side["format"], "beyond-semantic/1");
  EXPECT_EQ(side["mesh_objects"], json({{"object_3", 3}, {"object_7", 7}}));
  EXPECT_FALSE(side.contains("triangle_objects"));
  EXPECT_EQ(side["doors"][0]["width"].dump(), "0.95");  // shortest float text, not 0.9499999...
}

TEST(SaveScene, IsByteDeterministicAndStableThroughAReload) {
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b"), c = temp_dir("det_c");
  save_scene(sample_scene(), a);
  save_scene(sample_scene(), b);
  EXPECT_EQ(read_file(a / "house_t.glb"), read_file(b / "house_t.glb"));
  EXPECT_EQ(read_file(a / "house_t.semantic.json"), read_file(b / "house_t.semantic.json"));
  // Loading and saving again reproduces the same bytes (no drift through assimp).
  save_scene(load_scene(a / "house_t.glb"), c);
  EXPECT_EQ(read_file(a / "house_t.glb"), read_file(c / "house_t.glb"));
  EXPECT_EQ(read_file(a / "house_t.semantic.json"), read_file(c / "house_t.semantic.json"));
}

TEST(SaveScene, TexturesAreEmbeddedAndLoadBackWithTheirTriangles) {
  // The sample house with two textures: one on the floor box (structure), one on object 3's box
  // and on half of object 7's; the rest stays untextured.
  Scene s = sample_scene();
  s.uvs.resize(s.positions.size());
  for (size_t v = 0; v < s.positions.size(); ++v)
    s.uvs[v] = Vec2f(0.25f * s.positions[v].x(), 0.5f * s.positions[v].z() + 0.125f);
  Texture a, b;
  a.name = "floor_check";
  a.width = 3;
  a.height = 2;
  a.rgb = {10, 20, 30, 40, 50, 60, 70, 80, 90, 255, 0, 0, 0, 255, 0, 0, 0, 255};
  b.name = "wood";
  b.width = b.height = 1;
  b.rgb = {200, 120, 40};
  s.textures = {a, b};
  s.triangle_texture.assign(s.triangles.size(), -1);
  int in_seven = 0;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (s.triangle_object[t] == 0) s.triangle_texture[t] = 0;
    if (s.triangle_object[t] == 3) s.triangle_texture[t] = 1;
    if (s.triangle_object[t] == 7 && in_seven++ % 2 == 0) s.triangle_texture[t] = 1;
  }
  const fs::path dir = temp_dir("textured"), again = temp_dir("textured_again");
  save_scene(s, dir);
  const Scene l = load_scene(dir / "house_t.glb");
  ASSERT_EQ(l.textures.size(), 2u);
  EXPECT_EQ(l.textures[0].name, "floor_check");
  EXPECT_EQ(l.textures[0].width, 3);
  EXPECT_EQ(l.textures[0].height, 2);
  EXPECT_EQ(l.textures[0].rgb, a.rgb);  // PNG is lossless
  EXPECT_EQ(l.textures[1].rgb, b.rgb);
  ASSERT_EQ(l.triangles.size(), s.triangles.size());
  ASSERT_EQ(l.triangle_texture.size(), l.triangles.size());
  // Triangles come back grouped by object and texture: compare them as (object, texture, uvs).
  auto keyed = [](const Scene& x) {
    std::multiset<std::tuple<int, int, long, long>> out;
    for (size_t t = 0; t < x.triangles.size(); ++t) {
      Vec2f c = Vec2f::Zero();
      for (int k = 0; k < 3; ++k) c += x.uvs[static_cast<size_t>(x.triangles[t][k])];
      out.emplace(x.triangle_object[t], x.triangle_texture[t], std::lround(c.x() * 1e4),
                  std::lround(c.y() * 1e4));
    }
    return out;
  };
  EXPECT_EQ(keyed(l), keyed(s));
  // The objects' ids survive although object 7 is now two meshes.
  std::set<int> ids(l.triangle_object.begin(), l.triangle_object.end());
  EXPECT_EQ(ids, (std::set<int>{0, 3, 7}));
  // Deterministic, and stable through a reload.
  save_scene(l, again);
  EXPECT_TRUE(read_file(dir / "house_t.glb") == read_file(again / "house_t.glb"));
  // A scene without textures writes no glTF material (the files it had before stay byte-equal).
  save_scene(sample_scene(), again);
  EXPECT_EQ(read_file(again / "house_t.glb").find("\"materials\""), std::string::npos);
  // A texture index past the table is refused before anything is written.
  s.triangle_texture[0] = 2;
  const fs::path bad = temp_dir("textured_bad");
  EXPECT_THROW(save_scene(s, bad), InputError);
  EXPECT_FALSE(fs::exists(bad / "house_t.glb"));
}

TEST(SaveScene, FailedSaveLeavesNoFile) {
  const fs::path dir = temp_dir("failed");
  Scene s = sample_scene();
  s.positions[3].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(save_scene(s, dir), Error);
  Scene s2 = sample_scene();
  s2.colors[5].x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(save_scene(s2, dir), Error);
  Scene s3 = sample_scene();
  s3.doors[0].width = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(save_scene(s3, dir), Error);
  // A name that is not UTF-8 (found by tests/fuzz/glb_roundtrip: the sidecar's JSON writer
  // threw a library error, exit 3 with no file name) is bad input naming the field.
  Scene s4 = sample_scene();
  s4.objects[1].category = "cha\xA8ir";
  try {
    save_scene(s4, dir);
    ADD_FAILURE() << "saved a category that is not UTF-8";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects[1].category");
  }
  EXPECT_TRUE(fs::is_empty(dir));

  // The target folder is a file: nothing is created at the target names.
  write_text(dir / "blocker", "x");
  EXPECT_THROW(save_scene(sample_scene(), dir / "blocker"), Error);
  EXPECT_FALSE(fs::exists(dir / "blocker" / "house_t.glb"));
  EXPECT_FALSE(fs::exists(dir / "house_t.glb"));
}

// ---------------------------------------------------------------- layout A loaders

TEST(LoadScene, ObjWithZUpSidecarAndRle) {
  const Scene s = load_scene(kScenes / "two_boxes.obj");
  EXPECT_EQ(s.id, "two_boxes");
  ASSERT_EQ(s.num_triangles(), 16u);
  std::vector<int32_t> expect(16, 5);
  expect[0] = expect[1] = 0;
  expect[14] = expect[15] = 9;
  EXPECT_EQ(s.triangle_object, expect);  // triangle_objects wins over mesh_objects
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, 5);  // sorted by id
  EXPECT_EQ(s.objects[0].category, "bed");
  EXPECT_EQ(s.objects[0].room_id, 1);
  EXPECT_EQ(s.objects[1].name, "shelf_0");
  // Z-up converted: (x, y, z) -> (x, z, -y); the sidecar's aabb is replaced by the triangles'.
  expect_box(s.objects[0].box, Vec3f(1, 0, -2), Vec3f(2, 1, -1));
  expect_box(s.objects[1].box, Vec3f(3, 1.5f, -1), Vec3f(3.5f, 1.5f, -0.5f));
  expect_box(s.bounds(), Vec3f(0, 0, -3), Vec3f(4, 1.5f, 0));
  ASSERT_EQ(s.rooms.size(), 2u);
  EXPECT_EQ(s.rooms[0].type, "bedroom");
  ASSERT_EQ(s.doors.size(), 1u);
  EXPECT_FLOAT_EQ(s.doors[0].width, 0.9f);
  EXPECT_FALSE(s.doors[0].along_x);
}

TEST(LoadScene, AsciiPlyThroughAssimpKeepsColoursAndTriangulates) {
  const Scene s = load_scene(kScenes / "quads_colored.ply");
  EXPECT_EQ(s.id, "quads_colored");
  ASSERT_EQ(s.num_triangles(), 4u);
  EXPECT_EQ(s.triangle_object, std::vector<int32_t>(4, 0));  // no sidecar: all structure
  EXPECT_TRUE(s.objects.empty());
  ASSERT_EQ(s.colors.size(), s.positions.size());
  for (size_t t = 0; t < 4; ++t) {
    const Vec3f& c = s.colors[static_cast<size_t>(s.triangles[t][0])];
    const Vec3f& p = s.positions[static_cast<size_t>(s.triangles[t][0])];
    EXPECT_TRUE((c - (p.y() < 0.5f ? Vec3f(1, 0, 0) : Vec3f(0, 0, 1))).norm() < 1e-6f);
  }
  EXPECT_THROW(load_scene(kScenes / "quads_colored.ply", LoadOptions{true}), InputError);
}

TEST(LoadMeshAssimp, RecordsMeshNamesPerTriangleAndAppliesNodeTransforms) {
  std::vector<std::string> names;
  std::vector<int32_t> idx;
  const Scene s = load_mesh_assimp(kScenes / "two_boxes.obj", &names, &idx);
  ASSERT_EQ(idx.size(), 16u);
  EXPECT_EQ(names[static_cast<size_t>(idx[0])], "floor");
  EXPECT_EQ(names[static_cast<size_t>(idx[5])], "box");
  EXPECT_EQ(names[static_cast<size_t>(idx[15])], "shelf");

  // A glTF node transform is applied: write a scene, then wrap its node in a translation.
  const fs::path dir = temp_dir("xform");
  save_scene(sample_scene(), dir);
  std::string glb = read_file(dir / "house_t.glb");
  uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  json doc = json::parse(glb.substr(20, json_len));
  for (auto& n : doc["nodes"]) n["translation"] = {10.0, 0.0, 0.0};
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  const std::string bin = glb.substr(20 + json_len);
  std::string out = glb.substr(0, 8);
  auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  put(static_cast<uint32_t>(12 + 8 + text.size() + bin.size()));
  put(static_cast<uint32_t>(text.size()));
  out += "JSON" + text + bin;
  write_file_atomic(dir / "moved.glb", out);
  std::vector<std::string> mnames;
  std::vector<int32_t> midx;
  const Scene moved = load_mesh_assimp(dir / "moved.glb", &mnames, &midx);
  const Scene orig = load_mesh_assimp(dir / "house_t.glb");
  expect_box(moved.bounds(), orig.bounds().lo + Vec3f(10, 0, 0),
             orig.bounds().hi + Vec3f(10, 0, 0));
  EXPECT_EQ(mnames[static_cast<size_t>(midx.back())], "object_7");
}

// ---------------------------------------------------------------- Replica

TEST(LoadScene, ReplicaBinaryPlyTriangulatesQuadsAndConvertsZUp) {
  const fs::path root = temp_dir("replica");
  const fs::path dir = write_replica(root, "room_t");
  const Scene s = load_scene(dir);
  EXPECT_EQ(s.id, "room_t");
  ASSERT_EQ(s.num_triangles(), 5u);  // 2 quads -> 4 triangles, plus 1 triangle
  EXPECT_EQ(s.triangle_object, (std::vector<int32_t>{0, 0, 4, 4, 6}));
  ASSERT_EQ(s.objects.size(), 2u);  // object 8 has no faces and is dropped
  EXPECT_EQ(s.objects[0].category, "wall");
  EXPECT_EQ(s.objects[1].category, "chair");  // class_name looked up through class_id
  // Quad B in Z-up: x 0..1, y = 1, z 0..1.5  ->  Y-up: x 0..1, y 0..1.5, z = -1.
  expect_box(s.objects[0].box, Vec3f(0, 0, -1), Vec3f(1, 1.5f, -1));
  expect_box(s.objects[1].box, Vec3f(1, 0.5f, -0.5f), Vec3f(1.5f, 2, 0));
  ASSERT_EQ(s.normals.size(), 11u);
  EXPECT_TRUE((s.normals[0] - Vec3f(0, 1, 0)).norm() < 1e-6f);  // +Z normal becomes +Y
  ASSERT_EQ(s.colors.size(), 11u);
  EXPECT_TRUE((s.colors[3] - Vec3f(1, 30.f / 255.f, 0)).norm() < 1e-6f);
  // Fan triangulation of quad (4, 5, 6, 7): (4, 5, 6), (4, 6, 7).
  EXPECT_EQ(s.triangles[2], Vec3i(4, 5, 6));
  EXPECT_EQ(s.triangles[3], Vec3i(4, 6, 7));
}

TEST(LoadScene, ReplicaAsciiPlyAndHabitatSubfolder) {
  const fs::path root = temp_dir("replica_ascii");
  const fs::path dir = root / "apt_t" / "habitat";
  fs::create_directories(dir);
  write_text(dir / "mesh_semantic.ply",
             "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty double x\r\n"
             "property double y\r\nproperty double z\r\nelement face 1\r\n"
             "property list uint8 uint32 vertex_indices\r\nproperty int object_id\r\n"
             "end_header\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3 2\r\n");
  write_text(dir / "info_semantic.json",
             R"({"classes": [{"id": 5, "name": "rug"}], "objects": [{"id": 2, "class_id": 5}]})");
  const Scene s = load_scene(root / "apt_t");
  EXPECT_EQ(s.id, "apt_t");
  ASSERT_EQ(s.num_triangles(), 2u);
  EXPECT_EQ(s.triangle_object, (std::vector<int32_t>{2, 2}));
  EXPECT_EQ(s.objects[0].category, "rug");
  EXPECT_EQ(list_scenes(root), std::vector<fs::path>{root / "apt_t"});
}

TEST(LoadScene, ReplicaBadInputsAreInputErrorsNamingTheFile) {
  const fs::path root = temp_dir("replica_bad");
  const fs::path trunc = write_replica(root, "truncated", -1, 7);
  expect_input_error([&] { load_scene(trunc); }, trunc / "mesh_semantic.ply", "truncated");
  const fs::path range = write_replica(root, "range", 11);
  expect_input_error([&] { load_scene(range); }, range / "mesh_semantic.ply", "out of range");
  const fs::path unknown = write_replica(root, "unknown", -1, 0, 77);
  expect_input_error([&] { load_scene(unknown); }, unknown / "mesh_semantic.ply", "77");
  const fs::path noinfo = write_replica(root, "noinfo");
  fs::remove(noinfo / "info_semantic.json");
  expect_input_error([&] { load_scene(noinfo); }, noinfo / "info_semantic.json");

  // Small ascii Replica folders: three vertices, one face, an empty object table.
  auto ascii_replica = [&](const std::string& name, const std::string& face_props,
                           const std::string& body) {
    const fs::path d = root / name;
    write_text(d / "mesh_semantic.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
               "property float z\nelement face 1\nproperty list uchar int vertex_indices\n" +
                   face_props + "end_header\n" + body);
    write_text(d / "info_semantic.json", R"({"objects": []})");
    return d;
  };
  const fs::path nan_dir =
      ascii_replica("nan", "property int object_id\n", "0 0 0\n1 nan 0\n1 1 0\n3 0 1 2 0\n");
  expect_input_error([&] { load_scene(nan_dir); }, nan_dir / "mesh_semantic.ply", "vertex 1");
  const fs::path no_oid = ascii_replica("no_oid", "", "0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n");
  expect_input_error([&] { load_scene(no_oid); }, no_oid / "mesh_semantic.ply", "object_id");
}

// ---------------------------------------------------------------- bad inputs, layout A

TEST(LoadScene, MissingUnreadableAndNanMeshesAreInputErrors) {
  const fs::path dir = temp_dir("bad_mesh");
  expect_input_error([&] { load_scene(dir / "nope.glb"); }, dir / "nope.glb", "not found");
  write_text(dir / "garbage.glb", "glTF this is not a binary gltf file at all");
  expect_input_error([&] { load_scene(dir / "garbage.glb"); }, dir / "garbage.glb", "cannot read");
  // A NaN coordinate inside a glTF buffer: patch the first position float of a saved file.
  save_scene(sample_scene(), dir);
  std::string glb = read_file(dir / "house_t.glb");
  uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&glb[20 + json_len + 8 + 4], &nan, 4);  // vertex 0, y
  fs::remove(dir / "house_t.semantic.json");
  write_file_atomic(dir / "nan.glb", glb);
  expect_input_error([&] { load_scene(dir / "nan.glb"); }, dir / "nan.glb", "vertex 0");
  expect_input_error([&] { load_scene(dir); }, dir, "mesh_semantic.ply");
}

TEST(ApplySidecar, BadSidecarsAreInputErrorsNamingTheFile) {
  const fs::path dir = temp_dir("bad_sidecar");
  fs::copy_file(kScenes / "two_boxes.obj", dir / "s.obj");
  const fs::path side = dir / "s.semantic.json";
  const std::string objs = R"("objects": [{"id": 5, "category": "bed", "room_id": 1}], )"
                           R"("rooms": [{"id": 1, "type": "bedroom"}])";
  auto expect_bad = [&](const std::string& body, const std::string& needle) {
    write_text(side, "{" + body + "}");
    expect_input_error([&] { load_scene(dir / "s.obj"); }, side, needle);
  };
  const std::string fmt = R"("format": "beyond-semantic/1", )";
  expect_bad(R"("format": "beyond-semantic/9")", "unknown format");
  expect_bad(fmt + objs + R"(, "mesh_objects": {"lamp": 5})", "lamp");
  expect_bad(fmt + objs + R"(, "mesh_objects": {"box": 6})", "object id 6");
  expect_bad(fmt + objs + R"(, "triangle_objects": {"encoding": "rle", "runs": [[0, 2], [5, 13]]})",
             "runs");
  expect_bad(fmt + objs + R"(, "triangle_objects": {"encoding": "rle", "runs": [[0, 2], [5, 4]]})",
             "runs cover 6 triangles");
  expect_bad(fmt + objs + R"(, "triangle_objects": {"encoding": "rle", "runs": [[0, 2], [3, 14]]})",
             "object id 3");
  expect_bad(fmt + objs + R"(, "triangle_objects": {"encoding": "zip", "runs": []})",
             "unknown encoding");
  expect_bad(fmt + R"("objects": [{"id": 5, "category": "bed", "room_id": 4}])",
             "unknown room id 4");
  expect_bad(fmt + objs + R"(, "doors": [{"rooms": [1, 3], "center": [0, 0, 0], "width": 1}])",
             "unknown room id 3");
  expect_bad(fmt + R"("objects": [{"id": 5, "category": "bed",
             "aabb": {"min": [0, null, 0], "max": [1, 1, 1]}}])",
             "not a finite number");
  expect_bad(fmt + R"("up": "x")", "up");
  write_text(side, R"({"format": "beyond-semantic/1", "floors": [{"y": NaN}]})");
  expect_input_error([&] { load_scene(dir / "s.obj"); }, side, "invalid JSON");

  // The mesh alone (sidecar removed) takes its objects from its node names: of "floor", "box"
  // and "shelf" only the shelf is one (triangles 14 and 15); without names, all is structure.
  fs::remove(side);
  std::vector<int32_t> named(16, 0);
  named[14] = named[15] = 1;
  const Scene alone = load_scene(dir / "s.obj");
  EXPECT_EQ(alone.triangle_object, named);
  ASSERT_EQ(alone.objects.size(), 1u);
  EXPECT_EQ(alone.objects[0].category, "shelving");
  LoadOptions no_names;
  no_names.objects_from_names = false;
  EXPECT_EQ(load_scene(dir / "s.obj", no_names).triangle_object, std::vector<int32_t>(16, 0));
}

TEST(ApplySidecar, MeshObjectsMapNamedMeshes) {
  const fs::path dir = temp_dir("mesh_objects");
  fs::copy_file(kScenes / "two_boxes.obj", dir / "m.obj");
  write_text(dir / "m.semantic.json",
             R"({"format": "beyond-semantic/1", "objects": [{"id": 2, "category": "shelf"}],
                 "mesh_objects": {"shelf": 2}})");
  const Scene s = load_scene(dir / "m.obj");
  std::vector<int32_t> expect(16, 0);
  expect[14] = expect[15] = 2;
  EXPECT_EQ(s.triangle_object, expect);
  EXPECT_EQ(s.objects[0].name, "shelf_2");  // default name
  // Y-up (default): the shelf keeps its file coordinates.
  expect_box(s.objects[0].box, Vec3f(3, 0.5f, 1.5f), Vec3f(3.5f, 1, 1.5f));
}

// ---------------------------------------------------------------- list_scenes

TEST(ListScenes, ManifestSidecarsReplicaAndSingleFile) {
  const fs::path ds = temp_dir("list");
  Scene a = sample_scene(), b = sample_scene();
  a.id = "house_01";
  b.id = "house_00";
  save_scene(a, ds);
  save_scene(b, ds);
  EXPECT_EQ(list_scenes(ds), (std::vector<fs::path>{ds / "house_00.glb", ds / "house_01.glb"}));

  write_text(ds / "manifest.json", R"({"scenes": [{"id": "house_01", "split": "test"}]})");
  EXPECT_EQ(list_scenes(ds), std::vector<fs::path>{ds / "house_01.glb"});
  write_text(ds / "manifest.json", R"({"scenes": [{"id": "house_07"}]})");
  expect_input_error([&] { list_scenes(ds); }, ds / "manifest.json", "house_07");

  EXPECT_EQ(list_scenes(ds / "house_00.glb"), std::vector<fs::path>{ds / "house_00.glb"});
  EXPECT_EQ(list_scenes(kScenes), std::vector<fs::path>{kScenes / "two_boxes.obj"});

  const fs::path rep = temp_dir("list_replica");
  write_replica(rep, "b_room");
  write_replica(rep, "a_room");
  EXPECT_EQ(list_scenes(rep), (std::vector<fs::path>{rep / "a_room", rep / "b_room"}));
  EXPECT_EQ(list_scenes(rep / "a_room"), std::vector<fs::path>{rep / "a_room"});

  const fs::path empty = temp_dir("list_empty");
  expect_input_error([&] { list_scenes(empty); }, empty, "no scenes");
  expect_input_error([&] { list_scenes(empty / "missing"); }, empty / "missing");
}

// ---------------------------------------------------------------- the HM3D layout

TEST(Hm3dLayout, AGeneratedHouseRoundTripsItsObjectsCategoriesAndRegions) {
  const fs::path dir = temp_dir("hm3d");
  const Scene house = generate_house("house_rt", 7);
  ASSERT_GT(house.objects.size(), 5u);
  save_hm3d(house, dir);
  for (const char* f : {"house_rt.glb", "house_rt.semantic.glb", "house_rt.semantic.txt"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(read_file(dir / "house_rt.semantic.txt").substr(0, 26), "HM3D Semantic Annotations\n");

  auto expect_same = [&](const Scene& back) {
    EXPECT_EQ(back.id, "house_rt");
    EXPECT_EQ(back.num_triangles(), house.num_triangles());
    ASSERT_EQ(back.objects.size(), house.objects.size());
    for (size_t i = 0; i < house.objects.size(); ++i) {
      const SceneObject &a = house.objects[i], &b = back.objects[i];
      EXPECT_EQ(b.id, a.id);
      EXPECT_EQ(b.category, a.category);
      EXPECT_EQ(b.room_id, a.room_id) << a.name;  // HM3D's region
      EXPECT_LT((b.box.lo - a.box.lo).norm() + (b.box.hi - a.box.hi).norm(), 1e-4f) << a.name;
    }
    std::map<int, int> tris_a, tris_b;
    for (int id : house.triangle_object) ++tris_a[id];
    for (int id : back.triangle_object) ++tris_b[id];
    EXPECT_EQ(tris_b, tris_a);
    // What the layout has no place for is not invented.
    EXPECT_TRUE(back.rooms.empty());
    EXPECT_TRUE(back.floors.empty());
  };
  expect_same(load_scene(dir / "house_rt.glb"));
  // habitat-sim's name for the render mesh: <scene>.basis.glb beside <scene>.semantic.*.
  fs::rename(dir / "house_rt.glb", dir / "house_rt.basis.glb");
  expect_same(load_scene(dir / "house_rt.basis.glb"));
  // Both render meshes beside one semantic text are one scene in a folder listing.
  fs::copy_file(dir / "house_rt.basis.glb", dir / "house_rt.glb");
  EXPECT_EQ(list_scenes(dir), std::vector<fs::path>{dir / "house_rt.basis.glb"});

  // A category may hold commas (habitat-sim splits the line at its quotes).
  const std::string txt = read_file(dir / "house_rt.semantic.txt");
  const SceneObject& first = house.objects.front();
  const std::string line = std::to_string(first.id) + ",";
  const size_t at = txt.find("\n" + line) + 1;
  const size_t end = txt.find('\n', at);
  const std::string edited = txt.substr(0, at) + line + txt.substr(at + line.size(), 6) +
                             ",\"tv, wall-mounted\"," + std::to_string(first.room_id) +
                             txt.substr(end);
  write_text(dir / "house_rt.semantic.txt", edited);
  EXPECT_EQ(load_scene(dir / "house_rt.basis.glb").objects.front().category, "tv, wall-mounted");

  // A text that does not list a colour the mesh has: one line naming the mesh and the colour.
  write_text(dir / "house_rt.semantic.txt", txt.substr(0, at) + txt.substr(end + 1));
  try {
    load_scene(dir / "house_rt.basis.glb");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("house_rt.semantic.glb"), std::string::npos) << m;
    EXPECT_NE(m.find("is not in house_rt.semantic.txt"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  write_text(dir / "house_rt.semantic.txt", "id,colour,category,region\n" + txt.substr(26));
  try {
    load_scene(dir / "house_rt.basis.glb");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("house_rt.semantic.txt: line 1"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(Hm3dLayout, EveryBadLineOfTheSemanticTextIsOneLineNamingTheFileAndTheLine) {
  const fs::path dir = temp_dir("hm3d_bad");
  Scene s = sample_scene();  // objects 3 and 7 have triangles, 11 none
  save_hm3d(s, dir);
  const fs::path glb = dir / "house_t.glb", txt = dir / "house_t.semantic.txt";
  const std::string header = "HM3D Semantic Annotations\n";
  const std::string good3 = "3,000003,\"chair\",1\n", good7 = "7,000007,\"bed\",-1\n";
  // Trailing blanks and CRLF line ends are read.
  write_text(txt, header + "3,000003,\"chair\",1 \r\n" + good7);
  EXPECT_EQ(load_scene(glb).objects.size(), 2u);
  const struct {
    std::string line, message;
  } cases[] = {
      {"3,000003,chair,1", "expected id,RRGGBB,\"category\",region"},
      {"3,000003,\"chair,1", "expected id,RRGGBB,\"category\",region"},
      {"3,00003,\"chair\",1", "expected id,RRGGBB,\"category\",region"},
      {"3,00G003,\"chair\",1", "is not 6 hexadecimal digits"},
      {"4294967299,000003,\"chair\",1", "is not an integer in [1, 2^31)"},
      {"0,000003,\"chair\",1", "is not an integer in [1, 2^31)"},
      {"3,000003,\"chair\",x", "region \"x\" is not an integer"},
      {"3,000003,\"chair\",99999999999", "is not an integer in [-1, 2^31)"},
      {"3,000003,\"chair\"", "expected a region id after the category"},
      {"3,000003,\"\",1", "empty category"},
      {"3,000000,\"chair\",1", "colour 000000 is object 0"},
      {"7,000003,\"chair\",1", "duplicate object id 7 (line 2)"},
      {"8,000007,\"chair\",1", "duplicate colour 000007"},
  };
  for (const auto& c : cases) {
    write_text(txt, header + good7 + c.line + "\n" + good3);
    try {
      load_scene(glb);
      ADD_FAILURE() << "no error for " << c.line;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("house_t.semantic.txt: line 3"), std::string::npos) << c.line << ": " << m;
      EXPECT_NE(m.find(c.message), std::string::npos) << c.line << ": " << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  write_text(txt, "");
  EXPECT_THROW(load_scene(glb), InputError);
  // Ids that no 24-bit colour can carry are refused at export, not written to fail later.
  s.objects.push_back(s.objects.front());
  s.objects.back().id = 1 << 24;
  EXPECT_THROW(save_hm3d(s, temp_dir("hm3d_big")), Error);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- the Replica layout, written

TEST(ReplicaLayout, AGeneratedHouseWrittenAsReplicaReadsBackWithItsObjectsAndGeometry) {
  const fs::path dir = temp_dir("replica_out");
  const Scene house = generate_house("house_rp", 7);
  save_replica(house, dir);
  const Scene back = load_scene(dir / "house_rp");  // the folder, as Replica ships a scene
  EXPECT_EQ(back.id, "house_rp");
  ASSERT_EQ(back.positions.size(), house.positions.size());
  ASSERT_EQ(back.triangles.size(), house.triangles.size());
  for (size_t v = 0; v < house.positions.size(); ++v) {
    ASSERT_EQ(back.positions[v], house.positions[v]) << v;  // Z-up and back: exact
    EXPECT_LE((back.colors[v] - house.colors[v]).cwiseAbs().maxCoeff(), 0.5f / 255 + 1e-6f) << v;
  }
  EXPECT_EQ(back.triangles, house.triangles);
  EXPECT_EQ(back.triangle_object, house.triangle_object);
  // Objects: those with triangles (Replica's reader keeps no others), same ids and categories.
  std::map<int, std::string> with_triangles;
  for (const int id : house.triangle_object)
    if (id) with_triangles[id] = house.object(id)->category;
  std::map<int, std::string> read;
  for (const SceneObject& o : back.objects) read[o.id] = o.category;
  EXPECT_EQ(read, with_triangles);
  EXPECT_GT(read.size(), 5u);
  const json info = read_json(dir / "house_rp/habitat/info_semantic.json");
  EXPECT_EQ(info["objects"].size(), house.objects.size());
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- the MP3D layout

TEST(Mp3dLayout, AGeneratedHouseRoundTripsItsObjectsCategoriesRoomsAndLevels) {
  const fs::path dir = temp_dir("mp3d");
  const Scene house = generate_house("house_mp", 7);
  save_mp3d(house, dir);
  for (const char* f : {"house_mp.glb", "house_mp_semantic.ply", "house_mp.house"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_EQ(read_file(dir / "house_mp.house").substr(0, 10), "ASCII 1.1\n");
  const Scene back = load_scene(dir / "house_mp.glb");
  EXPECT_EQ(back.id, "house_mp");
  ASSERT_EQ(back.positions.size(), house.positions.size());
  for (size_t v = 0; v < house.positions.size(); ++v)
    ASSERT_EQ(back.positions[v], house.positions[v]) << v;  // Z-up and back: exact
  EXPECT_EQ(back.triangles, house.triangles);
  EXPECT_EQ(back.triangle_object, house.triangle_object);  // generated ids are 1..N in order
  ASSERT_EQ(back.objects.size(), house.objects.size());
  for (size_t i = 0; i < house.objects.size(); ++i) {
    EXPECT_EQ(back.objects[i].id, house.objects[i].id);
    EXPECT_EQ(back.objects[i].category, house.objects[i].category);
    EXPECT_EQ(back.objects[i].room_id, house.objects[i].room_id);
  }
  ASSERT_EQ(back.rooms.size(), house.rooms.size());
  for (size_t i = 0; i < house.rooms.size(); ++i) {
    const Room &a = house.rooms[i], &b = back.rooms[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.floor, a.floor);
    // Matterport's region names, where they differ from ours.
    const std::map<std::string, std::string> mp3d = {{"laundry", "laundryroom/mudroom"},
                                                     {"entryway", "entryway/foyer/lobby"},
                                                     {"storage", "utilityroom/toolroom"},
                                                     {"pantry", "utilityroom/toolroom"}};
    EXPECT_EQ(b.type, mp3d.count(a.type) ? mp3d.at(a.type) : a.type);
    Aabb fa, fb;  // the layout keeps a room's box, not its outline
    for (const Vec2f& p : a.footprint) fa.extend(Vec3f(p.x(), 0, p.y()));
    for (const Vec2f& p : b.footprint) fb.extend(Vec3f(p.x(), 0, p.y()));
    EXPECT_LT((fa.lo - fb.lo).norm() + (fa.hi - fb.hi).norm(), 1e-4f) << a.type;
  }
  ASSERT_EQ(back.floors.size(), house.floors.size());
  for (size_t i = 0; i < house.floors.size(); ++i)
    EXPECT_NEAR(back.floors[i].y, house.floors[i].y, 1e-6f);

  // A face whose object the house file does not have: one line naming the PLY and the house.
  const std::string text = read_file(dir / "house_mp.house");
  const size_t last_o = text.rfind("\nO ");
  write_text(dir / "house_mp.house",
             text.substr(0, last_o + 1) + text.substr(text.find('\n', last_o + 1) + 1));
  try {
    load_scene(dir / "house_mp.glb");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("house_mp_semantic.ply"), std::string::npos) << m;
    EXPECT_NE(m.find("is not an object of house_mp.house"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  write_text(dir / "house_mp.house", "ASCII 1.0\n");
  EXPECT_THROW(load_scene(dir / "house_mp.glb"), InputError);
  write_text(dir / "house_mp.house", "ASCII 1.1\nO 0 5 0 1 2 3\n");
  EXPECT_THROW(load_scene(dir / "house_mp.glb"), InputError);  // too few fields, region 5
  // Blank lines, also of spaces, are skipped; then the faces name objects it does not have.
  write_text(dir / "house_mp.house", "ASCII 1.1\n   \n\t\nL 0 0 - 0 0 0 0 0 0 1 1 1\n");
  EXPECT_THROW(load_scene(dir / "house_mp.glb"), InputError);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- Habitat's scene dataset config

/// The same objects (ids, categories, rooms) in the same order.
bool same_objects(const Scene& got, const Scene& want) {
  if (got.objects.size() != want.objects.size()) return false;
  for (size_t i = 0; i < want.objects.size(); ++i) {
    const SceneObject &g = got.objects[i], &w = want.objects[i];
    if (g.id != w.id || g.category != w.category || g.room_id != w.room_id) return false;
  }
  return true;
}

// An HM3D-like tree: <root>/<split>/<number>-<scene>/<scene>.basis.glb with the semantic files
// beside it, found through a dataset config as habitat-sim finds them.
TEST(SceneDatasetConfig, ListsItsStagesBySplitAndLoadsTheSemanticFilesItNames) {
  const fs::path root = temp_dir("dataset_config");
  const Scene a = generate_house("house_a", 3), b = generate_house("house_b", 4);
  for (const auto& [scene, folder] : {std::pair{&a, root / "val" / "00001-house_a"},
                                      std::pair{&b, root / "train" / "00002-house_b"}}) {
    save_hm3d(*scene, folder);
    fs::rename(folder / (scene->id + ".glb"), folder / (scene->id + ".basis.glb"));
  }
  const fs::path config = root / "hm3d_annotated_basis.scene_dataset_config.json";
  write_text(config, R"({"stages": {"paths": {".glb": ["*/*/*.basis.glb"]},
    "default_attributes": {"semantic_asset": "%%CONFIG_NAME_AS_ASSET_FILENAME%%.semantic.glb",
      "semantic_descriptor_filename": "%%CONFIG_NAME_AS_ASSET_FILENAME%%.semantic.txt",
      "has_semantic_textures": false}}, "objects": {}, "light_setups": {}})");
  const fs::path glb_a = root / "val/00001-house_a/house_a.basis.glb";
  const fs::path glb_b = root / "train/00002-house_b/house_b.basis.glb";
  EXPECT_EQ(list_scenes(config), (std::vector<fs::path>{glb_b, glb_a}));  // sorted by path
  EXPECT_EQ(list_scenes_in_split(config, "val"), std::vector<fs::path>{glb_a});
  EXPECT_EQ(list_scenes_in_split(config, "all").size(), 2u);
  try {
    list_scenes_in_split(config, "test");
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("folders: train, val"), std::string::npos) << e.what();
  }
  const SceneDatasetConfig cfg = SceneDatasetConfig::read(config);
  const StageAssets st = cfg.assets_for(glb_a);
  EXPECT_EQ(st.semantic_descriptor, glb_a.parent_path() / "house_a.semantic.txt");
  EXPECT_EQ(st.semantic_asset, glb_a.parent_path() / "house_a.semantic.glb");
  EXPECT_FALSE(st.has_semantic_textures);

  // Semantic files under names only the config knows: without it the mesh is read alone (its
  // objects from node names: none here), with it the objects come back.
  const fs::path dir_a = glb_a.parent_path();
  fs::rename(dir_a / "house_a.semantic.txt", dir_a / "objects-house_a.txt");
  fs::rename(dir_a / "house_a.semantic.glb", dir_a / "objects-house_a.glb");
  write_text(config, R"({"stages": {"paths": {".glb": ["val/*/*.basis.glb"]},
    "default_attributes": {"semantic_asset": "objects-%%CONFIG_NAME_AS_ASSET_FILENAME%%.glb",
      "semantic_descriptor_filename": "objects-%%CONFIG_NAME_AS_ASSET_FILENAME%%.txt"}}})");
  EXPECT_EQ(list_scenes(config), std::vector<fs::path>{glb_a});
  EXPECT_FALSE(same_objects(load_scene(glb_a), a));
  SceneLoadChoice choice;
  choice.dataset_config = config;
  const Scene back = load_scene(glb_a, choice);
  EXPECT_EQ(back.id, "house_a");
  EXPECT_TRUE(same_objects(back, a));
  // The choice is recorded (a run's fingerprint), and an edited config is another choice.
  const json rec = choice.to_json();
  EXPECT_EQ(rec["dataset_config"], fs::absolute(config).lexically_normal().string());
  EXPECT_EQ(SceneLoadChoice::from_json(rec, "summary.json").dataset_config,
            fs::absolute(config).lexically_normal());
  write_text(config, read_file(config) + "\n");
  EXPECT_NE(choice.to_json(), rec);

  // A descriptor the config names whose semantic mesh is missing: one line naming both.
  fs::remove(dir_a / "objects-house_a.glb");
  expect_input_error([&] { load_scene(glb_a, choice); }, dir_a / "objects-house_a.txt",
                     "objects-house_a.glb");
  fs::remove_all(root);
}

// MP3D's layout through stage config files (a ".json" stage path): each names its render asset
// relative to itself, and its own semantic files over the defaults.
TEST(SceneDatasetConfig, StageConfigFilesNameTheirOwnAssets) {
  const fs::path root = temp_dir("dataset_config_mp3d");
  const Scene house = generate_house("house_mp", 5);
  save_mp3d(house, root / "scans");
  fs::rename(root / "scans/house_mp.house", root / "scans/annotations.house");
  write_text(root / "stages/house_mp.stage_config.json",
             R"({"render_asset": "../scans/house_mp.glb",
                 "semantic_descriptor_filename": "../scans/annotations.house"})");
  const fs::path config = root / "mp3d.scene_dataset_config.json";
  write_text(config, R"({"stages": {"paths": {".json": ["stages/*.stage_config.json"]},
    "default_attributes": {"semantic_asset": "%%CONFIG_NAME_AS_ASSET_FILENAME%%_semantic.ply",
      "semantic_descriptor_filename": "%%CONFIG_NAME_AS_ASSET_FILENAME%%.house"}}})");
  const fs::path glb = root / "scans/house_mp.glb";
  EXPECT_EQ(list_scenes(config), std::vector<fs::path>{glb});
  SceneLoadChoice choice;
  choice.dataset_config = config;
  const Scene back = load_scene(glb, choice);
  EXPECT_EQ(back.triangle_object, house.triangle_object);
  EXPECT_EQ(back.rooms.size(), house.rooms.size());
  EXPECT_TRUE(same_objects(back, house));
  // Without the config the house file is not where MP3D's naming looks.
  EXPECT_FALSE(same_objects(load_scene(glb), house));
  fs::remove_all(root);
}

TEST(SceneDatasetConfig, BadConfigsAreOneLineInputErrorsNamingTheFile) {
  const fs::path root = temp_dir("dataset_config_bad");
  const fs::path config = root / "x.scene_dataset_config.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[1, 2]", "must be a JSON object"},
      {R"({"objects": {}})", "has no \"stages\""},
      {R"({"stages": {"paths": {".glb": "*.glb"}}})", "must be a list"},
      {R"({"stages": {"paths": {".glb": ["*.glb"]}}})", "matches no stage file"},
      {R"({"stages": {"paths": {".glb": [7]}}})", "stages.paths..glb[0]"},
      {R"({"stages": {"paths": {}, "default_attributes": {"semantic_asset": 3}}})",
       "semantic_asset"},
      {"{\"stages\": ", ""},
  };
  for (const auto& [text, needle] : cases) {
    write_text(config, text);
    expect_input_error([&] { list_scenes(config); }, config, needle);
  }
  write_text(root / "s.stage_config.json", R"({"semantic_asset": "a.glb"})");
  write_text(config, R"({"stages": {"paths": {".json": ["*.stage_config.json"]}}})");
  expect_input_error([&] { list_scenes(config); }, root / "s.stage_config.json", "render_asset");
  fs::remove_all(root);
}

// ---------------------------------------------------------------- HM3D's textured semantic meshes

/// A binary glTF of `quads` (two triangles each, every vertex at the quad's uv) with one material
/// whose base-colour texture is the embedded PNG `png`.
std::string textured_glb(const std::vector<std::array<Vec3f, 4>>& quads,
                         const std::vector<Vec2f>& quad_uv, const std::vector<uchar>& png) {
  std::string bin;
  auto put = [&bin](const void* p, size_t n) { bin.append(static_cast<const char*>(p), n); };
  auto align = [&bin] {
    while (bin.size() % 4) bin.push_back('\0');
  };
  Vec3f lo = Vec3f::Constant(1e9f), hi = Vec3f::Constant(-1e9f);
  for (const auto& q : quads)
    for (const Vec3f& p : q) {
      put(p.data(), 12);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  const size_t uv_at = bin.size();
  for (size_t i = 0; i < quads.size(); ++i)
    for (int k = 0; k < 4; ++k) put(quad_uv[i].data(), 8);
  const size_t idx_at = bin.size();
  for (uint32_t i = 0; i < quads.size(); ++i)
    for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) {
      const uint32_t v = 4 * i + k;
      put(&v, 4);
    }
  const size_t img_at = bin.size();
  put(png.data(), png.size());
  const size_t img_end = bin.size();
  align();
  const size_t n = 4 * quads.size();
  const json doc = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "semantic"}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}},
            {"indices", 2},
            {"material", 0}}}}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}}},
      {"textures", {{{"source", 0}}}},
      {"images", {{{"bufferView", 3}, {"mimeType", "image/png"}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", n},
         {"type", "VEC3"},
         {"min", {lo.x(), lo.y(), lo.z()}},
         {"max", {hi.x(), hi.y(), hi.z()}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}},
        {{"bufferView", 2},
         {"componentType", 5125},
         {"count", 6 * quads.size()},
         {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", uv_at}},
        {{"buffer", 0}, {"byteOffset", uv_at}, {"byteLength", idx_at - uv_at}},
        {{"buffer", 0}, {"byteOffset", idx_at}, {"byteLength", img_at - idx_at}},
        {{"buffer", 0}, {"byteOffset", img_at}, {"byteLength", img_end - img_at}}}},
      {"buffers", {{{"byteLength", bin.size()}}}}};
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::string out;
  auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67);
  u32(2);
  u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534A);
  out += text;
  u32(static_cast<uint32_t>(bin.size()));
  u32(0x004E4942);
  out += bin;
  return out;
}

// HM3D-Semantics v0.2 draws each object's colour into the semantic mesh's texture
// (habitat-sim's has_semantic_textures) instead of its vertex colours.
TEST(Hm3dLayout, ObjectsDrawnInTheSemanticTextureAreReadFromTheTexelUnderEachTriangle) {
  const fs::path dir = temp_dir("hm3d_texture");
  // A 2 x 2 texture: the objects' colours top-left and bottom-right, two colours no object has
  // elsewhere, so a texture read upside down or mirrored finds no object.
  cv::Mat image(2, 2, CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(0x3C, 0x2B, 0x1A);  // BGR of 1A2B3C
  image.at<cv::Vec3b>(1, 1) = cv::Vec3b(0x6F, 0x5E, 0x4D);  // 4D5E6F
  image.at<cv::Vec3b>(0, 1) = cv::Vec3b(0x77, 0x77, 0x77);
  image.at<cv::Vec3b>(1, 0) = cv::Vec3b(0x88, 0x88, 0x88);
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", image, png));
  auto quad = [](float x) {
    return std::array<Vec3f, 4>{Vec3f(x, 0, 0), Vec3f(x, 0, 1), Vec3f(x + 1, 0, 1),
                                Vec3f(x + 1, 0, 0)};
  };
  // glTF uvs: origin top-left. The first quad on the top-left texel, the second bottom-right.
  const std::string glb =
      textured_glb({quad(0), quad(2)}, {Vec2f(0.25f, 0.25f), Vec2f(0.75f, 0.75f)}, png);
  write_text(dir / "tex.semantic.glb", glb);
  write_text(dir / "tex.basis.glb", glb);
  const std::string header = "HM3D Semantic Annotations\n";
  write_text(dir / "tex.semantic.txt", header + "1,1A2B3C,\"chair\",0\n2,4D5E6F,\"bed\",1\n");
  const Scene s = load_scene(dir / "tex.basis.glb");
  EXPECT_EQ(s.id, "tex");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].category, "chair");
  EXPECT_EQ(s.objects[1].category, "bed");
  EXPECT_EQ(s.objects[1].room_id, 1);
  EXPECT_EQ(s.triangle_object, (std::vector<int>{1, 1, 2, 2}));
  expect_box(s.objects[1].box, Vec3f(2, 0, 0), Vec3f(3, 0, 1));

  // A texel colour the text does not list: one line naming the mesh, the triangle and the colour.
  write_text(dir / "tex.semantic.txt", header + "1,1A2B3C,\"chair\",0\n");
  expect_input_error([&] { load_scene(dir / "tex.basis.glb"); }, dir / "tex.semantic.glb",
                     "triangle 2: texture colour 4D5E6F is not in tex.semantic.txt");
  // A texture that is no image: one line naming the mesh and the material.
  std::string broken = glb;
  const size_t at = broken.find("\x89PNG");
  ASSERT_NE(at, std::string::npos);
  broken.replace(at, 8, "notapng!");
  write_text(dir / "tex.semantic.glb", broken);
  expect_input_error([&] { load_scene(dir / "tex.basis.glb"); }, dir / "tex.semantic.glb",
                     "material 0");
  fs::remove_all(dir);
}
