#pragma once
/// @file Loading and saving scenes. Supported layouts (see datasets/README.md):
///  - any mesh assimp reads (glb, gltf, obj, ply, ...) + optional sidecar "<stem>.semantic.json";
///  - Replica layout: a folder with mesh_semantic.ply (per-face object_id) + info_semantic.json.
#include <beyond/core/io.hpp>
#include <beyond/scene/scene.hpp>

namespace beyond {

class NamePatternTable;
struct NamedElement;
struct StageAssets;

/// What load_scene does with the door leaves a sidecar-less model's names identify (NameKind::Door;
/// IFC models draw them closed): Open (the default) leaves them out, so that the openings are
/// passable; AsModelled keeps them as the model has them; Closed keeps them and fills each door
/// element's bounding box with a solid box, so that no door is passable however it is drawn.
enum class DoorMode { Open, Closed, AsModelled };
const char* to_string(DoorMode mode);
/// "open", "closed" or "as-modelled"; anything else throws UsageError naming `option`.
DoorMode door_mode_from_string(const std::string& text, const std::string& option = "--doors");

struct LoadOptions {
  bool require_semantics = false;  ///< fail if no semantic annotation is found
  /// A mesh without a sidecar gets its objects from its node names (name_patterns.hpp), by this
  /// table (nullptr: the built-in one). Off: every triangle is structure.
  bool objects_from_names = true;
  const NamePatternTable* name_patterns = nullptr;
  /// With objects from names: leave out the triangles of elements the table calls `ignore`
  /// (IFC terrain, voids, room volumes), so that the ground around a building is not walkable.
  bool drop_ignored = true;
  /// With objects from names: the door leaves (see DoorMode).
  DoorMode doors = DoorMode::Open;
  /// When set, receives what each named element was taken for (scene-stats --explain); left
  /// empty for a scene whose objects come from a sidecar or a Replica folder.
  std::vector<NamedElement>* named_elements = nullptr;
  /// The semantic files a scene dataset config names for this mesh (dataset_config.hpp); null,
  /// or an empty path in it: the layout's own naming (<scene>.semantic.txt, <scan>.house).
  const StageAssets* stage = nullptr;
};

/// Loads a scene from a mesh file or a Replica-layout folder. Throws InputError on bad input.
Scene load_scene(const fs::path& path, const LoadOptions& options = {});

/// How a run (gen-episodes, eval) loads the meshes that have no sidecar: `--doors` and
/// `--name-patterns`. A run evaluates the scenes its episodes were generated on only when both
/// commands are given the same choice.
struct SceneLoadChoice {
  DoorMode doors = DoorMode::Open;
  /// A beyond-name-patterns/1 file, tried before the built-in table; empty: the built-in table.
  fs::path name_patterns;
  /// A Habitat *.scene_dataset_config.json naming each stage's semantic files; empty: none.
  fs::path dataset_config;
  /// Null for the defaults, so that what was written before these options existed (run
  /// fingerprints, summary.json) is unchanged; else the door mode and each file given (absolute)
  /// with an FNV-1a hash of its bytes (an edited table or config is another choice).
  json to_json() const;
  /// What to_json wrote (null: the defaults); errors name `source` and the field.
  static SceneLoadChoice from_json(const json& j, const std::string& source);
};

/// load_scene for a run: `choice`'s doors, dataset config and `patterns`, the table made once per
/// run from choice.name_patterns (NamePatternTable::user_then_builtin); named_elements as in
/// LoadOptions.
Scene load_scene(const fs::path& path, const SceneLoadChoice& choice,
                 const NamePatternTable& patterns,
                 std::vector<NamedElement>* named_elements = nullptr);
/// The same for one scene: the table is made here (a command that loads many scenes makes it
/// once and passes it).
Scene load_scene(const fs::path& path, const SceneLoadChoice& choice);

/// Loads only the geometry through assimp (all meshes flattened, world transforms applied,
/// triangulated). Object ids are left at 0. triangle_name_index receives, per triangle, the index
/// into `names` of the assimp mesh (or, for an unnamed mesh, node) name it came from;
/// triangle_element the index into `element_names` of the element it belongs to: the nearest
/// node, its own or an ancestor, whose name is not anonymous (is_anonymous_node_name), one entry
/// per such node; element_parent each element's nearest such ancestor (an element too), or -1.
/// With `keep_textures`, each material's base-colour (else diffuse) texture (embedded, or the
/// file it names beside the mesh) becomes one of Scene::textures, and the material's triangles
/// whose mesh has texture coordinates point at it. When a texture cannot be read or decoded, the
/// scene keeps no textures (its vertex colours draw it); one over 16384 texels a side is left out.
Scene load_mesh_assimp(const fs::path& path, std::vector<std::string>* names = nullptr,
                       std::vector<int32_t>* triangle_name_index = nullptr,
                       std::vector<std::string>* element_names = nullptr,
                       std::vector<int32_t>* triangle_element = nullptr,
                       std::vector<int32_t>* element_parent = nullptr, bool keep_textures = false);

/// Applies a sidecar file to a geometry-only scene (object ids per triangle, tables).
void apply_sidecar(Scene& scene, const fs::path& sidecar_path,
                   const std::vector<std::string>& names,
                   const std::vector<int32_t>& triangle_name_index);

/// Writes "<dir>/<scene.id>.glb" and "<dir>/<scene.id>.semantic.json" atomically.
/// Output bytes depend only on the scene (deterministic).
void save_scene(const Scene& scene, const fs::path& dir);

/// The sidecar path for a mesh path: "<dir>/<stem>.semantic.json".
fs::path sidecar_path_for(const fs::path& mesh_path);

/// Lists the scenes in a dataset folder, sorted by id: a manifest.json; else every mesh file
/// (.glb .gltf .obj .ply .fbx .dae .stl .off .ifc) with a sidecar; else Replica-layout subfolders,
/// or the folder itself; else every mesh file (models whose objects come from their node names),
/// but the semantic meshes of HM3D and MP3D (<scene>.semantic.glb, <scene>_semantic.ply).
/// One scene per file stem, by the extension order above. A single file is itself.
std::vector<fs::path> list_scenes(const fs::path& dataset_dir);

}  // namespace beyond
