#pragma once
// Internals shared by the navmesh sources: the immutable mesh data, per-polygon tables and the
// per-thread Detour query state.
#include <beyond/nav/navmesh.hpp>

#include <DetourNavMesh.h>
#include <DetourNavMeshQuery.h>

#include <array>
#include <mutex>

namespace beyond {

namespace detail {

enum PolyFlags : unsigned short {
  kPolyWalk = 0x01,      // walkable (the query filter includes only these)
  kPolyDisabled = 0x04,  // zero-area polygon, switched off as Habitat does
};

constexpr float kZeroPolyArea = 1e-5f;  // m², Habitat's threshold for disabling a polygon
constexpr int kMaxSearchNodes = 65535;  // Detour's node pool limit (Habitat uses 2048)
constexpr int kMaxPathPolys = 8192;
constexpr int kMaxStraightPoints = 8192;

struct NavMeshDeleter {
  void operator()(dtNavMesh* m) const { dtFreeNavMesh(m); }
};
struct NavQueryDeleter {
  void operator()(dtNavMeshQuery* q) const { dtFreeNavMeshQuery(q); }
};

using Triangle = std::array<Vec3f, 3>;

/// Appends the detail triangles of one polygon (world positions).
void poly_triangles(const dtMeshTile* tile, const dtPoly* poly, std::vector<Triangle>& out);
double triangle_area(const Triangle& t);

/// Per-thread scratch: a Detour query and result buffers.
/// `keep_alive` is set for NavQuery objects (they may outlive every NavMesh handle) and left
/// empty for the states pooled inside the mesh itself (which would otherwise form a cycle).
struct Snapped {
  dtPolyRef ref = 0;
  Vec3f point = Vec3f::Zero();
};

/// The last few snap_poly() answers of one query state. findNearestPoly is a pure function of
/// the mesh, the point and the box, and a follower asks it again and again for the same points
/// (the goal of every path query of a step, the agent's position of every step it simulates):
/// equal inputs (bit for bit) get the stored answer.
struct SnapCache {
  struct Entry {
    Vec3f point, half_extents;
    std::optional<Snapped> answer;
  };
  static constexpr size_t kSize = 8;
  std::array<Entry, kSize> entries;
  size_t used = 0, next = 0;
};

struct QueryState {
  const NavMesh::Impl* impl;
  std::shared_ptr<const NavMesh::Impl> keep_alive;
  std::unique_ptr<dtNavMeshQuery, NavQueryDeleter> query;
  std::vector<dtPolyRef> polys;
  std::vector<float> straight;
  mutable SnapCache snaps;  ///< one thread at a time, like the query
  QueryState(const NavMesh::Impl* mesh, std::shared_ptr<const NavMesh::Impl> keep);
};

std::optional<Snapped> snap_poly(const QueryState& q, const Vec3f& p, const Vec3f& half_extents);
PathResult find_path(QueryState& q, const Vec3f& start, const Vec3f& goal, bool with_points);
Vec3f try_step(QueryState& q, const Vec3f& from, const Vec3f& to, bool sliding);

}  // namespace detail

struct NavMesh::Impl {
  NavMeshSettings settings;
  uint64_t scene_hash = 0;
  NavMeshBuildInfo info;
  std::unique_ptr<dtNavMesh, detail::NavMeshDeleter> mesh;
  dtQueryFilter filter;

  // Per-polygon tables in (tile index, polygon index) order.
  std::vector<int> tile_base;  // per tile slot: index of its first polygon
  std::vector<dtPolyRef> poly_ref;
  std::vector<int> poly_island;   // -1 when disabled
  std::vector<double> poly_area;  // m², detail triangles
  std::vector<NavIsland> islands;
  std::vector<std::vector<int>> island_polys;   // polygon indices, ascending
  std::vector<std::vector<double>> island_cdf;  // running area sums over island_polys
  double area = 0.0;
  int enabled_polys = 0;
  Aabb bounds;

  // Pool of query states lent to NavMesh's thread-safe convenience methods.
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<detail::QueryState>> pool;

  Impl() {
    filter.setIncludeFlags(detail::kPolyWalk);
    filter.setExcludeFlags(0);
  }
  /// Index into the polygon tables, or -1 for an invalid reference.
  int poly_index(dtPolyRef ref) const;
  /// Island of a polygon reference, or -1.
  int island_of_ref(dtPolyRef ref) const;
  /// Disables zero-area polygons and fills every table from `mesh`.
  void finalize();
};

}  // namespace beyond
