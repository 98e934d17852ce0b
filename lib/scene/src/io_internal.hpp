#pragma once
/// @file Helpers shared by the scene io files (private to lib/scene).
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace Assimp {
class IOSystem;
}

namespace beyond::io_detail {

/// The double whose shortest decimal form is the shortest form that round-trips `v` as a float,
/// so JSON shows 0.95 rather than 0.949999988079071 and reading it back as float gives `v`.
double float_for_json(float v);

/// A mesh name -> object id pair as written to the sidecar's "mesh_objects".
using MeshObject = std::pair<std::string, int>;

/// Encodes the scene as a binary glTF 2.0 file (one mesh per object, "structure" for id 0);
/// `mesh_objects` receives the object meshes written. Throws Error on non-finite attributes.
std::string encode_glb(const Scene& scene, std::vector<MeshObject>* mesh_objects);

/// Encodes the beyond-semantic/1 sidecar (text with a trailing newline).
std::string encode_sidecar(const Scene& scene, const std::vector<MeshObject>& mesh_objects);

}  // namespace beyond::io_detail

namespace beyond::io_detail {

/// An sRGB value in [0, 1] (a display colour) to linear light, the IEC 61966-2-1 curve.
inline double srgb_to_linear_unit(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// load_mesh_assimp, and when `triangle_texture_rgb` is given, per triangle the colour (0xRRGGBB,
/// the texture's own 8-bit values) of its material's base-colour texture at the triangle's uv
/// centroid (nearest texel; -1 for a triangle without a texture). Throws InputError naming the
/// file and the material for a texture that cannot be read or decoded.
Scene load_assimp(const fs::path& path, std::vector<std::string>* names,
                  std::vector<int32_t>* triangle_name_index,
                  std::vector<std::string>* element_names, std::vector<int32_t>* triangle_element,
                  std::vector<int32_t>* element_parent, std::vector<int32_t>* triangle_texture_rgb,
                  bool keep_textures = false);

/// load_assimp of `file` as the importer opens it through `io` (which it takes over): a model
/// inside an archive (furniture.cpp). Errors name `display_name`. With `material_colors`, every
/// vertex is coloured by its mesh's material: the diffuse texture (read through `io` from beside
/// `file`, or by its file name alone there) at the vertex's uv, nearest texel, else the diffuse
/// colour (Kd), else white; both are display (sRGB) values, stored as linear. A texture that is
/// missing or cannot be decoded, and a vertex whose uv is not finite, get the diffuse colour.
Scene load_assimp_io(const std::string& file, std::unique_ptr<Assimp::IOSystem> io,
                     const std::string& display_name, bool material_colors = false);

/// A mesh read by our own PLY reader (assimp drops custom face properties).
struct PlyMesh {
  Scene scene;                       ///< positions, optional normals/colours, triangles
  std::vector<int32_t> face_object;  ///< per triangle: the face's object_id (fan-replicated)
  bool has_object_id = false;        ///< the face element has an "object_id" property
};

/// Reads an ascii, binary_little_endian or binary_big_endian PLY: vertex x y z (+ nx ny nz,
/// red green blue), face vertex_indices lists (fan-triangulated) and an optional integer face
/// property object_id. Throws InputError naming `path` on any malformed, truncated or
/// out-of-range content. Coordinates are returned as stored (no axis change).
PlyMesh read_ply(const fs::path& path);

/// Ours (x, y, z), Y-up, in the Z-up frame of Replica and MP3D files: (x, -z, y), the inverse of
/// the readers' (x, y, z) -> (x, z, -y).
Vec3f to_zup(const Vec3f& p);
/// A Z-up file's positions and normals in our Y-up frame: (x, y, z) -> (x, z, -y), a rotation.
void zup_to_yup(Scene& scene);
/// Throws Error unless the scene id can name files: not empty, not "." or "..", and none of
/// `forbidden` in it.
void check_scene_id(const Scene& scene, const char* forbidden = "/\\");
/// A binary little-endian PLY of the scene in that Z-up frame: vertex x y z (float) and red green
/// blue (uchar: the colours, or grey), faces as 3-index lists with an int object_id
/// (face_object[t] for triangle t), as habitat's Replica and MP3D semantic meshes are.
std::string encode_zup_ply(const Scene& scene, const std::vector<int32_t>& face_object);

/// One object of an HM3D <scene>.semantic.txt line `id,RRGGBB,"category",region`.
struct Hm3dObject {
  int id = 0;            ///< in [1, 2^31)
  std::string category;  ///< not empty, valid UTF-8 (it may hold commas)
  int region = -1;       ///< in [-1, 2^31)
};

/// Reads an HM3D <scene>.semantic.txt: the "HM3D Semantic Annotations" header, then one object
/// per line, keyed by its colour (never 000000, which is object 0). Ids and colours are unique.
/// Throws InputError naming `path` and the line on anything else.
std::map<uint32_t, Hm3dObject> read_hm3d_semantic_txt(const fs::path& path);

/// What an MP3D <scan>.house gives a scene (the records habitat-sim reads: L R C O).
struct Mp3dHouse {
  std::vector<Floor> floors;                 ///< levels in order (one at 0 when there are none)
  std::vector<Room> rooms;                   ///< regions; id = region index + 1
  std::vector<std::string> categories;       ///< by category index ('#' read as a space)
  std::vector<std::pair<int, int>> objects;  ///< (region index, category index) by object index,
                                             ///< each -1 or in range
};

/// Reads an MP3D .house file ("ASCII 1.1", then records; those habitat-sim skips are skipped).
/// Throws InputError naming `path` and the line on a short record, a field that is not a
/// number in range, or records numbered out of order.
Mp3dHouse read_mp3d_house(const fs::path& path);

}  // namespace beyond::io_detail
