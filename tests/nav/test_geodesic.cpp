// Exact geodesic distances on hand-built walkable meshes (lib/nav geodesic.hpp).
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/geodesic.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>
#include <vector>

using namespace beyond;

namespace {

/// Axis-aligned rectangle in the XZ plane (metres).
struct Rect {
  double x0, z0, x1, z1;
  bool contains(double x, double z) const { return x > x0 && x < x1 && z > z0 && z < z1; }
};

/// A walkable region: the grid cells of `bounds` whose centre lies outside every wall, each cell
/// split into two triangles. Heights come from `height(x, z)` (flat y=0 by default).
struct Floor {
  Rect bounds{0, 0, 1, 1};
  double cell = 0.25;
  std::vector<Rect> walls;
  std::function<double(double, double)> height;
  bool alternate_diagonals = false;  // checkerboard diagonals instead of all the same way
  bool free(double x, double z) const {
    for (const Rect& w : walls) {
      if (w.contains(x, z)) return false;
    }
    return true;
  }
};

TriMesh make_floor(const Floor& f) {
  const int nx = static_cast<int>(std::lround((f.bounds.x1 - f.bounds.x0) / f.cell));
  const int nz = static_cast<int>(std::lround((f.bounds.z1 - f.bounds.z0) / f.cell));
  TriMesh m;
  std::map<std::pair<int, int>, int> index;
  auto vertex = [&](int i, int j) {
    auto it = index.find({i, j});
    if (it != index.end()) return it->second;
    const double x = f.bounds.x0 + i * f.cell, z = f.bounds.z0 + j * f.cell;
    const double y = f.height ? f.height(x, z) : 0.0;
    m.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    const int id = static_cast<int>(m.positions.size()) - 1;
    index[{i, j}] = id;
    return id;
  };
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double cx = f.bounds.x0 + (i + 0.5) * f.cell, cz = f.bounds.z0 + (j + 0.5) * f.cell;
      if (!f.free(cx, cz)) continue;
      const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                d = vertex(i, j + 1);
      // Counter-clockwise seen from +Y (normal up), like a walkable surface.
      if (f.alternate_diagonals && (i + j) % 2 == 1) {
        m.triangles.emplace_back(a, d, b);
        m.triangles.emplace_back(b, d, c);
      } else {
        m.triangles.emplace_back(a, d, c);
        m.triangles.emplace_back(a, c, b);
      }
    }
  }
  return m;
}

Vec3f at(double x, double z, double y = 0.0) {
  return Vec3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}

/// A uniformly random point of the floor's free region, kept 1 mm off the walls.
Vec3f random_free_point(const Floor& f, Rng& rng) {
  for (;;) {
    const double x = rng.uniform(f.bounds.x0 + 1e-3, f.bounds.x1 - 1e-3);
    const double z = rng.uniform(f.bounds.z0 + 1e-3, f.bounds.z1 - 1e-3);
    bool ok = true;
    for (const Rect& w : f.walls) {
      if (Rect{w.x0 - 1e-3, w.z0 - 1e-3, w.x1 + 1e-3, w.z1 + 1e-3}.contains(x, z)) ok = false;
    }
    if (ok) return at(x, z, f.height ? f.height(x, z) : 0.0);
  }
}

/// Independent exact oracle for a flat floor: shortest path in the rectangle minus the walls,
/// by Dijkstra over the visibility graph of the wall corners (a shortest path in a polygonal
/// domain bends only at reflex corners, and every reflex corner here is a wall corner).
class VisibilityOracle {
 public:
  explicit VisibilityOracle(const Floor& f) : floor_(f) {
    for (const Rect& w : f.walls) {
      for (const Vec2d& c :
           {Vec2d(w.x0, w.z0), Vec2d(w.x1, w.z0), Vec2d(w.x0, w.z1), Vec2d(w.x1, w.z1)}) {
        if (c.x() >= f.bounds.x0 && c.x() <= f.bounds.x1 && c.y() >= f.bounds.z0 &&
            c.y() <= f.bounds.z1) {
          corners_.push_back(c);
        }
      }
    }
  }

  bool visible(const Vec2d& p, const Vec2d& q) const {
    for (const Rect& w : floor_.walls) {
      if (crosses_interior(p, q, w)) return false;
    }
    return true;
  }

  double distance(const Vec2d& a, const std::vector<Vec2d>& sources) const {
    const std::size_t n = corners_.size();
    std::vector<double> d(n, kInf);
    std::vector<char> done(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (visible(a, corners_[i])) d[i] = (corners_[i] - a).norm();
    }
    for (;;) {  // O(n²) Dijkstra: n is small
      std::size_t u = n;
      for (std::size_t i = 0; i < n; ++i) {
        if (!done[i] && d[i] < kInf && (u == n || d[i] < d[u])) u = i;
      }
      if (u == n) break;
      done[u] = 1;
      for (std::size_t v = 0; v < n; ++v) {
        if (done[v]) continue;
        const double nd = d[u] + (corners_[v] - corners_[u]).norm();
        if (nd < d[v] && visible(corners_[u], corners_[v])) d[v] = nd;
      }
    }
    double best = kInf;
    for (const Vec2d& s : sources) {
      if (visible(a, s)) best = std::min(best, (s - a).norm());
      for (std::size_t i = 0; i < n; ++i) {
        if (d[i] < kInf && visible(corners_[i], s))
          best = std::min(best, d[i] + (s - corners_[i]).norm());
      }
    }
    return best;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// Does segment pq pass through the open interior of w (shrunk by 1e-9)? Liang–Barsky.
  static bool crosses_interior(const Vec2d& p, const Vec2d& q, const Rect& w) {
    const double e = 1e-9;
    const Vec2d d = q - p;
    double t0 = 0.0, t1 = 1.0;
    const double lo[2] = {w.x0 + e, w.z0 + e}, hi[2] = {w.x1 - e, w.z1 - e};
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        if (p[k] <= lo[k] || p[k] >= hi[k]) return false;
        continue;
      }
      double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t1 - t0 <= 1e-12) return false;
    }
    return true;
  }

  Floor floor_;
  std::vector<Vec2d> corners_;
};

Vec2d xz(const Vec3f& p) {
  return Vec2d(p.x(), p.z());
}

/// An 8 x 6 m two-room floor with doors, a partition and a pillar. Walls that reach the outer
/// border extend past it, and walls overlap at joints, so no wall merely abuts another or the
/// border: the oracle's corner set is then exact.
Floor house_floor(bool alternate) {
  Floor f;
  f.bounds = {0, 0, 8, 6};
  f.walls = {
      {4, -1, 4.25, 2},      // vertical wall, door z in [2, 3]
      {4, 3, 4.25, 7},       //
      {-1, 4, 1.5, 4.25},    // left room partition, door x in [1.5, 2.5]
      {2.5, 4, 4.25, 4.25},  //
      {6, 1, 6.5, 1.5},      // pillar
      {5.5, 3, 9, 3.25},     // right room partition from the outer wall
  };
  f.alternate_diagonals = alternate;
  return f;
}

constexpr double kTol = 1e-6;  // metres; the meshes below represent their regions exactly

}  // namespace

TEST(MeshLocator, FindsTriangleAndBarycentricAndRespectsTolerances) {
  Floor f;
  f.bounds = {0, 0, 2, 2};
  const TriMesh mesh = make_floor(f);
  const MeshLocator loc(mesh);
  const auto l = loc.locate(at(0.6, 0.7, 0.1));
  ASSERT_TRUE(l.has_value());
  EXPECT_NEAR(l->point.x(), 0.6, 1e-6);
  EXPECT_NEAR(l->point.y(), 0.0, 1e-9);
  EXPECT_NEAR(l->point.z(), 0.7, 1e-6);
  EXPECT_NEAR(l->barycentric.sum(), 1.0, 1e-12);
  EXPECT_GE(l->barycentric.minCoeff(), 0.0);
  const Vec3i& t = mesh.triangles[l->triangle];
  const Vec3d rebuilt = l->barycentric[0] * mesh.positions[t[0]].cast<double>() +
                        l->barycentric[1] * mesh.positions[t[1]].cast<double>() +
                        l->barycentric[2] * mesh.positions[t[2]].cast<double>();
  EXPECT_LT((rebuilt - l->point).norm(), 1e-9);
  // A vertex is marked as a vertex (one weight exactly 1).
  const auto v = loc.locate(at(0.5, 0.5));
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->barycentric.maxCoeff(), 1.0);
  // Too high, too far outside, just outside within the horizontal tolerance.
  EXPECT_FALSE(loc.locate(at(1, 1, 0.5)).has_value());
  EXPECT_FALSE(loc.locate(at(2.2, 1)).has_value());
  const auto edge = loc.locate(at(2.03, 1));
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->point.x(), 2.0, 1e-6);
  EXPECT_FALSE(loc.locate(at(2.03, 1), LocateOptions{0.3f, 0.0f}).has_value());
}

TEST(Geodesic, FlatSquareEqualsEuclidean) {
  Floor f;
  f.bounds = {0, 0, 4, 4};
  const TriMesh mesh = make_floor(f);
  Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    const Vec3f s = random_free_point(f, rng);
    const GeodesicField field(mesh, {s});
    ASSERT_EQ(field.sources_located(), 1u);
    for (int q = 0; q < 10; ++q) {
      const Vec3f p = random_free_point(f, rng);
      const GeodesicResult r = field.distance(p);
      ASSERT_TRUE(r.ok());
      EXPECT_NEAR(r.distance, (p - s).cast<double>().norm(), kTol);
      EXPECT_EQ(r.nearest_source, 0);
    }
  }
}

TEST(Geodesic, SourcesAndQueriesOnEdgesAndVerticesAreExact) {
  // CGAL 5.5 mirrors a source seeded exactly on an edge; the field must not. Sources and queries
  // on interior edges (axis and diagonal), border edges, interior and border vertices, corners.
  Floor f;
  f.bounds = {0, 0, 2, 2};
  const std::vector<Vec3f> special = {at(1.0, 0.3), at(0.3, 0.3),  at(0.8, 0.55), at(2.0, 1.1),
                                      at(0.6, 0.0), at(1.0, 1.0),  at(0.0, 1.5),  at(0.0, 0.0),
                                      at(1.9, 1.9), at(1.25, 1.75)};
  for (const bool alt : {false, true}) {
    f.alternate_diagonals = alt;
    const TriMesh mesh = make_floor(f);
    for (std::size_t i = 0; i < special.size(); ++i) {
      const GeodesicField field(mesh, {special[i]});
      ASSERT_EQ(field.sources_located(), 1u);
      for (const Vec3f& q : special) {
        const GeodesicResult r = field.distance(q);
        ASSERT_TRUE(r.ok());
        EXPECT_NEAR(r.distance, (q - special[i]).cast<double>().norm(), kTol)
            << "source " << special[i].transpose() << " query " << q.transpose() << " alt " << alt;
      }
    }
  }
}

TEST(Geodesic, QueryByMeshLocationMatchesQueryByPoint) {
  const Floor f = house_floor(false);
  const TriMesh mesh = make_floor(f);
  Rng rng(8);
  const GeodesicField field(mesh, {random_free_point(f, rng), random_free_point(f, rng)});
  for (int k = 0; k < 50; ++k) {
    const Vec3f p = random_free_point(f, rng);
    const auto loc = field.locator().locate(p);
    ASSERT_TRUE(loc.has_value());
    const GeodesicResult a = field.distance(p), b = field.distance(*loc);
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.nearest_source, b.nearest_source);
  }
  MeshLocation bad;
  bad.triangle = 1 << 30;
  EXPECT_EQ(field.distance(bad).status, GeodesicResult::Status::OffMesh);
}

TEST(Geodesic, LCorridorGoesAroundTheInnerCorner) {
  // Arms [0,4]x[0,1] and [3,4]x[0,4]: everything in [0,3]x[1,4] is a wall.
  Floor f;
  f.bounds = {0, 0, 4, 4};
  f.walls = {{0, 1, 3, 4}};
  const TriMesh mesh = make_floor(f);
  const Vec3f a = at(0.5, 0.5), b = at(3.5, 3.5), c = at(3, 1);
  const double expect = (c - a).cast<double>().norm() + (b - c).cast<double>().norm();
  EXPECT_NEAR(expect, 2 * std::sqrt(6.5), 1e-6);
  const auto d = distance_between(mesh, a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, expect, kTol);
  EXPECT_GT(*d, (b - a).cast<double>().norm() + 0.1);  // not the straight line
  // Symmetric.
  const auto back = distance_between(mesh, b, a);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(*back, expect, kTol);
}

TEST(Geodesic, RoomWithPillarWrapsAroundTwoCorners) {
  Floor f;
  f.bounds = {0, 0, 6, 6};
  f.walls = {{2.5, 2.5, 3.5, 3.5}};
  for (const bool alt : {false, true}) {
    f.alternate_diagonals = alt;
    const TriMesh mesh = make_floor(f);
    const auto d = distance_between(mesh, at(1, 3), at(5, 3));
    ASSERT_TRUE(d.has_value());
    EXPECT_NEAR(*d, 1.0 + 2.0 * std::sqrt(2.5), kTol);  // via (2.5,2.5) and (3.5,2.5)
    // Off-axis: the lower route bends at both lower corners and beats the upper one.
    const auto e = distance_between(mesh, at(1, 2.75), at(5, 3));
    ASSERT_TRUE(e.has_value());
    const double via = std::hypot(1.5, 0.25) + 1.0 + std::hypot(1.5, 0.5);
    const double upper = std::hypot(1.5, 0.75) + 1.0 + std::hypot(1.5, 0.5);
    ASSERT_LT(via, upper);
    EXPECT_NEAR(*e, via, kTol);
  }
}

TEST(Geodesic, TwoRoomsThroughTheDoorCorners) {
  // Wall x in [4, 4.25] with a door at z in [2.5, 3.5].
  Floor f;
  f.bounds = {0, 0, 8, 6};
  f.walls = {{4, 0, 4.25, 2.5}, {4, 3.5, 4.25, 6}};
  const TriMesh mesh = make_floor(f);
  const auto d = distance_between(mesh, at(1, 1), at(7, 1));
  ASSERT_TRUE(d.has_value());
  const double expect = std::hypot(3.0, 1.5) + 0.25 + std::hypot(2.75, 1.5);
  EXPECT_NEAR(*d, expect, kTol);
  // Straight through the door: plain Euclidean.
  const auto s = distance_between(mesh, at(2, 3), at(6, 3));
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(*s, 4.0, kTol);
}

TEST(Geodesic, HouseFloorMatchesVisibilityGraphOracle) {
  for (const bool alt : {false, true}) {
    const Floor f = house_floor(alt);
    const TriMesh mesh = make_floor(f);
    const VisibilityOracle oracle(f);
    Rng rng(alt ? 11 : 10);
    std::vector<Vec3f> sources;
    for (int i = 0; i < 3; ++i) sources.push_back(random_free_point(f, rng));
    const GeodesicField field(mesh, sources);
    ASSERT_EQ(field.sources_located(), 3u);
    ASSERT_EQ(field.num_components(), 1);
    std::vector<Vec2d> src2;
    for (const Vec3f& s : sources) src2.push_back(xz(s));
    for (int q = 0; q < 150; ++q) {
      const Vec3f p = random_free_point(f, rng);
      const GeodesicResult r = field.distance(p);
      ASSERT_TRUE(r.ok()) << q;
      EXPECT_NEAR(r.distance, oracle.distance(xz(p), src2), kTol)
          << "query " << q << " at " << p.transpose();
    }
    EXPECT_EQ(field.fallback_queries(), 0u);
  }
}

TEST(Geodesic, MultiSourceIsMinOfSingleSources) {
  const Floor f = house_floor(true);
  const TriMesh mesh = make_floor(f);
  Rng rng(3);
  std::vector<Vec3f> sources;
  for (int i = 0; i < 6; ++i) sources.push_back(random_free_point(f, rng));
  const GeodesicField multi(mesh, sources);
  ASSERT_EQ(multi.sources_located(), sources.size());
  std::vector<GeodesicField> single;
  for (const Vec3f& s : sources) single.emplace_back(mesh, std::vector<Vec3f>{s});
  int checked_argmin = 0;
  for (int q = 0; q < 100; ++q) {
    const Vec3f p = random_free_point(f, rng);
    double best = std::numeric_limits<double>::infinity(), second = best;
    int arg = -1;
    for (std::size_t i = 0; i < single.size(); ++i) {
      const GeodesicResult r = single[i].distance(p);
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r.nearest_source, 0);
      if (r.distance < best) {
        second = best;
        best = r.distance;
        arg = static_cast<int>(i);
      } else {
        second = std::min(second, r.distance);
      }
    }
    const GeodesicResult m = multi.distance(p);
    ASSERT_TRUE(m.ok());
    EXPECT_NEAR(m.distance, best, 1e-9 * std::max(1.0, best));
    if (second - best > 1e-6) {
      EXPECT_EQ(m.nearest_source, arg);
      ++checked_argmin;
    }
  }
  EXPECT_GT(checked_argmin, 90);
  // At a source the distance is 0 and the source is its own nearest.
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const GeodesicResult r = multi.distance(sources[i]);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.distance, 0.0, 1e-9);
    EXPECT_EQ(r.nearest_source, static_cast<int>(i));
  }
}

TEST(Geodesic, OtherIslandIsUnreachable) {
  Floor f;
  f.bounds = {0, 0, 5, 2};
  f.walls = {{2, -1, 3, 3}};  // splits the strip into [0,2]x[0,2] and [3,5]x[0,2]
  const TriMesh mesh = make_floor(f);
  const GeodesicField field(mesh, {at(1, 1)});
  EXPECT_EQ(field.num_components(), 2);
  const GeodesicResult same = field.distance(at(1.5, 1.5));
  ASSERT_TRUE(same.ok());
  EXPECT_NEAR(same.distance, std::sqrt(0.5), kTol);
  for (const Vec3f& p : {at(4, 1), at(3, 0), at(5, 2), at(3.3, 1.7)}) {
    const GeodesicResult r = field.distance(p);
    EXPECT_EQ(r.status, GeodesicResult::Status::Unreachable) << p.transpose();
    EXPECT_EQ(r.distance, 0.0);
    EXPECT_EQ(r.nearest_source, -1);
  }
  EXPECT_FALSE(distance_between(mesh, at(1, 1), at(4, 1)).has_value());
  // Sources on both islands: each island measures to its own.
  const GeodesicField both(mesh, {at(1, 1), at(4, 1)});
  const GeodesicResult r = both.distance(at(4.5, 1));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.distance, 0.5, kTol);
  EXPECT_EQ(r.nearest_source, 1);
}

TEST(Geodesic, OffMeshPointsAndUnlocatedSourcesAreReported) {
  Floor f;
  f.bounds = {0, 0, 2, 2};
  f.walls = {{0.5, 0.5, 1.5, 1.5}};
  const TriMesh mesh = make_floor(f);
  const GeodesicField field(mesh, {at(0.25, 0.25), at(10, 10), at(1, 1), at(0.25, 1.75, 2.0)});
  EXPECT_EQ(field.num_sources(), 4u);
  EXPECT_EQ(field.sources_located(), 1u);
  EXPECT_EQ(field.unlocated_sources(), (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(field.source_point(2).has_value());
  ASSERT_TRUE(field.source_point(0).has_value());
  for (const Vec3f& p : {at(10, 10), at(1, 1), at(0.25, 0.25, 1.0), at(-0.5, 1)}) {
    const GeodesicResult r = field.distance(p);
    EXPECT_EQ(r.status, GeodesicResult::Status::OffMesh) << p.transpose();
    EXPECT_EQ(r.distance, 0.0);
  }
  // Slightly above the floor still counts (0.3 m vertical tolerance).
  const GeodesicResult above = field.distance(at(0.25, 1.75, 0.2));
  ASSERT_TRUE(above.ok());
  EXPECT_NEAR(above.distance, 1.5, kTol);
  // A field without any located source answers Unreachable on the mesh, OffMesh off it.
  const GeodesicField none(mesh, {at(10, 10)});
  EXPECT_EQ(none.distance(at(0.25, 0.25)).status, GeodesicResult::Status::Unreachable);
  EXPECT_EQ(none.distance(at(-3, 0)).status, GeodesicResult::Status::OffMesh);
}

TEST(Geodesic, SourceSlightlyOffTheMeshIsSnappedToItsEdge) {
  Floor f;
  f.bounds = {0, 0, 2, 2};
  const TriMesh mesh = make_floor(f);
  // 8 cm outside the x=2 border: within the default 0.1 m source tolerance.
  const GeodesicField field(mesh, {at(2.08, 1)});
  ASSERT_EQ(field.sources_located(), 1u);
  EXPECT_NEAR(field.source_point(0)->x(), 2.0, 1e-6);
  const GeodesicResult r = field.distance(at(0.5, 1));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.distance, 1.5, kTol);
  const GeodesicResult diag = field.distance(at(1, 0.25));
  ASSERT_TRUE(diag.ok());
  EXPECT_NEAR(diag.distance, std::hypot(1.0, 0.75), kTol);
}

TEST(Geodesic, SlopedRampUsesSurfaceDistance) {
  // A 1 m wide strip: flat y=0 for x in [0,2], a ramp up to y=1 for x in [2,4], flat y=1 after.
  Floor f;
  f.bounds = {0, 0, 6, 1};
  f.height = [](double x, double) { return x <= 2 ? 0.0 : (x >= 4 ? 1.0 : 0.5 * (x - 2)); };
  for (const bool alt : {false, true}) {
    f.alternate_diagonals = alt;
    const TriMesh mesh = make_floor(f);
    const double ramp = std::sqrt(5.0);  // 2 m run, 1 m rise
    const auto d = distance_between(mesh, at(1, 0.5, 0), at(5, 0.5, 1));
    ASSERT_TRUE(d.has_value());
    EXPECT_NEAR(*d, 2.0 + ramp, kTol);
    // Diagonal: the strip unfolds to a plane; the geodesic is straight there.
    const auto e = distance_between(mesh, at(1, 0.2, 0), at(5, 0.8, 1));
    ASSERT_TRUE(e.has_value());
    EXPECT_NEAR(*e, std::hypot(2.0 + ramp, 0.6), kTol);
    EXPECT_GT(*e, (at(5, 0.8, 1) - at(1, 0.2, 0)).cast<double>().norm() + 0.1);
    // On the ramp itself.
    const auto g = distance_between(mesh, at(2.5, 0.5, 0.25), at(3.5, 0.5, 0.75));
    ASSERT_TRUE(g.has_value());
    EXPECT_NEAR(*g, std::hypot(1.0, 0.5), kTol);
  }
}

TEST(Geodesic, ParallelBatchEqualsSequentialQueries) {
  const Floor f = house_floor(false);
  const TriMesh mesh = make_floor(f);
  Rng rng(5);
  std::vector<Vec3f> sources, points;
  for (int i = 0; i < 20; ++i) sources.push_back(random_free_point(f, rng));
  for (int i = 0; i < 3000; ++i) points.push_back(random_free_point(f, rng));
  points.push_back(at(100, 100));
  const GeodesicField field(mesh, sources);
  const std::vector<GeodesicResult> batch = field.distances(points);
  ASSERT_EQ(batch.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const GeodesicResult r = field.distance(points[i]);
    EXPECT_EQ(batch[i].status, r.status);
    EXPECT_EQ(batch[i].distance, r.distance);  // bitwise: no dependence on threads
    EXPECT_EQ(batch[i].nearest_source, r.nearest_source);
  }
  EXPECT_EQ(batch.back().status, GeodesicResult::Status::OffMesh);
}

TEST(Geodesic, MessyInputIsCleanedNotRejected) {
  // Two triangles of a unit square, with an unwelded duplicate vertex, a flipped triangle, a
  // duplicated triangle and a degenerate one; the result is still the unit square.
  TriMesh m;
  m.positions = {at(0, 0), at(1, 0), at(1, 1), at(0, 1), at(1, 1) /*dup of 2*/, at(0.5, 0)};
  m.triangles = {Vec3i(0, 3, 2), Vec3i(0, 1, 4) /*flipped, uses the duplicate*/, Vec3i(2, 3, 0),
                 Vec3i(0, 5, 1) /*zero area*/, Vec3i(1, 1, 2) /*repeated index*/};
  const GeodesicField field(m, {at(0.1, 0.1)});
  EXPECT_EQ(field.num_components(), 1);
  // The square's two triangles, the one holding the source split into three at it.
  const TriMesh& clean = field.locator().mesh();
  EXPECT_EQ(clean.triangles.size(), 4u);
  double area = 0;
  for (const Vec3i& t : clean.triangles) {
    const Vec3d a = clean.positions[t[0]].cast<double>(), b = clean.positions[t[1]].cast<double>(),
                c = clean.positions[t[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
  const GeodesicResult r = field.distance(at(0.9, 0.9));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.distance, 0.8 * std::sqrt(2.0), kTol);
  // An index out of range is a programming error upstream: it throws.
  TriMesh bad = m;
  bad.triangles.emplace_back(0, 1, 9);
  EXPECT_THROW(GeodesicField(bad, {at(0.1, 0.1)}), Error);
  EXPECT_THROW(MeshLocator{bad}, Error);
}
