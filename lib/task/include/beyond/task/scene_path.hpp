#pragma once
/// @file Where an episode's scene file is (habitat-lab's rule, docs/real-buildings.md).
#include <beyond/core/io.hpp>

#include <string>

namespace beyond {

/// Where an episode's scene is, as habitat-lab's dataset readers find it: a leading
/// "data/scene_datasets/" is stripped from the id, then the id is joined to scenes_dir (an
/// absolute id stays absolute). "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb" and
/// "data/scene_datasets/hm3d/val/..." are both scenes_dir/hm3d/val/....
fs::path scene_path(const fs::path& scenes_dir, const std::string& scene_id);

}  // namespace beyond
