// GeodesicField: multi-source exact geodesics with CGAL's Surface_mesh_shortest_path.
#include <beyond/core/error.hpp>
#include <beyond/core/parallel.hpp>
#include <beyond/nav/geodesic.hpp>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <utility>

namespace beyond {
// Named, not anonymous: GeodesicField::Impl holds these types (a unity build would warn).
namespace geodesic_detail {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using SpTraits = CGAL::Surface_mesh_shortest_path_traits<K, SurfaceMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<SpTraits>;
using FaceIndex = SurfaceMesh::Face_index;
using VertexIndex = SurfaceMesh::Vertex_index;
using Polygon = std::vector<std::size_t>;

constexpr double kMinTriangleArea = 1e-12;  // m²: triangles with less 3-D area are dropped

/// Welds exactly equal positions; returns the index each input position maps to.
std::vector<int> weld_exact(const std::vector<Vec3f>& pos) {
  std::vector<int> order(pos.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) { return std::array<float, 3>{pos[i].x(), pos[i].y(), pos[i].z()}; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> canon(pos.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int i = order[k];
    canon[i] = (k > 0 && key(order[k - 1]) == key(i)) ? canon[order[k - 1]] : i;
  }
  return canon;
}

double area3(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

constexpr double kSourceSnap = 1e-5;  // m: a source this close to a vertex or an edge is put on it

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using FaceDt = CGAL::Delaunay_triangulation_2<
    Epeck,
    CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<int, Epeck>>>;

/// The cleaned mesh with every located source inserted as a vertex (see refine_with_sources()).
struct RefinedMesh {
  std::vector<Vec3d> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> source_vertex;  // per source: its vertex, -1 when unlocated
};

/// Undirected edge (lo, hi) -> (parameter from lo, source or vertex), ascending.
using EdgePoints = std::map<std::pair<int, int>, std::vector<std::pair<double, int>>>;
/// Face -> (barycentric weights, source).
using FacePoints = std::map<int, std::vector<std::pair<Vec3d, int>>>;

/// Puts each located source on a vertex (r.source_vertex), an edge (on_edge) or inside its face
/// (in_face), by kSourceSnap.
void place_sources(const std::vector<Vec3d>& pos, const std::vector<std::array<int, 3>>& tris,
                   const std::vector<std::optional<MeshLocation>>& locs, RefinedMesh& r,
                   EdgePoints& on_edge, FacePoints& in_face) {
  for (std::size_t i = 0; i < locs.size(); ++i) {
    if (!locs[i]) continue;
    const std::array<int, 3>& t = tris[static_cast<std::size_t>(locs[i]->triangle)];
    const Vec3d& w = locs[i]->barycentric;
    const Vec3d c[3] = {pos[t[0]], pos[t[1]], pos[t[2]]};
    const Vec3d p = w[0] * c[0] + w[1] * c[1] + w[2] * c[2];
    int corner = -1;
    double best = kSourceSnap;
    for (int k = 0; k < 3; ++k) {
      const double d = (p - c[k]).norm();
      if (d <= best) {
        best = d;
        corner = k;
      }
    }
    if (corner >= 0) {
      r.source_vertex[i] = t[corner];
      continue;
    }
    int edge = -1;
    double edge_s = 0.0;
    best = kSourceSnap;
    for (int k = 0; k < 3; ++k) {
      const Vec3d ab = c[(k + 1) % 3] - c[k];
      const double s = (p - c[k]).dot(ab) / ab.squaredNorm();
      if (!(s > 0.0 && s < 1.0)) continue;
      const double d = (c[k] + s * ab - p).norm();
      if (d <= best) {
        best = d;
        edge = k;
        edge_s = s;
      }
    }
    if (edge >= 0) {
      const int a = t[edge], b = t[(edge + 1) % 3];
      on_edge[{std::min(a, b), std::max(a, b)}].emplace_back(a < b ? edge_s : 1.0 - edge_s,
                                                             static_cast<int>(i));
      continue;
    }
    in_face[locs[i]->triangle].emplace_back(w, static_cast<int>(i));
  }
}

/// New vertices on edges (appended to r.positions), merged where closer than kSourceSnap; the
/// sources on edges get theirs in r.source_vertex. Sorts on_edge's lists.
EdgePoints edge_vertices_of(const std::vector<Vec3d>& pos, EdgePoints& on_edge, RefinedMesh& r) {
  EdgePoints edge_vertices;
  for (auto& [key, pts] : on_edge) {
    std::sort(pts.begin(), pts.end());
    const Vec3d a = pos[key.first], b = pos[key.second];
    const double len = (b - a).norm();
    std::vector<std::pair<double, int>>& out = edge_vertices[key];
    for (const auto& [s, src] : pts) {
      if (s * len <= kSourceSnap || (1.0 - s) * len <= kSourceSnap) {  // at an end after all
        r.source_vertex[static_cast<std::size_t>(src)] = s < 0.5 ? key.first : key.second;
        continue;
      }
      if (out.empty() || (s - out.back().first) * len > kSourceSnap) {
        out.emplace_back(s, static_cast<int>(r.positions.size()));
        r.positions.push_back(a + s * (b - a));
      }
      r.source_vertex[static_cast<std::size_t>(src)] = out.back().second;
    }
  }
  return edge_vertices;
}

/// Inserts the located sources into the mesh as vertices, so that CGAL only ever sees vertex
/// sources. Why: CGAL 5.5 roots a source inside a face (or on an edge) as cones whose entry edge
/// is an edge of that face, and settles which cone keeps the angle at the opposite vertex by the
/// "one angle, one split" rule: the cone farther from the vertex loses the side of the closer
/// cone's ray. The rule assumes both cones enter the face through that edge; a face source lies
/// inside the face, so the losing cone (another source in the same face, or a window of another
/// source entering the face) loses points it is in fact the closest to, and the field there is
/// too long (issue 19: +0.081 m on a 5.7 m episode of the demo house). Vertex sources and the
/// pseudo-sources at saddle and border vertices sit on the entry edge, where the rule is exact.
///
/// A source within kSourceSnap of a vertex becomes that vertex; within kSourceSnap of an edge, a
/// point on the edge (both faces beside it are split there); otherwise a point inside its face.
/// Each face that receives points is replaced by the Delaunay triangulation of its corners and
/// points in its own plane (exact constructions, so points on an edge stay exactly on it and no
/// flat triangle appears); orientation is kept.
RefinedMesh refine_with_sources(const std::vector<Vec3d>& pos,
                                const std::vector<std::array<int, 3>>& tris,
                                const std::vector<std::optional<MeshLocation>>& locs) {
  RefinedMesh r;
  r.positions = pos;
  r.source_vertex.assign(locs.size(), -1);
  EdgePoints on_edge;
  FacePoints in_face;
  place_sources(pos, tris, locs, r, on_edge, in_face);
  const EdgePoints edge_vertices = edge_vertices_of(pos, on_edge, r);

  auto edge_points = [&](int a, int b) {  // vertices on edge a -> b, in that order, as (s, id)
    std::vector<std::pair<double, int>> out;
    const auto it = edge_vertices.find({std::min(a, b), std::max(a, b)});
    if (it == edge_vertices.end()) return out;
    for (const auto& [s, id] : it->second) out.emplace_back(a < b ? s : 1.0 - s, id);
    if (a > b) std::reverse(out.begin(), out.end());
    return out;
  };

  for (std::size_t f = 0; f < tris.size(); ++f) {
    const std::array<int, 3>& t = tris[f];
    const auto face_it = in_face.find(static_cast<int>(f));
    const bool has_edge_points = !edge_points(t[0], t[1]).empty() ||
                                 !edge_points(t[1], t[2]).empty() ||
                                 !edge_points(t[2], t[0]).empty();
    if (face_it == in_face.end() && !has_edge_points) {
      r.triangles.push_back(t);
      continue;
    }
    // The face in its own plane: corner 0 at the origin, corner 1 on +x, corner 2 at y > 0.
    const Vec3d c0 = pos[t[0]], e1 = pos[t[1]] - c0, e2 = pos[t[2]] - c0;
    const double len = e1.norm();
    const double along = e2.dot(e1) / len;
    const double height = e1.cross(e2).norm() / len;
    const Epeck::Point_2 corner2[3] = {Epeck::Point_2(0, 0), Epeck::Point_2(len, 0),
                                       Epeck::Point_2(along, height)};
    FaceDt dt;
    for (int k = 0; k < 3; ++k) dt.insert(corner2[k])->info() = t[k];
    for (int k = 0; k < 3; ++k) {
      const Epeck::Point_2& a2 = corner2[k];
      const Epeck::Vector_2 ab2 = corner2[(k + 1) % 3] - a2;
      for (const auto& [s, id] : edge_points(t[k], t[(k + 1) % 3]))
        dt.insert(a2 + Epeck::FT(s) * ab2)->info() = id;
    }
    if (face_it != in_face.end()) {
      std::vector<std::pair<Vec3d, int>> kept;  // (position, vertex)
      for (const auto& [w, src] : face_it->second) {
        const Vec3d p = w[0] * pos[t[0]] + w[1] * pos[t[1]] + w[2] * pos[t[2]];
        int id = -1;
        for (const auto& [q, qid] : kept)
          if ((p - q).norm() <= kSourceSnap) id = qid;
        if (id < 0) {
          const Epeck::Vector_2 v1 = corner2[1] - corner2[0], v2 = corner2[2] - corner2[0];
          const std::size_t before = dt.number_of_vertices();
          const auto vh = dt.insert(corner2[0] + Epeck::FT(w[1]) * v1 + Epeck::FT(w[2]) * v2);
          if (dt.number_of_vertices() == before) {  // exactly on a point already there
            id = vh->info();
          } else {
            id = static_cast<int>(r.positions.size());
            r.positions.push_back(p);
            vh->info() = id;
          }
          kept.emplace_back(p, id);
        }
        r.source_vertex[static_cast<std::size_t>(src)] = id;
      }
    }
    for (auto fit = dt.finite_faces_begin(); fit != dt.finite_faces_end(); ++fit)
      r.triangles.push_back(
          {fit->vertex(0)->info(), fit->vertex(1)->info(), fit->vertex(2)->info()});
  }
  return r;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Read access to two members of CGAL 5.5's Surface_mesh_shortest_path that it has no accessor
// for: the per-face lists of sequence-tree nodes ("occupiers") its own point query scans, and the
// root node of each source. An explicit instantiation may name a private member (C++17
// [temp.spec]/6), so this is well-formed; it is read once after the build, and the result is
// checked against CGAL's own query (see check_against_cgal). If a later CGAL renames a member,
// this stops compiling instead of misbehaving.
using ConeNode = CGAL::Surface_mesh_shortest_paths_3::internal::Cone_tree_node<SpTraits>;
using FaceOccupiers = std::vector<std::vector<ConeNode*>>;
using RootNodes = std::vector<std::pair<ConeNode*, ShortestPath::Source_point_iterator>>;

template <class Tag, typename Tag::type Member>
struct MemberAccess {
  friend typename Tag::type member(Tag) { return Member; }
};
struct FaceOccupiersTag {
  using type = FaceOccupiers ShortestPath::*;
  friend type member(FaceOccupiersTag);
};
struct RootNodesTag {
  using type = RootNodes ShortestPath::*;
  friend type member(RootNodesTag);
};
template struct MemberAccess<FaceOccupiersTag, &ShortestPath::m_faceOccupiers>;
template struct MemberAccess<RootNodesTag, &ShortestPath::m_rootNodes>;

/// One window of the sequence tree on one face, in the face's own 2-D frame: every point p of
/// the face inside the cone from `image` between directions `left` and `right` is reached from
/// `source` with length |p - image| + `base` (the cone of a pseudo-source at a vertex included).
struct Window {
  double ix, iy;  // source image
  double lx, ly;  // unit direction of the left boundary
  double rx, ry;  // unit direction of the right boundary
  double base;    // distance from the (pseudo-)source image to the source
  int source;     // index into the field's source list
};

/// A face's 2-D frame: vertex 0 at the origin, vertex 1 on +x, vertex 2 at y > 0.
struct FaceFrame {
  double c1x, c2x, c2y;
  std::uint32_t begin, end;  // its windows, sorted by `base`
  std::array<int, 3> adj;    // face across the edge opposite vertex k, -1 on the border
};

}  // namespace geodesic_detail
using namespace geodesic_detail;

struct GeodesicField::Impl {
  SurfaceMesh sm;
  std::unique_ptr<MeshLocator> locator;
  GeodesicOptions opt;
  std::vector<int> component;           // per cleaned triangle
  std::vector<char> component_has_src;  // per component
  int num_components = 0;
  std::size_t num_sources = 0;
  std::vector<int> unlocated;
  std::vector<std::optional<Vec3d>> source_points;
  std::size_t located = 0;
  // The distance field, copied out of CGAL's sequence tree (see extract()).
  std::vector<FaceFrame> frames;
  std::vector<Window> windows;
  std::vector<double> vertex_dist;  // -1: unreachable
  std::vector<int> vertex_src;
  mutable std::atomic<std::size_t> fallbacks{0};

  std::vector<int> source_vertex;  // per source: its vertex in sm, -1 when unlocated

  /// Cleans the input into sm (see the header).
  void build_mesh(const TriMesh& in);
  /// Replaces sm by the mesh with the located sources inserted as vertices and fills
  /// source_vertex (see refine_with_sources()).
  void insert_sources_into_mesh(const std::vector<std::optional<MeshLocation>>& locs);
  /// The locator (a float copy of sm) and the connected components, from sm.
  void finish_mesh();
  void extract(ShortestPath& sp, const std::vector<std::pair<const void*, int>>& source_of);
  void check_against_cgal(ShortestPath& sp) const;
  /// Best window of face f at weights w (f's vertex order); false when none covers the point.
  bool scan_face(int f, const Vec3d& w, double& best, int& src) const;
  GeodesicResult query(const MeshLocation& loc) const;

  // The cleaned triangle t lists its vertices in CGAL's barycentric order (source, target,
  // target(next) of halfedge(face)), so weights pass through unchanged.
  static ShortestPath::Barycentric_coordinates to_cgal(const Vec3d& w) {
    return {w[0], w[1], w[2]};
  }
};

void GeodesicField::Impl::build_mesh(const TriMesh& in) {
  const int nv = static_cast<int>(in.positions.size());
  for (std::size_t t = 0; t < in.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int i = in.triangles[t][k];
      if (i < 0 || i >= nv) {
        throw Error("GeodesicField: triangle " + std::to_string(t) + " has vertex index " +
                    std::to_string(i) + " out of range [0, " + std::to_string(nv) + ")");
      }
    }
  }
  for (const Vec3f& p : in.positions) {
    if (!p.allFinite()) throw Error("GeodesicField: mesh has a non-finite vertex position");
  }
  const std::vector<int> canon = weld_exact(in.positions);

  // Polygon soup without degenerate or duplicate triangles.
  std::vector<Polygon> polys;
  std::set<std::array<int, 3>> seen;
  for (const Vec3i& tri : in.triangles) {
    const std::array<int, 3> v = {canon[tri[0]], canon[tri[1]], canon[tri[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    if (!(area3(in.positions[v[0]].cast<double>(), in.positions[v[1]].cast<double>(),
                in.positions[v[2]].cast<double>()) >= kMinTriangleArea)) {
      continue;
    }
    std::array<int, 3> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) continue;
    polys.push_back({static_cast<std::size_t>(v[0]), static_cast<std::size_t>(v[1]),
                     static_cast<std::size_t>(v[2])});
  }

  // Add faces; a face Surface_mesh refuses is dropped and the rest rebuilt, so the mesh never
  // keeps an isolated vertex (Surface_mesh_shortest_path crashes on one, CGAL issue 5280).
  for (int attempt = 0;; ++attempt) {
    // Compact the points to the used ones.
    std::vector<int> remap(in.positions.size(), -1);
    std::vector<Point3> points;
    for (const Polygon& poly : polys) {
      for (const std::size_t i : poly) {
        if (remap[i] < 0) {
          remap[i] = static_cast<int>(points.size());
          const Vec3f& p = in.positions[i];
          points.emplace_back(p.x(), p.y(), p.z());
        }
      }
    }
    std::vector<Polygon> soup = polys;
    for (Polygon& poly : soup) {
      for (std::size_t& i : poly) i = static_cast<std::size_t>(remap[i]);
    }
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, soup);

    sm.clear();
    for (const Point3& p : points) sm.add_vertex(p);
    std::vector<char> refused(soup.size(), 0);
    bool any_refused = false;
    for (std::size_t f = 0; f < soup.size(); ++f) {
      const FaceIndex fi =
          sm.add_face(VertexIndex(static_cast<SurfaceMesh::size_type>(soup[f][0])),
                      VertexIndex(static_cast<SurfaceMesh::size_type>(soup[f][1])),
                      VertexIndex(static_cast<SurfaceMesh::size_type>(soup[f][2])));
      if (fi == SurfaceMesh::null_face()) {
        refused[f] = 1;
        any_refused = true;
      }
    }
    if (any_refused && attempt < 3) {
      std::vector<Polygon> kept;
      for (std::size_t f = 0; f < polys.size(); ++f) {
        if (!refused[f]) kept.push_back(polys[f]);
      }
      polys = std::move(kept);
      continue;
    }
    if (any_refused) {  // not expected after orient_polygon_soup; keep what was accepted
      for (const VertexIndex v : sm.vertices()) {
        if (sm.is_isolated(v)) sm.remove_vertex(v);
      }
      sm.collect_garbage();
    }
    break;
  }
}

void GeodesicField::Impl::insert_sources_into_mesh(
    const std::vector<std::optional<MeshLocation>>& locs) {
  std::vector<Vec3d> pos;
  pos.reserve(sm.number_of_vertices());
  for (VertexIndex v : sm.vertices()) {
    const Point3& p = sm.point(v);
    pos.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<std::array<int, 3>> tris;
  tris.reserve(sm.number_of_faces());
  for (FaceIndex f : sm.faces()) {  // in the cleaned TriMesh's (CGAL's barycentric) order
    const auto h = sm.halfedge(f);
    tris.push_back({static_cast<int>(sm.source(h)), static_cast<int>(sm.target(h)),
                    static_cast<int>(sm.target(sm.next(h)))});
  }
  RefinedMesh refined = refine_with_sources(pos, tris, locs);
  sm.clear();
  for (const Vec3d& p : refined.positions) sm.add_vertex(Point3(p.x(), p.y(), p.z()));
  for (const std::array<int, 3>& t : refined.triangles) {
    const FaceIndex f = sm.add_face(VertexIndex(static_cast<SurfaceMesh::size_type>(t[0])),
                                    VertexIndex(static_cast<SurfaceMesh::size_type>(t[1])),
                                    VertexIndex(static_cast<SurfaceMesh::size_type>(t[2])));
    if (f == SurfaceMesh::null_face())
      throw Error("GeodesicField: inserting the sources made the mesh non-manifold (a bug)");
  }
  for (const VertexIndex v : sm.vertices()) {  // CGAL's shortest paths crash on one
    if (sm.is_isolated(v)) throw Error("GeodesicField: inserting the sources left a loose vertex");
  }
  source_vertex = std::move(refined.source_vertex);
}

void GeodesicField::Impl::finish_mesh() {
  // The cleaned TriMesh, in Surface_mesh face/vertex order.
  TriMesh clean;
  clean.positions.reserve(sm.number_of_vertices());
  for (VertexIndex v : sm.vertices()) {
    const Point3& p = sm.point(v);
    clean.positions.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                 static_cast<float>(p.z()));
  }
  clean.triangles.reserve(sm.number_of_faces());
  for (FaceIndex f : sm.faces()) {
    const auto h = sm.halfedge(f);
    const std::array<int, 3> cg = {static_cast<int>(sm.source(h)), static_cast<int>(sm.target(h)),
                                   static_cast<int>(sm.target(sm.next(h)))};
    clean.triangles.emplace_back(cg[0], cg[1], cg[2]);
  }
  locator = std::make_unique<MeshLocator>(clean);

  // Connected components through shared edges.
  UnionFind uf(sm.number_of_faces());
  for (FaceIndex f : sm.faces()) {
    for (auto h : sm.halfedges_around_face(sm.halfedge(f))) {
      const auto o = sm.opposite(h);
      if (!sm.is_border(o)) uf.unite(static_cast<int>(f), static_cast<int>(sm.face(o)));
    }
  }
  component.assign(sm.number_of_faces(), -1);
  num_components = 0;
  std::vector<int> id_of_root(sm.number_of_faces(), -1);
  for (std::size_t f = 0; f < component.size(); ++f) {
    const int r = uf.find(static_cast<int>(f));
    if (id_of_root[r] < 0) id_of_root[r] = num_components++;
    component[f] = id_of_root[r];
  }
  component_has_src.assign(static_cast<std::size_t>(num_components), 0);
}

void GeodesicField::Impl::extract(ShortestPath& sp,
                                  const std::vector<std::pair<const void*, int>>& source_of) {
  const TriMesh& mesh = locator->mesh();
  const std::size_t nf = mesh.triangles.size();
  frames.assign(nf, FaceFrame{});
  auto point = [&](int v) {  // sm's double position (the float mesh rounds inserted sources)
    const Point3& p = sm.point(VertexIndex(static_cast<SurfaceMesh::size_type>(v)));
    return Vec3d(p.x(), p.y(), p.z());
  };
  for (std::size_t f = 0; f < nf; ++f) {
    const Vec3i& t = mesh.triangles[f];
    const Vec3d v0 = point(t[0]);
    const Vec3d e1 = point(t[1]) - v0;
    const Vec3d e2 = point(t[2]) - v0;
    const double len = e1.norm();
    const double along = e2.dot(e1) / len;
    frames[f].c1x = len;
    frames[f].c2x = along;
    frames[f].c2y = e1.cross(e2).norm() / len;
    const auto h0 = sm.halfedge(FaceIndex(static_cast<SurfaceMesh::size_type>(f)));
    auto h = h0;
    for (int k = 0; k < 3; ++k) {  // halfedge k runs from vertex k to vertex k+1
      const auto o = sm.opposite(h);
      frames[f].adj[(k + 2) % 3] = sm.is_border(o) ? -1 : static_cast<int>(sm.face(o));
      h = sm.next(h);
    }
  }

  // Source of each tree: root node -> Source_point_iterator -> our index.
  const RootNodes& roots = sp.*member(RootNodesTag{});
  std::vector<int> tree_source(roots.size(), -1);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    const void* key = &*roots[i].second;
    auto pos = std::lower_bound(source_of.begin(), source_of.end(), std::make_pair(key, -1));
    if (pos != source_of.end() && pos->first == key) tree_source[i] = pos->second;
  }

  const FaceOccupiers& occ = sp.*member(FaceOccupiersTag{});
  std::size_t total = 0;
  for (const auto& list : occ) total += list.size();
  windows.clear();
  windows.reserve(total);
  for (std::size_t f = 0; f < nf && f < occ.size(); ++f) {
    frames[f].begin = static_cast<std::uint32_t>(windows.size());
    const Vec2d c[3] = {Vec2d(0, 0), Vec2d(frames[f].c1x, 0), Vec2d(frames[f].c2x, frames[f].c2y)};
    for (const ConeNode* node : occ[f]) {  // CGAL keeps them sorted by base distance
      const std::size_t shift = node->edge_face_index();
      const auto& lay = node->layout_face();
      const Vec2d v[3] = {Vec2d(lay[0].x(), lay[0].y()), Vec2d(lay[1].x(), lay[1].y()),
                          Vec2d(lay[2].x(), lay[2].y())};
      // Layout vertex k is face vertex (k + shift) % 3. Map the layout frame onto the face's
      // frame by the rigid motion fixing the longest edge (and a reflection if the layout is
      // mirrored).
      int k = 0;
      for (int j = 1; j < 3; ++j) {
        if ((v[(j + 1) % 3] - v[j]).squaredNorm() > (v[(k + 1) % 3] - v[k]).squaredNorm()) k = j;
      }
      const Vec2d& a0 = v[k];
      const Vec2d u = (v[(k + 1) % 3] - a0).normalized();
      const Vec2d& b0 = c[(k + shift) % 3];
      const Vec2d u2 = (c[(k + 1 + shift) % 3] - b0).normalized();
      const Vec2d n2(-u2.y(), u2.x());
      const double area =
          (v[1] - v[0]).x() * (v[2] - v[0]).y() - (v[1] - v[0]).y() * (v[2] - v[0]).x();
      const double sigma = area < 0 ? -1.0 : 1.0;
      auto map_dir = [&](const Vec2d& d) {
        return Vec2d(u2 * d.dot(u) + n2 * (sigma * (u.x() * d.y() - u.y() * d.x())));
      };
      const Vec2d img(node->source_image().x(), node->source_image().y());
      const Vec2d wl(node->window_left().x(), node->window_left().y());
      const Vec2d wr(node->window_right().x(), node->window_right().y());
      const Vec2d i2 = b0 + map_dir(img - a0);
      Vec2d dl = map_dir(wl - img), dr = map_dir(wr - img);
      dl = dl.squaredNorm() > 0 ? Vec2d(dl.normalized()) : Vec2d::Zero();
      dr = dr.squaredNorm() > 0 ? Vec2d(dr.normalized()) : Vec2d::Zero();
      if (sigma < 0) std::swap(dl, dr);
      const std::size_t tree = node->tree_id();
      windows.push_back(Window{i2.x(), i2.y(), dl.x(), dl.y(), dr.x(), dr.y(),
                               node->distance_from_source_to_root(),
                               tree < tree_source.size() ? tree_source[tree] : -1});
    }
    frames[f].end = static_cast<std::uint32_t>(windows.size());
  }

  vertex_dist.assign(sm.number_of_vertices(), -1.0);
  vertex_src.assign(sm.number_of_vertices(), -1);
  for (const VertexIndex v : sm.vertices()) {
    const auto r = sp.shortest_distance_to_source_points(v);
    if (r.first >= 0.0 && std::isfinite(r.first) && r.second != sp.source_points_end()) {
      const void* key = &*r.second;
      auto pos = std::lower_bound(source_of.begin(), source_of.end(), std::make_pair(key, -1));
      if (pos != source_of.end() && pos->first == key) {
        vertex_dist[v] = r.first;
        vertex_src[v] = pos->second;
      }
    }
  }
}

bool GeodesicField::Impl::scan_face(int f, const Vec3d& w, double& best, int& src) const {
  const FaceFrame& fr = frames[static_cast<std::size_t>(f)];
  const double px = w[1] * fr.c1x + w[2] * fr.c2x, py = w[2] * fr.c2y;
  constexpr double kSlack = 1e-9;  // radians: a point this close to a window's edge is inside
  bool found = false;
  for (std::uint32_t i = fr.begin; i < fr.end; ++i) {
    const Window& win = windows[i];
    if (src >= 0 && win.base >= best) break;  // sorted by base: none further can be closer
    const double qx = px - win.ix, qy = py - win.iy;
    const double len = std::sqrt(qx * qx + qy * qy);
    const double d = len + win.base;
    if (src >= 0 && d >= best) continue;
    const double slack = kSlack * len;
    if (win.lx * qy - win.ly * qx > slack) continue;   // left of the left boundary
    if (win.rx * qy - win.ry * qx < -slack) continue;  // right of the right boundary
    if (win.source < 0) continue;
    best = d;
    src = win.source;
    found = true;
  }
  return found;
}

GeodesicResult GeodesicField::Impl::query(const MeshLocation& loc) const {
  GeodesicResult r;
  r.status = GeodesicResult::Status::Unreachable;
  const int t = loc.triangle;
  if (!component_has_src[static_cast<std::size_t>(component[t])]) return r;
  const Vec3i& tri = locator->mesh().triangles[t];
  double best = 0.0;
  int src = -1;
  const Vec3d& w = loc.barycentric;
  int zeros = 0, zero_at = -1;
  for (int k = 0; k < 3; ++k) {
    if (w[k] == 1.0) {  // on a vertex: its distance is stored
      if (vertex_src[tri[k]] < 0) return r;
      r.status = GeodesicResult::Status::Ok;
      r.distance = vertex_dist[tri[k]];
      r.nearest_source = vertex_src[tri[k]];
      return r;
    }
    if (w[k] == 0.0) {
      ++zeros;
      zero_at = k;
    }
  }
  scan_face(t, w, best, src);
  if (zeros == 1) {  // on an edge: the windows of the face across it count too
    const int g = frames[static_cast<std::size_t>(t)].adj[zero_at];
    if (g >= 0) {
      const Vec3i& gt = locator->mesh().triangles[g];
      Vec3d wg = Vec3d::Zero();
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          if (gt[j] == tri[k]) wg[j] = w[k];
        }
      }
      scan_face(g, wg, best, src);
    }
  }
  if (src < 0) {
    // No window covers the point although its island holds a source (a round-off gap between
    // windows): the best path through one of the face's vertices, a valid upper bound.
    fallbacks.fetch_add(1, std::memory_order_relaxed);
    for (int k = 0; k < 3; ++k) {
      if (vertex_src[tri[k]] < 0) continue;
      const double d = vertex_dist[tri[k]] +
                       (locator->mesh().positions[tri[k]].cast<double>() - loc.point).norm();
      if (src < 0 || d < best) {
        best = d;
        src = vertex_src[tri[k]];
      }
    }
    if (src < 0) return r;
  }
  r.status = GeodesicResult::Status::Ok;
  r.distance = best;
  r.nearest_source = src;
  return r;
}

void GeodesicField::Impl::check_against_cgal(ShortestPath& sp) const {
  // The copied field must answer what CGAL's own query answers. Checked at the centroid and at a
  // point near a corner of up to 256 faces spread over the mesh.
  const std::size_t nf = frames.size();
  const std::size_t step = std::max<std::size_t>(1, nf / 256);
  for (std::size_t f = 0; f < nf; f += step) {
    if (!component_has_src[static_cast<std::size_t>(component[f])]) continue;
    for (const Vec3d& w : {Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3), Vec3d(0.9, 0.06, 0.04)}) {
      const auto ref = sp.shortest_distance_to_source_points(
          FaceIndex(static_cast<SurfaceMesh::size_type>(f)), to_cgal(w));
      if (!(ref.first >= 0.0)) continue;
      double best = 0.0;
      int src = -1;
      scan_face(static_cast<int>(f), w, best, src);
      if (src < 0 || std::abs(best - ref.first) > 1e-6 + 1e-9 * ref.first) {
        throw Error("GeodesicField: internal check failed on face " + std::to_string(f) +
                    ": copied field gives " +
                    (src < 0 ? std::string("no window") : std::to_string(best)) + ", CGAL gives " +
                    std::to_string(ref.first) + " (an unsupported CGAL version?)");
      }
    }
  }
}

GeodesicField::GeodesicField(const TriMesh& mesh, const std::vector<Vec3f>& sources,
                             const GeodesicOptions& opt)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = opt;
  m.build_mesh(mesh);
  m.finish_mesh();
  m.num_sources = sources.size();
  m.source_points.resize(sources.size());
  std::vector<std::optional<MeshLocation>> locs(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    locs[i] = m.locator->locate(sources[i], opt.source_locate);
    if (!locs[i]) m.unlocated.push_back(static_cast<int>(i));
  }
  m.located = sources.size() - m.unlocated.size();
  if (m.located > 0) {
    m.insert_sources_into_mesh(locs);
    m.finish_mesh();
  }
  ShortestPath sp(m.sm);
  // Address of each seeded source's Face_location inside `sp` -> source index, sorted. Sources
  // that share a vertex are seeded once, as the lowest index among them.
  std::vector<std::pair<const void*, int>> source_of;
  std::vector<char> seeded(m.sm.number_of_vertices(), 0);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (!locs[i]) continue;
    const int v = m.source_vertex[i];
    const VertexIndex vi(static_cast<SurfaceMesh::size_type>(v));
    const Point3& p = m.sm.point(vi);
    m.source_points[i] = Vec3d(p.x(), p.y(), p.z());
    if (seeded[static_cast<std::size_t>(v)]) continue;
    seeded[static_cast<std::size_t>(v)] = 1;
    const auto it = sp.add_source_point(vi);
    source_of.emplace_back(&*it, static_cast<int>(i));
    for (const auto h : m.sm.halfedges_around_target(m.sm.halfedge(vi))) {
      if (m.sm.is_border(h)) continue;
      m.component_has_src[static_cast<std::size_t>(m.component[m.sm.face(h)])] = 1;
      break;
    }
  }
  std::sort(source_of.begin(), source_of.end());
  if (!source_of.empty()) sp.build_sequence_tree();
  m.extract(sp, source_of);
  if (!source_of.empty()) m.check_against_cgal(sp);
  // `sp` (the sequence tree, several times the size of the copied field) is released here.
}

GeodesicField::~GeodesicField() = default;
GeodesicField::GeodesicField(GeodesicField&&) noexcept = default;
GeodesicField& GeodesicField::operator=(GeodesicField&&) noexcept = default;

GeodesicResult GeodesicField::distance(const Vec3f& p) const {
  const Impl& m = *impl_;
  const std::optional<MeshLocation> loc = m.locator->locate(p, m.opt.query_locate);
  if (!loc) return GeodesicResult{};
  return m.query(*loc);
}

GeodesicResult GeodesicField::distance(const MeshLocation& loc) const {
  const Impl& m = *impl_;
  if (loc.triangle < 0 || static_cast<std::size_t>(loc.triangle) >= m.frames.size() ||
      !loc.barycentric.allFinite()) {
    return GeodesicResult{};
  }
  return m.query(loc);
}

std::vector<GeodesicResult> GeodesicField::distances(const std::vector<Vec3f>& points) const {
  std::vector<GeodesicResult> out(points.size());
  beyond::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 256),
                       [&](const tbb::blocked_range<std::size_t>& r) {
                         for (std::size_t i = r.begin(); i != r.end(); ++i)
                           out[i] = distance(points[i]);
                       });
  return out;
}

std::size_t GeodesicField::num_sources() const {
  return impl_->num_sources;
}
std::size_t GeodesicField::sources_located() const {
  return impl_->located;
}
const std::vector<int>& GeodesicField::unlocated_sources() const {
  return impl_->unlocated;
}
std::optional<Vec3d> GeodesicField::source_point(int i) const {
  if (i < 0 || static_cast<std::size_t>(i) >= impl_->source_points.size()) return std::nullopt;
  return impl_->source_points[static_cast<std::size_t>(i)];
}
std::size_t GeodesicField::fallback_queries() const {
  return impl_->fallbacks.load(std::memory_order_relaxed);
}
const MeshLocator& GeodesicField::locator() const {
  return *impl_->locator;
}
int GeodesicField::num_components() const {
  return impl_->num_components;
}
int GeodesicField::component_of(int triangle) const {
  if (triangle < 0 || static_cast<std::size_t>(triangle) >= impl_->component.size()) return -1;
  return impl_->component[static_cast<std::size_t>(triangle)];
}

std::optional<double> distance_between(const TriMesh& mesh, const Vec3f& a, const Vec3f& b) {
  const GeodesicField field(mesh, {a});
  if (field.sources_located() == 0) return std::nullopt;
  const GeodesicResult r = field.distance(b);
  if (!r.ok()) return std::nullopt;
  return r.distance;
}

}  // namespace beyond
