#pragma once
/// @file Exact geodesic (shortest on-surface path) distances on a walkable triangle mesh.
///
/// ObjectNav's distance_to_goal(p) is the geodesic distance on the navmesh from p to the nearest
/// view point of any goal object of the target category (objectnav-spec.md §2). Episode
/// generation asks it for 1e5..1e6 candidate start points per run, so the design is: build one
/// GeodesicField per (scene, goal category) from all its view points, then answer each point query
/// without any search.
///
/// Method: CGAL's Surface_mesh_shortest_path (Xin & Wang's improvement of the Chen & Han
/// "sequence tree" algorithm), run once from all located sources together; then its windows are
/// copied into a flat per-face table and CGAL's structure is released.
/// - Why not a visibility graph over the boundary vertices: it is exact only on a flat surface
///   (straight segments in the plane); a navmesh has ramps, stairs and uneven detail heights, and
///   building it costs O(n²) visibility tests. A vertex-graph Dijkstra or Detour's polygon A* +
///   string pulling are approximations (the bench measures +8..9 % for the vertex graph).
/// - Sources are mesh vertices: every located source is inserted into the mesh (its face, or the
///   two faces beside its edge, re-triangulated: a Delaunay triangulation of the face's corners
///   and sources in the face's plane), and CGAL is seeded with vertex sources only. CGAL 5.5
///   seeds a source inside a face as cones entering from that face's own edges and then settles
///   the angle at each vertex between cones by the "one angle, one split" rule, which holds only
///   for cones that enter through the edge: with a second source in the same face, or another
///   source's window entering it, the farther cone lost points it is the closest to, and
///   distances came out too long (issue 19: 18 % of the demo episodes off by up to 0.30 m).
/// - Accuracy: exact shortest paths on the triangulated surface (paths may bend over ramps and
///   touch boundary corners), up to double rounding. tests/nav/test_geodesic_oracle.cpp
///   re-measures every episode of a demo set and random point pairs and source clusters of the
///   6 default houses with an independent flat-floor visibility-graph solver: they agree to
///   < 1e-7 m, except where CGAL cuts a boundary corner that lies on a straight run of border
///   vertices (a degenerate "border" cone of a pseudo-source): once in 12288 demo episodes,
///   4.7e-4 m too short. A source may be moved by up to 1e-5 m (onto a vertex or an edge it is
///   that close to), and inserted vertices are rounded to float in locator()'s copy.
/// - Build cost: one propagation over the refined mesh for all sources at once (a source's
///   windows stop where another source is already closer). Inserting the sources costs little on
///   a fine mesh (bench_geodesic, 7k triangles: 0.26 s for 300 view points, was 0.20 s with face
///   sources; 0.3 s for a single source) and more on Recast's coarse one (a demo house: 725
///   triangles, 3 050 view points of one class make 6 750; its 8 classes 0.46 s, was 0.11 s).
/// - Query cost: locate the point (AABB tree, ~0.7 us), then scan the windows stored on its face
///   (sorted by base distance, ~20 on average with 300 sources; plain double arithmetic): about
///   1 us in all, independent of the path length. No graph search per query.
/// - Memory: 64 bytes per stored window (~10 MB for 7k triangles and 300 sources).
///
/// CGAL 5.5 pitfalls handled here (see geodesic.cpp): face and edge sources (above; an edge
/// source is also mirrored along its edge by CGAL) are never seeded; a vertex source is seeded
/// by its vertex descriptor, never by barycentric weights (CGAL classifies them with exact zero
/// tests); isolated vertices are never passed to CGAL. The copied table is checked against
/// CGAL's own point query at build time.
///
/// How the input is prepared (it is whatever NavMesh::walkable_mesh() produced):
/// - triangles with an index out of range throw; triangles with a repeated vertex, a zero-area
///   triangle (area < 1e-12 m²) or an exact duplicate of an earlier triangle are dropped;
///   exactly equal positions are welded;
/// - the soup is consistently oriented and made manifold by CGAL's orient_polygon_soup (at a
///   non-manifold vertex or edge the mesh is cut, so a path cannot pass through such a point);
/// - every connected component (island) is handled: a point on an island that holds no located
///   source is Unreachable.
///
/// Thread safety: a built GeodesicField and a built MeshLocator are immutable (no lazy state, no
/// caches; the only mutable member is an atomic diagnostic counter); distance(), distances() and
/// locate() may be called from any number of threads at once. Results do not depend on the
/// thread count.
#include <beyond/core/math.hpp>
#include <beyond/nav/trimesh.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace beyond {

/// How far a point may be from the surface and still be "on" it.
struct LocateOptions {
  /// Metres: largest |p.y - surface height| at the located surface point.
  float max_vertical = 0.3f;
  /// Metres: largest horizontal (XZ) distance from p to the located surface point; 0 means p must
  /// lie above or below a triangle. A small value absorbs float round-off at mesh borders.
  float max_horizontal = 0.05f;
};

/// A point on a mesh triangle.
struct MeshLocation {
  int triangle = -1;  ///< index into the mesh's `triangles`
  /// Barycentric weights of the triangle's vertices 0, 1, 2: each in [0, 1], sum 1. Weights
  /// within 1e-9 of 0 are snapped to exactly 0 (a point on an edge or a vertex is marked so).
  Vec3d barycentric = Vec3d::Zero();
  Vec3d point = Vec3d::Zero();  ///< the located surface point, metres
};

/// Point → triangle + barycentric on a TriMesh, through an AABB tree over its triangles.
///
/// The located point is the surface point q that minimises |p - q| among the triangles whose XZ
/// projection passes within `max_horizontal` of p and whose height at q is within `max_vertical`
/// of p.y (ties: the lowest triangle index). Triangles that are degenerate or vertical in XZ
/// (projected area < 1e-12 m²) are never returned. Keeps a copy of the mesh.
class MeshLocator {
 public:
  explicit MeshLocator(const TriMesh& mesh);
  ~MeshLocator();
  MeshLocator(MeshLocator&&) noexcept;
  MeshLocator& operator=(MeshLocator&&) noexcept;
  MeshLocator(const MeshLocator&) = delete;
  MeshLocator& operator=(const MeshLocator&) = delete;

  /// @return the location of p, or nullopt when no triangle is within the tolerances.
  std::optional<MeshLocation> locate(const Vec3f& p, const LocateOptions& opt = {}) const;

  const TriMesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Result of a geodesic query. `distance` is meaningful only when status is Ok; otherwise it is 0
/// (never inf or NaN) and nearest_source is -1.
struct GeodesicResult {
  enum class Status : std::uint8_t {
    Ok,           ///< distance holds the geodesic distance
    Unreachable,  ///< p is on the mesh, but no source lies on its connected component
    OffMesh,      ///< p could not be located on the mesh (see LocateOptions)
  };
  Status status = Status::OffMesh;
  double distance = 0.0;    ///< metres, along the surface, from the located point of p
  int nearest_source = -1;  ///< index into the source list given to the field (of sources at
                            ///< one point, the lowest)
  bool ok() const { return status == Status::Ok; }
};

struct GeodesicOptions {
  /// Tolerances for locating each source (a view point may sit a little off the navmesh in use,
  /// e.g. when it was generated for another agent radius: it is snapped to the nearest surface
  /// point, and distances are measured from there).
  LocateOptions source_locate{0.3f, 0.1f};
  /// Tolerances for locating each query point.
  LocateOptions query_locate{0.3f, 0.05f};
};

/// Geodesic distance field to the nearest of a set of source points.
///
/// distance(p) = min over located sources s of the geodesic distance from p to s (the same value
/// a single-source field of each s would give, minimised). Built once, read-only afterwards, and
/// safe to query from several threads at once.
class GeodesicField {
 public:
  /// Builds the field. Sources that cannot be located are left out and reported by
  /// unlocated_sources(); an empty or all-unlocated source list gives a field that answers
  /// Unreachable (or OffMesh) everywhere.
  /// @throws beyond::Error when a triangle index is out of range or a position is not finite,
  ///         or when the build-time check of the copied field against CGAL fails (a bug).
  GeodesicField(const TriMesh& mesh, const std::vector<Vec3f>& sources,
                const GeodesicOptions& opt = {});
  ~GeodesicField();
  GeodesicField(GeodesicField&&) noexcept;
  GeodesicField& operator=(GeodesicField&&) noexcept;
  GeodesicField(const GeodesicField&) = delete;
  GeodesicField& operator=(const GeodesicField&) = delete;

  /// Geodesic distance (metres) from p to the nearest source. Thread-safe.
  GeodesicResult distance(const Vec3f& p) const;

  /// The same for a point already located on this field's mesh (`locator()`, e.g. a start point
  /// sampled on its triangles): skips the locate step. OffMesh for a triangle out of range.
  GeodesicResult distance(const MeshLocation& loc) const;

  /// distance() for many points, in parallel (TBB); results[i] belongs to points[i] and does not
  /// depend on the thread count.
  std::vector<GeodesicResult> distances(const std::vector<Vec3f>& points) const;

  std::size_t num_sources() const;      ///< sources given
  std::size_t sources_located() const;  ///< sources that were located and seeded
  /// Indices (ascending) of the sources that could not be located on the mesh.
  const std::vector<int>& unlocated_sources() const;
  /// Seeded point of source i (nullopt for an unlocated one): its located surface point, or the
  /// vertex or edge point within 1e-5 m it was moved to.
  std::optional<Vec3d> source_point(int i) const;

  /// Queries so far whose point no stored window covered although its island holds a source (a
  /// round-off gap at a window seam); they were answered with the best path through one of the
  /// face's vertices, which may be slightly long. Diagnostic; 0 in every test and bench run.
  std::size_t fallback_queries() const;

  /// The mesh the field works on: the cleaned input with the sources inserted as vertices (see
  /// the file comment; positions rounded to float), and its locator. A MeshLocation for
  /// distance(const MeshLocation&) must come from this locator.
  const MeshLocator& locator() const;
  /// Number of connected components (islands) of locator()'s mesh.
  int num_components() const;
  /// Component id of a triangle of locator()'s mesh, -1 if out of range.
  int component_of(int triangle) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Geodesic distance (metres) between two points on the mesh, located with default
/// GeodesicOptions (a as source, b as query). nullopt when either is off the mesh or they lie on
/// different components. For many queries build one GeodesicField instead.
std::optional<double> distance_between(const TriMesh& mesh, const Vec3f& a, const Vec3f& b);

}  // namespace beyond
