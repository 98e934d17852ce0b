/// The beyond-semantic/1 sidecar: reading (apply_sidecar) and writing (encode_sidecar).
#include "io_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/io.hpp>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

namespace beyond {

namespace {

constexpr const char* kFormat = "beyond-semantic/1";

int as_int32(const JsonField& f) {
  const int64_t v = f.as_int();
  if (v < std::numeric_limits<int32_t>::min() || v > std::numeric_limits<int32_t>::max())
    f.fail("integer out of range");
  return static_cast<int>(v);
}

float as_float(const JsonField& f) {
  const double v = f.as_double();
  if (std::abs(v) > std::numeric_limits<float>::max()) f.fail("number out of float range");
  return static_cast<float>(v);
}

Vec3f as_vec3f(const JsonField& f) {
  const Vec3d v = f.as_vec3();
  for (int k = 0; k < 3; ++k)
    if (std::abs(v[k]) > std::numeric_limits<float>::max()) f.fail("number out of float range");
  return v.cast<float>();
}

/// An optional array member: absent or null means empty.
std::vector<JsonField> array_items(const JsonField& root, const std::string& key) {
  std::vector<JsonField> out;
  if (!root.has(key) || root.value()[key].is_null()) return out;
  const JsonField arr = root[key];
  if (!arr.value().is_array()) arr.fail("expected an array");
  for (size_t i = 0; i < arr.size(); ++i) out.push_back(arr[i]);
  return out;
}

std::vector<Floor> read_floors(const JsonField& root) {
  std::vector<Floor> floors;
  for (const JsonField& f : array_items(root, "floors")) {
    Floor fl;
    fl.index = f.get_or<int>("index", static_cast<int>(floors.size()));
    fl.y = as_float(f["y"]);
    fl.name = f.get_or<std::string>("name", "");
    floors.push_back(fl);
  }
  return floors;
}

std::vector<Room> read_rooms(const JsonField& root, const std::vector<Floor>& floors) {
  std::vector<Room> rooms;
  std::set<int> ids;
  for (const JsonField& r : array_items(root, "rooms")) {
    Room room;
    room.id = as_int32(r["id"]);
    if (!ids.insert(room.id).second) r["id"].fail("duplicate room id " + std::to_string(room.id));
    room.type = r.get_or<std::string>("type", "");
    room.floor = r.get_or<int>("floor", 0);
    if (!floors.empty() && std::none_of(floors.begin(), floors.end(),
                                        [&](const Floor& f) { return f.index == room.floor; }))
      r["floor"].fail("unknown floor index " + std::to_string(room.floor));
    if (r.has("footprint")) {
      const JsonField fp = r["footprint"];
      if (!fp.value().is_array()) fp.fail("expected an array of [x, z]");
      for (size_t i = 0; i < fp.size(); ++i) {
        const JsonField p = fp[i];
        if (!p.value().is_array() || p.size() != 2) p.fail("expected [x, z]");
        room.footprint.emplace_back(as_float(p[0]), as_float(p[1]));
      }
    }
    rooms.push_back(std::move(room));
  }
  return rooms;
}

void check_room(const JsonField& f, int room_id, const std::vector<Room>& rooms) {
  if (room_id == -1) return;
  if (std::none_of(rooms.begin(), rooms.end(), [&](const Room& r) { return r.id == room_id; }))
    f.fail("unknown room id " + std::to_string(room_id));
}

std::vector<Door> read_doors(const JsonField& root, const std::vector<Room>& rooms) {
  std::vector<Door> doors;
  for (const JsonField& d : array_items(root, "doors")) {
    Door door;
    const JsonField rs = d["rooms"];
    if (!rs.value().is_array() || rs.size() != 2) rs.fail("expected [room_a, room_b]");
    door.room_a = as_int32(rs[0]);
    door.room_b = as_int32(rs[1]);
    check_room(rs[0], door.room_a, rooms);
    check_room(rs[1], door.room_b, rooms);
    door.center = as_vec3f(d["center"]);
    door.width = as_float(d["width"]);
    door.along_x = d.get_or<bool>("along_x", true);
    doors.push_back(door);
  }
  return doors;
}

std::vector<SceneObject> read_objects(const JsonField& root, const std::vector<Room>& rooms) {
  std::vector<SceneObject> objects;
  std::set<int> ids;
  for (const JsonField& o : array_items(root, "objects")) {
    SceneObject obj;
    obj.id = as_int32(o["id"]);
    if (obj.id <= 0) o["id"].fail("must be > 0 (0 is structure)");
    if (!ids.insert(obj.id).second) o["id"].fail("duplicate object id " + std::to_string(obj.id));
    obj.category = o["category"].as_string();
    if (obj.category.empty()) o["category"].fail("is empty");
    obj.name = o.get_or<std::string>("name", obj.category + "_" + std::to_string(obj.id));
    obj.room_id = o.get_or<int>("room_id", -1);
    if (o.has("room_id")) check_room(o["room_id"], obj.room_id, rooms);
    if (o.has("aabb") && !o.value()["aabb"].is_null()) {
      const JsonField box = o["aabb"];
      obj.box = Aabb(as_vec3f(box["min"]), as_vec3f(box["max"]));
    }
    objects.push_back(std::move(obj));
  }
  std::sort(objects.begin(), objects.end(),
            [](const SceneObject& a, const SceneObject& b) { return a.id < b.id; });
  return objects;
}

void check_object_id(const JsonField& f, int oid, const std::set<int>& ids) {
  if (oid != 0 && !ids.count(oid))
    f.fail("object id " + std::to_string(oid) + " is not in \"objects\"");
}

std::vector<int32_t> read_triangle_runs(const JsonField& tobj, size_t num_triangles,
                                        const std::set<int>& ids) {
  const std::string encoding = tobj["encoding"].as_string();
  if (encoding != "rle")
    tobj["encoding"].fail("unknown encoding '" + encoding + "' (expected rle)");
  const JsonField runs = tobj["runs"];
  if (!runs.value().is_array()) runs.fail("expected an array of [object_id, count]");
  std::vector<int32_t> out;
  out.reserve(num_triangles);
  for (size_t i = 0; i < runs.size(); ++i) {
    const JsonField run = runs[i];
    if (!run.value().is_array() || run.size() != 2) run.fail("expected [object_id, count]");
    const int oid = as_int32(run[0]);
    check_object_id(run[0], oid, ids);
    const int64_t count = run[1].as_int();
    if (count < 0) run[1].fail("negative count");
    if (static_cast<uint64_t>(count) > num_triangles - out.size())
      run.fail("runs cover more than the mesh's " + std::to_string(num_triangles) + " triangles");
    out.insert(out.end(), static_cast<size_t>(count), oid);
  }
  if (out.size() != num_triangles)
    runs.fail("runs cover " + std::to_string(out.size()) + " triangles, the mesh has " +
              std::to_string(num_triangles));
  return out;
}

std::vector<int32_t> read_mesh_objects(const JsonField& mo, const Scene& scene,
                                       const std::vector<std::string>& names,
                                       const std::vector<int32_t>& triangle_name_index,
                                       const std::set<int>& ids) {
  if (!mo.value().is_object()) mo.fail("expected an object {mesh name: object id}");
  if (triangle_name_index.size() != scene.num_triangles())
    mo.fail("the mesh carries no per-triangle mesh names");
  std::unordered_map<std::string, size_t> name_index;
  for (size_t i = 0; i < names.size(); ++i) name_index.emplace(names[i], i);
  std::vector<int32_t> id_of_name(names.size(), 0);
  for (const auto& item : mo.value().items()) {
    const JsonField f = mo[item.key()];
    const auto it = name_index.find(item.key());
    if (it == name_index.end()) f.fail("no mesh or node named '" + item.key() + "' in the mesh");
    const int oid = as_int32(f);
    check_object_id(f, oid, ids);
    id_of_name[it->second] = oid;
  }
  std::vector<int32_t> out(scene.num_triangles(), 0);
  for (size_t t = 0; t < out.size(); ++t) {
    const int32_t ni = triangle_name_index[t];
    if (ni >= 0 && static_cast<size_t>(ni) < id_of_name.size())
      out[t] = id_of_name[static_cast<size_t>(ni)];
  }
  return out;
}

}  // namespace

void apply_sidecar(Scene& scene, const fs::path& sidecar_path,
                   const std::vector<std::string>& names,
                   const std::vector<int32_t>& triangle_name_index) {
  const json j = read_json(sidecar_path);
  const JsonField root(j, sidecar_path.string());
  if (!j.is_object()) root.fail("expected a JSON object");
  const std::string format = root["format"].as_string();
  if (format != kFormat)
    root["format"].fail("unknown format '" + format + "' (expected " + kFormat + ")");

  const std::string up = root.get_or<std::string>("up", "y");
  if (up != "y" && up != "z") root["up"].fail("expected \"y\" or \"z\", got '" + up + "'");
  const bool open_sky_walkable = root.get_or<bool>("open_sky_walkable", true);

  // Parse everything before touching the scene, so a bad sidecar leaves it unchanged.
  std::vector<Floor> floors = read_floors(root);
  std::vector<Room> rooms = read_rooms(root, floors);
  std::vector<Door> doors = read_doors(root, rooms);
  std::vector<SceneObject> objects = read_objects(root, rooms);
  std::set<int> ids;
  for (const auto& o : objects) ids.insert(o.id);

  std::vector<int32_t> tri_obj(scene.num_triangles(), 0);
  if (root.has("triangle_objects") && !j["triangle_objects"].is_null())
    tri_obj = read_triangle_runs(root["triangle_objects"], scene.num_triangles(), ids);
  else if (root.has("mesh_objects") && !j["mesh_objects"].is_null())
    tri_obj = read_mesh_objects(root["mesh_objects"], scene, names, triangle_name_index, ids);

  // Only the mesh is in the file's frame; the tables (floors, rooms, doors, aabb) use ours.
  if (up == "z") {
    // Z-up file: (x, y, z) -> (x, z, -y), a rotation, so normals follow the same map.
    io_detail::zup_to_yup(scene);
  }
  scene.triangle_object = std::move(tri_obj);
  scene.objects = std::move(objects);
  scene.rooms = std::move(rooms);
  scene.floors = std::move(floors);
  scene.doors = std::move(doors);
  scene.open_sky_walkable = open_sky_walkable;
  scene.recompute_object_boxes();
}

fs::path sidecar_path_for(const fs::path& mesh_path) {
  return mesh_path.parent_path() / (mesh_path.stem().string() + ".semantic.json");
}

namespace io_detail {

namespace {
ordered_json vec_json(const float* v, int n) {
  ordered_json a = ordered_json::array();
  for (int i = 0; i < n; ++i) a.push_back(float_for_json(v[i]));
  return a;
}
}  // namespace

std::string encode_sidecar(const Scene& scene, const std::vector<MeshObject>& mesh_objects) {
  ordered_json j;
  j["format"] = kFormat;
  j["scene_id"] = scene.id;
  j["up"] = "y";
  j["floors"] = ordered_json::array();
  for (const auto& f : scene.floors) {
    ordered_json fj = {{"index", f.index}, {"y", float_for_json(f.y)}};
    if (!f.name.empty()) fj["name"] = f.name;  // what files had before names stays byte-equal
    j["floors"].push_back(fj);
  }
  j["rooms"] = ordered_json::array();
  for (const auto& r : scene.rooms) {
    ordered_json fp = ordered_json::array();
    for (const auto& p : r.footprint) fp.push_back(vec_json(p.data(), 2));
    j["rooms"].push_back({{"id", r.id}, {"type", r.type}, {"floor", r.floor}, {"footprint", fp}});
  }
  j["doors"] = ordered_json::array();
  for (const auto& d : scene.doors)
    j["doors"].push_back({{"rooms", {d.room_a, d.room_b}},
                          {"center", vec_json(d.center.data(), 3)},
                          {"width", float_for_json(d.width)},
                          {"along_x", d.along_x}});
  j["objects"] = ordered_json::array();
  for (const auto& o : scene.objects) {
    ordered_json e = {
        {"id", o.id}, {"category", o.category}, {"name", o.name}, {"room_id", o.room_id}};
    if (!o.box.empty())
      e["aabb"] = {{"min", vec_json(o.box.lo.data(), 3)}, {"max", vec_json(o.box.hi.data(), 3)}};
    j["objects"].push_back(std::move(e));
  }
  ordered_json mo = ordered_json::object();
  for (const auto& [name, oid] : mesh_objects) mo[name] = oid;
  j["mesh_objects"] = mo;
  // Written only where it is not Habitat's reading (an IFC model's), so other sidecars keep
  // their bytes.
  if (!scene.open_sky_walkable) j["open_sky_walkable"] = false;
  return j.dump(2, ' ', false, ordered_json::error_handler_t::strict) + "\n";
}

}  // namespace io_detail
}  // namespace beyond
