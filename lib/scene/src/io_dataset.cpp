/// load_scene and list_scenes: layout detection, the Replica layout, dataset folders.
#include "io_internal.hpp"
#include "procgen_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/text.hpp>
#include <beyond/scene/dataset_config.hpp>
#include <beyond/scene/hm3d.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/mp3d.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace beyond {

namespace {

constexpr const char* kReplicaMesh = "mesh_semantic.ply";
constexpr const char* kReplicaInfo = "info_semantic.json";

/// Mesh extensions looked for in dataset folders, in order of preference.
const std::vector<std::string>& mesh_extensions() {
  static const std::vector<std::string> exts = {".glb", ".gltf", ".obj", ".ply", ".fbx",
                                                ".dae", ".stl",  ".off", ".ifc"};
  return exts;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

/// The folder holding mesh_semantic.ply for a Replica scene folder: the folder itself or its
/// "habitat" subfolder (the layout Replica ships); empty if neither.
fs::path replica_folder(const fs::path& dir) {
  if (is_file(dir / kReplicaMesh)) return dir;
  if (is_file(dir / "habitat" / kReplicaMesh)) return dir / "habitat";
  return {};
}

/// The folder's own name, ignoring a trailing separator and a "habitat" subfolder.
std::string replica_scene_id(const fs::path& folder) {
  fs::path p = fs::absolute(folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename() == "habitat" && p.has_parent_path()) p = p.parent_path();
  return p.filename().string();
}

/// An MP3D or HM3D scene for a .glb without our sidecar: the semantic files `stage` names, else
/// <scan>.house + <scan>_semantic.ply, else <scene>.semantic.txt + <scene>.semantic.glb beside
/// it. Nothing (the mesh is read alone) when there is no descriptor, or one of a kind not read
/// (Gibson's .scn).
std::optional<Scene> load_habitat_layout(const fs::path& glb, const StageAssets* stage) {
  if (stage && !stage->semantic_descriptor.empty()) {
    const fs::path& d = stage->semantic_descriptor;
    if (!is_file(d)) return std::nullopt;  // habitat-sim, too, goes on without semantics
    const std::string ext = lower_ascii(d.extension().string());
    if (ext == ".house")
      return load_mp3d(
          glb, stage->semantic_asset.empty() ? mp3d_semantic_ply_for(glb) : stage->semantic_asset,
          d);
    if (ext == ".txt")
      return load_hm3d(
          glb, stage->semantic_asset.empty() ? hm3d_semantic_mesh_for(glb) : stage->semantic_asset,
          d);
    log_warn(d.string() + ": semantic descriptors of this kind are not read; " +
             glb.filename().string() + " is loaded without them");
    return std::nullopt;
  }
  if (is_file(mp3d_house_for(glb))) return load_mp3d(glb);
  if (is_file(hm3d_semantic_txt_for(glb))) return load_hm3d(glb);
  return std::nullopt;
}

/// An IFC model's storeys (its IfcBuildingStorey nodes), bottom up: each one's floor is the 5 cm
/// height band holding most of the up-facing area of its slabs (IfcSlab elements below it; of all
/// its structure when it has none), at that band's area-weighted height. Empty without storey
/// nodes, or when none has an up-facing surface.
std::vector<Floor> ifc_storey_floors(const Scene& scene, const std::vector<std::string>& elements,
                                     const std::vector<int32_t>& parents,
                                     const std::vector<int32_t>& tri_elements,
                                     const std::vector<NameKind>& kinds) {
  constexpr float kBand = 0.05f;
  std::vector<int> storey_of(elements.size(), -1);
  std::vector<char> slab(elements.size(), 0);
  std::vector<std::string> names;
  for (size_t e = 0; e < elements.size(); ++e) {
    const NodeName n = parse_node_name(elements[e]);
    slab[e] = n.ifc_class == "IfcSlab";
    if (n.ifc_class == "IfcBuildingStorey") {
      storey_of[e] = static_cast<int>(names.size());
      names.push_back(n.element);
    }
  }
  if (names.empty()) return {};
  // Parents come before their children (assimp's depth-first order); walk up where they do not.
  for (size_t e = 0; e < elements.size(); ++e)
    for (int32_t k = parents[e]; storey_of[e] < 0 && k >= 0; k = parents[static_cast<size_t>(k)])
      storey_of[e] = storey_of[static_cast<size_t>(k)];
  // Per storey and band: (area, area * height), of slabs [0] and of any structure [1].
  std::vector<std::array<std::map<int, std::pair<double, double>>, 2>> bands(names.size());
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const int32_t e = tri_elements[t];
    if (e < 0 || storey_of[static_cast<size_t>(e)] < 0) continue;
    if (kinds[t] != NameKind::Structure && kinds[t] != NameKind::Unmatched) continue;
    const auto& tri = scene.triangles[t];
    const Vec3f& a = scene.positions[static_cast<size_t>(tri[0])];
    const Vec3f n = (scene.positions[static_cast<size_t>(tri[1])] - a)
                        .cross(scene.positions[static_cast<size_t>(tri[2])] - a);
    const double area = 0.5 * static_cast<double>(n.norm());
    if (area <= 0 || n.y() < 0.9f * n.norm()) continue;
    const double y = (a.y() + scene.positions[static_cast<size_t>(tri[1])].y() +
                      scene.positions[static_cast<size_t>(tri[2])].y()) /
                     3.0;
    const int band = static_cast<int>(std::floor(y / kBand));
    auto& s = bands[static_cast<size_t>(storey_of[static_cast<size_t>(e)])];
    for (int k = slab[static_cast<size_t>(e)] ? 0 : 1; k < 2; ++k) {
      s[static_cast<size_t>(k)][band].first += area;
      s[static_cast<size_t>(k)][band].second += area * y;
    }
  }
  std::vector<Floor> floors;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& pick = bands[i][0].empty() ? bands[i][1] : bands[i][0];
    if (pick.empty()) continue;
    const auto best = std::max_element(pick.begin(), pick.end(), [](const auto& x, const auto& y) {
      return x.second.first < y.second.first;
    });
    floors.push_back({0, static_cast<float>(best->second.second / best->second.first), names[i]});
  }
  std::stable_sort(floors.begin(), floors.end(),
                   [](const Floor& x, const Floor& y) { return x.y < y.y; });
  for (size_t i = 0; i < floors.size(); ++i) floors[i].index = static_cast<int>(i);
  return floors;
}

Scene load_replica(const fs::path& folder) {
  const fs::path ply_path = folder / kReplicaMesh;
  const fs::path info_path = folder / kReplicaInfo;
  io_detail::PlyMesh ply = io_detail::read_ply(ply_path);
  if (!ply.has_object_id)
    throw InputError(ply_path.string(), "element face", "has no object_id property");

  const json j = read_json(info_path);
  const JsonField root(j, info_path.string());
  std::map<int64_t, std::string> class_names;
  if (root.has("classes")) {
    const JsonField classes = root["classes"];
    for (size_t i = 0; i < classes.size(); ++i)
      class_names[classes[i]["id"].as_int()] = classes[i]["name"].as_string();
  }
  std::map<int, SceneObject> objects;
  const JsonField objs = root["objects"];
  for (size_t i = 0; i < objs.size(); ++i) {
    const JsonField o = objs[i];
    const int64_t id = o["id"].as_int();
    if (id < 0 || id > std::numeric_limits<int32_t>::max()) o["id"].fail("out of range");
    SceneObject obj;
    obj.id = static_cast<int>(id);
    if (o.has("class_name") && !o.value()["class_name"].is_null()) {
      obj.category = o["class_name"].as_string();
    } else {
      const int64_t cid = o["class_id"].as_int();
      const auto it = class_names.find(cid);
      if (it == class_names.end())
        o["class_id"].fail("class id " + std::to_string(cid) + " is not in \"classes\"");
      obj.category = it->second;
    }
    if (obj.category.empty()) obj.category = "unknown";
    obj.name = obj.category + "_" + std::to_string(obj.id);
    if (!objects.emplace(obj.id, obj).second)
      o["id"].fail("duplicate object id " + std::to_string(obj.id));
  }

  Scene scene = std::move(ply.scene);
  scene.id = replica_scene_id(folder);
  // Replica is Z-up: (x, y, z) -> (x, z, -y) gives Y-up, right-handed.
  io_detail::zup_to_yup(scene);

  // Replica's id 0 is unlabelled surface: structure in our model. Only objects that own
  // triangles are kept (an object without geometry cannot be seen or reached).
  std::set<int> used;
  for (size_t t = 0; t < ply.face_object.size(); ++t) {
    const int oid = ply.face_object[t];
    if (oid == 0) continue;
    if (oid < 0 || !objects.count(oid))
      throw InputError(ply_path.string(), "face object_id",
                       "object id " + std::to_string(oid) + " (triangle " + std::to_string(t) +
                           ") is not in " + info_path.string());
    used.insert(oid);
  }
  scene.triangle_object = std::move(ply.face_object);
  for (int oid : used) scene.objects.push_back(objects.at(oid));
  scene.recompute_object_boxes();
  scene.validate(ply_path.string());
  return scene;
}

/// The mesh file for scene `id` in `dir` (first existing extension), or a Replica folder.
std::optional<fs::path> find_scene_file(const fs::path& dir, const std::string& id) {
  for (const auto& ext : mesh_extensions())
    if (is_file(dir / (id + ext))) return dir / (id + ext);
  if (is_dir(dir / id) && !replica_folder(dir / id).empty()) return dir / id;
  return std::nullopt;
}

std::vector<fs::path> scenes_from_manifest(const fs::path& dir, const fs::path& manifest) {
  const json j = read_json(manifest);
  const JsonField root(j, manifest.string());
  const JsonField scenes = root["scenes"];
  if (!scenes.value().is_array()) scenes.fail("expected an array");
  std::map<std::string, fs::path> found;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const JsonField idf = scenes[i]["id"];
    const std::string id = idf.as_string();
    if (id.empty() || id.find_first_of("/\\") != std::string::npos) idf.fail("invalid scene id");
    const auto file = find_scene_file(dir, id);
    if (!file) idf.fail("no mesh file " + (dir / (id + ".glb")).string() + " (or other format)");
    if (!found.emplace(id, *file).second) idf.fail("duplicate scene id '" + id + "'");
  }
  if (found.empty()) scenes.fail("lists no scenes");
  std::vector<fs::path> out;
  for (const auto& [id, p] : found) out.push_back(p);
  return out;
}

}  // namespace

Scene load_scene(const fs::path& path, const LoadOptions& options) {
  if (options.named_elements) options.named_elements->clear();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "", "file not found");
  if (is_dir(path)) {
    const fs::path folder = replica_folder(path);
    if (folder.empty())
      throw InputError(path.string(), "",
                       "is a folder without " + std::string(kReplicaMesh) +
                           " (pass a mesh file, a Replica scene folder, or use a dataset command)");
    return load_replica(folder);
  }
  // Habitat's layouts: a .glb without our sidecar, with an MP3D house file or an HM3D semantic
  // text beside it, or the files a dataset config names for it.
  if (lower_ascii(path.extension().string()) == ".glb" && !is_file(sidecar_path_for(path))) {
    std::optional<Scene> habitat = load_habitat_layout(path, options.stage);
    if (habitat) {
      habitat->validate(path.string());
      if (options.require_semantics && habitat->objects.empty())
        throw InputError(path.string(), "", "its semantic descriptor lists no objects");
      return std::move(*habitat);
    }
  }
  std::vector<std::string> names, elements;
  std::vector<int32_t> tri_names, tri_elements, element_parents;
  // A mesh with our sidecar keeps its textures (ours are the generated houses'; the renderer
  // samples them); other meshes are read for their geometry and names only.
  const fs::path sidecar = sidecar_path_for(path);
  Scene scene = load_mesh_assimp(path, &names, &tri_names, &elements, &tri_elements,
                                 &element_parents, is_file(sidecar));
  scene.id = path.stem().string();
  if (is_file(sidecar)) {
    apply_sidecar(scene, sidecar, names, tri_names);
  } else {
    if (options.objects_from_names) {
      std::vector<NameKind> kinds;
      std::vector<NamedElement> found = objects_from_names(
          scene, elements, element_parents, tri_elements,
          options.name_patterns ? *options.name_patterns : NamePatternTable::builtin(), &kinds);
      // Closed doors: each door element's bounds, filled once the triangles are settled.
      std::map<int32_t, Aabb> door_boxes;
      if (options.doors == DoorMode::Closed)
        for (size_t t = 0; t < kinds.size(); ++t)
          if (kinds[t] == NameKind::Door)
            for (int k = 0; k < 3; ++k)
              door_boxes[tri_elements[t]].extend(
                  scene.positions[static_cast<size_t>(scene.triangles[t][k])]);
      scene.floors = ifc_storey_floors(scene, elements, element_parents, tri_elements, kinds);
      std::vector<char> drop(kinds.size());
      for (size_t t = 0; t < kinds.size(); ++t)
        drop[t] = (options.drop_ignored && kinds[t] == NameKind::Ignore) ||
                  (options.doors == DoorMode::Open && kinds[t] == NameKind::Door);
      scene.remove_triangles(drop);
      procgen::MeshOut out(scene);
      for (const auto& [element, box] : door_boxes) out.box(box, Vec3f(0.5f, 0.5f, 0.5f), 0);
      // An IFC model draws its roofs (and its site, left out above): their tops are no floor.
      for (const std::string& e : elements)
        if (!parse_node_name(e).ifc_class.empty()) scene.open_sky_walkable = false;
      if (options.named_elements) *options.named_elements = std::move(found);
    }
    if (options.require_semantics && scene.objects.empty())
      throw InputError(path.string(), "",
                       "no semantic sidecar " + sidecar.string() +
                           " and no node name that the name patterns call an object");
  }
  scene.validate(path.string());
  return scene;
}

Scene load_scene(const fs::path& path, const SceneLoadChoice& choice,
                 const NamePatternTable& patterns, std::vector<NamedElement>* named_elements) {
  LoadOptions lo;
  lo.doors = choice.doors;
  lo.name_patterns = &patterns;
  lo.named_elements = named_elements;
  StageAssets stage;
  if (!choice.dataset_config.empty()) {
    stage = SceneDatasetConfig::read(choice.dataset_config).assets_for(path);
    lo.stage = &stage;
  }
  return load_scene(path, lo);
}

Scene load_scene(const fs::path& path, const SceneLoadChoice& choice) {
  return load_scene(path, choice, NamePatternTable::user_then_builtin(choice.name_patterns));
}

json SceneLoadChoice::to_json() const {
  if (doors == DoorMode::Open && name_patterns.empty() && dataset_config.empty()) return nullptr;
  json j{{"doors", to_string(doors)}};
  auto file = [&j](const char* key, const fs::path& p) {
    if (p.empty()) return;
    j[key] = fs::absolute(p).lexically_normal().string();
    j[std::string(key) + "_fnv1a"] = hex_digits(fnv1a64(read_file(p)));
  };
  file("name_patterns", name_patterns);
  file("dataset_config", dataset_config);
  return j;
}

SceneLoadChoice SceneLoadChoice::from_json(const json& j, const std::string& source) {
  SceneLoadChoice c;
  if (j.is_null()) return c;
  if (!j.is_object()) throw InputError(source, "scene_load", "must be an object");
  const JsonField fields(j, source, "scene_load");
  if (const std::string doors = fields.get_or<std::string>("doors", ""); !doors.empty()) {
    try {
      c.doors = door_mode_from_string(doors, "doors");
    } catch (const UsageError& e) {
      throw InputError(source, "scene_load.doors", e.what());
    }
  }
  c.name_patterns = fields.get_or<std::string>("name_patterns", "");
  c.dataset_config = fields.get_or<std::string>("dataset_config", "");
  return c;
}

const char* to_string(DoorMode mode) {
  switch (mode) {
    case DoorMode::Open:
      return "open";
    case DoorMode::Closed:
      return "closed";
    case DoorMode::AsModelled:
      return "as-modelled";
  }
  return "?";
}

DoorMode door_mode_from_string(const std::string& text, const std::string& option) {
  for (const DoorMode m : {DoorMode::Open, DoorMode::Closed, DoorMode::AsModelled})
    if (text == to_string(m)) return m;
  throw UsageError(option + ": \"" + text + "\" is not one of open, closed, as-modelled");
}

std::vector<fs::path> list_scenes(const fs::path& dataset_dir) {
  std::error_code ec;
  if (!fs::exists(dataset_dir, ec)) throw InputError(dataset_dir.string(), "", "not found");
  if (SceneDatasetConfig::is_config_file(dataset_dir))
    return SceneDatasetConfig::read(dataset_dir).stage_files();
  if (!is_dir(dataset_dir)) return {dataset_dir};  // a single scene file
  const fs::path manifest = dataset_dir / "manifest.json";
  if (is_file(manifest)) return scenes_from_manifest(dataset_dir, manifest);

  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dataset_dir, ec)) entries.push_back(e.path());
  if (ec) throw InputError(dataset_dir.string(), "", "cannot list folder: " + ec.message());
  std::sort(entries.begin(), entries.end());

  // Mesh files with a sidecar; one per stem, by extension preference.
  std::map<std::string, fs::path> meshes;
  for (const auto& ext : mesh_extensions())
    for (const auto& p : entries)
      if (is_file(p) && lower_ascii(p.extension().string()) == ext && is_file(sidecar_path_for(p)))
        meshes.emplace(p.stem().string(), p);
  std::vector<fs::path> out;
  for (const auto& [id, p] : meshes) out.push_back(p);
  if (!out.empty()) return out;

  for (const auto& p : entries)
    if (is_dir(p) && !replica_folder(p).empty()) out.push_back(p);
  if (!out.empty()) return out;

  if (!replica_folder(dataset_dir).empty()) return {dataset_dir};
  // Models without sidecars (IFC exports, artist-made glb): objects from their node names. Not
  // the semantic meshes of the HM3D and MP3D layouts (<scene>.semantic.glb, <scene>_semantic.ply).
  auto semantic_mesh = [](const std::string& stem) {
    for (const char* end : {".semantic", "_semantic"})
      if (stem.size() > 9 && stem.compare(stem.size() - 9, 9, end) == 0) return true;
    return false;
  };
  // An HM3D scene's <scene>.basis.glb and <scene>.glb are one scene (the first, by name, is kept).
  for (const auto& ext : mesh_extensions())
    for (const auto& p : entries)
      if (is_file(p) && lower_ascii(p.extension().string()) == ext &&
          !semantic_mesh(p.stem().string())) {
        const bool hm3d = ext == ".glb" && is_file(hm3d_semantic_txt_for(p));
        meshes.emplace(hm3d ? hm3d_semantic_txt_for(p).stem().stem().string() : p.stem().string(),
                       p);
      }
  for (const auto& [id, p] : meshes) out.push_back(p);
  if (!out.empty()) return out;
  throw InputError(dataset_dir.string(), "",
                   "no scenes found (no manifest.json, no mesh file, no Replica scene folder)");
}

}  // namespace beyond
