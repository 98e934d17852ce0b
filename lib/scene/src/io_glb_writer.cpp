/// Our own minimal glTF 2.0 binary (GLB) writer and save_scene.
///
/// Why not assimp's exporter: the generated datasets must be byte-identical on every machine and
/// with every assimp version (the demo set is regenerated, never committed, and its files are
/// compared by hash). assimp's exporter output changes between releases (generator string, buffer
/// layout, float printing, material defaults), so we write the few glTF features we need ourselves
/// with a fixed layout: little-endian bytes, sorted JSON keys, shortest round-trip float text.
#include "io_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/scene/io.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <system_error>

namespace beyond {
namespace io_detail {

double float_for_json(float v) {
  if (!std::isfinite(v)) throw Error("cannot save a non-finite number (NaN or inf)");
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  double d = 0.0;
  std::from_chars(buf, res.ptr, d);
  return d;
}

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67u;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534Au;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942u;   // "BIN\0"
constexpr int kFloat = 5126;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void put_f32(std::string& out, float f) {
  uint32_t bits = 0;
  static_assert(sizeof(bits) == sizeof(f), "float must be 32-bit");
  std::memcpy(&bits, &f, sizeof(bits));
  put_u32(out, bits);
}

void check_finite(const float* v, int n, const char* what, const std::string& scene_id) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      throw Error("cannot save scene '" + scene_id + "': a " + what + " is not a finite number");
}

/// Accumulates the BIN chunk, its buffer views and accessors.
class GltfBuilder {
 public:
  /// Appends a float attribute (`dims` floats per element) and returns its accessor index.
  int add_floats(const std::vector<float>& data, int dims, bool with_bounds) {
    const size_t count = data.size() / static_cast<size_t>(dims);
    const int view = add_view(kArrayBuffer, data.size() * 4);
    for (float f : data) put_f32(bin_, f);
    json acc = {{"bufferView", view},
                {"componentType", kFloat},
                {"count", count},
                {"type", dims == 2 ? "VEC2" : "VEC3"}};
    if (with_bounds) {
      json lo = json::array(), hi = json::array();
      for (int k = 0; k < dims; ++k) {
        float mn = data[static_cast<size_t>(k)], mx = mn;
        for (size_t i = 0; i < count; ++i) {
          const float v = data[i * static_cast<size_t>(dims) + static_cast<size_t>(k)];
          mn = std::min(mn, v);
          mx = std::max(mx, v);
        }
        lo.push_back(float_for_json(mn));
        hi.push_back(float_for_json(mx));
      }
      acc["min"] = lo;
      acc["max"] = hi;
    }
    accessors_.push_back(std::move(acc));
    return static_cast<int>(accessors_.size()) - 1;
  }

  /// Appends an encoded image (PNG bytes) and returns its buffer view, padded to 4 bytes after.
  int add_image(const std::vector<uint8_t>& bytes) {
    views_.push_back({{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes.size()}});
    bin_.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    while (bin_.size() % 4) bin_.push_back('\0');
    return static_cast<int>(views_.size()) - 1;
  }

  int add_indices(const std::vector<uint32_t>& idx) {
    const int view = add_view(kElementArrayBuffer, idx.size() * 4);
    for (uint32_t i : idx) put_u32(bin_, i);
    accessors_.push_back({{"bufferView", view},
                          {"componentType", kUnsignedInt},
                          {"count", idx.size()},
                          {"type", "SCALAR"}});
    return static_cast<int>(accessors_.size()) - 1;
  }

  const std::string& bin() const { return bin_; }
  json accessors() const { return accessors_; }
  json views() const { return views_; }

 private:
  int add_view(int target, size_t bytes) {
    views_.push_back(
        {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}, {"target", target}});
    return static_cast<int>(views_.size()) - 1;
  }

  std::string bin_;
  json accessors_ = json::array();
  json views_ = json::array();
};

/// The scene's textures as glTF images (PNG in the BIN chunk), textures and materials (material k
/// shows texture k), with one sampler: nearest texels, repeated, as the renderer samples them.
void add_textures(const Scene& scene, GltfBuilder& b, json& doc) {
  json materials = json::array(), textures = json::array(), images = json::array();
  for (size_t k = 0; k < scene.textures.size(); ++k) {
    const Texture& x = scene.textures[k];
    cv::Mat bgr(x.height, x.width, CV_8UC3);
    for (int y = 0; y < x.height; ++y)
      for (int c = 0; c < x.width; ++c) {
        const uint8_t* p = &x.rgb[3 * (static_cast<size_t>(y) * static_cast<size_t>(x.width) +
                                       static_cast<size_t>(c))];
        bgr.at<cv::Vec3b>(y, c) = cv::Vec3b(p[2], p[1], p[0]);
      }
    std::vector<uint8_t> png;
    if (!cv::imencode(".png", bgr, png))
      throw Error("cannot save scene '" + scene.id + "': texture " + std::to_string(k) +
                  " cannot be encoded");
    images.push_back({{"bufferView", b.add_image(png)}, {"mimeType", "image/png"}});
    textures.push_back({{"sampler", 0}, {"source", k}});
    materials.push_back(
        {{"name", x.name},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", k}}}, {"metallicFactor", 0}, {"roughnessFactor", 1}}}});
  }
  doc["samplers"] = json::array(
      {json{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 10497}, {"wrapT", 10497}}});
  doc["materials"] = materials;
  doc["textures"] = textures;
  doc["images"] = images;
}

/// The GLB file: header, the JSON chunk (padded with spaces) and the BIN chunk (padded with 0).
std::string glb_container(const json& doc, std::string bin_chunk, const std::string& scene_id) {
  std::string json_chunk = doc.dump(-1, ' ', false, json::error_handler_t::strict);
  while (json_chunk.size() % 4) json_chunk.push_back(' ');
  while (bin_chunk.size() % 4) bin_chunk.push_back('\0');

  const size_t total = 12 + 8 + json_chunk.size() + 8 + bin_chunk.size();
  if (total > 0xffffffffu) throw Error("cannot save scene '" + scene_id + "': over 4 GiB");
  std::string out;
  out.reserve(total);
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<uint32_t>(total));
  put_u32(out, static_cast<uint32_t>(json_chunk.size()));
  put_u32(out, kChunkJson);
  out += json_chunk;
  put_u32(out, static_cast<uint32_t>(bin_chunk.size()));
  put_u32(out, kChunkBin);
  out += bin_chunk;
  return out;
}

}  // namespace

std::string encode_glb(const Scene& scene, std::vector<MeshObject>* mesh_objects) {
  const size_t nv = scene.positions.size();
  const bool has_n = !scene.normals.empty() && scene.normals.size() == nv;
  const bool has_c = !scene.colors.empty() && scene.colors.size() == nv;
  const bool has_uv = !scene.uvs.empty() && scene.uvs.size() == nv;

  // Triangles grouped by object id: structure (0) first, then ascending ids; within an object, by
  // texture (untextured first), one mesh each, all named after the object.
  const bool textured = std::any_of(scene.triangle_texture.begin(), scene.triangle_texture.end(),
                                    [](int32_t t) { return t >= 0; });
  std::map<std::pair<int, int>, std::vector<size_t>> groups;
  for (size_t t = 0; t < scene.triangles.size(); ++t)
    groups[{scene.triangle_object[t], textured ? scene.triangle_texture[t] : -1}].push_back(t);

  GltfBuilder b;
  json meshes = json::array(), nodes = json::array(), scene_nodes = json::array();
  std::vector<int32_t> remap(nv, -1);
  int last_oid = -1;
  for (const auto& [key, tris] : groups) {
    const auto [oid, tex] = key;
    std::vector<int32_t> used;  // scene vertex ids in order of first use
    std::vector<uint32_t> idx;
    idx.reserve(tris.size() * 3);
    for (size_t t : tris)
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<size_t>(scene.triangles[t][k]);
        if (remap[v] < 0) {
          remap[v] = static_cast<int32_t>(used.size());
          used.push_back(static_cast<int32_t>(v));
        }
        idx.push_back(static_cast<uint32_t>(remap[v]));
      }
    for (int32_t v : used) remap[static_cast<size_t>(v)] = -1;

    auto gather = [&](const auto& src, int dims, const char* what) {
      std::vector<float> out;
      out.reserve(used.size() * static_cast<size_t>(dims));
      for (int32_t v : used) {
        const auto& e = src[static_cast<size_t>(v)];
        check_finite(e.data(), dims, what, scene.id);
        for (int k = 0; k < dims; ++k) out.push_back(e[k]);
      }
      return out;
    };
    json attributes;
    attributes["POSITION"] = b.add_floats(gather(scene.positions, 3, "position"), 3, true);
    if (has_n) attributes["NORMAL"] = b.add_floats(gather(scene.normals, 3, "normal"), 3, false);
    if (has_c) attributes["COLOR_0"] = b.add_floats(gather(scene.colors, 3, "colour"), 3, false);
    if (has_uv) {
      // Scene uvs follow assimp's convention (origin bottom-left, v up); glTF's origin is
      // top-left, so v is flipped here exactly as assimp's glTF importer flips it back.
      std::vector<float> uv = gather(scene.uvs, 2, "uv");
      for (size_t i = 1; i < uv.size(); i += 2) uv[i] = 1.f - uv[i];
      attributes["TEXCOORD_0"] = b.add_floats(uv, 2, false);
    }
    const int indices = b.add_indices(idx);

    const std::string name = oid == 0 ? std::string("structure") : "object_" + std::to_string(oid);
    if (oid != 0 && mesh_objects && oid != last_oid) mesh_objects->emplace_back(name, oid);
    last_oid = oid;
    json prim = {{"attributes", attributes}, {"indices", indices}, {"mode", kTriangles}};
    if (tex >= 0) prim["material"] = tex;  // material k shows texture k
    meshes.push_back({{"name", name}, {"primitives", json::array({prim})}});
    scene_nodes.push_back(nodes.size());
    nodes.push_back({{"name", name}, {"mesh", meshes.size() - 1}});
  }

  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "beyond"}};
  if (textured) add_textures(scene, b, doc);
  doc["scene"] = 0;
  doc["scenes"] = json::array({json{{"nodes", scene_nodes}}});
  doc["nodes"] = nodes;
  doc["meshes"] = meshes;
  doc["accessors"] = b.accessors();
  doc["bufferViews"] = b.views();
  doc["buffers"] = json::array({json{{"byteLength", b.bin().size()}}});

  return glb_container(doc, b.bin(), scene.id);
}

}  // namespace io_detail

void save_scene(const Scene& scene, const fs::path& dir) {
  io_detail::check_scene_id(scene);
  const fs::path glb_path = dir / (scene.id + ".glb");
  scene.validate(glb_path.string());
  // Encode both files before writing either, so a bad scene leaves nothing behind.
  std::vector<io_detail::MeshObject> mesh_objects;
  const std::string glb = io_detail::encode_glb(scene, &mesh_objects);
  const std::string sidecar = io_detail::encode_sidecar(scene, mesh_objects);
  write_file_atomic(glb_path, glb);
  write_file_atomic(sidecar_path_for(glb_path), sidecar);
}

}  // namespace beyond
