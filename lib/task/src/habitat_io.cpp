#include <beyond/task/habitat_io.hpp>

#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/log.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <set>

namespace beyond {

namespace {

constexpr const char* kEpisodes = "episodes";
constexpr const char* kGoalsByCategory = "goals_by_category";
constexpr const char* kTaskMap = "category_to_task_category_id";
constexpr const char* kSceneMap = "category_to_scene_annotation_category_id";
constexpr const char* kLegacyMap = "category_to_mp3d_category_id";

std::string indexed(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

bool is_known(const std::string& key, std::initializer_list<const char*> known) {
  for (const char* k : known)
    if (key == k) return true;
  return false;
}

/// The keys of `obj` not in `known`, in their original order.
ordered_json unknown_keys(const ordered_json& obj, std::initializer_list<const char*> known) {
  ordered_json out = ordered_json::object();
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!is_known(it.key(), known)) out[it.key()] = *it;
  return out;
}

/// Appends the keys of `extra` that `j` does not have yet (known keys always win).
void append_extra(ordered_json& j, const ordered_json& extra) {
  if (!extra.is_object()) return;
  for (auto it = extra.begin(); it != extra.end(); ++it)
    if (!j.contains(it.key())) j[it.key()] = *it;
}

bool present(const JsonField& f, const std::string& key) {
  return f.has(key) && !f.value()[key].is_null();
}

Eigen::Vector4d as_quat(const JsonField& f) {
  const json& v = f.value();
  if (!v.is_array() || v.size() != 4) f.fail("expected a quaternion [x, y, z, w]");
  Eigen::Vector4d q;
  for (size_t i = 0; i < 4; ++i) {
    // nlohmann writes NaN/inf as null: a null here was a non-finite value.
    if (!v[i].is_number()) f.fail("component " + std::to_string(i) + " is not a finite number");
    q[static_cast<Eigen::Index>(i)] = v[i].get<double>();
    if (!std::isfinite(q[static_cast<Eigen::Index>(i)]))
      f.fail("component " + std::to_string(i) + " is not a finite number");
  }
  return q;
}

std::optional<double> opt_number(const JsonField& f, const std::string& key) {
  if (!present(f, key)) return std::nullopt;
  return f[key].as_double();
}

std::optional<int64_t> opt_int(const JsonField& f, const std::string& key) {
  if (!present(f, key)) return std::nullopt;
  return f[key].as_int();
}

std::optional<std::string> opt_string(const JsonField& f, const std::string& key) {
  if (!present(f, key)) return std::nullopt;
  return f[key].as_string();
}

void require_object(const JsonField& f) {
  if (!f.value().is_object()) f.fail("expected an object");
}

// ---------------------------------------------------------------------------------------------
// Parsing. Values are read through JsonField on a plain-json copy of each small subtree (an
// episode, a goal); unknown keys are taken from the ordered original so their order survives.

ViewPoint parse_view_point(const ordered_json& ov, const JsonField& f) {
  require_object(f);
  ViewPoint vp;
  const JsonField state = f["agent_state"];
  require_object(state);
  vp.position = state["position"].as_vec3();
  vp.rotation = as_quat(state["rotation"]);
  vp.agent_state_extra = unknown_keys(ov["agent_state"], {"position", "rotation"});
  vp.iou = f["iou"].as_double();
  vp.extra = unknown_keys(ov, {"agent_state", "iou"});
  return vp;
}

ObjectGoal parse_object_goal(const ordered_json& og, const std::string& file,
                             const std::string& path) {
  const json copy = og;
  const JsonField f(copy, file, path);
  require_object(f);
  ObjectGoal g;
  g.position = f["position"].as_vec3();
  g.radius = opt_number(f, "radius");
  g.object_id = f["object_id"].as_int();
  g.object_name = opt_string(f, "object_name").value_or("");
  g.object_category = opt_string(f, "object_category").value_or("");
  g.room_id = opt_int(f, "room_id");
  g.room_name = opt_string(f, "room_name");
  const JsonField vps = f["view_points"];
  if (!vps.value().is_array()) vps.fail("expected a list of view points");
  const ordered_json& ovps = og["view_points"];
  g.view_points.reserve(ovps.size());
  for (size_t i = 0; i < ovps.size(); ++i)
    g.view_points.push_back(parse_view_point(ovps[i], vps[i]));
  g.extra = unknown_keys(og, {"position", "radius", "object_id", "object_name", "object_category",
                              "room_id", "room_name", "view_points"});
  return g;
}

PointGoal parse_point_goal(const ordered_json& og, const JsonField& f) {
  require_object(f);
  PointGoal g;
  g.position = f["position"].as_vec3();
  g.radius = opt_number(f, "radius");
  g.extra = unknown_keys(og, {"position", "radius"});
  return g;
}

constexpr std::initializer_list<const char*> kEpisodeKeys = {
    "episode_id", "scene_id",   "start_position", "start_rotation", "info",
    "goals",      "start_room", "shortest_paths", "object_category"};

/// Where an episode came from, for errors found after merging.
struct EpisodeSource {
  std::string file;
  std::string path;  ///< "episodes[i]"
  bool has_category = false;
};

Episode parse_episode(const ordered_json& oe, const std::string& file, const std::string& path,
                      bool& has_category) {
  const json copy = oe;
  const JsonField f(copy, file, path);
  require_object(f);
  Episode e;
  e.episode_id = f["episode_id"].as_string();
  e.scene_id = f["scene_id"].as_string();
  if (e.scene_id.empty() || scene_basename(e.scene_id).empty())
    f["scene_id"].fail("empty scene id");
  e.start_position = f["start_position"].as_vec3();
  e.start_rotation = as_quat(f["start_rotation"]);

  has_category = present(f, "object_category");
  if (has_category) e.object_category = f["object_category"].as_string();

  if (present(f, "goals")) {
    const JsonField goals = f["goals"];
    if (!goals.value().is_array()) goals.fail("expected a list of goals");
    const ordered_json& ogoals = oe["goals"];
    for (size_t i = 0; i < ogoals.size(); ++i)
      e.goals.push_back(parse_point_goal(ogoals[i], goals[i]));
  }

  if (present(f, "info")) {
    const JsonField info = f["info"];
    require_object(info);
    // Checked for type; absent or null (a NaN/inf written by nlohmann) means unknown.
    opt_number(info, "geodesic_distance");
    opt_number(info, "euclidean_distance");
    e.info = oe["info"];
  }

  e.start_room = opt_string(f, "start_room");

  if (present(f, "shortest_paths")) {
    const JsonField paths = f["shortest_paths"];
    if (!paths.value().is_array()) paths.fail("expected null or a list of paths");
    for (size_t i = 0; i < paths.value().size(); ++i)
      if (!paths[i].value().is_array()) paths[i].fail("expected a list of path points");
    e.shortest_paths = oe["shortest_paths"];
  }

  e.extra = unknown_keys(oe, kEpisodeKeys);
  return e;
}

void parse_category_map(const ordered_json& doc, const char* key, const std::string& file,
                        OrderedMap<int64_t>& out) {
  const json copy = doc[key];
  const JsonField f(copy, file, key);
  require_object(f);
  // Inserted in the file's order.
  const ordered_json& om = doc[key];
  for (auto it = om.begin(); it != om.end(); ++it) out[it.key()] = f[it.key()].as_int();
}

/// One parsed document plus what the merge needs to know about it.
struct Part {
  std::string file;
  EpisodeDataset data;
  std::vector<EpisodeSource> sources;
  bool has_goals_by_category = false;
  bool has_task_map = false;
  bool has_scene_map = false;  ///< either key
  std::map<std::string, std::string> map_key_used;
};

Part parse_part(const ordered_json& doc, const std::string& file) {
  Part part;
  part.file = file;
  if (!doc.is_object()) throw InputError(file, "<root>", "expected an object");
  EpisodeDataset& d = part.data;

  if (!doc.contains(kEpisodes)) throw InputError(file, kEpisodes, "missing key");
  const ordered_json& eps = doc[kEpisodes];
  if (!eps.is_array()) throw InputError(file, kEpisodes, "expected a list of episodes");
  d.episodes.reserve(eps.size());
  for (size_t i = 0; i < eps.size(); ++i) {
    EpisodeSource src{file, indexed(kEpisodes, i), false};
    d.episodes.push_back(parse_episode(eps[i], file, src.path, src.has_category));
    part.sources.push_back(std::move(src));
  }

  if (doc.contains(kGoalsByCategory) && !doc[kGoalsByCategory].is_null()) {
    part.has_goals_by_category = true;
    const ordered_json& gbc = doc[kGoalsByCategory];
    if (!gbc.is_object()) throw InputError(file, kGoalsByCategory, "expected an object");
    for (auto it = gbc.begin(); it != gbc.end(); ++it) {
      const std::string path = child(kGoalsByCategory, it.key());
      if (!it->is_array()) throw InputError(file, path, "expected a list of goals");
      std::vector<ObjectGoal> goals;
      goals.reserve(it->size());
      for (size_t j = 0; j < it->size(); ++j)
        goals.push_back(parse_object_goal((*it)[j], file, indexed(path, j)));
      d.goals_by_category[it.key()] = std::move(goals);
    }
  }

  if (doc.contains(kTaskMap) && !doc[kTaskMap].is_null()) {
    part.has_task_map = true;
    parse_category_map(doc, kTaskMap, file, d.category_to_task_category_id);
  }
  // The current key wins when a file has both; the legacy one is then kept as an unknown key.
  const bool has_scene = doc.contains(kSceneMap) && !doc[kSceneMap].is_null();
  const bool has_legacy = !has_scene && doc.contains(kLegacyMap) && !doc[kLegacyMap].is_null();
  if (has_scene || has_legacy) {
    part.has_scene_map = true;
    d.legacy_mp3d_key = has_legacy;
    parse_category_map(doc, has_scene ? kSceneMap : kLegacyMap, file,
                       d.category_to_scene_annotation_category_id);
  }

  ordered_json extra = ordered_json::object();
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& k = it.key();
    if (k == kEpisodes || k == kGoalsByCategory || k == kTaskMap) continue;
    if (k == kSceneMap && has_scene) continue;
    if (k == kLegacyMap && has_legacy) continue;
    extra[k] = *it;
  }
  d.extra = std::move(extra);
  return part;
}

/// Merges category maps; a key with two different values is an error.
void merge_map(OrderedMap<int64_t>& into, const OrderedMap<int64_t>& from, const std::string& file,
               const char* key) {
  for (const auto& [k, v] : from) {
    if (const int64_t* old = into.find(k)) {
      if (*old != v)
        throw InputError(file, child(key, k),
                         "conflicts with an earlier file (" + std::to_string(*old) + " vs " +
                             std::to_string(v) + ")");
    } else {
      into[k] = v;
    }
  }
}

struct Merged {
  EpisodeDataset data;
  std::vector<EpisodeSource> sources;
  std::map<std::string, std::string> goals_file;  ///< goals key -> file that defined it
  bool object_nav = false;
  bool scene_map_seen = false;
  std::string task_map_file, scene_map_file;
};

void merge(Merged& m, Part&& p) {
  EpisodeDataset& d = m.data;
  for (size_t i = 0; i < p.data.episodes.size(); ++i) {
    d.episodes.push_back(std::move(p.data.episodes[i]));
    m.sources.push_back(std::move(p.sources[i]));
    if (m.sources.back().has_category) m.object_nav = true;
  }
  if (p.has_goals_by_category || p.has_task_map) m.object_nav = true;
  for (const auto& [key, goals] : p.data.goals_by_category) {
    if (const auto* old = d.goals_by_category.find(key)) {
      if (*old != goals)
        throw InputError(p.file, child(kGoalsByCategory, key),
                         "also defined, differently, in " + m.goals_file[key]);
      continue;
    }
    d.goals_by_category[key] = goals;
    m.goals_file[key] = p.file;
  }
  if (p.has_task_map) {
    merge_map(d.category_to_task_category_id, p.data.category_to_task_category_id, p.file,
              kTaskMap);
    if (m.task_map_file.empty()) m.task_map_file = p.file;
  }
  if (p.has_scene_map) {
    const char* key = p.data.legacy_mp3d_key ? kLegacyMap : kSceneMap;
    merge_map(d.category_to_scene_annotation_category_id,
              p.data.category_to_scene_annotation_category_id, p.file, key);
    if (!m.scene_map_seen) {
      d.legacy_mp3d_key = p.data.legacy_mp3d_key;
      m.scene_map_seen = true;
      m.scene_map_file = p.file;
    }
  }
  for (auto it = p.data.extra.begin(); it != p.data.extra.end(); ++it)
    if (!d.extra.contains(it.key())) d.extra[it.key()] = *it;
}

EpisodeDataset finish(Merged&& m) {
  EpisodeDataset& d = m.data;
  d.task = m.object_nav ? EpisodeDataset::Task::ObjectNav : EpisodeDataset::Task::PointNav;

  // Habitat asserts that both category maps name the same categories.
  const auto& tmap = d.category_to_task_category_id;
  const auto& smap = d.category_to_scene_annotation_category_id;
  if (!tmap.empty() && !smap.empty()) {
    const char* skey = d.legacy_mp3d_key ? kLegacyMap : kSceneMap;
    for (const auto& [k, v] : tmap)
      if (!smap.contains(k))
        throw InputError(m.scene_map_file, child(skey, k),
                         "missing key (it is in " + std::string(kTaskMap) + ")");
    for (const auto& [k, v] : smap)
      if (!tmap.contains(k))
        throw InputError(m.task_map_file, child(kTaskMap, k),
                         "missing key (it is in " + std::string(skey) + ")");
  }

  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    const EpisodeSource& src = m.sources[i];
    if (d.task == EpisodeDataset::Task::ObjectNav) {
      if (!src.has_category)
        throw InputError(src.file, child(src.path, "object_category"), "missing key");
      if (!tmap.empty() && !tmap.contains(e.object_category))
        throw InputError(src.file, child(src.path, "object_category"),
                         "unknown category '" + e.object_category + "' (not in " + kTaskMap + ")");
      if (!d.goals_for(e))
        throw InputError(src.file, child(src.path, "object_category"),
                         "unknown category '" + e.object_category +
                             "': goals_by_category has no '" +
                             goals_key(e.scene_id, e.object_category) + "'");
    } else if (e.goals.empty()) {
      throw InputError(src.file, child(src.path, "goals"), "a PointNav episode needs a goal");
    }
  }
  return std::move(m.data);
}

Part read_part(const fs::path& file) {
  return parse_part(read_ordered_json(file), file.string());
}

bool is_json_gz(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > 8 && name.compare(name.size() - 8, 8, ".json.gz") == 0;
}

/// The *.json.gz files directly in `dir`, sorted by file name.
std::vector<fs::path> json_gz_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (is_json_gz(it->path()) && it->is_regular_file()) out.push_back(it->path());
  if (ec) throw InputError(dir.string(), "", "cannot list folder: " + ec.message());
  std::sort(out.begin(), out.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return out;
}

void merge_content(Merged& m, const fs::path& content_dir) {
  const std::vector<fs::path> files = json_gz_files(content_dir);
  log_debug("reading " + std::to_string(files.size()) + " content files from " +
            content_dir.string());
  for (const fs::path& f : files) merge(m, read_part(f));
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// ---------------------------------------------------------------------------------------------
// Writing.

ordered_json vec_json(const Vec3d& v) {
  return ordered_json::array({v.x(), v.y(), v.z()});
}
ordered_json quat_json(const Eigen::Vector4d& q) {
  return ordered_json::array({q[0], q[1], q[2], q[3]});
}
template <class T>
ordered_json opt_json(const std::optional<T>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json object_goal_json(const ObjectGoal& g) {
  ordered_json j = ordered_json::object();
  j["position"] = vec_json(g.position);
  j["radius"] = opt_json(g.radius);
  j["object_id"] = g.object_id;
  j["object_name"] = g.object_name;
  j["object_category"] = g.object_category;
  j["room_id"] = opt_json(g.room_id);
  j["room_name"] = opt_json(g.room_name);
  ordered_json vps = ordered_json::array();
  for (const ViewPoint& vp : g.view_points) {
    ordered_json v = ordered_json::object();
    ordered_json state = ordered_json::object();
    state["position"] = vec_json(vp.position);
    state["rotation"] = quat_json(vp.rotation);
    append_extra(state, vp.agent_state_extra);
    v["agent_state"] = std::move(state);
    v["iou"] = vp.iou;
    append_extra(v, vp.extra);
    vps.push_back(std::move(v));
  }
  j["view_points"] = std::move(vps);
  append_extra(j, g.extra);
  return j;
}

ordered_json episode_json(const Episode& e, EpisodeDataset::Task task) {
  ordered_json j = ordered_json::object();
  j["episode_id"] = e.episode_id;
  j["scene_id"] = e.scene_id;
  j["start_position"] = vec_json(e.start_position);
  j["start_rotation"] = quat_json(e.start_rotation);
  j["info"] = e.info;
  ordered_json goals = ordered_json::array();
  for (const PointGoal& g : e.goals) {
    ordered_json gj = ordered_json::object();
    gj["position"] = vec_json(g.position);
    gj["radius"] = opt_json(g.radius);
    append_extra(gj, g.extra);
    goals.push_back(std::move(gj));
  }
  j["goals"] = std::move(goals);
  j["start_room"] = opt_json(e.start_room);
  j["shortest_paths"] = e.shortest_paths;
  if (task == EpisodeDataset::Task::ObjectNav) j["object_category"] = e.object_category;
  append_extra(j, e.extra);
  return j;
}

ordered_json map_json(const OrderedMap<int64_t>& m) {
  ordered_json j = ordered_json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

void put_category_maps(ordered_json& j, const EpisodeDataset& d) {
  j[kTaskMap] = map_json(d.category_to_task_category_id);
  j[d.legacy_mp3d_key ? kLegacyMap : kSceneMap] =
      map_json(d.category_to_scene_annotation_category_id);
}

ordered_json goals_json(const EpisodeDataset& d, const std::vector<std::string>& keys) {
  ordered_json j = ordered_json::object();
  for (const std::string& k : keys) {
    ordered_json list = ordered_json::array();
    for (const ObjectGoal& g : *d.goals_by_category.find(k)) list.push_back(object_goal_json(g));
    j[k] = std::move(list);
  }
  return j;
}

}  // namespace

const char* to_string(EpisodeDataset::Task task) {
  return task == EpisodeDataset::Task::PointNav ? "pointnav" : "objectnav";
}

std::optional<EpisodeDataset::Task> parse_task(std::string_view text) {
  if (text == "objectnav") return EpisodeDataset::Task::ObjectNav;
  if (text == "pointnav") return EpisodeDataset::Task::PointNav;
  return std::nullopt;
}

EpisodeDataset parse_dataset(const ordered_json& doc, const std::string& file) {
  Merged m;
  merge(m, parse_part(doc, file));
  return finish(std::move(m));
}

EpisodeDataset read_dataset(const fs::path& path) {
  Merged m;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "", "file not found");
  if (is_dir(path)) {
    fs::path dir = path.lexically_normal();
    if (!dir.has_filename()) dir = dir.parent_path();
    const bool has_content = is_dir(dir / "content");
    fs::path split;
    const fs::path named = dir / (dir.filename().string() + ".json.gz");
    if (fs::is_regular_file(named, ec)) {
      split = named;
    } else {
      const std::vector<fs::path> files = json_gz_files(dir);
      // A folder named "content" with no content/ of its own is a content folder.
      if (!has_content && dir.filename() == "content") {
        merge_content(m, dir);
        return finish(std::move(m));
      }
      if (files.size() > 1)
        throw InputError(dir.string(), "",
                         "several split files (" + files[0].filename().string() + ", " +
                             files[1].filename().string() + ", ...): name one");
      if (files.size() == 1) split = files[0];
    }
    if (split.empty()) {
      if (!has_content)
        throw InputError(dir.string(), "", "no split file (*.json.gz) and no content/ folder");
      merge_content(m, dir / "content");
      return finish(std::move(m));
    }
    merge(m, read_part(split));
    if (m.data.episodes.empty() && has_content) merge_content(m, dir / "content");
    return finish(std::move(m));
  }
  merge(m, read_part(path));
  const fs::path content = path.parent_path() / "content";
  if (m.data.episodes.empty() && is_dir(content)) merge_content(m, content);
  return finish(std::move(m));
}

ordered_json dataset_to_json(const EpisodeDataset& d) {
  ordered_json j = ordered_json::object();
  const bool object_nav = d.task == EpisodeDataset::Task::ObjectNav;
  if (object_nav) {
    std::vector<std::string> keys;
    for (const auto& item : d.goals_by_category) keys.push_back(item.first);
    j[kGoalsByCategory] = goals_json(d, keys);
  }
  ordered_json eps = ordered_json::array();
  for (const Episode& e : d.episodes) eps.push_back(episode_json(e, d.task));
  j[kEpisodes] = std::move(eps);
  if (object_nav) put_category_maps(j, d);
  append_extra(j, d.extra);
  return j;
}

void write_dataset(const EpisodeDataset& d, const fs::path& out_dir, const std::string& split_name,
                   DatasetLayout layout) {
  if (split_name.empty() || split_name.find_first_of("/\\") != std::string::npos ||
      split_name == "." || split_name == "..")
    throw UsageError("invalid split name '" + split_name + "'");
  const bool object_nav = d.task == EpisodeDataset::Task::ObjectNav;
  const fs::path content_dir = out_dir / "content";

  // Plan the content files: file name -> episodes, goals keys.
  struct ContentFile {
    std::vector<const Episode*> episodes;
    std::vector<std::string> goal_keys;
  };
  std::map<std::string, ContentFile> files;
  std::vector<std::string> orphan_keys;
  if (layout == DatasetLayout::Content) {
    std::map<std::string, std::string> file_of_basename;
    for (const Episode& e : d.episodes) {
      const std::string name = scene_name(e.scene_id);
      if (name.empty() || name == "." || name == "..")
        throw UsageError("episode " + e.episode_id + ": scene id '" + e.scene_id +
                         "' gives no usable content file name");
      const std::string fname = name + ".json.gz";
      files[fname].episodes.push_back(&e);
      file_of_basename.emplace(scene_basename(e.scene_id), fname);
    }
    if (object_nav) {
      for (const auto& item : d.goals_by_category) {
        const std::string& key = item.first;
        // The longest "<basename>_" prefix that is an episode's scene.
        const std::string* match = nullptr;
        for (size_t pos = key.find('_'); pos != std::string::npos; pos = key.find('_', pos + 1)) {
          auto it = file_of_basename.find(key.substr(0, pos));
          if (it != file_of_basename.end()) match = &it->second;
        }
        if (match)
          files[*match].goal_keys.push_back(key);
        else
          orphan_keys.push_back(key);
      }
    }
  }

  // Refuse to mix with content files of another dataset: the next read would merge them in.
  if (is_dir(content_dir)) {
    for (const fs::path& f : json_gz_files(content_dir))
      if (!files.count(f.filename().string()))
        throw UsageError(content_dir.string() + " already holds " + f.filename().string() +
                         ", which this dataset would not replace; write into an empty folder");
  }

  const fs::path split_path = out_dir / (split_name + ".json.gz");
  if (layout == DatasetLayout::Split) {
    write_json(split_path, dataset_to_json(d), -1);
    return;
  }

  for (const auto& [fname, cf] : files) {
    ordered_json j = ordered_json::object();
    if (object_nav) j[kGoalsByCategory] = goals_json(d, cf.goal_keys);
    ordered_json eps = ordered_json::array();
    for (const Episode* e : cf.episodes) eps.push_back(episode_json(*e, d.task));
    j[kEpisodes] = std::move(eps);
    if (object_nav) put_category_maps(j, d);
    write_json(content_dir / fname, j, -1);
  }
  ordered_json j = ordered_json::object();
  if (object_nav && !orphan_keys.empty()) j[kGoalsByCategory] = goals_json(d, orphan_keys);
  j[kEpisodes] = ordered_json::array();
  if (object_nav) put_category_maps(j, d);
  append_extra(j, d.extra);
  write_json(split_path, j, -1);
}

}  // namespace beyond
