#pragma once
/// @file The HM3D scene layout (habitat-sim's reader, docs/real-buildings.md, datasets/README.md).
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

namespace beyond {

/// The HM3D layout (habitat-sim's reader, docs/real-buildings.md): <scene>.glb or
/// <scene>.basis.glb, <scene>.semantic.glb (each object's vertices in its own colour, stored as
/// the linear value of an 8-bit sRGB colour) and <scene>.semantic.txt (header line, then
/// `id,RRGGBB,"category",region`). load_scene reads it for a .glb whose semantic.txt is beside it
/// (and no beyond sidecar): geometry and objects from the semantic mesh, each object's room_id its
/// region; the colours become a neutral grey (the render mesh's textures are not read); a colour
/// the text does not list is an InputError naming the mesh, the triangle and the colour. A
/// semantic mesh whose objects are drawn in its texture (HM3D-Semantics v0.2) gives each
/// triangle the texel under its uv centroid.
fs::path hm3d_semantic_txt_for(const fs::path& glb);
fs::path hm3d_semantic_mesh_for(const fs::path& glb);  ///< <scene>.semantic.glb beside `glb`
Scene load_hm3d(const fs::path& glb);
/// The same with the semantic mesh and text named (a dataset config's semantic_asset and
/// semantic_descriptor_filename).
Scene load_hm3d(const fs::path& glb, const fs::path& semantic_glb, const fs::path& txt);
/// Writes <dir>/<id>.glb, <id>.semantic.glb and <id>.semantic.txt (each object coloured by its id;
/// structure black, HM3D's object 0). Room footprints, floors and doors have no place in the
/// layout and are not written.
void save_hm3d(const Scene& scene, const fs::path& dir);

}  // namespace beyond
