// NavMesh files, the on-disk cache, the scene hash and OBJ export.
#include "navmesh_internal.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/text.hpp>

#include <cctype>
#include <cstdio>
#include <cstring>

namespace beyond {

static_assert(sizeof(dtTileRef) == 4, "file format assumes 32-bit Detour references");

namespace {

constexpr char kMagic[8] = {'B', 'Y', 'N', 'A', 'V', 'M', 'S', 'H'};
constexpr uint32_t kVersion = 1;

// Little-endian byte writer/reader (the Detour tile blobs themselves are native-endian; Detour
// rejects a blob of the other endianness by its magic number).
class Writer {
 public:
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void u64(uint64_t v) {
    for (int i = 0; i < 8; ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  void f32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void bytes(const void* p, size_t n) { buf_.append(static_cast<const char*>(p), n); }
  std::string& str() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const std::string& buf, size_t end, std::string file)
      : buf_(buf), end_(end), file_(std::move(file)) {}
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
      v |= static_cast<uint32_t>(static_cast<unsigned char>(buf_[pos_ + static_cast<size_t>(i)]))
           << (8 * i);
    pos_ += 4;
    return v;
  }
  uint64_t u64() {
    const uint64_t lo = u32();
    const uint64_t hi = u32();
    return lo | (hi << 32);
  }
  float f32() {
    const uint32_t bits = u32();
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  const char* bytes(size_t n) {
    need(n);
    const char* p = buf_.data() + pos_;
    pos_ += n;
    return p;
  }
  void need(size_t n) const {
    if (n > end_ - pos_) throw InputError(file_, "", "truncated navmesh file");
  }

 private:
  const std::string& buf_;
  size_t end_;
  size_t pos_ = 0;
  std::string file_;
};

std::string sanitize(const std::string& id) {
  std::string out;
  for (char c : id)
    out.push_back((std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')
                      ? c
                      : '_');
  if (out.empty() || out[0] == '.') out = "scene" + out;
  return out;
}

}  // namespace

uint64_t scene_geometry_hash(const Scene& scene) {
  Writer w;
  uint64_t h = fnv1a64("beyond-scene-geometry-v1");
  auto flush = [&](bool force) {
    if (force || w.str().size() >= (1u << 16)) {
      h = fnv1a64(w.str(), h);
      w.str().clear();
    }
  };
  w.u64(scene.positions.size());
  w.u64(scene.triangles.size());
  for (const Vec3f& p : scene.positions) {
    for (int k = 0; k < 3; ++k) w.f32(p[k]);
    flush(false);
  }
  for (const Vec3i& t : scene.triangles) {
    for (int k = 0; k < 3; ++k) w.u32(static_cast<uint32_t>(t[k]));
    flush(false);
  }
  flush(true);
  // Only a scene that leaves the open sky out has it in its hash: other hashes are unchanged.
  if (!scene.open_sky_walkable) h = fnv1a64("open sky not walkable", h);
  return h;
}

void NavMesh::save(const fs::path& path) const {
  const Impl& m = *impl_;
  const dtNavMesh& nav = *m.mesh;
  Writer w;
  w.bytes(kMagic, sizeof(kMagic));
  w.u32(kVersion);
  w.u64(m.settings.hash());
  w.u64(m.scene_hash);
  const std::string sj = to_json(m.settings).dump();
  w.u32(static_cast<uint32_t>(sj.size()));
  w.bytes(sj.data(), sj.size());
  w.u32(static_cast<uint32_t>(m.info.grid_width));
  w.u32(static_cast<uint32_t>(m.info.grid_height));
  const dtNavMeshParams* p = nav.getParams();
  for (int k = 0; k < 3; ++k) w.f32(p->orig[k]);
  w.f32(p->tileWidth);
  w.f32(p->tileHeight);
  w.u32(static_cast<uint32_t>(p->maxTiles));
  w.u32(static_cast<uint32_t>(p->maxPolys));
  uint32_t ntiles = 0;
  for (int i = 0; i < nav.getMaxTiles(); ++i) {
    const dtMeshTile* t = nav.getTile(i);
    if (t && t->header && t->dataSize > 0) ++ntiles;
  }
  w.u32(ntiles);
  for (int i = 0; i < nav.getMaxTiles(); ++i) {
    const dtMeshTile* t = nav.getTile(i);
    if (!t || !t->header || t->dataSize <= 0) continue;
    w.u32(nav.getTileRef(t));
    w.u32(static_cast<uint32_t>(t->dataSize));
    w.bytes(t->data, static_cast<size_t>(t->dataSize));
  }
  w.u64(fnv1a64(w.str()));
  write_file_atomic(path, w.str());
}

NavMesh NavMesh::load(const fs::path& path) {
  const std::string file = path.string();
  const std::string buf = read_file(path);
  if (buf.size() < sizeof(kMagic) + 12 || std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
    throw InputError(file, "", "not a beyond navmesh file");
  {
    Reader tail(buf, buf.size(), file);
    tail.bytes(buf.size() - 8);
    if (tail.u64() != fnv1a64(std::string_view(buf.data(), buf.size() - 8)))
      throw InputError(file, "", "checksum mismatch (corrupt navmesh file)");
  }
  Reader r(buf, buf.size() - 8, file);
  r.bytes(sizeof(kMagic));
  const uint32_t version = r.u32();
  if (version != kVersion)
    throw InputError(file, "version",
                     "unsupported navmesh file version " + std::to_string(version) + " (expected " +
                         std::to_string(kVersion) + ")");
  const uint64_t settings_hash = r.u64();
  auto impl = std::make_shared<Impl>();
  impl->scene_hash = r.u64();
  const uint32_t jlen = r.u32();
  const std::string sj(r.bytes(jlen), jlen);
  json j;
  try {
    j = json::parse(sj);
  } catch (const json::exception& e) {
    throw InputError(file, "settings", std::string("unreadable: ") + e.what());
  }
  impl->settings = navmesh_settings_from_json(j, file);
  if (impl->settings.hash() != settings_hash)
    throw InputError(file, "settings", "hash does not match the stored settings");
  impl->info.grid_width = static_cast<int>(r.u32());
  impl->info.grid_height = static_cast<int>(r.u32());
  dtNavMeshParams params;
  std::memset(&params, 0, sizeof(params));
  for (int k = 0; k < 3; ++k) params.orig[k] = r.f32();
  params.tileWidth = r.f32();
  params.tileHeight = r.f32();
  params.maxTiles = static_cast<int>(r.u32());
  params.maxPolys = static_cast<int>(r.u32());
  const uint32_t ntiles = r.u32();
  if (ntiles == 0 || params.maxTiles <= 0 || ntiles > static_cast<uint32_t>(params.maxTiles))
    throw InputError(file, "tiles", "bad tile count");
  impl->mesh.reset(dtAllocNavMesh());
  if (!impl->mesh || dtStatusFailed(impl->mesh->init(&params)))
    throw InputError(file, "params", "Detour rejected the navmesh parameters");
  for (uint32_t i = 0; i < ntiles; ++i) {
    const dtTileRef ref = r.u32();
    const uint32_t size = r.u32();
    if (size < sizeof(dtMeshHeader)) throw InputError(file, "tiles", "tile too small");
    const char* src = r.bytes(size);
    auto* data = static_cast<unsigned char*>(dtAlloc(static_cast<int>(size), DT_ALLOC_PERM));
    if (!data) throw Error("out of memory loading " + file);
    std::memcpy(data, src, size);
    const dtStatus st =
        impl->mesh->addTile(data, static_cast<int>(size), DT_TILE_FREE_DATA, ref, nullptr);
    if (dtStatusFailed(st)) {
      dtFree(data);
      throw InputError(file, "tiles",
                       dtStatusDetail(st, DT_WRONG_MAGIC) || dtStatusDetail(st, DT_WRONG_VERSION)
                           ? "tile is not Detour data of this version/endianness"
                           : "Detour rejected a tile");
    }
  }
  impl->finalize();
  return NavMesh(std::move(impl));
}

fs::path NavMesh::cache_path(const Scene& scene, const NavMeshSettings& settings,
                             const fs::path& cache_dir) {
  const uint64_t key = fnv1a64(hex_digits(scene_geometry_hash(scene)) + to_json(settings).dump());
  return cache_dir / (sanitize(scene.id) + "-" + hex_digits(key) + ".navmesh");
}

NavMesh NavMesh::build_cached(const Scene& scene, const NavMeshSettings& settings,
                              const fs::path& cache_dir) {
  settings.validate("navmesh settings");
  const fs::path path = cache_path(scene, settings, cache_dir);
  const uint64_t scene_hash = scene_geometry_hash(scene);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    try {
      NavMesh m = load(path);
      if (m.scene_hash() == scene_hash && m.settings() == settings) {
        m.impl_->info.from_cache = true;
        log_debug("navmesh cache hit: loaded " + path.string());
        return m;
      }
      log_debug("navmesh cache file " + path.string() + " is for other inputs; rebuilding");
    } catch (const InputError& e) {
      log_warn(std::string("navmesh cache: ") + e.what() + "; rebuilding");
    }
  }
  NavMesh m = build(scene, settings);
  m.save(path);
  log_debug("navmesh cache miss: built and saved " + path.string());
  return m;
}

void NavMesh::export_obj(const fs::path& path) const {
  const TriMesh mesh = walkable_mesh();
  std::string out;
  out.reserve(mesh.positions.size() * 40 + mesh.triangles.size() * 24 + 128);
  char line[128];
  std::snprintf(line, sizeof(line), "# beyond navmesh walkable surface: %zu vertices, %zu faces\n",
                mesh.positions.size(), mesh.triangles.size());
  out += line;
  for (const Vec3f& p : mesh.positions) {
    std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", static_cast<double>(p.x()),
                  static_cast<double>(p.y()), static_cast<double>(p.z()));
    out += line;
  }
  for (const Vec3i& t : mesh.triangles) {
    std::snprintf(line, sizeof(line), "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += line;
  }
  write_file_atomic(path, out);
}

}  // namespace beyond
