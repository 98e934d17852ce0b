#pragma once
/// @file The MP3D scene layout (habitat-sim's reader, docs/real-buildings.md, datasets/README.md).
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

namespace beyond {

/// The MP3D layout: <scan>.glb (the render mesh), <scan>_semantic.ply (Z-up; a per-face object_id,
/// the house file's object index or -1) and <scan>.house (`ASCII 1.1`; the L, R, C and O records
/// habitat-sim reads). load_scene reads it for a .glb whose .house is beside it (and no beyond
/// sidecar): geometry and objects from the semantic PLY; object k is id k + 1, its category the
/// mpcat40 name ('#' read as a space); region r is room r + 1, its type Matterport's name for its
/// label, its footprint its box; level l is floor l at its box's bottom. A face whose object_id
/// the house does not have is an InputError naming the PLY, the face and the house file.
fs::path mp3d_house_for(const fs::path& glb);
fs::path mp3d_semantic_ply_for(const fs::path& glb);  ///< <scan>_semantic.ply beside `glb`
Scene load_mp3d(const fs::path& glb);
/// The same with the semantic PLY and house file named (a dataset config's semantic_asset and
/// semantic_descriptor_filename).
Scene load_mp3d(const fs::path& glb, const fs::path& semantic_ply, const fs::path& house);
/// Writes <dir>/<id>.glb (Z-up, as MP3D's are), <id>_semantic.ply and <id>.house: objects, rooms
/// and floors in their order (ids renumbered from 1 on reading), each category in both name
/// fields with spaces as '#', room types as Matterport's labels (`z`, other room, for a type it
/// has none for), rooms as their boxes. Doors and open_sky_walkable have no place in it.
void save_mp3d(const Scene& scene, const fs::path& dir);

}  // namespace beyond
