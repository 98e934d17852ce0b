// The HM3D scene layout, as habitat-sim reads it (docs/real-buildings.md): <scene>.glb (or
// <scene>.basis.glb) to render, <scene>.semantic.glb with each object's vertices in a colour of
// its own, and <scene>.semantic.txt naming each colour's object, category and region.
#include "io_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/text.hpp>
#include <beyond/scene/hm3d.hpp>
#include <beyond/scene/io.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

namespace beyond {

namespace {

constexpr const char* kHm3dHeader = "HM3D Semantic Annotations";

/// The file name with ".glb" and a ".basis" before it removed: habitat-sim's
/// %%CONFIG_NAME_AS_ASSET_FILENAME%% (TEEsavR23oF.basis.glb -> TEEsavR23oF).
std::string hm3d_base(const fs::path& glb) {
  std::string base = glb.stem().string();
  const std::string basis = ".basis";
  if (base.size() > basis.size() &&
      base.compare(base.size() - basis.size(), basis.size(), basis) == 0)
    base.resize(base.size() - basis.size());
  return base;
}

/// 8-bit sRGB channel -> the linear value a glTF COLOR_0 stores for it, and back (rounded), as
/// habitat-sim converts a semantic mesh's vertex colours before looking them up.
float srgb_to_linear(int c8) {
  return static_cast<float>(io_detail::srgb_to_linear_unit(c8 / 255.0));
}
int linear_to_srgb(float linear) {
  const double l = std::clamp(static_cast<double>(linear), 0.0, 1.0);
  const double c = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
  return static_cast<int>(std::lround(c * 255.0));
}

/// Our houses' objects take the colour of their id (an id < 2^24, never black: black is id 0).
uint32_t colour_of(int id) {
  return static_cast<uint32_t>(id) & 0xffffffu;
}

/// A colour as a semantic.txt writes it: six upper-case hex digits.
std::string hex(uint32_t rgb) {
  return hex_digits(rgb, 6, true);
}

/// An integer in [lo, hi] that is all of `text`, or nothing.
std::optional<int> whole_int(const std::string& text, int lo, int hi) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty() || v < lo || v > hi) return std::nullopt;
  return static_cast<int>(v);
}

}  // namespace

namespace io_detail {

std::map<uint32_t, Hm3dObject> read_hm3d_semantic_txt(const fs::path& path) {
  std::istringstream in(read_file(path));
  std::string line;
  if (!std::getline(in, line) || line.find(kHm3dHeader) == std::string::npos)
    throw InputError(path.string(), "line 1", "is not \"" + std::string(kHm3dHeader) + "\"");
  std::map<uint32_t, Hm3dObject> by_colour;
  std::map<int, int> ids;  // id -> line
  for (int n = 2; std::getline(in, line); ++n) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.pop_back();
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(n);
    auto fail = [&](const std::string& why) -> void {
      throw InputError(path.string(), where, why);
    };
    // The category is quoted and may hold commas: split at the quotes, as habitat-sim does.
    const size_t q0 = line.find('"'), q1 = line.rfind('"');
    if (q0 == std::string::npos || q1 == q0) fail("expected id,RRGGBB,\"category\",region");
    const std::string head = line.substr(0, q0), tail = line.substr(q1 + 1);
    // head: "<id>,<RRGGBB>," and tail: ",<region>"
    const size_t comma = head.find(',');
    if (comma == std::string::npos || head.size() != comma + 8 || head.back() != ',')
      fail("expected id,RRGGBB,\"category\",region");
    const std::string hex6 = head.substr(comma + 1, 6);
    if (hex6.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      fail("colour \"" + hex6 + "\" is not 6 hexadecimal digits");
    const std::optional<int> id = whole_int(head.substr(0, comma), 1, 0x7fffffff);
    if (!id) fail("object id \"" + head.substr(0, comma) + "\" is not an integer in [1, 2^31)");
    if (tail.empty() || tail[0] != ',') fail("expected a region id after the category");
    const std::optional<int> region = whole_int(tail.substr(1), -1, 0x7fffffff);
    if (!region) fail("region \"" + tail.substr(1) + "\" is not an integer in [-1, 2^31)");
    Hm3dObject o;
    o.id = *id;
    o.region = *region;
    o.category = line.substr(q0 + 1, q1 - q0 - 1);
    if (o.category.empty()) fail("empty category");
    if (!is_valid_utf8(o.category)) fail("the category is not valid UTF-8");
    const auto rgb = static_cast<uint32_t>(std::stoul(hex6, nullptr, 16));
    if (rgb == 0) fail("colour 000000 is object 0 (Unknown)");
    if (!ids.emplace(o.id, n).second)
      fail("duplicate object id " + std::to_string(o.id) + " (line " + std::to_string(ids[o.id]) +
           ")");
    if (!by_colour.emplace(rgb, o).second) fail("duplicate colour " + hex(rgb));
  }
  return by_colour;
}

}  // namespace io_detail

fs::path hm3d_semantic_txt_for(const fs::path& glb) {
  return glb.parent_path() / (hm3d_base(glb) + ".semantic.txt");
}

fs::path hm3d_semantic_mesh_for(const fs::path& glb) {
  return glb.parent_path() / (hm3d_base(glb) + ".semantic.glb");
}

Scene load_hm3d(const fs::path& glb) {
  return load_hm3d(glb, hm3d_semantic_mesh_for(glb), hm3d_semantic_txt_for(glb));
}

Scene load_hm3d(const fs::path& glb, const fs::path& mesh, const fs::path& txt) {
  const std::map<uint32_t, io_detail::Hm3dObject> table = io_detail::read_hm3d_semantic_txt(txt);
  if (!fs::exists(mesh)) throw InputError(txt.string(), "", "has no " + mesh.filename().string());
  // HM3D-Semantics v0.2 draws its objects in textures (has_semantic_textures); our exporter and
  // older files in vertex colours.
  std::vector<int32_t> texture_rgb;
  Scene scene =
      io_detail::load_assimp(mesh, nullptr, nullptr, nullptr, nullptr, nullptr, &texture_rgb);
  scene.id = hm3d_base(glb);
  const bool textured =
      std::any_of(texture_rgb.begin(), texture_rgb.end(), [](int32_t c) { return c >= 0; });
  if (!textured && scene.colors.size() != scene.positions.size())
    throw InputError(mesh.string(), "COLOR_0",
                     "has neither vertex colours nor a texture to read the objects from");
  std::map<int, SceneObject> objects;
  for (const auto& [rgb, o] : table) {
    SceneObject obj;
    obj.id = o.id;
    obj.category = o.category;
    obj.name = o.category + "_" + std::to_string(o.id);
    obj.room_id = o.region;
    objects.emplace(o.id, obj);
  }
  scene.triangle_object.assign(scene.triangles.size(), 0);
  scene.validate(mesh.string());  // index ranges before the colours are read through them
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    uint32_t rgb = 0;
    if (textured) {
      // The texel at the triangle's uv centroid: a texture's 8-bit values are the sRGB codes.
      if (texture_rgb[t] < 0)
        throw InputError(mesh.string(), "triangle " + std::to_string(t),
                         "has no texture where the rest of the mesh has");
      rgb = static_cast<uint32_t>(texture_rgb[t]);
    } else {
      // A triangle is its first vertex's object (the semantic mesh keeps objects' vertices
      // apart).
      const Vec3f& c = scene.colors[static_cast<size_t>(scene.triangles[t][0])];
      rgb = static_cast<uint32_t>(linear_to_srgb(c.x()) << 16) |
            static_cast<uint32_t>(linear_to_srgb(c.y()) << 8) |
            static_cast<uint32_t>(linear_to_srgb(c.z()));
    }
    if (rgb == 0) continue;  // Unknown: structure
    const auto it = table.find(rgb);
    if (it == table.end())
      throw InputError(
          mesh.string(), "triangle " + std::to_string(t),
          std::string(textured ? "texture colour " : "vertex colour ") + hex(rgb) + " is not in " +
              txt.filename().string() +
              (rgb == 0xffffff && !textured ? " (a part of the mesh without vertex colours?)"
                                            : ""));
    scene.triangle_object[t] = it->second.id;
  }
  // Its colours are the objects' codes, not what a camera sees: a neutral grey instead.
  scene.colors.assign(scene.positions.size(), Vec3f(0.7f, 0.7f, 0.7f));
  for (const auto& [id, o] : objects) scene.objects.push_back(o);
  scene.recompute_object_boxes();
  return scene;
}

void save_hm3d(const Scene& scene, const fs::path& dir) {
  io_detail::check_scene_id(scene);
  for (const SceneObject& o : scene.objects) {
    if (o.id <= 0 || o.id > 0xffffff)
      throw Error("cannot save scene '" + scene.id + "' as HM3D: object id " +
                  std::to_string(o.id) + " does not fit a 24-bit colour");
    if (o.category.find_first_of("\"\r\n") != std::string::npos)
      throw Error("cannot save scene '" + scene.id + "' as HM3D: category '" + o.category +
                  "' holds a double quote or a line break");
  }
  const fs::path glb = dir / (scene.id + ".glb");
  scene.validate(glb.string());
  // The semantic mesh: every triangle with vertices of its own, in its object's colour.
  Scene sem;
  sem.id = scene.id;
  sem.triangles.reserve(scene.triangles.size());
  const bool normals = scene.normals.size() == scene.positions.size();
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const int id = scene.triangle_object[t];
    const uint32_t rgb = id == 0 ? 0u : colour_of(id);
    const Vec3f c(srgb_to_linear(static_cast<int>(rgb >> 16)),
                  srgb_to_linear(static_cast<int>((rgb >> 8) & 0xff)),
                  srgb_to_linear(static_cast<int>(rgb & 0xff)));
    const int base = static_cast<int>(sem.positions.size());
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(scene.triangles[t][k]);
      sem.positions.push_back(scene.positions[v]);
      if (normals) sem.normals.push_back(scene.normals[v]);
      sem.colors.push_back(c);
    }
    sem.triangles.emplace_back(base, base + 1, base + 2);
    sem.triangle_object.push_back(id);
  }
  std::string txt = std::string(kHm3dHeader) + "\n";
  for (const SceneObject& o : scene.objects) {
    txt += std::to_string(o.id) + "," + hex(colour_of(o.id)) + ",\"" + o.category + "\"," +
           std::to_string(o.room_id) + "\n";
  }
  // Encode everything before writing anything, so a bad scene leaves nothing behind.
  const std::string render = io_detail::encode_glb(scene, nullptr);
  const std::string semantic = io_detail::encode_glb(sem, nullptr);
  write_file_atomic(glb, render);
  write_file_atomic(dir / (scene.id + ".semantic.glb"), semantic);
  write_file_atomic(dir / (scene.id + ".semantic.txt"), txt);
}

}  // namespace beyond
