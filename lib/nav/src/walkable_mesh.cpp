// The walkable surface as one welded triangle mesh, clean enough for exact geodesics.
#include "navmesh_internal.hpp"

#include <beyond/core/log.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace beyond {

namespace {

constexpr float kWeldTol = 1e-4f;         // m: vertices closer than this merge
constexpr double kMinAltitude = 1e-5;     // m: a triangle flatter than this is degenerate
constexpr double kMinSliverArea = 1e-10;  // m²

struct CellKey {
  int64_t x, y, z;
  int island;
  bool operator==(const CellKey& o) const {
    return x == o.x && y == o.y && z == o.z && island == o.island;
  }
};
struct CellHash {
  size_t operator()(const CellKey& k) const {
    uint64_t h = static_cast<uint64_t>(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<uint64_t>(k.y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.z) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    h ^= static_cast<uint64_t>(k.island) + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

// Merges points closer than kWeldTol that belong to the same island.
class Welder {
 public:
  int add(const Vec3f& p, int island) {
    const int64_t cx = cell(p.x()), cy = cell(p.y()), cz = cell(p.z());
    int best = -1;
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find({cx + dx, cy + dy, cz + dz, island});
          if (it == grid_.end()) continue;
          for (int v : it->second)
            if ((positions[static_cast<size_t>(v)] - p).norm() <= kWeldTol &&
                (best < 0 || v < best))
              best = v;
        }
    if (best >= 0) return best;
    const int id = static_cast<int>(positions.size());
    positions.push_back(p);
    vertex_island.push_back(island);
    grid_[{cx, cy, cz, island}].push_back(id);
    return id;
  }
  std::vector<Vec3f> positions;
  std::vector<int> vertex_island;

 private:
  static int64_t cell(float v) { return static_cast<int64_t>(std::floor(v / kWeldTol)); }
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid_;
};

uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<uint32_t>(std::min(a, b));
  const auto hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

bool degenerate(const std::vector<Vec3f>& pos, const Vec3i& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3d a = pos[static_cast<size_t>(t[0])].cast<double>();
  const Vec3d b = pos[static_cast<size_t>(t[1])].cast<double>();
  const Vec3d c = pos[static_cast<size_t>(t[2])].cast<double>();
  const double twice_area = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return 0.5 * twice_area < kMinSliverArea || twice_area / longest < kMinAltitude;
}

// Splits triangle edges that have another boundary vertex lying on them (T-junctions), so
// that neighbouring triangles share whole edges. One edge per triangle per pass.
int split_t_junctions(const std::vector<Vec3f>& pos, const std::vector<int>& vertex_island,
                      std::vector<Vec3i>& tris, std::vector<int>& tri_island,
                      std::vector<int>& tri_source) {
  std::unordered_map<uint64_t, int> edge_count;
  edge_count.reserve(tris.size() * 3);
  for (const Vec3i& t : tris)
    for (int k = 0; k < 3; ++k) ++edge_count[edge_key(t[k], t[(k + 1) % 3])];

  // Boundary vertices in a coarse XZ grid.
  constexpr float kCell = 0.5f;
  auto gkey = [](int64_t gx, int64_t gz) {
    return (static_cast<uint64_t>(gx) << 32) ^ static_cast<uint64_t>(gz & 0xffffffff);
  };
  std::unordered_map<uint64_t, std::vector<int>> grid;
  std::vector<char> on_boundary(pos.size(), 0);
  for (const Vec3i& t : tris)
    for (int k = 0; k < 3; ++k)
      if (edge_count[edge_key(t[k], t[(k + 1) % 3])] == 1) {
        on_boundary[static_cast<size_t>(t[k])] = 1;
        on_boundary[static_cast<size_t>(t[(k + 1) % 3])] = 1;
      }
  for (size_t v = 0; v < pos.size(); ++v)
    if (on_boundary[v])
      grid[gkey(static_cast<int64_t>(std::floor(pos[v].x() / kCell)),
                static_cast<int64_t>(std::floor(pos[v].z() / kCell)))]
          .push_back(static_cast<int>(v));

  int splits = 0;
  std::vector<Vec3i> out;
  std::vector<int> out_island, out_source;
  out.reserve(tris.size());
  for (size_t ti = 0; ti < tris.size(); ++ti) {
    const Vec3i t = tris[ti];
    bool split = false;
    for (int k = 0; k < 3 && !split; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      if (edge_count[edge_key(a, b)] != 1) continue;
      const Vec3d pa = pos[static_cast<size_t>(a)].cast<double>();
      const Vec3d pb = pos[static_cast<size_t>(b)].cast<double>();
      const Vec3d ab = pb - pa;
      const double len2 = ab.squaredNorm();
      if (len2 <= 0) continue;
      std::vector<std::pair<double, int>> on_edge;
      const int64_t gx0 =
          static_cast<int64_t>(std::floor((std::min(pa.x(), pb.x()) - kWeldTol) / kCell));
      const int64_t gx1 =
          static_cast<int64_t>(std::floor((std::max(pa.x(), pb.x()) + kWeldTol) / kCell));
      const int64_t gz0 =
          static_cast<int64_t>(std::floor((std::min(pa.z(), pb.z()) - kWeldTol) / kCell));
      const int64_t gz1 =
          static_cast<int64_t>(std::floor((std::max(pa.z(), pb.z()) + kWeldTol) / kCell));
      for (int64_t gx = gx0; gx <= gx1; ++gx)
        for (int64_t gz = gz0; gz <= gz1; ++gz) {
          auto it = grid.find(gkey(gx, gz));
          if (it == grid.end()) continue;
          for (int v : it->second) {
            if (v == a || v == b || v == c) continue;
            if (vertex_island[static_cast<size_t>(v)] != tri_island[ti]) continue;
            const Vec3d pv = pos[static_cast<size_t>(v)].cast<double>();
            const double s = (pv - pa).dot(ab) / len2;
            if (s <= 1e-6 || s >= 1 - 1e-6) continue;
            if ((pa + s * ab - pv).norm() > kWeldTol) continue;
            on_edge.emplace_back(s, v);
          }
        }
      if (on_edge.empty()) continue;
      std::sort(on_edge.begin(), on_edge.end());
      on_edge.erase(std::unique(on_edge.begin(), on_edge.end(),
                                [](const auto& x, const auto& y) { return x.second == y.second; }),
                    on_edge.end());
      int prev = a;
      for (const auto& [s, v] : on_edge) {
        (void)s;
        out.emplace_back(prev, v, c);
        out_island.push_back(tri_island[ti]);
        out_source.push_back(tri_source[ti]);
        prev = v;
      }
      out.emplace_back(prev, b, c);
      out_island.push_back(tri_island[ti]);
      out_source.push_back(tri_source[ti]);
      split = true;
      ++splits;
    }
    if (!split) {
      out.push_back(t);
      out_island.push_back(tri_island[ti]);
      out_source.push_back(tri_source[ti]);
    }
  }
  tris.swap(out);
  tri_island.swap(out_island);
  tri_source.swap(out_source);
  return splits;
}

// weld_triangle_soup, and the input triangle each output triangle comes from.
TriMesh weld_soup(const std::vector<Vec3f>& corners, const std::vector<int>* groups,
                  std::vector<int>* triangle_group, std::vector<int>* triangle_source) {
  const size_t ntri = corners.size() / 3;
  Welder welder;
  std::vector<Vec3i> tris;
  std::vector<int> tri_island, tri_source;
  tris.reserve(ntri);
  tri_island.reserve(ntri);
  tri_source.reserve(ntri);
  for (size_t i = 0; i < ntri; ++i) {
    const int island = groups && i < groups->size() ? (*groups)[i] : 0;
    Vec3i idx;
    for (int k = 0; k < 3; ++k)
      idx[k] = welder.add(corners[3 * i + static_cast<size_t>(k)], island);
    tris.push_back(idx);
    tri_island.push_back(island);
    tri_source.push_back(static_cast<int>(i));
  }
  const std::vector<Vec3f>& pos = welder.positions;

  // Drop degenerate triangles, wind the rest counter-clockwise seen from +Y.
  auto clean = [&]() {
    size_t w = 0;
    for (size_t i = 0; i < tris.size(); ++i) {
      Vec3i t = tris[i];
      if (degenerate(pos, t)) continue;
      const Vec3f n = (pos[static_cast<size_t>(t[1])] - pos[static_cast<size_t>(t[0])])
                          .cross(pos[static_cast<size_t>(t[2])] - pos[static_cast<size_t>(t[0])]);
      if (n.y() < 0.f) std::swap(t[1], t[2]);
      tris[w] = t;
      tri_island[w] = tri_island[i];
      tri_source[w] = tri_source[i];
      ++w;
    }
    tris.resize(w);
    tri_island.resize(w);
    tri_source.resize(w);
  };
  clean();
  const size_t dropped = ntri - tris.size();
  int splits = 0;
  for (int pass = 0; pass < 16; ++pass) {
    const int n = split_t_junctions(pos, welder.vertex_island, tris, tri_island, tri_source);
    if (n == 0) break;
    splits += n;
  }
  clean();
  if (dropped > 0 || splits > 0)
    log_debug("weld: dropped " + std::to_string(dropped) + " degenerate triangles, split " +
              std::to_string(splits) + " T-junction edges");

  // Keep only referenced vertices, in their original order.
  std::vector<int> remap(pos.size(), -1);
  for (const Vec3i& t : tris)
    for (int k = 0; k < 3; ++k) remap[static_cast<size_t>(t[k])] = 0;
  TriMesh out;
  for (size_t v = 0; v < pos.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<int>(out.positions.size());
      out.positions.push_back(pos[v]);
    }
  out.triangles.reserve(tris.size());
  for (const Vec3i& t : tris)
    out.triangles.emplace_back(remap[static_cast<size_t>(t[0])], remap[static_cast<size_t>(t[1])],
                               remap[static_cast<size_t>(t[2])]);
  if (triangle_group) *triangle_group = std::move(tri_island);
  if (triangle_source) *triangle_source = std::move(tri_source);
  return out;
}

}  // namespace

TriMesh weld_triangle_soup(const std::vector<Vec3f>& corners, const std::vector<int>* groups,
                           std::vector<int>* triangle_group) {
  return weld_soup(corners, groups, triangle_group, nullptr);
}

TriMesh NavMesh::walkable_mesh(std::vector<int>* triangle_island,
                               std::vector<int>* triangle_polygon) const {
  const Impl& m = *impl_;
  std::vector<Vec3f> corners;
  std::vector<int> groups, polygon_of;
  std::vector<detail::Triangle> poly_tris;
  for (size_t i = 0; i < m.poly_ref.size(); ++i) {
    const int island = m.poly_island[i];
    if (island < 0) continue;
    const dtMeshTile* tile = nullptr;
    const dtPoly* poly = nullptr;
    m.mesh->getTileAndPolyByRefUnsafe(m.poly_ref[i], &tile, &poly);
    poly_tris.clear();
    detail::poly_triangles(tile, poly, poly_tris);
    for (const auto& t : poly_tris) {
      corners.insert(corners.end(), t.begin(), t.end());
      groups.push_back(island);
      polygon_of.push_back(static_cast<int>(i));
    }
  }
  std::vector<int> source;
  TriMesh out = weld_soup(corners, &groups, triangle_island, &source);
  if (triangle_polygon) {
    triangle_polygon->resize(source.size());
    for (size_t t = 0; t < source.size(); ++t)
      (*triangle_polygon)[t] = polygon_of[static_cast<size_t>(source[t])];
  }
  return out;
}

std::vector<NavPolygonLink> NavMesh::polygon_links() const {
  const Impl& m = *impl_;
  std::vector<NavPolygonLink> out;
  for (size_t i = 0; i < m.poly_ref.size(); ++i) {
    if (m.poly_island[i] < 0) continue;
    const dtMeshTile* tile = nullptr;
    const dtPoly* poly = nullptr;
    m.mesh->getTileAndPolyByRefUnsafe(m.poly_ref[i], &tile, &poly);
    for (unsigned int l = poly->firstLink; l != DT_NULL_LINK; l = tile->links[l].next) {
      const dtLink& link = tile->links[l];
      const int nb = m.poly_index(link.ref);
      if (nb < 0 || m.poly_island[static_cast<size_t>(nb)] < 0) continue;
      const float* a = &tile->verts[poly->verts[link.edge] * 3];
      const float* b = &tile->verts[poly->verts[(link.edge + 1) % poly->vertCount] * 3];
      out.push_back({static_cast<int>(i), nb, Vec3f(a[0], a[1], a[2]), Vec3f(b[0], b[1], b[2])});
    }
  }
  return out;
}

}  // namespace beyond
