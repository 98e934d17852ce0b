#pragma once
/// @file Dataset folders with a manifest: selecting the scenes of one split.
#include <beyond/core/io.hpp>

#include <string>
#include <vector>

namespace beyond {

/// The scenes of `dir` (as list_scenes) whose manifest split is `split`; "all" (or a folder
/// without manifest.json, or a single scene file) returns every scene. An unknown split name
/// (no scene has it) is a UsageError naming the splits that exist. For a Habitat
/// *.scene_dataset_config.json the split is the first folder of a stage's path below the
/// config's folder (HM3D's train/, val/, minival/).
std::vector<fs::path> list_scenes_in_split(const fs::path& dir, const std::string& split);

}  // namespace beyond
