#pragma once
/// @file Subcommand registry. Each cli/cmd_*.cpp registers itself with BEYOND_COMMAND; the
/// setup function declares the subcommand's options and returns the function that runs it.
#include <CLI/CLI.hpp>
#include <beyond/core/error.hpp>
#include <beyond/scene/dataset_config.hpp>
#include <beyond/scene/io.hpp>

#include <functional>
#include <string>

namespace beyond::cli {

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

bool register_command(const char* name, const char* description, Setup setup);

/// --doors and --name-patterns, for the commands that load scenes (beyond::SceneLoadChoice).
struct SceneLoadArgs {
  std::string doors = "open";
  std::string name_patterns;
  std::string dataset_config;
  SceneLoadChoice choice() const {
    return {door_mode_from_string(doors), name_patterns, dataset_config};
  }
  /// choice() for a command given `scenes`: a *.scene_dataset_config.json there is the config
  /// (a different --scene-dataset-config beside it is a UsageError).
  SceneLoadChoice choice_for(const std::string& scenes) const;
};

inline SceneLoadChoice SceneLoadArgs::choice_for(const std::string& scenes) const {
  SceneLoadChoice c = choice();
  if (!SceneDatasetConfig::is_config_file(scenes)) return c;
  const fs::path given = fs::absolute(scenes).lexically_normal();
  if (!c.dataset_config.empty() && fs::absolute(c.dataset_config).lexically_normal() != given)
    throw UsageError("--scene-dataset-config " + dataset_config + " is not " + scenes +
                     ", the config the scenes come from");
  c.dataset_config = given;
  return c;
}
inline void add_scene_load_options(CLI::App& sub, SceneLoadArgs& a) {
  sub.add_option("--doors", a.doors,
                 "Door leaves of a model without a sidecar (IFC: drawn closed): open leaves them "
                 "out, closed fills each door's bounds, as-modelled keeps them")
      ->check(CLI::IsMember({"open", "closed", "as-modelled"}))
      ->capture_default_str();
  sub.add_option("--name-patterns", a.name_patterns,
                 "For meshes without a sidecar: name rules (beyond-name-patterns/1 JSON) tried "
                 "before the built-in ones (lib/scene/data/name_patterns.json)");
  sub.add_option("--scene-dataset-config", a.dataset_config,
                 "A Habitat *.scene_dataset_config.json naming each stage's semantic files "
                 "(semantic_asset, semantic_descriptor_filename); default: each layout's own "
                 "file names");
}

}  // namespace beyond::cli

#define BEYOND_COMMAND(ident, name, description, setup) \
  static const bool beyond_cmd_##ident = ::beyond::cli::register_command(name, description, setup)
