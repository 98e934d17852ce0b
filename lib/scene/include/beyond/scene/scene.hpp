#pragma once
/// @file The scene model every loader and the procedural generator produce.
/// Units are metres; Y is up; right-handed; forward is -Z (Habitat's convention).
#include <beyond/core/math.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

/// One annotated object instance. Id 0 is reserved for structure (walls, floor, ceiling).
struct SceneObject {
  int id = 0;            ///< > 0, unique within the scene
  std::string category;  ///< the scene's own category name (e.g. "chair", "refrigerator")
  std::string name;      ///< instance name, e.g. "chair_3"
  Aabb box;              ///< axis-aligned bounds of its triangles (metres)
  int room_id = -1;      ///< room it stands in, -1 if unknown
};

/// A room: a type and a footprint polygon in the XZ plane (counter-clockwise seen from +Y).
struct Room {
  int id = 0;
  std::string type;              ///< "bedroom", "bathroom", "kitchen", ...
  std::vector<Vec2f> footprint;  ///< (x, z) vertices
  int floor = 0;                 ///< index into Scene::floors
};

/// A storey: its floor height (Y of the walkable floor surface).
struct Floor {
  int index = 0;
  float y = 0.f;
  std::string name = {};  ///< the model's own name (an IfcBuildingStorey's); empty: none
};

/// A door opening between two rooms (or a room and outside, -1).
struct Door {
  int room_a = -1;
  int room_b = -1;
  Vec3f center = Vec3f::Zero();  ///< centre of the opening at floor height
  float width = 0.f;             ///< metres
  bool along_x = true;           ///< the opening spans the X axis (wall runs along X)
};

/// An RGB image a triangle's colour is read from (8-bit sRGB, rows top to bottom; texture
/// coordinate (0, 0) is the bottom-left corner, as assimp reports them, and both wrap around).
struct Texture {
  std::string name;  ///< where it came from or what it shows, e.g. "floor_oak"
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< width * height * 3 bytes
};

/// A triangle mesh with per-triangle object ids and the semantic tables.
struct Scene {
  std::string id;                ///< scene name (file stem), e.g. "house_00"
  std::vector<Vec3f> positions;  ///< vertex positions
  std::vector<Vec3f> normals;    ///< per-vertex normals (empty or positions.size())
  std::vector<Vec3f> colors;     ///< per-vertex linear RGB in [0,1] (empty or positions.size())
  std::vector<Vec2f> uvs;        ///< per-vertex texture coordinates (empty or positions.size())
  std::vector<Vec3i> triangles;  ///< vertex indices
  std::vector<int32_t> triangle_object;  ///< object id per triangle (0 = structure)
  std::vector<Texture> textures;
  /// Per triangle: the index of its texture in `textures` (its colour is the texel at its uvs,
  /// times its vertex colours when it has them), or -1 for none. Empty: no triangle is textured.
  std::vector<int32_t> triangle_texture;
  std::vector<SceneObject> objects;  ///< sorted by id
  std::vector<Room> rooms;
  std::vector<Floor> floors;
  std::vector<Door> doors;  ///< known for generated houses; may be empty
  /// Whether a surface with nothing above it (the open sky) can be walked on. True, as in
  /// Habitat, for scans and generated houses; false for a model whose objects come from its
  /// node names when those carry IFC classes (its roof tops are no floor), or when its sidecar
  /// says "open_sky_walkable": false. NavMesh::build leaves such surfaces out.
  bool open_sky_walkable = true;

  size_t num_triangles() const { return triangles.size(); }
  /// The object with this id, or nullptr.
  const SceneObject* object(int id) const;
  /// Bounds of all vertices.
  Aabb bounds() const;
  /// Recomputes each object's box from its triangles (objects with no triangles keep theirs).
  void recompute_object_boxes();
  /// Removes the triangles with drop[t] != 0 (drop has one entry per triangle), and the vertices
  /// only they used; the object table is kept. Returns how many triangles went.
  size_t remove_triangles(const std::vector<char>& drop);
  /// Checks internal consistency (sizes, index ranges, finite coordinates, object ids known);
  /// throws InputError naming `source` on the first problem.
  void validate(const std::string& source) const;
  /// The texture part of validate (triangle_texture's size and indices, uvs for textured
  /// triangles, each texture's size and UTF-8 name), for readers that need only that.
  void validate_textures(const std::string& source) const;
};

}  // namespace beyond
