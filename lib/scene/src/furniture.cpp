/// Sweet Home 3D furniture catalogues (furniture.hpp): libzip for the archive, our reader for its
/// properties, assimp (through an IOSystem over the archive) for the models.
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/text.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/furniture.hpp>

#include "io_internal.hpp"

#include <zip.h>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

namespace beyond {

namespace {

// --- Java properties ----------------------------------------------------------------------------

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

bool properties_blank(char c) {
  return c == ' ' || c == '\t' || c == '\f';
}

// One logical line's key or value, escapes resolved, as UTF-16 code units (then joined to UTF-8,
// so that a \u surrogate pair becomes one code point).
std::string properties_unescape(const std::string& raw, const std::string& file, int line) {
  std::vector<uint32_t> units;
  for (size_t i = 0; i < raw.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(raw[i]);
    if (c != '\\' || i + 1 == raw.size()) {
      units.push_back(c);  // ISO-8859-1: the byte is the code point
      continue;
    }
    const char e = raw[++i];
    switch (e) {
      case 't':
        units.push_back('\t');
        break;
      case 'n':
        units.push_back('\n');
        break;
      case 'r':
        units.push_back('\r');
        break;
      case 'f':
        units.push_back('\f');
        break;
      case 'u': {
        uint32_t v = 0;
        for (int k = 0; k < 4; ++k) {
          const char h = i + 1 < raw.size() ? raw[++i] : '\0';
          const int d = h >= '0' && h <= '9'   ? h - '0'
                        : h >= 'a' && h <= 'f' ? h - 'a' + 10
                        : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                               : -1;
          if (d < 0)
            throw InputError(file, "line " + std::to_string(line),
                             "malformed \\uXXXX escape (four hex digits expected)");
          v = v * 16 + static_cast<uint32_t>(d);
        }
        units.push_back(v);
        break;
      }
      default:
        units.push_back(static_cast<unsigned char>(e));
        break;
    }
  }
  std::string out;
  for (size_t i = 0; i < units.size(); ++i) {
    uint32_t u = units[i];
    if (u >= 0xD800 && u < 0xDC00 && i + 1 < units.size() && units[i + 1] >= 0xDC00 &&
        units[i + 1] < 0xE000) {
      u = 0x10000 + ((u - 0xD800) << 10) + (units[i + 1] - 0xDC00);
      ++i;
    } else if (u >= 0xD800 && u < 0xE000) {
      u = 0xFFFD;  // a lone surrogate
    }
    append_utf8(out, u);
  }
  return out;
}

// --- zip archives (libzip) ----------------------------------------------------------------------

class ZipArchive {
 public:
  /// Opens the archive at `path`.
  explicit ZipArchive(const fs::path& path) : path_(path.string()) {
    int code = 0;
    z_ = zip_open(path_.c_str(), ZIP_RDONLY, &code);
    if (z_ == nullptr) fail(code);
  }
  /// Opens an archive already in memory (`bytes` must outlive it); `path` names it in errors.
  ZipArchive(const std::string& bytes, const fs::path& path) : path_(path.string()) {
    zip_error_t err;
    zip_error_init(&err);
    zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &err);
    if (src != nullptr) z_ = zip_open_from_source(src, ZIP_RDONLY, &err);
    if (z_ == nullptr) {
      if (src != nullptr) zip_source_free(src);  // not taken over by a failed open
      const int code = zip_error_code_zip(&err);
      zip_error_fini(&err);
      fail(code);
    }
    zip_error_fini(&err);
  }
  ~ZipArchive() {
    if (z_ != nullptr) zip_discard(z_);  // read-only: nothing to write back
  }
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  bool has(const std::string& name) const { return zip_name_locate(z_, name.c_str(), 0) >= 0; }

  std::string read(const std::string& name) const {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat(z_, name.c_str(), 0, &st) != 0 || (st.valid & ZIP_STAT_SIZE) == 0)
      throw InputError(path_, name, "not in the archive");
    // A declared size is only a claim: refuse what no furniture model needs (a zip bomb).
    constexpr zip_uint64_t kMaxBytes = zip_uint64_t{256} << 20;
    if (st.size > kMaxBytes)
      throw InputError(path_, name, "over 256 MiB uncompressed: not a furniture file");
    std::string bytes(static_cast<size_t>(st.size), '\0');  // before the handle: no leak
    zip_file_t* f = zip_fopen(z_, name.c_str(), 0);
    if (f == nullptr)
      throw InputError(path_, name, std::string("cannot open: ") + zip_strerror(z_));
    const zip_int64_t got = bytes.empty() ? 0 : zip_fread(f, bytes.data(), st.size);
    // One byte more must give end of file: libzip checks the CRC there, and an entry longer
    // than it declared is caught.
    char extra = 0;
    const zip_int64_t more = got < 0 ? 0 : zip_fread(f, &extra, 1);
    const std::string why = got < 0 || more < 0 ? zip_file_strerror(f) : "";
    zip_fclose(f);
    if (got < 0 || more < 0 || static_cast<zip_uint64_t>(got) != st.size || more != 0)
      throw InputError(path_, name,
                       "cannot read: " + (why.empty() ? "not the size it declares" : why));
    return bytes;
  }

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(int code) const {
    zip_error_t err;
    zip_error_init_with_code(&err, code);
    const std::string why = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw InputError(path_, "", "not a furniture catalogue (a zip archive): " + why);
  }

  std::string path_;
  zip_t* z_ = nullptr;
};

// An archive path: / as the separator, "." and ".." resolved (std::filesystem), no leading /.
std::string archive_path(const std::string& p) {
  std::string s = p;
  std::replace(s.begin(), s.end(), '\\', '/');
  return fs::path(s).lexically_normal().relative_path().generic_string();
}

// assimp's file access through the archive: the OBJ, then the MTL it names beside it.
class ZipStream : public Assimp::IOStream {
 public:
  explicit ZipStream(std::string bytes) : bytes_(std::move(bytes)) {}
  size_t Read(void* buffer, size_t size, size_t count) override {
    if (size == 0) return 0;
    const size_t n = std::min(count, (bytes_.size() - pos_) / size);
    std::memcpy(buffer, bytes_.data() + pos_, n * size);
    pos_ += n * size;
    return n;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  // As assimp's own streams: SET from the start; END back from the end (MemoryIOStream); CUR by
  // a signed offset passed as size_t (DefaultIOStream hands it to fseek as a long), so a
  // backward seek is (size_t)-k.
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    const size_t n = bytes_.size();
    if (origin == aiOrigin_SET) {
      if (offset > n) return aiReturn_FAILURE;
      pos_ = offset;
    } else if (origin == aiOrigin_END) {
      if (offset > n) return aiReturn_FAILURE;
      pos_ = n - offset;
    } else {
      const auto d = static_cast<std::ptrdiff_t>(offset);
      const auto at = static_cast<std::ptrdiff_t>(pos_) + d;
      if (at < 0 || at > static_cast<std::ptrdiff_t>(n)) return aiReturn_FAILURE;
      pos_ = static_cast<size_t>(at);
    }
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return pos_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

class ZipIOSystem : public Assimp::IOSystem {
 public:
  explicit ZipIOSystem(const fs::path& archive) : zip_(archive) {}
  bool Exists(const char* file) const override { return zip_.has(archive_path(file)); }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (mode != nullptr && std::strchr(mode, 'w') != nullptr) return nullptr;
    const std::string name = archive_path(file);
    if (!zip_.has(name)) return nullptr;
    return new ZipStream(zip_.read(name));
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

 private:
  ZipArchive zip_;
};

// --- catalogue entries --------------------------------------------------------------------------

double furniture_number(const std::string& file, const std::string& key, const std::string& v) {
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size() && std::isfinite(d)) return d;
  } catch (const std::exception&) {
  }
  throw InputError(file, key, "'" + v + "' is not a number");
}

bool furniture_bool(const std::string& v) {
  return v == "true" || v == "TRUE" || v == "True";
}

std::vector<std::string> furniture_tags(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream in(v);
  std::string t;
  while (std::getline(in, t, ',')) {
    const size_t a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(t.substr(a, b - a + 1));
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> parse_properties(
    const std::string& text, const std::string& name_for_errors) {
  std::vector<std::pair<std::string, std::string>> out;
  size_t i = 0;
  int line_no = 0;
  // The next natural line (without its terminator), or false at the end.
  auto natural = [&](std::string& line) {
    if (i >= text.size()) return false;
    const size_t end = text.find_first_of("\r\n", i);
    line = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
    i = end == std::string::npos ? text.size() : end + 1;
    if (end != std::string::npos && text[end] == '\r' && i < text.size() && text[i] == '\n') ++i;
    ++line_no;
    return true;
  };
  auto trailing_backslashes = [](const std::string& s) {
    size_t n = 0;
    while (n < s.size() && s[s.size() - 1 - n] == '\\') ++n;
    return n;
  };
  std::string line;
  while (natural(line)) {
    size_t start = 0;
    while (start < line.size() && properties_blank(line[start])) ++start;
    if (start == line.size() || line[start] == '#' || line[start] == '!') continue;
    const int first_line = line_no;
    std::string logical = line.substr(start);
    while (trailing_backslashes(logical) % 2 == 1) {
      logical.pop_back();
      std::string next;
      if (!natural(next)) break;
      size_t s = 0;
      while (s < next.size() && properties_blank(next[s])) ++s;
      logical += next.substr(s);
    }
    // The key ends at the first unescaped '=', ':' or blank.
    size_t k = 0;
    while (k < logical.size()) {
      const char c = logical[k];
      if (c == '\\') {
        k += 2;
        continue;
      }
      if (c == '=' || c == ':' || properties_blank(c)) break;
      ++k;
    }
    k = std::min(k, logical.size());
    size_t v = k;
    while (v < logical.size() && properties_blank(logical[v])) ++v;
    if (v < logical.size() && (logical[v] == '=' || logical[v] == ':')) ++v;
    while (v < logical.size() && properties_blank(logical[v])) ++v;
    out.emplace_back(properties_unescape(logical.substr(0, k), name_for_errors, first_line),
                     properties_unescape(logical.substr(v), name_for_errors, first_line));
  }
  return out;
}

FurnitureCatalog FurnitureCatalog::read(const fs::path& sh3f, const NamePatternTable& names) {
  std::error_code ec;
  if (!fs::exists(sh3f, ec)) throw InputError(sh3f.string(), "", "file not found");
  if (fs::is_directory(sh3f, ec))
    throw InputError(sh3f.string(), "", "is a folder, not a furniture catalogue (.sh3f)");
  FurnitureCatalog cat;
  cat.path = sh3f.string();
  const std::string bytes = read_file(sh3f);  // read once: hashed, then opened from memory
  cat.content_hash = hex_digits(fnv1a64(bytes));
  const ZipArchive zip(bytes, sh3f);
  const std::string props_name = "PluginFurnitureCatalog.properties";
  if (!zip.has(props_name))
    throw InputError(cat.path, props_name, "not in the archive: not a furniture catalogue");
  const std::string props_file = cat.path + ":" + props_name;
  std::map<int, std::map<std::string, std::string>> by_index;
  for (auto& [key, value] : parse_properties(zip.read(props_name), props_file)) {
    const size_t hash = key.rfind('#');
    if (hash == std::string::npos) {
      if (key == "id") cat.id = value;
      if (key == "name") cat.name = value;
      if (key == "version") cat.version = value;
      if (key == "license") cat.license = value;
      if (key == "provider") cat.provider = value;
      continue;
    }
    const std::string num = key.substr(hash + 1);
    if (num.empty() || num.size() > 9 ||
        !std::all_of(num.begin(), num.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;  // a '#' inside a top-level key: not an entry's
    by_index[std::stoi(num)][key.substr(0, hash)] = value;
  }
  const CategoryTable goals = CategoryTable::thesis_default();
  for (const auto& item : by_index) {
    const int n = item.first;
    const std::map<std::string, std::string>& kv = item.second;  // captured: not a binding
    auto get = [&](const char* k) {
      const auto it = kv.find(k);
      return it == kv.end() ? std::string() : it->second;
    };
    const std::string suffix = "#" + std::to_string(n);
    FurnitureEntry e;
    e.index = n;
    e.id = get("id");
    e.name = get("name");
    e.catalog_category = get("category");
    e.tags = furniture_tags(get("tags"));
    e.creator = get("creator");
    e.model = archive_path(get("model"));
    if (e.model.empty()) throw InputError(props_file, "model" + suffix, "missing");
    if (!zip.has(e.model))
      throw InputError(props_file, "model" + suffix, "'" + e.model + "' is not in the archive");
    e.multi_part = furniture_bool(get("multiPartModel"));
    auto size = [&](const char* k) {
      const std::string v = get(k);
      if (v.empty()) throw InputError(props_file, k + suffix, "missing");
      const double cm = furniture_number(props_file, k + suffix, v);
      if (!(cm > 0.0)) throw InputError(props_file, k + suffix, v + " is not a positive size");
      return cm / 100.0;
    };
    e.width = size("width");
    e.depth = size("depth");
    e.height = size("height");
    if (!get("elevation").empty())
      e.elevation = furniture_number(props_file, "elevation" + suffix, get("elevation")) / 100.0;
    if (!get("modelRotation").empty()) {
      std::stringstream in(get("modelRotation"));
      std::vector<std::string> parts;
      std::string p;
      while (in >> p) parts.push_back(p);
      if (parts.size() != 9)
        throw InputError(props_file, "modelRotation" + suffix,
                         std::to_string(parts.size()) + " numbers, 9 expected (a 3 x 3 matrix)");
      for (size_t k = 0; k < 9; ++k)
        e.model_rotation[k] = furniture_number(props_file, "modelRotation" + suffix, parts[k]);
    }
    e.door_or_window = furniture_bool(get("doorOrWindow"));
    e.staircase = !get("staircaseCutOutShape").empty();
    const NameMatch m = names.classify(e.name);
    e.kind = m.kind;
    e.category = m.category;
    e.rule = m.rule;
    if (e.kind == NameKind::Object)
      if (const GoalCategory* g = goals.goal_of_scene_category(e.category)) e.goal = g->name;
    cat.entries.push_back(std::move(e));
  }
  return cat;
}

Scene FurnitureCatalog::load_model(const FurnitureEntry& entry) const {
  const std::string display = path + ":" + entry.model;
  Scene s = io_detail::load_assimp_io(entry.model, std::make_unique<ZipIOSystem>(path), display,
                                      /*material_colors=*/true);
  if (s.triangles.empty()) throw InputError(display, "", "the model has no triangles");
  const Eigen::Matrix3d r =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(entry.model_rotation.data());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::vector<Eigen::Vector3d> rotated(s.positions.size());
  for (size_t i = 0; i < s.positions.size(); ++i) {
    rotated[i] = r * s.positions[i].cast<double>();
    lo = lo.cwiseMin(rotated[i]);
    hi = hi.cwiseMax(rotated[i]);
  }
  const Eigen::Vector3d target(entry.width, entry.height, entry.depth);
  const Eigen::Vector3d extent = hi - lo;
  Eigen::Vector3d scale;
  for (int k = 0; k < 3; ++k) scale[k] = extent[k] > 1e-12 ? target[k] / extent[k] : 1.0;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (size_t i = 0; i < s.positions.size(); ++i) {
    const Eigen::Vector3d p = rotated[i];
    s.positions[i] = Vec3f(static_cast<float>((p.x() - centre.x()) * scale.x()),
                           static_cast<float>((p.y() - lo.y()) * scale.y()),
                           static_cast<float>((p.z() - centre.z()) * scale.z()));
  }
  // Normals: through the inverse transpose of (scale * r); r need not be a rotation.
  const Eigen::Matrix3d m = scale.asDiagonal() * r;
  const Eigen::Matrix3d normal_map = m.inverse().transpose();
  const bool invertible = std::isfinite(m.determinant()) && std::abs(m.determinant()) > 1e-300 &&
                          normal_map.allFinite();
  for (Vec3f& n : s.normals) {
    const Eigen::Vector3d v =
        invertible ? Eigen::Vector3d(normal_map * n.cast<double>()) : Eigen::Vector3d::Zero();
    const double len = v.norm();
    n = len > 0.0 && std::isfinite(len) ? Vec3f((v / len).cast<float>()) : Vec3f(Vec3f::Zero());
  }
  // A mirroring transform turns the triangles inside out: keep them facing outwards.
  if (m.determinant() < 0.0)
    for (Vec3i& t : s.triangles) std::swap(t[1], t[2]);
  for (const Vec3f& p : s.positions)
    if (!p.allFinite())
      throw InputError(display, "", "its rotation and size give coordinates that are not finite");
  // Most catalogue OBJs have no normals: area-weighted vertex normals from the faces (outwards
  // after the winding fix above), so that every vertex of a placed model has a unit normal.
  if (s.normals.size() != s.positions.size()) {
    s.normals.assign(s.positions.size(), Vec3f::Zero());
    for (const Vec3i& t : s.triangles) {
      const Vec3f& a = s.positions[static_cast<size_t>(t[0])];
      const Vec3f n = (s.positions[static_cast<size_t>(t[1])] - a)
                          .cross(s.positions[static_cast<size_t>(t[2])] - a);
      for (int k = 0; k < 3; ++k) s.normals[static_cast<size_t>(t[k])] += n;
    }
    for (Vec3f& n : s.normals) {
      const float len = n.norm();
      n = len > 0.f && std::isfinite(len) ? Vec3f(n / len) : Vec3f(Vec3f::UnitY());
    }
  }
  s.id = entry.id;
  s.triangle_object.assign(s.triangles.size(), 0);
  return s;
}

std::vector<fs::path> list_furniture_catalogues(const fs::path& dir_or_file) {
  std::error_code ec;
  if (!fs::exists(dir_or_file, ec))
    throw InputError(dir_or_file.string(), "", "no such file or folder");
  if (!fs::is_directory(dir_or_file, ec)) return {dir_or_file};
  std::vector<fs::path> out;
  for (const auto& de : fs::directory_iterator(dir_or_file, ec))
    if (de.is_regular_file(ec) && de.path().extension() == ".sh3f") out.push_back(de.path());
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw InputError(dir_or_file.string(), "", "no furniture catalogue (*.sh3f) in this folder");
  return out;
}

fs::path default_furniture_dir() {
  const fs::path debian = "/usr/share/sweethome3d/furniture";
  std::error_code ec;
  if (!fs::is_directory(debian, ec)) return {};
  for (const auto& de : fs::directory_iterator(debian, ec))
    if (de.path().extension() == ".sh3f") return debian;
  return {};
}

// --- FurnitureLibrary ---------------------------------------------------------------------------

struct FurnitureLibrary::State {
  std::vector<FurnitureCatalog> catalogues;
  Options options;
  std::map<std::string, std::vector<Ref>> by_goal, by_category;
  mutable std::mutex mutex;
  /// Loaded models by (catalogue, entry); a null pointer for one left out.
  mutable std::map<std::pair<int, int>, std::shared_ptr<const Scene>> models;
  mutable std::vector<std::pair<std::string, std::string>> skipped;
};

FurnitureLibrary::FurnitureLibrary(std::vector<FurnitureCatalog> catalogues, Options options)
    : state_(std::make_unique<State>()) {
  state_->catalogues = std::move(catalogues);
  state_->options = options;
  for (size_t c = 0; c < state_->catalogues.size(); ++c) {
    const auto& entries = state_->catalogues[c].entries;
    for (size_t e = 0; e < entries.size(); ++e) {
      const Ref r{static_cast<int>(c), static_cast<int>(e)};
      if (!entries[e].goal.empty()) state_->by_goal[entries[e].goal].push_back(r);
      if (entries[e].kind == NameKind::Object && !entries[e].category.empty())
        state_->by_category[entries[e].category].push_back(r);
    }
  }
}

FurnitureLibrary::FurnitureLibrary(FurnitureLibrary&&) noexcept = default;
FurnitureLibrary& FurnitureLibrary::operator=(FurnitureLibrary&&) noexcept = default;
FurnitureLibrary::~FurnitureLibrary() = default;

FurnitureLibrary FurnitureLibrary::open(const std::vector<fs::path>& dirs_or_files,
                                        Options options) {
  std::vector<FurnitureCatalog> cats;
  for (const fs::path& p : dirs_or_files)
    for (const fs::path& f : list_furniture_catalogues(p))
      cats.push_back(FurnitureCatalog::read(f));
  return FurnitureLibrary(std::move(cats), options);
}

const std::vector<FurnitureCatalog>& FurnitureLibrary::catalogues() const {
  return state_->catalogues;
}

const FurnitureLibrary::Options& FurnitureLibrary::options() const {
  return state_->options;
}

const std::vector<FurnitureLibrary::Ref>& FurnitureLibrary::models_of(
    const std::string& goal_class) const {
  static const std::vector<Ref> kNone;
  const auto it = state_->by_goal.find(goal_class);
  return it == state_->by_goal.end() ? kNone : it->second;
}

const std::vector<FurnitureLibrary::Ref>& FurnitureLibrary::models_in_category(
    const std::string& category) const {
  static const std::vector<Ref> kNone;
  const auto it = state_->by_category.find(category);
  return it == state_->by_category.end() ? kNone : it->second;
}

const FurnitureCatalog& FurnitureLibrary::catalogue(Ref r) const {
  return state_->catalogues.at(static_cast<size_t>(r.catalogue));
}

const FurnitureEntry& FurnitureLibrary::entry(Ref r) const {
  return catalogue(r).entries.at(static_cast<size_t>(r.entry));
}

const Scene* FurnitureLibrary::model(Ref r) const {
  const FurnitureEntry& e = entry(r);  // checks the reference
  std::lock_guard<std::mutex> lock(state_->mutex);
  const auto key = std::make_pair(r.catalogue, r.entry);
  const auto it = state_->models.find(key);
  if (it != state_->models.end()) return it->second.get();
  std::shared_ptr<const Scene> m;
  try {
    auto s = std::make_shared<Scene>(catalogue(r).load_model(e));
    if (s->num_triangles() > state_->options.max_triangles)
      state_->skipped.emplace_back(e.id, std::to_string(s->num_triangles()) +
                                             " triangles, above the limit of " +
                                             std::to_string(state_->options.max_triangles));
    else
      m = std::move(s);
  } catch (const InputError& err) {
    state_->skipped.emplace_back(e.id, err.what());
  }
  state_->models.emplace(key, m);
  return m.get();
}

std::vector<std::pair<std::string, std::string>> FurnitureLibrary::skipped() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->skipped;
}

std::string FurnitureLibrary::hash() const {
  std::string text;
  for (const FurnitureCatalog& c : state_->catalogues) text += c.content_hash + "\n";
  text += "max_triangles " + std::to_string(state_->options.max_triangles) + "\n";
  char stretch[40];
  std::snprintf(stretch, sizeof stretch, "max_stretch %.17g\n", state_->options.max_stretch);
  text += stretch;
  return hex_digits(fnv1a64(text));
}

}  // namespace beyond
