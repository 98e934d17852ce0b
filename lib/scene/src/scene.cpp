#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/scene.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace beyond {

const SceneObject* Scene::object(int oid) const {
  auto it = std::lower_bound(objects.begin(), objects.end(), oid,
                             [](const SceneObject& o, int v) { return o.id < v; });
  return it != objects.end() && it->id == oid ? &*it : nullptr;
}

Aabb Scene::bounds() const {
  Aabb b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

size_t Scene::remove_triangles(const std::vector<char>& drop) {
  if (drop.size() != triangles.size())
    throw UsageError("remove_triangles: " + std::to_string(drop.size()) + " flags for " +
                     std::to_string(triangles.size()) + " triangles");
  std::vector<int> keep_vertex(positions.size(), -1);
  size_t out = 0;
  const bool per_tri_object = triangle_object.size() == triangles.size();
  const bool per_tri_texture = triangle_texture.size() == triangles.size();
  for (size_t t = 0; t < triangles.size(); ++t) {
    if (drop[t]) continue;
    for (int k = 0; k < 3; ++k) keep_vertex[static_cast<size_t>(triangles[t][k])] = 0;
    triangles[out] = triangles[t];
    if (per_tri_object) triangle_object[out] = triangle_object[t];
    if (per_tri_texture) triangle_texture[out] = triangle_texture[t];
    ++out;
  }
  const size_t removed = triangles.size() - out;
  if (removed == 0) return 0;
  triangles.resize(out);
  if (per_tri_object) triangle_object.resize(out);
  if (per_tri_texture) triangle_texture.resize(out);
  // Vertices in their old order, renumbered.
  int next = 0;
  for (size_t v = 0; v < positions.size(); ++v)
    if (keep_vertex[v] == 0) keep_vertex[v] = next++;
  auto compact = [&](auto& attr) {
    if (attr.size() != positions.size()) return;
    size_t w = 0;
    for (size_t v = 0; v < attr.size(); ++v)
      if (keep_vertex[v] >= 0) attr[w++] = attr[v];
    attr.resize(w);
  };
  compact(normals);
  compact(colors);
  compact(uvs);
  compact(positions);
  for (Vec3i& tri : triangles)
    for (int k = 0; k < 3; ++k) tri[k] = keep_vertex[static_cast<size_t>(tri[k])];
  return removed;
}

void Scene::recompute_object_boxes() {
  std::vector<Aabb> boxes(objects.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    const int oid = triangle_object[t];
    if (oid == 0) continue;
    auto it = std::lower_bound(objects.begin(), objects.end(), oid,
                               [](const SceneObject& o, int v) { return o.id < v; });
    if (it == objects.end() || it->id != oid) continue;
    Aabb& b = boxes[static_cast<size_t>(it - objects.begin())];
    for (int k = 0; k < 3; ++k) b.extend(positions[static_cast<size_t>(triangles[t][k])]);
  }
  for (size_t i = 0; i < objects.size(); ++i)
    if (!boxes[i].empty()) objects[i].box = boxes[i];
}

void Scene::validate(const std::string& source) const {
  const size_t nv = positions.size();
  if (nv == 0 || triangles.empty()) throw InputError(source, "mesh", "has no triangles");
  auto check_size = [&](size_t n, const char* what) {
    if (n != 0 && n != nv)
      throw InputError(
          source, what,
          "has " + std::to_string(n) + " entries for " + std::to_string(nv) + " vertices");
  };
  check_size(normals.size(), "normals");
  check_size(colors.size(), "colors");
  check_size(uvs.size(), "uvs");
  for (size_t i = 0; i < nv; ++i)
    if (!positions[i].allFinite())
      throw InputError(source, "vertex " + std::to_string(i), "coordinate is not a finite number");
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles[t][k] < 0 || static_cast<size_t>(triangles[t][k]) >= nv)
        throw InputError(source, "triangle " + std::to_string(t), "vertex index out of range");
  if (triangle_object.size() != triangles.size())
    throw InputError(source, "triangle_object", "size differs from the triangle count");
  validate_textures(source);
  std::unordered_set<int> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    if (o.id <= 0) throw InputError(source, "objects[" + std::to_string(i) + "].id", "must be > 0");
    if (!ids.insert(o.id).second)
      throw InputError(source, "objects[" + std::to_string(i) + "].id",
                       "duplicate id " + std::to_string(o.id));
    if (i > 0 && objects[i - 1].id > o.id) throw InputError(source, "objects", "not sorted by id");
    if (o.category.empty())
      throw InputError(source, "objects[" + std::to_string(i) + "].category", "is empty");
    // Names end up in JSON files (sidecars, episodes, result lines), which hold UTF-8 only.
    if (!is_valid_utf8(o.category))
      throw InputError(source, "objects[" + std::to_string(i) + "].category", "is not UTF-8");
    if (!is_valid_utf8(o.name))
      throw InputError(source, "objects[" + std::to_string(i) + "].name", "is not UTF-8");
  }
  for (size_t i = 0; i < rooms.size(); ++i)
    if (!is_valid_utf8(rooms[i].type))
      throw InputError(source, "rooms[" + std::to_string(i) + "].type", "is not UTF-8");
  if (!is_valid_utf8(id)) throw InputError(source, "id", "is not UTF-8");
  for (size_t t = 0; t < triangle_object.size(); ++t) {
    const int oid = triangle_object[t];
    if (oid != 0 && !ids.count(oid))
      throw InputError(source, "triangle " + std::to_string(t),
                       "names unknown object id " + std::to_string(oid));
  }
}

void Scene::validate_textures(const std::string& source) const {
  if (!triangle_texture.empty()) {
    if (triangle_texture.size() != triangles.size())
      throw InputError(source, "triangle_texture", "size differs from the triangle count");
    if (uvs.size() != positions.size())
      throw InputError(source, "uvs", "textured triangles need texture coordinates");
    for (size_t t = 0; t < triangle_texture.size(); ++t)
      if (triangle_texture[t] < -1 || triangle_texture[t] >= static_cast<int32_t>(textures.size()))
        throw InputError(source, "triangle " + std::to_string(t), "texture index out of range");
  }
  for (size_t i = 0; i < textures.size(); ++i) {
    const Texture& x = textures[i];
    if (x.width <= 0 || x.height <= 0 || x.width > 16384 || x.height > 16384 ||
        x.rgb.size() != static_cast<size_t>(x.width) * static_cast<size_t>(x.height) * 3)
      throw InputError(source, "textures[" + std::to_string(i) + "]",
                       "size does not match its width and height (1-16384 each)");
    if (!is_valid_utf8(x.name))
      throw InputError(source, "textures[" + std::to_string(i) + "].name", "is not UTF-8");
  }
}

}  // namespace beyond
