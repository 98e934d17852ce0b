// The MP3D scene layout, as habitat-sim reads it (docs/real-buildings.md): <scan>.glb to render,
// <scan>_semantic.ply (Z-up, a per-face object_id: the house file's object index, -1 for none)
// and <scan>.house (ASCII 1.1: levels, regions, categories, objects, segments).
#include "io_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/mp3d.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace beyond {

namespace {

/// Matterport's region labels (its data_organization.md; habitat-sim's table): label <-> type.
const std::vector<std::pair<char, std::string>>& region_labels() {
  static const std::vector<std::pair<char, std::string>> labels = {
      {'a', "bathroom"},
      {'b', "bedroom"},
      {'c', "closet"},
      {'d', "dining room"},
      {'e', "entryway/foyer/lobby"},
      {'f', "familyroom/lounge"},
      {'g', "garage"},
      {'h', "hallway"},
      {'i', "library"},
      {'j', "laundryroom/mudroom"},
      {'k', "kitchen"},
      {'l', "living room"},
      {'m', "meetingroom/conferenceroom"},
      {'n', "lounge"},
      {'o', "office"},
      {'p', "porch/terrace/deck"},
      {'r', "rec/game"},
      {'s', "stairs"},
      {'t', "toilet"},
      {'u', "utilityroom/toolroom"},
      {'v', "tv"},
      {'w', "workout/gym/exercise"},
      {'x', "outdoor"},
      {'y', "balcony"},
      {'z', "other room"},
      {'B', "bar"},
      {'C', "classroom"},
      {'D', "dining booth"},
      {'S', "spa/sauna"},
      {'Z', "junk"},
  };
  return labels;
}

/// A room type's label: the first whose name is the type or begins with it (`laundry` is
/// `laundryroom/mudroom`), storage and pantry `u` (utilityroom/toolroom), else `z` (other room).
char label_of(const std::string& type) {
  if (type == "storage" || type == "pantry") return 'u';  // our generated houses' other rooms
  if (!type.empty())
    for (const auto& [c, name] : region_labels())
      if (name.compare(0, type.size(), type) == 0) return c;
  return 'z';
}

std::string type_of(char label) {
  for (const auto& [c, name] : region_labels())
    if (c == label) return name;
  return "other room";
}

/// Spaces in a name become '#', as the house file writes them (and back).
std::string hashed(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '#');
  return s;
}
std::string unhashed(std::string s) {
  std::replace(s.begin(), s.end(), '#', ' ');
  return s;
}

std::string num(float v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

}  // namespace

namespace io_detail {

Mp3dHouse read_mp3d_house(const fs::path& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ASCII 1.1") throw InputError(path.string(), "line 1", "is not \"ASCII 1.1\"");
  Mp3dHouse h;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(n);
    std::vector<std::string> tok;
    std::istringstream ls(line);
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;  // blanks only
    auto need = [&](size_t count) {
      if (tok.size() < count)
        throw InputError(path.string(), where,
                         std::string("a ") + tok[0] + " record needs " + std::to_string(count) +
                             " fields, not " + std::to_string(tok.size()));
    };
    auto integer = [&](size_t i, int lo, int hi) {
      int v = 0;
      const std::string& t = tok[i];
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || p != t.data() + t.size() || v < lo || v > hi)
        throw InputError(path.string(), where,
                         "field " + std::to_string(i) + " \"" + t + "\" is not an integer in [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return v;
    };
    auto real = [&](size_t i) {
      char* end = nullptr;
      const float v = std::strtof(tok[i].c_str(), &end);
      if (end != tok[i].c_str() + tok[i].size() || !std::isfinite(v) ||
          std::abs(v) > JsonField::kMaxCoordinate)
        throw InputError(path.string(), where,
                         "field " + std::to_string(i) + " \"" + tok[i] + "\" is not a coordinate");
      return v;
    };
    // House coordinates are Z-up: (x, y, z) -> ours (x, z, -y).
    auto point = [&](size_t i) { return Vec3f(real(i), real(i + 2), -real(i + 1)); };
    const std::string& kind = tok[0];
    if (kind == "L") {
      need(13);
      if (integer(1, 0, 1 << 20) != static_cast<int>(h.floors.size()))
        throw InputError(path.string(), where, "levels must be numbered 0, 1, ... in order");
      h.floors.push_back({static_cast<int>(h.floors.size()), real(9)});  // zlo: the floor
    } else if (kind == "R") {
      need(15);
      if (integer(1, 0, 1 << 20) != static_cast<int>(h.rooms.size()))
        throw InputError(path.string(), where, "regions must be numbered 0, 1, ... in order");
      Room r;
      r.id = static_cast<int>(h.rooms.size()) + 1;
      r.floor = integer(2, -1, static_cast<int>(h.floors.size()) - 1);
      if (tok[5].size() != 1) throw InputError(path.string(), where, "a label is one character");
      r.type = type_of(tok[5][0]);
      const Vec3f a = point(9), b = point(12);
      const float x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
      const float z0 = std::min(a.z(), b.z()), z1 = std::max(a.z(), b.z());
      r.footprint = {{x0, z1}, {x1, z1}, {x1, z0}, {x0, z0}};
      if (r.floor < 0) r.floor = 0;
      h.rooms.push_back(std::move(r));
    } else if (kind == "C") {
      need(6);
      if (integer(1, 0, 1 << 20) != static_cast<int>(h.categories.size()))
        throw InputError(path.string(), where, "categories must be numbered 0, 1, ... in order");
      // mpcat40's name is what Habitat's ObjectNav goals use; '#' stands for a space.
      h.categories.push_back(unhashed(tok[5]));
    } else if (kind == "O") {
      need(16);
      if (integer(1, 0, 1 << 24) != static_cast<int>(h.objects.size()))
        throw InputError(path.string(), where, "objects must be numbered 0, 1, ... in order");
      h.objects.emplace_back(integer(2, -1, static_cast<int>(h.rooms.size()) - 1),
                             integer(3, -1, static_cast<int>(h.categories.size()) - 1));
    }
  }
  if (h.floors.empty()) h.floors.push_back({0, 0.f});
  return h;
}

}  // namespace io_detail

fs::path mp3d_house_for(const fs::path& glb) {
  return glb.parent_path() / (glb.stem().string() + ".house");
}

fs::path mp3d_semantic_ply_for(const fs::path& glb) {
  return glb.parent_path() / (glb.stem().string() + "_semantic.ply");
}

Scene load_mp3d(const fs::path& glb) {
  return load_mp3d(glb, mp3d_semantic_ply_for(glb), mp3d_house_for(glb));
}

Scene load_mp3d(const fs::path& glb, const fs::path& ply_path, const fs::path& house_path) {
  const io_detail::Mp3dHouse h = io_detail::read_mp3d_house(house_path);
  if (!fs::exists(ply_path))
    throw InputError(house_path.string(), "", "has no " + ply_path.filename().string());
  io_detail::PlyMesh ply = io_detail::read_ply(ply_path);
  if (!ply.has_object_id)
    throw InputError(ply_path.string(), "element face", "has no object_id property");
  Scene scene = std::move(ply.scene);
  scene.id = glb.stem().string();
  io_detail::zup_to_yup(scene);
  scene.triangle_object.assign(scene.triangles.size(), 0);
  for (size_t t = 0; t < ply.face_object.size(); ++t) {
    const int index = ply.face_object[t];
    if (index == -1) continue;  // no segment: structure
    if (index < 0 || index >= static_cast<int>(h.objects.size()))
      throw InputError(ply_path.string(), "face " + std::to_string(t),
                       "object_id " + std::to_string(index) + " is not an object of " +
                           house_path.filename().string() + " (it has " +
                           std::to_string(h.objects.size()) + ")");
    scene.triangle_object[t] = index + 1;
  }
  for (size_t k = 0; k < h.objects.size(); ++k) {
    SceneObject o;
    o.id = static_cast<int>(k) + 1;
    const auto [region, category] = h.objects[k];
    o.category = category < 0 ? "unknown" : h.categories[static_cast<size_t>(category)];
    if (o.category.empty()) o.category = "unknown";
    o.name = o.category + "_" + std::to_string(o.id);
    o.room_id = region < 0 ? -1 : region + 1;
    scene.objects.push_back(std::move(o));
  }
  scene.floors = h.floors;
  scene.rooms = h.rooms;
  scene.recompute_object_boxes();
  return scene;
}

void save_mp3d(const Scene& scene, const fs::path& dir) {
  io_detail::check_scene_id(scene, "/\\ ");
  const fs::path glb = dir / (scene.id + ".glb");
  scene.validate(glb.string());
  // Indices: floors, rooms and objects in their order, categories in order of first use.
  std::map<int, int> region_of, level_of, index_of;  // room id, floor index, object id -> index
  for (size_t i = 0; i < scene.floors.size(); ++i)
    level_of[scene.floors[i].index] = static_cast<int>(i);
  std::map<std::string, int> category_index;
  std::vector<std::string> categories;
  for (const SceneObject& o : scene.objects)
    if (category_index.emplace(o.category, static_cast<int>(categories.size())).second)
      categories.push_back(o.category);
  for (size_t i = 0; i < scene.rooms.size(); ++i)
    region_of[scene.rooms[i].id] = static_cast<int>(i);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    index_of[scene.objects[i].id] = static_cast<int>(i);

  const Aabb all = scene.bounds();
  auto zup_box = [](const Aabb& b) {  // xlo ylo zlo xhi yhi zhi in the Z-up frame
    const Vec3f a = io_detail::to_zup(b.lo), c = io_detail::to_zup(b.hi);
    const Vec3f lo = a.cwiseMin(c), hi = a.cwiseMax(c);
    return num(lo.x()) + " " + num(lo.y()) + " " + num(lo.z()) + " " + num(hi.x()) + " " +
           num(hi.y()) + " " + num(hi.z());
  };
  auto zup_point = [](const Vec3f& p) {
    const Vec3f q = io_detail::to_zup(p);
    return num(q.x()) + " " + num(q.y()) + " " + num(q.z());
  };
  std::vector<Floor> floors = scene.floors;
  if (floors.empty()) floors.push_back({0, all.empty() ? 0.f : all.lo.y()});
  std::string house = "ASCII 1.1\n";
  house += "H " + scene.id + " beyond 0 0 0 0 " + std::to_string(scene.objects.size()) + " " +
           std::to_string(scene.objects.size()) + " " + std::to_string(categories.size()) + " " +
           std::to_string(scene.rooms.size()) + " 0 " + std::to_string(floors.size()) +
           " 0 0 0 0 0 " + (all.empty() ? "0 0 0 0 0 0" : zup_box(all)) + " 0 0 0 0 0\n";
  for (size_t i = 0; i < floors.size(); ++i) {
    int regions = 0;
    for (const Room& r : scene.rooms)
      if (r.floor == floors[i].index) ++regions;
    Aabb b = all.empty() ? Aabb(Vec3f::Zero(), Vec3f::Zero()) : all;
    b.lo.y() = floors[i].y;  // a level's box starts at its floor
    house += "L " + std::to_string(i) + " " + std::to_string(regions) + " - " +
             zup_point(0.5f * (b.lo + b.hi)) + " " + zup_box(b) + " 0 0 0 0 0\n";
  }
  for (size_t i = 0; i < scene.rooms.size(); ++i) {
    const Room& r = scene.rooms[i];
    Aabb b;
    const auto level = level_of.find(r.floor);
    const float y0 =
        level == level_of.end() ? floors.front().y : floors[static_cast<size_t>(level->second)].y;
    for (const Vec2f& p : r.footprint) {
      b.extend(Vec3f(p.x(), y0, p.y()));
      b.extend(Vec3f(p.x(), all.empty() ? y0 : std::max(y0, all.hi.y()), p.y()));
    }
    if (b.empty()) b = Aabb(Vec3f(0, y0, 0), Vec3f(0, y0, 0));
    house += "R " + std::to_string(i) + " " +
             std::to_string(level == level_of.end() ? 0 : level->second) + " 0 0 " +
             label_of(r.type) + " " + zup_point(0.5f * (b.lo + b.hi)) + " " + zup_box(b) + " " +
             num(b.hi.y() - b.lo.y()) + " 0 0 0 0\n";
  }
  for (size_t k = 0; k < categories.size(); ++k)
    house += "C " + std::to_string(k) + " " + std::to_string(k) + " " + hashed(categories[k]) +
             " " + std::to_string(k) + " " + hashed(categories[k]) + " 0 0 0 0 0\n";
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const auto region = region_of.find(o.room_id);
    const Aabb b = o.box.empty() ? Aabb(Vec3f::Zero(), Vec3f::Zero()) : o.box;
    const Vec3f half = io_detail::to_zup(0.5f * (b.hi - b.lo)).cwiseAbs();
    house += "O " + std::to_string(i) + " " +
             std::to_string(region == region_of.end() ? -1 : region->second) + " " +
             std::to_string(category_index.at(o.category)) + " " + zup_point(0.5f * (b.lo + b.hi)) +
             " 1 0 0 0 1 0 " + num(half.x()) + " " + num(half.y()) + " " + num(half.z()) +
             " 0 0 0 0 0 0 0 0\n";
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const Aabb b = o.box.empty() ? Aabb(Vec3f::Zero(), Vec3f::Zero()) : o.box;
    house += "E " + std::to_string(i) + " " + std::to_string(i) + " " + std::to_string(i) + " 0 " +
             zup_point(0.5f * (b.lo + b.hi)) + " " + zup_box(b) + " 0 0 0 0 0\n";
  }

  std::vector<int32_t> face_object(scene.triangles.size(), -1);
  for (size_t t = 0; t < scene.triangles.size(); ++t)
    if (scene.triangle_object[t] != 0) face_object[t] = index_of.at(scene.triangle_object[t]);
  // The render mesh in MP3D's Z-up frame, as habitat-sim expects it.
  Scene zup = scene;
  for (auto& p : zup.positions) p = io_detail::to_zup(p);
  for (auto& n : zup.normals) n = io_detail::to_zup(n);
  const std::string render = io_detail::encode_glb(zup, nullptr);
  const std::string ply = io_detail::encode_zup_ply(scene, face_object);
  write_file_atomic(glb, render);
  write_file_atomic(dir / (scene.id + "_semantic.ply"), ply);
  write_file_atomic(dir / (scene.id + ".house"), house);
}

}  // namespace beyond
