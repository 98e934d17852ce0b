#pragma once
/// @file The navigation mesh: Recast builds it from a Scene's triangles, Detour answers queries
/// (snapping, islands, shortest paths, constrained motion). Metres, degrees, Y up.
///
/// Thread safety: a NavMesh is immutable after build/load and may be shared by any number of
/// threads. Detour queries need per-thread scratch memory (a dtNavMeshQuery); NavQuery owns one
/// and must be used by one thread at a time (make one per worker with NavMesh::make_query()).
/// The query methods on NavMesh itself are thread-safe too: each call borrows a NavQuery from
/// a mutex-protected pool inside the mesh. Results never depend on which query object ran them.
#include <beyond/core/io.hpp>
#include <beyond/core/math.hpp>
#include <beyond/core/params.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/trimesh.hpp>
#include <beyond/scene/scene.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// Recast build parameters (an rcConfig in world units, as habitat-sim's NavMeshSettings).
/// The defaults are Habitat's (NavMeshSettings::setDefaults).
struct NavMeshSettings {
  double cell_size = 0.05;          ///< XZ voxel size (m)
  double cell_height = 0.2;         ///< Y voxel size (m)
  double agent_height = 1.5;        ///< min floor-to-ceiling clearance (m), rounded up to cells
  double agent_radius = 0.1;        ///< erosion from obstacles and ledges (m), rounded up to cells
  double agent_max_climb = 0.2;     ///< max traversable step (m), rounded down to cells
  double agent_max_slope = 45.0;    ///< max walkable slope (degrees), [0, 90)
  double region_min_size = 20.0;    ///< regions smaller than size² cells are dropped (cells)
  double region_merge_size = 20.0;  ///< regions under size² cells merge into neighbours (cells)
  double edge_max_len = 12.0;       ///< max contour edge length (m); 0 = unlimited
  double edge_max_error = 1.3;      ///< max contour deviation from the raw outline (cells)
  int verts_per_poly = 6;           ///< max vertices per polygon, [3, 6]
  double detail_sample_dist = 6.0;  ///< detail mesh sample spacing (cells); < 0.9 = off
  double detail_sample_max_error = 1.0;          ///< max detail height error (cell heights)
  bool filter_low_hanging_obstacles = true;      ///< rcFilterLowHangingWalkableObstacles
  bool filter_ledge_spans = true;                ///< rcFilterLedgeSpans
  bool filter_walkable_low_height_spans = true;  ///< rcFilterWalkableLowHeightSpans

  /// Restores Habitat's defaults (the values above).
  void set_defaults() { *this = NavMeshSettings{}; }
  /// Throws InputError(source, field, ...) naming the first out-of-range field, in the format of
  /// ParamTable; agent_height must also round up to at least 3 cell heights.
  void validate(const std::string& source = "navmesh settings") const;
  /// Stable 64-bit hash of the canonical JSON (sorted keys, round-trip numbers).
  uint64_t hash() const;
  bool operator==(const NavMeshSettings& o) const;
  bool operator!=(const NavMeshSettings& o) const { return !(*this == o); }
};

/// The parameter table (keys, units, ranges, docs) of NavMeshSettings, declared once in
/// navmesh_settings.cpp.
const ParamTable<NavMeshSettings>& navmesh_settings_params();

/// All fields, snake_case keys as habitat-sim's Python properties (sorted, as hash() reads them).
json to_json(const NavMeshSettings& s);
/// Reads a (possibly partial) object: missing keys keep Habitat's default; an unknown key, a
/// wrong type or an out-of-range value throws InputError(source, field, ...), e.g.
/// `settings.json: verts_per_poly: 7 is out of range (expected an integer in [3, 6])`.
NavMeshSettings navmesh_settings_from_json(const json& j, const std::string& source = "<json>");

/// Habitat's snap search box: half extents (x, y, z) around the query point (m).
inline Vec3f habitat_snap_extents() {
  return Vec3f(2.f, 4.f, 2.f);
}

/// A connected component of the navmesh (polygons joined by Detour links).
struct NavIsland {
  int index = 0;        ///< position in NavMesh::islands() (discovery order over polygons)
  int polygons = 0;     ///< polygon count
  double area = 0.0;    ///< surface area of its detail triangles (m²)
  double radius = 0.0;  ///< Habitat's island radius: max distance from the mean of its polygons'
                        ///< vertices (one entry per polygon corner) to any of them (m)
  Vec3f centroid = Vec3f::Zero();  ///< that mean (m)
};

/// A Detour link from one polygon to another (polygon indices as in NavMesh::walkable_mesh()'s
/// triangle_polygon) across the edge a-b of the first polygon. Every link is listed from both
/// sides.
struct NavPolygonLink {
  int from = -1;            ///< polygon the link belongs to
  int to = -1;              ///< polygon it leads to
  Vec3f a = Vec3f::Zero();  ///< first end of the shared polygon edge (m)
  Vec3f b = Vec3f::Zero();  ///< second end (m)
};

/// Result of a shortest-path query (Detour findPath + findStraightPath, Habitat's method).
struct PathResult {
  enum class Status {
    kOk,            ///< points and length are valid
    kNoPath,        ///< start and goal are on different islands
    kStartOffMesh,  ///< no polygon within the snap box around the start
    kGoalOffMesh,   ///< no polygon within the snap box around the goal
    kPartial,       ///< Detour gave a partial result (out of nodes / buffer): treat as failure
  };
  Status status = Status::kNoPath;
  std::vector<Vec3f> points;  ///< straight-path corners from snapped start to snapped goal (m);
                              ///< empty unless kOk
  double length = 0.0;  ///< sum of 3D segment lengths (m); 0 unless kOk — check status first
  bool ok() const { return status == Status::kOk; }
};
const char* to_string(PathResult::Status status);

/// Which part of the mesh sample_point draws from.
struct SampleFilter {
  int island = -1;                 ///< only this island (index), -1 = any
  double min_island_radius = 0.0;  ///< only islands with radius >= this (m)
};

/// Facts about how a NavMesh came to be (for logs and for tests of the cache).
struct NavMeshBuildInfo {
  bool from_cache = false;   ///< loaded from a cache file instead of built
  double build_seconds = 0;  ///< wall time of the Recast/Detour build (0 when loaded)
  int grid_width = 0;        ///< voxel grid size along X (cells)
  int grid_height = 0;       ///< voxel grid size along Z (cells)
  int tiles = 0;             ///< Detour tiles
  int vertices = 0;          ///< polygon vertices
  int detail_triangles = 0;  ///< detail-mesh triangles of enabled polygons
};

/// Welds a triangle soup (3 corners per triangle) into a clean surface, as walkable_mesh() does:
/// merges corners closer than 1e-4 m (only within the same group, e.g. island), drops degenerate
/// triangles (area < 1e-10 m² or an altitude < 1e-5 m), splits edges at T-junctions (a vertex
/// of the same group within 1e-4 m of a boundary edge's interior) and winds every triangle
/// counter-clockwise seen from +Y. groups (optional, one per input triangle, default 0);
/// triangle_group (optional) receives the group of each output triangle.
TriMesh weld_triangle_soup(const std::vector<Vec3f>& corners,
                           const std::vector<int>* groups = nullptr,
                           std::vector<int>* triangle_group = nullptr);

/// Stable hash of a scene's geometry (positions and triangles; nothing else affects a navmesh).
uint64_t scene_geometry_hash(const Scene& scene);

class NavMesh;
namespace detail {
struct QueryState;
}

/// Per-thread query object. Cheap to move, not copyable; one thread at a time.
class NavQuery {
 public:
  NavQuery(NavQuery&&) noexcept;
  NavQuery& operator=(NavQuery&&) noexcept;
  ~NavQuery();

  /// Nearest navmesh point to `point` within the box point ± half_extents (m); nullopt if none.
  std::optional<Vec3f> snap(const Vec3f& point,
                            const Vec3f& half_extents = habitat_snap_extents()) const;
  /// Habitat's isNavigable: the snapped point lies within 1 cm of `point` in XZ and within
  /// max_y_delta (m) in Y.
  bool is_navigable(const Vec3f& point, float max_y_delta = 0.5f) const;
  /// Island index of the polygon `point` snaps to (Habitat's snap box), or nullopt.
  std::optional<int> island_of(const Vec3f& point) const;
  /// Shortest path between the snapped start and goal (see PathResult). with_points = false:
  /// the same status and length, points left empty (no allocation).
  PathResult path(const Vec3f& start, const Vec3f& goal, bool with_points = true) const;
  /// Moves from `from` toward `to` on the mesh (Habitat's tryStep / tryStepNoSliding).
  /// sliding = false: stops where the segment first crosses the mesh boundary.
  /// sliding = true: Detour moveAlongSurface (slides along the boundary).
  /// As in Habitat, returns `from` unchanged when either point is off the mesh or they lie on
  /// different islands. The result is on the mesh surface (Y from the detail mesh).
  Vec3f try_step(const Vec3f& from, const Vec3f& to, bool sliding) const;

 private:
  friend class NavMesh;
  explicit NavQuery(std::unique_ptr<detail::QueryState> state);
  std::unique_ptr<detail::QueryState> s_;
};

/// A built or loaded navigation mesh. Copies share the same immutable data.
class NavMesh {
 public:
  /// Runs the Recast pipeline on all scene triangles (walkable by slope) and creates the Detour
  /// mesh: one tile over the scene's bounds, as Habitat does. Polygons of (near) zero area are
  /// disabled, as Habitat does. Throws InputError if the settings are invalid or nothing is
  /// walkable, Error if Recast/Detour fail (e.g. more than 65534 polygon vertices).
  static NavMesh build(const Scene& scene, const NavMeshSettings& settings);
  /// Loads "<cache_dir>/<scene id>-<hash>.navmesh" when it exists and matches the scene geometry
  /// and the settings; otherwise builds and saves it there (atomically). A corrupt cache file is
  /// rebuilt with a warning. build_info().from_cache tells which happened.
  static NavMesh build_cached(const Scene& scene, const NavMeshSettings& settings,
                              const fs::path& cache_dir);
  /// Path of the cache file build_cached uses.
  static fs::path cache_path(const Scene& scene, const NavMeshSettings& settings,
                             const fs::path& cache_dir);

  /// Binary file: header (magic, version, settings hash, scene hash, settings JSON), Detour
  /// tiles, trailing checksum. Written atomically; bytes depend only on the mesh.
  void save(const fs::path& path) const;
  /// Reads a file written by save(); throws InputError on a missing, corrupt or foreign file.
  static NavMesh load(const fs::path& path);

  const NavMeshSettings& settings() const;
  uint64_t scene_hash() const;  ///< scene_geometry_hash of the scene it was built from
  const NavMeshBuildInfo& build_info() const;
  int num_polygons() const;  ///< enabled polygons
  double area() const;       ///< walkable surface area (m²)
  Aabb bounds() const;       ///< bounds of the polygon vertices (m)
  const std::vector<NavIsland>& islands() const;

  /// The detail triangles of every enabled polygon, vertices welded (closer than 1e-4 m, within
  /// the same island only) so that neighbouring polygons share edges; T-junctions split,
  /// degenerate triangles dropped, every triangle wound counter-clockwise seen from above
  /// (normal +Y). triangle_island (optional) receives the island of each triangle,
  /// triangle_polygon (optional) the polygon it comes from (an index over all polygons, in
  /// Detour's tile and polygon order; disabled polygons have no triangles).
  TriMesh walkable_mesh(std::vector<int>* triangle_island = nullptr,
                        std::vector<int>* triangle_polygon = nullptr) const;
  /// The links Detour walks between enabled polygons (for checks of walkable_mesh(): two linked
  /// polygons must share an edge of the welded mesh along their common edge).
  std::vector<NavPolygonLink> polygon_links() const;
  /// Writes walkable_mesh() as Wavefront OBJ (atomically).
  void export_obj(const fs::path& path) const;

  /// Uniform by area over the allowed islands (island by area, polygon by area, detail
  /// triangle by area, uniform point in it); all draws from `rng`. nullopt if nothing matches.
  std::optional<Vec3f> sample_point(Rng& rng, const SampleFilter& filter = {}) const;

  /// A query object for one thread.
  NavQuery make_query() const;

  /// Thread-safe conveniences (see NavQuery for the semantics).
  std::optional<Vec3f> snap(const Vec3f& point,
                            const Vec3f& half_extents = habitat_snap_extents()) const;
  bool is_navigable(const Vec3f& point, float max_y_delta = 0.5f) const;
  std::optional<int> island_of(const Vec3f& point) const;
  PathResult path(const Vec3f& start, const Vec3f& goal) const;
  Vec3f try_step(const Vec3f& from, const Vec3f& to, bool sliding) const;

  struct Impl;

 private:
  explicit NavMesh(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace beyond
