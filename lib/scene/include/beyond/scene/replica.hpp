#pragma once
/// @file Writing the Replica layout (load_scene reads it: datasets/README.md, Layout B).
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

namespace beyond {

/// Writes <dir>/<id>/habitat/mesh_semantic.ply (binary little-endian, Z-up, vertex colours, a
/// per-face object_id) and info_semantic.json (classes, and objects with their boxes as Replica's
/// oriented boxes, unrotated). load_scene(<dir>/<id>) reads it back. The layout has no rooms,
/// floors or doors, and its reader keeps only objects that own triangles. Object ids above 10000
/// (habitat-sim's limit for Replica) are an Error.
void save_replica(const Scene& scene, const fs::path& dir);

}  // namespace beyond
