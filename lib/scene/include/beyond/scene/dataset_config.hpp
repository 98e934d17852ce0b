#pragma once
/// @file Habitat's `*.scene_dataset_config.json`: which stage files a dataset has and where each
/// one's semantic files are (docs/real-buildings.md, "*.scene_dataset_config.json").
#include <beyond/core/io.hpp>

#include <string>
#include <vector>

namespace beyond {

/// One stage's files, as a dataset config names them. An empty path: the config names none, and
/// load_scene finds the file by the layout's own naming (<scene>.semantic.txt, <scan>.house).
struct StageAssets {
  fs::path render_asset;
  fs::path semantic_asset;       ///< HM3D <scene>.semantic.glb, MP3D <scan>_semantic.ply
  fs::path semantic_descriptor;  ///< HM3D <scene>.semantic.txt, MP3D <scan>.house
  fs::path nav_asset;            ///< Habitat's prebuilt navmesh (not read: beyond builds its own)
  bool has_semantic_textures = false;
};

/// The stages of a scene dataset config. What is read: `stages.paths` (extension -> list of glob
/// patterns relative to the config's folder; a ".json" key lists stage config files, each with
/// its own `render_asset`, relative to it, and attributes), and the stage attributes
/// `render_asset`, `semantic_asset`, `semantic_descriptor_filename`, `nav_asset` and
/// `has_semantic_textures`, from `stages.default_attributes` under each stage config's own.
/// `%%CONFIG_NAME_AS_ASSET_FILENAME%%` in a value is the stage file's name without its last two
/// extensions (TEEsavR23oF.basis.glb -> TEEsavR23oF), in the stage file's folder. Not read:
/// objects, articulated objects, lights, scene instances, inline `configs`, `up`/`front`.
class SceneDatasetConfig {
 public:
  /// Reads and checks `file`; InputError naming the file and the field on bad input.
  static SceneDatasetConfig read(const fs::path& file);

  const fs::path& file() const { return file_; }
  /// The config's folder, which its stage patterns are relative to.
  fs::path folder() const { return file_.parent_path(); }
  /// Every stage file the patterns match (for a ".json" stage config, its render asset),
  /// absolute, sorted, each once. InputError when none matches.
  const std::vector<fs::path>& stage_files() const { return stage_files_; }
  /// The files of the stage whose render asset is `render_asset`: a stage config's own
  /// attributes over the defaults, or the defaults alone for any other file (as habitat-sim makes
  /// a stage it was not told of).
  StageAssets assets_for(const fs::path& render_asset) const;

  /// True when the name ends in ".scene_dataset_config.json".
  static bool is_config_file(const fs::path& p);

 private:
  struct Attributes {
    std::string render_asset, semantic_asset, semantic_descriptor, nav_asset;
    int has_semantic_textures = -1;  ///< -1: not given
  };
  struct ConfiguredStage {
    fs::path render_asset;  ///< absolute
    Attributes attributes;
  };
  static Attributes read_attributes(const json& j, const std::string& file,
                                    const std::string& path);
  StageAssets resolve(const fs::path& render_asset, const Attributes& own) const;

  fs::path file_;
  Attributes defaults_;
  std::vector<ConfiguredStage> configured_;
  std::vector<fs::path> stage_files_;
};

}  // namespace beyond
