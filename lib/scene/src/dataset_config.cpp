/// Habitat's *.scene_dataset_config.json: the stage files and their semantic files.
#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/dataset_config.hpp>

#include <glob.h>

#include <algorithm>

namespace beyond {

namespace {

constexpr const char* kAssetNameTag = "%%CONFIG_NAME_AS_ASSET_FILENAME%%";

/// The files matching `pattern` (POSIX glob(3): *, ? and [...] in any component), sorted.
std::vector<fs::path> glob_files(const fs::path& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<fs::path> out;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) {
      std::error_code ec;
      if (fs::is_regular_file(g.gl_pathv[i], ec)) out.emplace_back(g.gl_pathv[i]);
    }
  ::globfree(&g);
  if (rc != 0 && rc != GLOB_NOMATCH)
    throw Error(pattern.string() + ": cannot list the files this pattern names");
  return out;
}

/// `p` made absolute and normal, so that two spellings of one file compare equal.
fs::path normal_absolute(const fs::path& p) {
  return fs::absolute(p).lexically_normal();
}

/// The file name without its last two extensions, habitat-sim's value for the tag.
std::string asset_name_base(const fs::path& render_asset) {
  return render_asset.stem().stem().string();
}

}  // namespace

bool SceneDatasetConfig::is_config_file(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string end = ".scene_dataset_config.json";
  return name.size() > end.size() && name.compare(name.size() - end.size(), end.size(), end) == 0;
}

SceneDatasetConfig::Attributes SceneDatasetConfig::read_attributes(const json& j,
                                                                   const std::string& file,
                                                                   const std::string& path) {
  Attributes a;
  if (j.is_null()) return a;
  const JsonField f(j, file, path);
  if (!j.is_object()) f.fail("must be an object");
  a.render_asset = f.get_or<std::string>("render_asset", "");
  a.semantic_asset = f.get_or<std::string>("semantic_asset", "");
  a.semantic_descriptor = f.get_or<std::string>("semantic_descriptor_filename", "");
  a.nav_asset = f.get_or<std::string>("nav_asset", "");
  if (f.has("has_semantic_textures"))
    a.has_semantic_textures = f["has_semantic_textures"].as_bool() ? 1 : 0;
  return a;
}

SceneDatasetConfig SceneDatasetConfig::read(const fs::path& file) {
  SceneDatasetConfig c;
  c.file_ = normal_absolute(file);
  const std::string name = file.string();
  const json j = read_json(file);
  const JsonField root(j, name);
  if (!j.is_object()) root.fail("must be a JSON object");
  if (!root.has("stages")) root.fail("has no \"stages\" (a scene dataset config names its stages)");
  const JsonField stages = root["stages"];
  if (!stages.value().is_object()) stages.fail("must be an object");
  if (stages.has("default_attributes"))
    c.defaults_ =
        read_attributes(stages.value()["default_attributes"], name, "stages.default_attributes");
  if (!stages.has("paths")) stages.fail("has no \"paths\" (extension -> file patterns)");
  const JsonField paths = stages["paths"];
  if (!paths.value().is_object()) paths.fail("must be an object (extension -> file patterns)");

  std::vector<fs::path> files;
  for (const auto& [ext, list] : paths.value().items()) {
    const JsonField patterns = paths[ext];
    if (!list.is_array()) patterns.fail("must be a list of file patterns");
    for (size_t i = 0; i < patterns.size(); ++i) {
      const fs::path pattern = c.folder() / patterns[i].as_string();
      for (const fs::path& match : glob_files(pattern)) {
        if (ext != ".json") {
          files.push_back(normal_absolute(match));
          continue;
        }
        // A stage config file: its render asset is relative to it.
        const json sj = read_json(match);
        ConfiguredStage s;
        s.attributes = read_attributes(sj, match.string(), "");
        if (s.attributes.render_asset.empty())
          JsonField(sj, match.string()).fail("has no \"render_asset\"");
        s.render_asset = normal_absolute(match.parent_path() / s.attributes.render_asset);
        for (std::string* v : {&s.attributes.semantic_asset, &s.attributes.semantic_descriptor,
                               &s.attributes.nav_asset})
          if (!v->empty() && v->find(kAssetNameTag) == std::string::npos)
            *v = (match.parent_path() / *v).string();  // relative to the stage config
        files.push_back(s.render_asset);
        c.configured_.push_back(std::move(s));
      }
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  if (files.empty())
    paths.fail("matches no stage file under " + c.folder().string() +
               " (the patterns are relative to the config's folder)");
  c.stage_files_ = std::move(files);
  // Defaults without the tag are relative to the config's folder.
  for (std::string* v :
       {&c.defaults_.semantic_asset, &c.defaults_.semantic_descriptor, &c.defaults_.nav_asset})
    if (!v->empty() && v->find(kAssetNameTag) == std::string::npos) *v = (c.folder() / *v).string();
  return c;
}

StageAssets SceneDatasetConfig::resolve(const fs::path& render_asset, const Attributes& own) const {
  auto pick = [&](const std::string& mine, const std::string& fallback) -> fs::path {
    std::string v = mine.empty() ? fallback : mine;
    if (v.empty()) return {};
    const size_t at = v.find(kAssetNameTag);
    if (at == std::string::npos) return normal_absolute(v);
    v.replace(at, std::string(kAssetNameTag).size(), asset_name_base(render_asset));
    return normal_absolute(render_asset.parent_path() / v);
  };
  StageAssets s;
  s.render_asset = render_asset;
  s.semantic_asset = pick(own.semantic_asset, defaults_.semantic_asset);
  s.semantic_descriptor = pick(own.semantic_descriptor, defaults_.semantic_descriptor);
  s.nav_asset = pick(own.nav_asset, defaults_.nav_asset);
  const int textures =
      own.has_semantic_textures >= 0 ? own.has_semantic_textures : defaults_.has_semantic_textures;
  s.has_semantic_textures = textures == 1;
  return s;
}

StageAssets SceneDatasetConfig::assets_for(const fs::path& render_asset) const {
  const fs::path p = normal_absolute(render_asset);
  for (const ConfiguredStage& s : configured_)
    if (s.render_asset == p) return resolve(p, s.attributes);
  return resolve(p, Attributes{});
}

}  // namespace beyond
