// The exact geodesic checked against an independent solver (tests/nav/flat_floor_oracle.hpp):
// the solver itself on hand-made floors, the smallest mesh of issue 19 (two sources in one face),
// and every episode of a generated demo set plus random point pairs on the 6 default houses.
// Also: every pair of polygons Detour links shares an edge of the welded walkable mesh, and the
// welded mesh keeps Detour's area.
#include "flat_floor_oracle.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/io.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

using namespace beyond;
using beyond::test::FlatFloorOracle;

namespace {

using Tri = FlatFloorOracle::Tri;

Vec3f oracle_at(double x, double z, double y = 0.0) {
  return Vec3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
}
Vec2d oracle_xz(const Vec3f& p) {
  return Vec2d(p.x(), p.z());
}
Tri tri(double ax, double az, double bx, double bz, double cx, double cz) {
  return {Vec2d(ax, az), Vec2d(bx, bz), Vec2d(cx, cz)};
}
/// The two triangles of an axis-aligned rectangle.
void add_rect(std::vector<Tri>& out, double x0, double z0, double x1, double z1) {
  out.push_back(tri(x0, z0, x1, z0, x1, z1));
  out.push_back(tri(x0, z0, x1, z1, x0, z1));
}

/// The agreement asked of the exact field: 1 mm plus 1e-4 of the distance.
double tolerance(double d) {
  return 1e-3 + 1e-4 * d;
}

// --- The independent solver on floors whose answer is known ----------------------------------

TEST(FlatFloorOracle, LCorridorBendsAtTheReflexCornerAndGrazesIt) {
  std::vector<Tri> t;
  add_rect(t, 0, 0, 2, 1);
  add_rect(t, 1, 1, 2, 2);
  const FlatFloorOracle o(t);
  // Reflex corners: only (1, 1) (T-junction vertices on straight edges are not corners).
  ASSERT_EQ(o.corners().size(), 1u);
  EXPECT_NEAR(o.corners()[0].x(), 1.0, 1e-12);
  EXPECT_NEAR(o.corners()[0].y(), 1.0, 1e-12);
  // A segment through the corner itself only touches the boundary: walkable.
  EXPECT_NEAR(o.distance(Vec2d(0.5, 0.5), Vec2d(1.5, 1.5)), std::sqrt(2.0), 1e-12);
  // Around the corner.
  const Vec2d a(0.2, 0.8), b(1.5, 1.8), c(1, 1);
  EXPECT_NEAR(o.distance(a, b), (c - a).norm() + (b - c).norm(), 1e-12);
  EXPECT_FALSE(o.visible(a, b));
}

TEST(FlatFloorOracle, WalksAlongCollinearBoundaryEdges) {
  // A rectangle whose bottom edge is split into three collinear edges by a fan of triangles.
  std::vector<Tri> t = {tri(0, 0, 1, 0, 1.5, 1), tri(1, 0, 2, 0, 1.5, 1), tri(2, 0, 3, 0, 1.5, 1),
                        tri(0, 0, 1.5, 1, 0, 1), tri(3, 0, 3, 1, 1.5, 1)};
  const FlatFloorOracle o(t);
  EXPECT_TRUE(o.corners().empty());  // convex
  EXPECT_NEAR(o.distance(Vec2d(0, 0), Vec2d(3, 0)), 3.0, 1e-12);
  EXPECT_NEAR(o.distance(Vec2d(0, 1), Vec2d(3, 1)), 3.0, 1e-12);
  EXPECT_FALSE(o.visible(Vec2d(0, 0), Vec2d(3, -0.01)));
}

TEST(FlatFloorOracle, PassesThroughAVertexWherePartsTouch) {
  std::vector<Tri> t;
  add_rect(t, 0, 0, 1, 1);
  add_rect(t, 1, 1, 2, 2);
  const FlatFloorOracle o(t);
  ASSERT_EQ(o.corners().size(), 1u);  // the pinch point
  EXPECT_NEAR(o.distance(Vec2d(0.5, 0.5), Vec2d(1.5, 1.5)), std::sqrt(2.0), 1e-12);
  const Vec2d a(0.2, 0.8), b(1.8, 1.2), c(1, 1);
  EXPECT_NEAR(o.distance(a, b), (c - a).norm() + (b - c).norm(), 1e-12);
}

TEST(FlatFloorOracle, AnUnweldedTJunctionDoesNotCutTheFloorButAGapDoes) {
  // [0, 2] x [0, 1]: the right half is split at (1, 0.5), a vertex the left half does not have.
  std::vector<Tri> t = {tri(0, 0, 1, 0, 1, 1), tri(0, 0, 1, 1, 0, 1), tri(1, 0, 2, 0, 1, 0.5),
                        tri(1, 0.5, 2, 0, 2, 1), tri(1, 0.5, 2, 1, 1, 1)};
  const FlatFloorOracle o(t);
  EXPECT_TRUE(o.corners().empty());
  EXPECT_NEAR(o.distance(Vec2d(0.1, 0.1), Vec2d(1.9, 0.9)), (Vec2d(1.8, 0.8)).norm(), 1e-12);
  // Two rectangles 1 mm apart are two floors.
  std::vector<Tri> g;
  add_rect(g, 0, 0, 1, 1);
  add_rect(g, 1.001, 0, 2, 1);
  EXPECT_EQ(FlatFloorOracle(g).distance(Vec2d(0.5, 0.5), Vec2d(1.5, 0.5)), FlatFloorOracle::kInf);
}

// --- Issue 19 on the smallest mesh -------------------------------------------------------------

TEST(GeodesicRegression, TwoSourcesInOneFaceBothKeepTheirCones) {
  // A long thin face holding both sources and a face below its long edge. CGAL 5.5 seeds a
  // source inside a face as cones entering from that face's edges; with two of them in one face
  // the "one angle, one split" rule took the region across the long edge from the nearer source
  // B and gave it to A: 0.461 m instead of 0.1 m at q.
  TriMesh m;
  m.positions = {oracle_at(0, 0), oracle_at(1, 0), oracle_at(0, 0.15), oracle_at(-0.15, -0.25)};
  m.triangles = {Vec3i(2, 1, 0), Vec3i(0, 1, 3)};
  const Vec3f a = oracle_at(0.05, 0.05), b = oracle_at(0.5, 0.05), q = oracle_at(0.5, -0.05);
  const GeodesicField field(m, {a, b});
  const GeodesicResult r = field.distance(q);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.distance, 0.1, 1e-6);  // float positions
  EXPECT_EQ(r.nearest_source, 1);
  const FlatFloorOracle o({tri(0, 0.15, 1, 0, 0, 0), tri(0, 0, 1, 0, -0.15, -0.25)});
  EXPECT_NEAR(r.distance, o.path(o.goal_field({oracle_xz(a), oracle_xz(b)}), oracle_xz(q)).length,
              1e-6);
}

TEST(GeodesicRegression, ManySourcesInFewLargeFacesGiveTheNearestEuclidean) {
  // A convex room of 4 large triangles (like Recast's) and 300 sources: in a convex room the
  // geodesic is the euclidean distance to the nearest source.
  TriMesh m;
  m.positions = {oracle_at(0, 0), oracle_at(6, 0), oracle_at(6, 4), oracle_at(0, 4),
                 oracle_at(3, 2.2)};
  m.triangles = {Vec3i(0, 4, 1), Vec3i(1, 4, 2), Vec3i(2, 4, 3), Vec3i(3, 4, 0)};
  Rng rng(19);
  std::vector<Vec3f> sources;
  for (int i = 0; i < 300; ++i)
    sources.push_back(oracle_at(rng.uniform(0.0, 6.0), rng.uniform(0.0, 4.0)));
  const GeodesicField field(m, sources);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3f p = oracle_at(rng.uniform(0.0, 6.0), rng.uniform(0.0, 4.0));
    double truth = FlatFloorOracle::kInf;
    for (const Vec3f& s : sources) truth = std::min(truth, static_cast<double>((s - p).norm()));
    const GeodesicResult r = field.distance(p);
    ASSERT_TRUE(r.ok());
    worst = std::max(worst, std::abs(r.distance - truth));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(GeodesicRegression, SourcesOnVerticesEdgesAndTwiceAreInsertedOnce) {
  // A unit square of two triangles: sources at a corner, on the shared diagonal, on a border
  // edge, twice at one point, and a micrometre off a corner and off the diagonal (moved onto
  // them). The field stays the nearest euclidean distance.
  TriMesh m;
  m.positions = {oracle_at(0, 0), oracle_at(1, 0), oracle_at(1, 1), oracle_at(0, 1)};
  m.triangles = {Vec3i(0, 3, 2), Vec3i(0, 2, 1)};
  const std::vector<Vec3f> sources = {
      oracle_at(1, 1),     oracle_at(0.3, 0.3), oracle_at(0.6, 0),        oracle_at(0.2, 0.7),
      oracle_at(0.2, 0.7), oracle_at(1e-6, 0),  oracle_at(0.5, 0.500001), oracle_at(0.1, 0.6)};
  const GeodesicField field(m, sources);
  ASSERT_EQ(field.sources_located(), sources.size());
  EXPECT_NEAR(field.source_point(5)->x(), 0.0, 1e-12);  // moved onto the corner
  EXPECT_NEAR(field.source_point(6)->z(), field.source_point(6)->x(), 1e-12);  // on the diagonal
  EXPECT_EQ(field.distance(oracle_at(0.2, 0.7)).nearest_source, 3);  // the first of the two
  Rng rng(7);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3f p = oracle_at(rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));
    double truth = FlatFloorOracle::kInf;
    for (const Vec3f& s : sources) truth = std::min(truth, static_cast<double>((s - p).norm()));
    const GeodesicResult r = field.distance(p);
    ASSERT_TRUE(r.ok());
    worst = std::max(worst, std::abs(r.distance - truth));
  }
  EXPECT_LT(worst, 2e-5);
  EXPECT_EQ(field.fallback_queries(), 0u);
}

// --- The demo houses ---------------------------------------------------------------------------

/// The 6 default houses and a small episode set of them, generated once per process with the
/// binary (`gen-scenes --count 6 --train 2 --seed 1`, the thesis spec with 2 episodes per class,
/// set and scene: 384 episodes).
struct DemoSet {
  fs::path dir;
  std::vector<std::string> scenes;  // ids
  json spec;

  DemoSet() {
    dir = fs::temp_directory_path() / ("beyond_geodesic_oracle_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string bin = BEYOND_BIN;
    const std::string log = " >" + (dir / "log.txt").string() + " 2>&1";
    const fs::path spec_path = fs::path(BEYOND_SOURCE_DIR) / "episodes/specs/thesis.json";
    run(bin + " gen-scenes --out " + (dir / "demo").string() + " --count 6 --train 2 --seed 1" +
        log);
    run(bin + " gen-episodes --scenes " + (dir / "demo").string() + " --spec " +
        spec_path.string() + " --out " + (dir / "ep").string() + " --per-class 2" + log);
    const json manifest = read_json(dir / "demo/manifest.json");
    for (const json& s : manifest["scenes"]) scenes.push_back(s["id"].get<std::string>());
    spec = read_json(spec_path);
  }
  ~DemoSet() { fs::remove_all(dir); }

  void run(const std::string& cmd) const {
    if (std::system(cmd.c_str()) != 0)
      throw Error("failed: " + cmd + "\n" + read_file(dir / "log.txt"));
  }
  fs::path scene_path(const std::string& id) const { return dir / "demo" / (id + ".glb"); }
  std::vector<std::string> sets() const {
    std::vector<std::string> out;
    for (const json& b : spec["bins"]) out.push_back(b["name"].get<std::string>());
    return out;
  }
};

const DemoSet& demo_set() {
  static const std::unique_ptr<DemoSet> set = std::make_unique<DemoSet>();
  return *set;
}

/// One house: its navmesh, welded walkable mesh and the independent solver on its floor.
struct House {
  NavMesh nav;
  TriMesh walk;
  std::vector<int> tri_island;
  int floor_island = 0;
  double floor_y = 0;
  /// On the floor's flat triangles (within 1 mm of floor_y): every path it finds is walkable,
  /// so the exact distance is at most its answer.
  std::unique_ptr<FlatFloorOracle> flat;
  /// On all the floor island's triangles projected to XZ: a lower bound, nullptr when the floor
  /// is flat (then it is `flat`).
  std::unique_ptr<FlatFloorOracle> all;
  std::vector<std::array<Vec3d, 3>> floor_tris;  // the floor island's triangles, 3-D

  /// Length of the 2-D polyline lifted onto the floor's triangles (a path on the surface); inf
  /// when part of it is over no triangle.
  double lifted_length(const std::vector<Vec2d>& pts) const {
    constexpr double kEps = 1e-7;  // m: triangles grown by this (round-off along shared edges)
    double len = 0;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec2d a = pts[i], d = pts[i + 1] - pts[i];
      const double seg = d.norm();
      if (seg == 0) continue;
      struct Piece {
        double lo, hi;
        std::size_t tri;
        bool operator<(const Piece& o) const { return lo < o.lo; }
      };
      std::vector<Piece> pieces;
      for (std::size_t ti = 0; ti < floor_tris.size(); ++ti) {
        const auto& t = floor_tris[ti];
        double area = 0;
        for (int k = 0; k < 3; ++k) {
          const Vec3d& p = t[static_cast<std::size_t>(k)];
          const Vec3d& q = t[static_cast<std::size_t>((k + 1) % 3)];
          area += p.x() * q.z() - q.x() * p.z();
        }
        const double sign = area > 0 ? 1.0 : -1.0;
        double lo = 0, hi = 1;
        for (int k = 0; k < 3 && lo <= hi; ++k) {  // signed distance to each edge's line
          const Vec3d& p = t[static_cast<std::size_t>(k)];
          const Vec3d& q = t[static_cast<std::size_t>((k + 1) % 3)];
          const Vec2d e(q.x() - p.x(), q.z() - p.z());
          const double f0 =
              sign * (e.x() * (a.y() - p.z()) - e.y() * (a.x() - p.x())) / e.norm() + kEps;
          const double df = sign * (e.x() * d.y() - e.y() * d.x()) / e.norm();
          if (df == 0) {
            if (f0 < 0) hi = -1;
          } else if (df > 0) {
            lo = std::max(lo, -f0 / df);
          } else {
            hi = std::min(hi, -f0 / df);
          }
        }
        if (hi > lo) pieces.push_back({lo, hi, ti});
      }
      std::sort(pieces.begin(), pieces.end());
      double reach = 0;
      for (const Piece& pc : pieces) {
        if (pc.hi <= reach) continue;
        if (pc.lo > reach + kEps / seg) return FlatFloorOracle::kInf;  // off the floor
        len += (lift(pc.tri, a + pc.hi * d) - lift(pc.tri, a + std::max(pc.lo, reach) * d)).norm();
        reach = pc.hi;
      }
      if (reach < 1 - kEps / seg) return FlatFloorOracle::kInf;
    }
    return len;
  }

  /// The point of floor triangle ti's plane above p (XZ).
  Vec3d lift(std::size_t ti, const Vec2d& p) const {
    const Vec3d &t0 = floor_tris[ti][0], &t1 = floor_tris[ti][1], &t2 = floor_tris[ti][2];
    const double det =
        (t1.x() - t0.x()) * (t2.z() - t0.z()) - (t2.x() - t0.x()) * (t1.z() - t0.z());
    const double u =
        ((p.x() - t0.x()) * (t2.z() - t0.z()) - (t2.x() - t0.x()) * (p.y() - t0.z())) / det;
    const double v =
        ((t1.x() - t0.x()) * (p.y() - t0.z()) - (p.x() - t0.x()) * (t1.z() - t0.z())) / det;
    return Vec3d(p.x(), t0.y() + u * (t1.y() - t0.y()) + v * (t2.y() - t0.y()), p.y());
  }

  House(const fs::path& scene, const std::string& body)
      : nav(NavMesh::build(load_scene(scene), agent_preset(body).navmesh_settings())) {
    walk = nav.walkable_mesh(&tri_island);
    double best = -1;
    for (const NavIsland& isl : nav.islands())
      if (isl.area > best) {
        best = isl.area;
        floor_island = isl.index;
      }
    std::vector<float> ys;
    for (std::size_t t = 0; t < walk.triangles.size(); ++t)
      if (tri_island[t] == floor_island)
        for (int k = 0; k < 3; ++k) ys.push_back(walk.positions[walk.triangles[t][k]].y());
    std::nth_element(ys.begin(), ys.begin() + static_cast<long>(ys.size() / 2), ys.end());
    floor_y = ys[ys.size() / 2];
    std::vector<Tri> flat_tris, all_tris;
    for (std::size_t t = 0; t < walk.triangles.size(); ++t) {
      if (tri_island[t] != floor_island) continue;
      Tri tr;
      bool level = true;
      for (int k = 0; k < 3; ++k) {
        const Vec3f& p = walk.positions[walk.triangles[t][k]];
        tr[static_cast<std::size_t>(k)] = oracle_xz(p);
        if (std::abs(p.y() - floor_y) > 1e-3) level = false;
      }
      all_tris.push_back(tr);
      if (level) flat_tris.push_back(tr);
      floor_tris.push_back({walk.positions[walk.triangles[t][0]].cast<double>(),
                            walk.positions[walk.triangles[t][1]].cast<double>(),
                            walk.positions[walk.triangles[t][2]].cast<double>()});
    }
    flat = std::make_unique<FlatFloorOracle>(flat_tris);
    if (flat_tris.size() != all_tris.size()) all = std::make_unique<FlatFloorOracle>(all_tris);
  }

  const FlatFloorOracle& lower() const { return all ? *all : *flat; }
};

/// Independent bounds for one query point against one goal set.
struct Bounds {
  double lo = FlatFloorOracle::kInf, hi = FlatFloorOracle::kInf;
  int goal = -1;  // goal of the walkable (upper-bound) path
  bool exact() const { return hi - lo <= 1e-9; }
};

struct GoalSet {
  std::vector<Vec2d> goals;
  std::vector<Vec3d> goals3;
  FlatFloorOracle::GoalField hi, lo;
};

GoalSet goal_set(const House& h, const GeodesicField& field) {
  GoalSet g;
  for (std::size_t i = 0; i < field.num_sources(); ++i) {
    const std::optional<Vec3d> p = field.source_point(static_cast<int>(i));
    if (!p || std::abs(p->y() - h.floor_y) > 0.5) continue;  // not on the floor
    g.goals.emplace_back(p->x(), p->z());
    g.goals3.push_back(*p);
  }
  g.hi = h.flat->goal_field(g.goals);
  if (h.all) g.lo = h.all->goal_field(g.goals);
  return g;
}

/// lo: the shortest path on the projected floor; hi: the shorter of the shortest path on the
/// flat part and that first path lifted onto the surface (both walkable).
Bounds bounds(const House& h, const GoalSet& g, const Vec3f& p) {
  Bounds b;
  const FlatFloorOracle::Path up = h.flat->path(g.hi, oracle_xz(p));
  b.hi = up.length;
  b.goal = up.goal;
  b.lo = b.hi;
  if (h.all) {
    const FlatFloorOracle::Path down = h.all->path(g.lo, oracle_xz(p));
    b.lo = down.length;
    if (down.length < FlatFloorOracle::kInf) {
      const double lifted = h.lifted_length(down.points);
      if (lifted < b.hi - 1e-9) {
        b.hi = lifted;
        b.goal = down.goal;
      }
    }
  }
  return b;
}

/// |exact - independent| over a group of checks, with the worst case named.
struct Agreement {
  std::vector<double> errors;
  double worst = -1;
  std::string worst_case;
  int bounded_only = 0;  // paths over non-flat floor: only lo <= exact <= hi is checked
  double widest = 0;     // largest hi - lo among those
  double detour_margin = FlatFloorOracle::kInf;  // smallest Detour length - exact
  double detour_excess = 0;                      // sum of Detour length / exact - 1
  int detour_n = 0;

  void add(double err, const std::string& what) {
    errors.push_back(err);
    if (err > worst) {
      worst = err;
      worst_case = what;
    }
  }
  std::string summary() const {
    std::vector<double> e = errors;
    std::sort(e.begin(), e.end());
    const double p99 = e.empty() ? 0.0 : e[std::min(e.size() - 1, e.size() * 99 / 100)];
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "n %zu  max %.3g m  p99 %.3g m  (over non-flat floor, only bounded: %d, "
                  "bounds up to %.3g m apart); Detour - exact >= %.3g m, Detour %.3f %% longer "
                  "on average; worst: %s",
                  e.size(), e.empty() ? 0.0 : e.back(), p99, bounded_only, widest, detour_margin,
                  detour_n ? 100.0 * detour_excess / detour_n : 0.0, worst_case.c_str());
    return buf;
  }
};

std::string describe(const std::string& what, double exact, const Bounds& b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: exact %.6f, independent %.6f", what.c_str(), exact, b.hi);
  if (!b.exact())
    std::snprintf(buf, sizeof buf, "%s: exact %.6f, independent in [%.6f, %.6f]", what.c_str(),
                  exact, b.lo, b.hi);
  return buf;
}

/// Checks one exact distance against the independent bounds and Detour's path to `goal` (the
/// walkable path's goal): lo - tol <= exact <= hi + tol, and exact <= Detour + 1e-4 where the
/// floor under the path is flat.
void check(const House& h, const GoalSet& g, const Vec3f& p, const GeodesicResult& r,
           const std::string& what, Agreement& agree) {
  const Bounds b = bounds(h, g, p);
  const std::string where = what + " at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                            ", " + std::to_string(p.z()) + ")";
  ASSERT_TRUE(r.ok()) << where;
  ASSERT_LT(b.hi, FlatFloorOracle::kInf) << where << ": no walkable path found independently";
  auto walkable = [&] {
    std::string s = "; path on the flat floor:";
    for (const Vec2d& q : h.flat->path(g.hi, oracle_xz(p)).points)
      s += " (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) + ")";
    if (h.all) {
      s += "; on the projected floor:";
      for (const Vec2d& q : h.all->path(g.lo, oracle_xz(p)).points)
        s += " (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) + ")";
    }
    return s;
  };
  EXPECT_LE(r.distance, b.hi + tolerance(b.hi)) << describe(where, r.distance, b) << walkable();
  EXPECT_GE(r.distance, b.lo - tolerance(b.lo)) << describe(where, r.distance, b);
  if (!b.exact()) {
    ++agree.bounded_only;
    agree.widest = std::max(agree.widest, b.hi - b.lo);
    return;
  }
  agree.add(std::abs(r.distance - b.hi), describe(what, r.distance, b));
  const PathResult detour = h.nav.path(p, g.goals3[static_cast<std::size_t>(b.goal)].cast<float>());
  ASSERT_TRUE(detour.ok()) << where << ": " << to_string(detour.status);
  EXPECT_LE(r.distance, detour.length + 1e-4) << where << ": Detour " << detour.length;
  agree.detour_margin = std::min(agree.detour_margin, detour.length - r.distance);
  if (r.distance > 0) {
    agree.detour_excess += detour.length / r.distance - 1.0;
    ++agree.detour_n;
  }
}

/// The view points of every goal of `category` in a content file.
std::vector<Vec3f> view_points(const json& content, const std::string& category) {
  std::vector<Vec3f> out;
  for (const auto& [key, goals] : content["goals_by_category"].items())
    for (const json& g : goals) {
      if (g["object_category"] != category) continue;
      for (const json& vp : g["view_points"]) {
        const json& p = vp["agent_state"]["position"];
        out.emplace_back(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
      }
    }
  return out;
}

Vec3f vec3(const json& p) {
  return Vec3f(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
}

TEST(DemoHouses, ExactGeodesicMatchesAnIndependentFlatFloorSolver) {
  const DemoSet& demo = demo_set();
  const std::string body = demo.spec["agent"].get<std::string>();
  Agreement episodes, pairs;
  int checked_episodes = 0;
  for (const std::string& id : demo.scenes) {
    const House h(demo.scene_path(id), body);
    // Episodes, per class: the field of its view points, as gen-episodes builds it.
    std::map<std::string, std::vector<std::pair<std::string, json>>> by_class;  // (set, episode)
    json any_content;
    for (const std::string& set : demo.sets()) {
      const fs::path f = demo.dir / "ep" / set / "content" / (id + ".json.gz");
      if (!fs::exists(f)) continue;
      json content = read_json(f);
      for (const json& e : content["episodes"])
        by_class[e["object_category"].get<std::string>()].emplace_back(set, e);
      any_content = std::move(content);
    }
    ASSERT_FALSE(any_content.is_null()) << id;
    for (const auto& [category, eps] : by_class) {
      const GeodesicField field(h.walk, view_points(any_content, category));
      const GoalSet g = goal_set(h, field);
      for (const auto& [set, e] : eps) {
        const Vec3f start = vec3(e["start_position"]);
        GeodesicResult recorded = field.distance(start);
        ASSERT_TRUE(recorded.ok());
        EXPECT_NEAR(recorded.distance, e["info"]["geodesic_distance"].get<double>(), 1e-5);
        recorded.distance = e["info"]["geodesic_distance"].get<double>();
        check(h, g, start, recorded,
              id + " " + set + " episode " + e["episode_id"].get<std::string>() + " (" + category +
                  ")",
              episodes);
        ++checked_episodes;
      }
      if (id == "house_00" && category == "tv") {  // the start of issue 19
        const Vec3f start(-5.9112f, 0.1f, -4.2904f);
        check(h, g, start, field.distance(start), "house_00 tv issue-19 start", episodes);
      }
    }

    // Random pairs, and random clusters of sources shaped like view points.
    Rng rng(derive_seed(19, id));
    const SampleFilter on_floor{h.floor_island, 0.0};
    for (int i = 0; i < 24; ++i) {
      const std::optional<Vec3f> a = h.nav.sample_point(rng, on_floor);
      const std::optional<Vec3f> b = h.nav.sample_point(rng, on_floor);
      ASSERT_TRUE(a && b);
      const GeodesicField field(h.walk, {*a});
      check(h, goal_set(h, field), *b, field.distance(*b), id + " pair " + std::to_string(i),
            pairs);
    }
    for (int c = 0; c < 2; ++c) {
      std::vector<Vec3f> sources;
      for (int k = 0; k < 3; ++k) {
        const std::optional<Vec3f> centre = h.nav.sample_point(rng, on_floor);
        ASSERT_TRUE(centre);
        for (int dx = -6; dx <= 6; ++dx)
          for (int dz = -6; dz <= 6; ++dz) {
            const Vec3f p(std::round(centre->x() * 10.f + dx) / 10.f, centre->y(),
                          std::round(centre->z() * 10.f + dz) / 10.f);
            if (h.nav.is_navigable(p)) sources.push_back(*h.nav.snap(p));
          }
      }
      const GeodesicField field(h.walk, sources);
      const GoalSet g = goal_set(h, field);
      for (int i = 0; i < 16; ++i) {
        const std::optional<Vec3f> q = h.nav.sample_point(rng, on_floor);
        ASSERT_TRUE(q);
        check(h, g, *q, field.distance(*q),
              id + " cluster " + std::to_string(c) + " query " + std::to_string(i), pairs);
      }
    }
  }
  EXPECT_GT(checked_episodes, 300);
  std::printf("episodes (%d): %s\n", checked_episodes, episodes.summary().c_str());
  std::printf("random pairs and source clusters: %s\n", pairs.summary().c_str());
  RecordProperty("episodes", episodes.summary());
  RecordProperty("pairs", pairs.summary());
}

TEST(DemoHouses, DetourLinksShareAnEdgeOfTheWeldedMesh) {
  const DemoSet& demo = demo_set();
  const std::string body = demo.spec["agent"].get<std::string>();
  int links = 0;
  for (const std::string& id : demo.scenes) {
    const NavMesh nav =
        NavMesh::build(load_scene(demo.scene_path(id)), agent_preset(body).navmesh_settings());
    std::vector<int> tri_poly;
    const TriMesh walk = nav.walkable_mesh(nullptr, &tri_poly);
    // Welding drops only degenerate triangles: the area is Detour's.
    double area = 0;
    for (const Vec3i& t : walk.triangles) {
      const Vec3d a = walk.positions[t[0]].cast<double>();
      area += 0.5 * (walk.positions[t[1]].cast<double>() - a)
                        .cross(walk.positions[t[2]].cast<double>() - a)
                        .norm();
    }
    EXPECT_NEAR(area, nav.area(), 1e-5 * nav.area()) << id;
    // Welded edges of each polygon's triangles: (lo, hi) vertex pairs.
    std::map<int, std::set<std::pair<int, int>>> edges;
    for (std::size_t t = 0; t < walk.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = walk.triangles[t][k], b = walk.triangles[t][(k + 1) % 3];
        edges[tri_poly[t]].insert({std::min(a, b), std::max(a, b)});
      }
    for (const NavPolygonLink& l : nav.polygon_links()) {
      ++links;
      // The shared welded edges that lie on the polygons' common edge must cover it.
      const Vec3d a = l.a.cast<double>(), ab = l.b.cast<double>() - a;
      auto on_portal = [&](int v) {
        const Vec3d p = walk.positions[static_cast<std::size_t>(v)].cast<double>();
        const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        return (a + s * ab - p).norm() <= 2e-4;
      };
      double covered = 0;
      const auto& mine = edges[l.from];
      const auto& theirs = edges[l.to];
      for (const auto& e : mine)
        if (theirs.count(e) && on_portal(e.first) && on_portal(e.second))
          covered += (walk.positions[static_cast<std::size_t>(e.first)] -
                      walk.positions[static_cast<std::size_t>(e.second)])
                         .norm();
      EXPECT_GE(covered, ab.norm() - 4e-4)
          << id << ": polygons " << l.from << " and " << l.to << " are linked across (" << l.a.x()
          << ", " << l.a.z() << ") - (" << l.b.x() << ", " << l.b.z()
          << ") but the welded mesh joins them along " << covered << " m of its " << ab.norm()
          << " m";
    }
  }
  EXPECT_GT(links, 1000);
  std::printf("%d Detour links checked\n", links);
}

}  // namespace
