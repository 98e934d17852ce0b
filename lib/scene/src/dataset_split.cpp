#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/dataset.hpp>
#include <beyond/scene/dataset_config.hpp>
#include <beyond/scene/io.hpp>

#include <iterator>
#include <set>

namespace beyond {

namespace {

/// A dataset config's scenes whose path below the config's folder starts with the folder `split`
/// (HM3D's train/, val/, minival/).
std::vector<fs::path> config_scenes_in_split(const fs::path& file, const std::string& split) {
  const SceneDatasetConfig config = SceneDatasetConfig::read(file);
  std::vector<fs::path> out;
  std::set<std::string> splits;
  for (const fs::path& p : config.stage_files()) {
    const fs::path rel = p.lexically_relative(config.folder());
    const std::string first = rel.empty() ? "" : rel.begin()->string();
    if (std::distance(rel.begin(), rel.end()) < 2 || first == "..") continue;  // no split folder
    splits.insert(first);
    if (first == split) out.push_back(p);
  }
  if (out.empty()) {
    std::string names;
    for (const auto& s : splits) names += (names.empty() ? "" : ", ") + s;
    throw UsageError(file.string() + ": no stage in a folder \"" + split +
                     "\" (folders: " + (names.empty() ? "none" : names) + "; or all)");
  }
  return out;
}

}  // namespace

std::vector<fs::path> list_scenes_in_split(const fs::path& dir, const std::string& split) {
  if (split != "all" && SceneDatasetConfig::is_config_file(dir))
    return config_scenes_in_split(dir, split);
  std::vector<fs::path> all = list_scenes(dir);
  const fs::path manifest = dir / "manifest.json";
  std::error_code ec;
  if (split == "all" || !fs::is_regular_file(manifest, ec)) return all;
  const json j = read_json(manifest);
  const JsonField scenes = JsonField(j, manifest.string())["scenes"];
  std::set<std::string> ids, splits;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const std::string s = scenes[i].get_or<std::string>("split", "");
    splits.insert(s);
    if (s == split) ids.insert(scenes[i]["id"].as_string());
  }
  if (ids.empty()) {
    std::string names;
    for (const auto& s : splits) names += (names.empty() ? "" : ", ") + s;
    throw UsageError(manifest.string() + ": no scene in split \"" + split + "\" (splits: " + names +
                     ", all)");
  }
  std::vector<fs::path> out;
  for (const auto& p : all) {
    // list_scenes names each scene by its mesh file, "<id>.<ext>" (or a Replica folder "<id>").
    std::string id = p.filename().string();
    const auto dot = id.find('.');
    if (dot != std::string::npos) id = id.substr(0, dot);
    if (ids.count(id)) out.push_back(p);
  }
  return out;
}

}  // namespace beyond
