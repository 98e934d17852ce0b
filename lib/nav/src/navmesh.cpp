#include "navmesh_internal.hpp"

#include <beyond/core/error.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace beyond {

namespace detail {

void poly_triangles(const dtMeshTile* tile, const dtPoly* poly, std::vector<Triangle>& out) {
  const auto ip = static_cast<size_t>(poly - tile->polys);
  const dtPolyDetail& pd = tile->detailMeshes[ip];
  for (int j = 0; j < pd.triCount; ++j) {
    const unsigned char* t = &tile->detailTris[(pd.triBase + static_cast<unsigned>(j)) * 4];
    Triangle tri;
    for (int k = 0; k < 3; ++k) {
      const float* v = t[k] < poly->vertCount
                           ? &tile->verts[poly->verts[t[k]] * 3]
                           : &tile->detailVerts[(pd.vertBase + (t[k] - poly->vertCount)) * 3];
      tri[static_cast<size_t>(k)] = Vec3f(v[0], v[1], v[2]);
    }
    out.push_back(tri);
  }
}

double triangle_area(const Triangle& t) {
  const Vec3d a = t[0].cast<double>(), b = t[1].cast<double>(), c = t[2].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

QueryState::QueryState(const NavMesh::Impl* mesh, std::shared_ptr<const NavMesh::Impl> keep)
    : impl(mesh),
      keep_alive(std::move(keep)),
      query(dtAllocNavMeshQuery()),
      polys(kMaxPathPolys),
      straight(3 * kMaxStraightPoints) {
  if (!query || dtStatusFailed(query->init(impl->mesh.get(), kMaxSearchNodes)))
    throw Error("could not allocate a Detour navmesh query");
}

std::optional<Snapped> snap_poly(const QueryState& q, const Vec3f& p, const Vec3f& half_extents) {
  if (!p.allFinite() || !half_extents.allFinite()) return std::nullopt;
  SnapCache& cache = q.snaps;
  for (size_t i = 0; i < cache.used; ++i) {
    const SnapCache::Entry& e = cache.entries[i];
    if (e.point == p && e.half_extents == half_extents) return e.answer;
  }
  std::optional<Snapped> answer;
  Snapped s;
  float out[3] = {NAN, NAN, NAN};
  const dtStatus st =
      q.query->findNearestPoly(p.data(), half_extents.data(), &q.impl->filter, &s.ref, out);
  if (!dtStatusFailed(st) && s.ref != 0 && std::isfinite(out[0]) && std::isfinite(out[1]) &&
      std::isfinite(out[2])) {
    s.point = Vec3f(out[0], out[1], out[2]);
    answer = s;
  }
  cache.entries[cache.next] = {p, half_extents, answer};
  cache.next = (cache.next + 1) % SnapCache::kSize;
  cache.used = std::min(cache.used + 1, SnapCache::kSize);
  return answer;
}

PathResult find_path(QueryState& q, const Vec3f& start, const Vec3f& goal, bool with_points) {
  using S = PathResult::Status;
  PathResult r;
  const NavMesh::Impl& m = *q.impl;
  const auto s = snap_poly(q, start, habitat_snap_extents());
  if (!s) {
    r.status = S::kStartOffMesh;
    return r;
  }
  const auto g = snap_poly(q, goal, habitat_snap_extents());
  if (!g) {
    r.status = S::kGoalOffMesh;
    return r;
  }
  if (m.island_of_ref(s->ref) != m.island_of_ref(g->ref)) {
    r.status = S::kNoPath;
    return r;
  }
  if ((s->point - g->point).squaredNorm() < 1e-12f) {
    r.status = S::kOk;
    if (with_points) r.points = {s->point, g->point};
    r.length = 0.0;
    return r;
  }
  int npolys = 0;
  dtStatus st = q.query->findPath(s->ref, g->ref, s->point.data(), g->point.data(), &m.filter,
                                  q.polys.data(), &npolys, kMaxPathPolys);
  if (dtStatusFailed(st) || npolys == 0) {
    r.status = S::kNoPath;
    return r;
  }
  if (dtStatusDetail(st, DT_PARTIAL_RESULT) || dtStatusDetail(st, DT_OUT_OF_NODES) ||
      dtStatusDetail(st, DT_BUFFER_TOO_SMALL) ||
      q.polys[static_cast<size_t>(npolys - 1)] != g->ref) {
    r.status = S::kPartial;
    return r;
  }
  int npoints = 0;
  st = q.query->findStraightPath(s->point.data(), g->point.data(), q.polys.data(), npolys,
                                 q.straight.data(), nullptr, nullptr, &npoints, kMaxStraightPoints,
                                 0);
  if (dtStatusFailed(st) || dtStatusDetail(st, DT_BUFFER_TOO_SMALL) || npoints == 0) {
    r.status = S::kPartial;
    return r;
  }
  if (with_points) r.points.reserve(static_cast<size_t>(npoints));
  double length = 0.0;
  Vec3f prev = Vec3f::Zero();
  for (int i = 0; i < npoints; ++i) {
    const float* p = &q.straight[static_cast<size_t>(i) * 3];
    const Vec3f cur(p[0], p[1], p[2]);
    if (with_points) r.points.push_back(cur);
    if (i > 0) length += (cur - prev).cast<double>().norm();
    prev = cur;
  }
  r.length = length;
  r.status = S::kOk;
  return r;
}

Vec3f try_step(QueryState& q, const Vec3f& from, const Vec3f& to, bool sliding) {
  const NavMesh::Impl& m = *q.impl;
  const auto s = snap_poly(q, from, habitat_snap_extents());
  if (!s) return from;
  const auto e = snap_poly(q, to, habitat_snap_extents());
  if (!e) return from;
  const int island = m.island_of_ref(s->ref);
  if (island != m.island_of_ref(e->ref)) return from;  // Habitat: no step between islands

  Vec3f result = to;
  dtPolyRef last = 0;
  int n = 0;
  if (sliding) {
    float out[3];
    const dtStatus st = q.query->moveAlongSurface(s->ref, s->point.data(), to.data(), &m.filter,
                                                  out, q.polys.data(), &n, kMaxPathPolys);
    if (dtStatusFailed(st) || n == 0) return from;
    result = Vec3f(out[0], out[1], out[2]);
  } else {
    // Stop where the segment first leaves the mesh: a walkability ray along the surface.
    float t = 0.f;
    float normal[3];
    const dtStatus st = q.query->raycast(s->ref, s->point.data(), to.data(), &m.filter, &t, normal,
                                         q.polys.data(), &n, kMaxPathPolys);
    if (dtStatusFailed(st) || n == 0) return from;
    if (t <= 1.f) result = s->point + t * (to - s->point);
  }
  last = q.polys[static_cast<size_t>(n - 1)];
  // Put the point on the detail surface of the polygon it ended in.
  float closest[3];
  if (dtStatusSucceed(q.query->closestPointOnPoly(last, result.data(), closest, nullptr)))
    result = Vec3f(closest[0], closest[1], closest[2]);

  // As Habitat: an end point on an edge shared with another island (a zero-thickness wall) is
  // nudged 0.1 mm toward the centre of the polygon it belongs to.
  const auto back = snap_poly(q, result, habitat_snap_extents());
  if (!back || m.island_of_ref(back->ref) != island) {
    const dtMeshTile* tile = nullptr;
    const dtPoly* poly = nullptr;
    m.mesh->getTileAndPolyByRefUnsafe(last, &tile, &poly);
    Vec3f centre = Vec3f::Zero();
    for (int i = 0; i < poly->vertCount; ++i) {
      const float* v = &tile->verts[poly->verts[i] * 3];
      centre += Vec3f(v[0], v[1], v[2]);
    }
    centre /= static_cast<float>(poly->vertCount);
    const Vec3f dir = centre - result;
    if (dir.norm() > 0.f) result += 1e-4f * dir.normalized();
  }
  return result;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Impl

int NavMesh::Impl::poly_index(dtPolyRef ref) const {
  if (!mesh || !mesh->isValidPolyRef(ref)) return -1;
  unsigned int salt = 0, it = 0, ip = 0;
  mesh->decodePolyId(ref, salt, it, ip);
  if (it >= tile_base.size()) return -1;
  return tile_base[it] + static_cast<int>(ip);
}

int NavMesh::Impl::island_of_ref(dtPolyRef ref) const {
  const int i = poly_index(ref);
  return i < 0 ? -1 : poly_island[static_cast<size_t>(i)];
}

void NavMesh::Impl::finalize() {
  const dtNavMesh& nav = *mesh;
  tile_base.assign(static_cast<size_t>(nav.getMaxTiles()), 0);
  poly_ref.clear();
  std::vector<detail::Triangle> tris;
  info.tiles = 0;
  info.vertices = 0;
  for (int it = 0; it < nav.getMaxTiles(); ++it) {
    tile_base[static_cast<size_t>(it)] = static_cast<int>(poly_ref.size());
    const dtMeshTile* tile = nav.getTile(it);
    if (!tile || !tile->header) continue;
    ++info.tiles;
    info.vertices += tile->header->vertCount;
    const dtPolyRef base = nav.getPolyRefBase(tile);
    for (int ip = 0; ip < tile->header->polyCount; ++ip)
      poly_ref.push_back(base | static_cast<dtPolyRef>(ip));
  }
  const size_t np = poly_ref.size();
  poly_area.assign(np, 0.0);
  poly_island.assign(np, -1);
  std::vector<char> enabled(np, 0);
  info.detail_triangles = 0;
  for (size_t i = 0; i < np; ++i) {
    const dtMeshTile* tile = nullptr;
    const dtPoly* poly = nullptr;
    nav.getTileAndPolyByRefUnsafe(poly_ref[i], &tile, &poly);
    if (poly->getType() != DT_POLYTYPE_GROUND) continue;
    tris.clear();
    detail::poly_triangles(tile, poly, tris);
    double a = 0.0;
    for (const auto& t : tris) a += detail::triangle_area(t);
    if (a < detail::kZeroPolyArea) {
      mesh->setPolyFlags(poly_ref[i], detail::kPolyDisabled);
      continue;
    }
    // The query filter's test (dtQueryFilter::passFilter is not exported by the library).
    if ((poly->flags & filter.getIncludeFlags()) == 0 || (poly->flags & filter.getExcludeFlags()))
      continue;
    poly_area[i] = a;
    enabled[i] = 1;
    info.detail_triangles += static_cast<int>(tris.size());
  }

  // Islands: connected components over Detour links, discovered in polygon order.
  islands.clear();
  island_polys.clear();
  island_cdf.clear();
  area = 0.0;
  enabled_polys = 0;
  bounds = Aabb();
  std::vector<int> stack;
  for (size_t seed = 0; seed < np; ++seed) {
    if (!enabled[seed] || poly_island[seed] >= 0) continue;
    const int id = static_cast<int>(islands.size());
    std::vector<int> members;
    poly_island[seed] = id;
    stack.assign(1, static_cast<int>(seed));
    while (!stack.empty()) {
      const int cur = stack.back();
      stack.pop_back();
      members.push_back(cur);
      const dtMeshTile* tile = nullptr;
      const dtPoly* poly = nullptr;
      nav.getTileAndPolyByRefUnsafe(poly_ref[static_cast<size_t>(cur)], &tile, &poly);
      for (unsigned int l = poly->firstLink; l != DT_NULL_LINK; l = tile->links[l].next) {
        const int nb = poly_index(tile->links[l].ref);
        if (nb < 0 || !enabled[static_cast<size_t>(nb)] ||
            poly_island[static_cast<size_t>(nb)] >= 0)
          continue;
        poly_island[static_cast<size_t>(nb)] = id;
        stack.push_back(nb);
      }
    }
    std::sort(members.begin(), members.end());
    NavIsland isl;
    isl.index = id;
    isl.polygons = static_cast<int>(members.size());
    // Habitat's radius: the mean of all polygon corners (with repeats), then the largest
    // distance from that mean to a corner.
    Vec3d sum = Vec3d::Zero();
    size_t corners = 0;
    std::vector<double> cdf;
    cdf.reserve(members.size());
    for (int pi : members) {
      const dtMeshTile* tile = nullptr;
      const dtPoly* poly = nullptr;
      nav.getTileAndPolyByRefUnsafe(poly_ref[static_cast<size_t>(pi)], &tile, &poly);
      for (int k = 0; k < poly->vertCount; ++k) {
        const float* v = &tile->verts[poly->verts[k] * 3];
        sum += Vec3d(v[0], v[1], v[2]);
        bounds.extend(Vec3f(v[0], v[1], v[2]));
        ++corners;
      }
      isl.area += poly_area[static_cast<size_t>(pi)];
      cdf.push_back(isl.area);
    }
    const Vec3d centroid = sum / static_cast<double>(std::max<size_t>(corners, 1));
    double radius = 0.0;
    for (int pi : members) {
      const dtMeshTile* tile = nullptr;
      const dtPoly* poly = nullptr;
      nav.getTileAndPolyByRefUnsafe(poly_ref[static_cast<size_t>(pi)], &tile, &poly);
      for (int k = 0; k < poly->vertCount; ++k) {
        const float* v = &tile->verts[poly->verts[k] * 3];
        radius = std::max(radius, (Vec3d(v[0], v[1], v[2]) - centroid).norm());
      }
    }
    isl.centroid = centroid.cast<float>();
    isl.radius = radius;
    area += isl.area;
    enabled_polys += isl.polygons;
    islands.push_back(isl);
    island_polys.push_back(std::move(members));
    island_cdf.push_back(std::move(cdf));
  }
}

// ---------------------------------------------------------------------------------------------
// NavQuery

NavQuery::NavQuery(std::unique_ptr<detail::QueryState> state) : s_(std::move(state)) {}
NavQuery::NavQuery(NavQuery&&) noexcept = default;
NavQuery& NavQuery::operator=(NavQuery&&) noexcept = default;
NavQuery::~NavQuery() = default;

std::optional<Vec3f> NavQuery::snap(const Vec3f& point, const Vec3f& half_extents) const {
  const auto s = detail::snap_poly(*s_, point, half_extents);
  if (!s) return std::nullopt;
  return s->point;
}

bool NavQuery::is_navigable(const Vec3f& point, float max_y_delta) const {
  const auto s = detail::snap_poly(*s_, point, habitat_snap_extents());
  if (!s) return false;
  if (!(std::abs(s->point.y() - point.y()) <= max_y_delta)) return false;
  return Vec2f(s->point.x() - point.x(), s->point.z() - point.z()).norm() <= 1e-2f;
}

std::optional<int> NavQuery::island_of(const Vec3f& point) const {
  const auto s = detail::snap_poly(*s_, point, habitat_snap_extents());
  if (!s) return std::nullopt;
  const int i = s_->impl->island_of_ref(s->ref);
  if (i < 0) return std::nullopt;
  return i;
}

PathResult NavQuery::path(const Vec3f& start, const Vec3f& goal, bool with_points) const {
  return detail::find_path(*s_, start, goal, with_points);
}

Vec3f NavQuery::try_step(const Vec3f& from, const Vec3f& to, bool sliding) const {
  return detail::try_step(*s_, from, to, sliding);
}

const char* to_string(PathResult::Status status) {
  switch (status) {
    case PathResult::Status::kOk:
      return "ok";
    case PathResult::Status::kNoPath:
      return "no_path";
    case PathResult::Status::kStartOffMesh:
      return "start_off_mesh";
    case PathResult::Status::kGoalOffMesh:
      return "goal_off_mesh";
    case PathResult::Status::kPartial:
      return "partial";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// NavMesh

NavMesh::NavMesh(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

const NavMeshSettings& NavMesh::settings() const {
  return impl_->settings;
}
uint64_t NavMesh::scene_hash() const {
  return impl_->scene_hash;
}
const NavMeshBuildInfo& NavMesh::build_info() const {
  return impl_->info;
}
int NavMesh::num_polygons() const {
  return impl_->enabled_polys;
}
double NavMesh::area() const {
  return impl_->area;
}
Aabb NavMesh::bounds() const {
  return impl_->bounds;
}
const std::vector<NavIsland>& NavMesh::islands() const {
  return impl_->islands;
}

NavQuery NavMesh::make_query() const {
  return NavQuery(std::make_unique<detail::QueryState>(impl_.get(), impl_));
}

namespace {

// Borrows a query state from the mesh's pool for the duration of one call.
class PooledQuery {
 public:
  explicit PooledQuery(const std::shared_ptr<NavMesh::Impl>& impl) : impl_(*impl) {
    {
      std::lock_guard<std::mutex> lock(impl_.pool_mutex);
      if (!impl_.pool.empty()) {
        state_ = std::move(impl_.pool.back());
        impl_.pool.pop_back();
      }
    }
    if (!state_) state_ = std::make_unique<detail::QueryState>(impl.get(), nullptr);
  }
  ~PooledQuery() {
    std::lock_guard<std::mutex> lock(impl_.pool_mutex);
    impl_.pool.push_back(std::move(state_));
  }
  PooledQuery(const PooledQuery&) = delete;
  PooledQuery& operator=(const PooledQuery&) = delete;
  detail::QueryState& operator*() { return *state_; }

 private:
  NavMesh::Impl& impl_;
  std::unique_ptr<detail::QueryState> state_;
};

}  // namespace

std::optional<Vec3f> NavMesh::snap(const Vec3f& point, const Vec3f& half_extents) const {
  PooledQuery q(impl_);
  const auto s = detail::snap_poly(*q, point, half_extents);
  if (!s) return std::nullopt;
  return s->point;
}

bool NavMesh::is_navigable(const Vec3f& point, float max_y_delta) const {
  PooledQuery q(impl_);
  const auto s = detail::snap_poly(*q, point, habitat_snap_extents());
  if (!s) return false;
  if (!(std::abs(s->point.y() - point.y()) <= max_y_delta)) return false;
  return Vec2f(s->point.x() - point.x(), s->point.z() - point.z()).norm() <= 1e-2f;
}

std::optional<int> NavMesh::island_of(const Vec3f& point) const {
  PooledQuery q(impl_);
  const auto s = detail::snap_poly(*q, point, habitat_snap_extents());
  if (!s) return std::nullopt;
  const int i = impl_->island_of_ref(s->ref);
  if (i < 0) return std::nullopt;
  return i;
}

PathResult NavMesh::path(const Vec3f& start, const Vec3f& goal) const {
  PooledQuery q(impl_);
  return detail::find_path(*q, start, goal, true);
}

Vec3f NavMesh::try_step(const Vec3f& from, const Vec3f& to, bool sliding) const {
  PooledQuery q(impl_);
  return detail::try_step(*q, from, to, sliding);
}

namespace {

// Index drawn from running sums `cdf` (ascending, last = total) with u in [0, 1).
size_t pick(const std::vector<double>& cdf, double u) {
  const double total = cdf.back();
  size_t i = static_cast<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u * total) - cdf.begin());
  if (i >= cdf.size()) i = cdf.size() - 1;
  // Never land on a zero-width entry (possible only through rounding at the top end).
  while (i > 0 && cdf[i] <= cdf[i - 1]) --i;
  return i;
}

}  // namespace

std::optional<Vec3f> NavMesh::sample_point(Rng& rng, const SampleFilter& filter) const {
  const Impl& m = *impl_;
  std::vector<int> allowed;
  std::vector<double> cdf;
  double total = 0.0;
  for (const NavIsland& isl : m.islands) {
    if (filter.island >= 0 && isl.index != filter.island) continue;
    if (!(isl.radius >= filter.min_island_radius)) continue;
    if (isl.area <= 0.0) continue;
    allowed.push_back(isl.index);
    total += isl.area;
    cdf.push_back(total);
  }
  if (allowed.empty()) return std::nullopt;
  const int island = allowed[pick(cdf, rng.uniform())];
  const auto& polys = m.island_polys[static_cast<size_t>(island)];
  const int pi = polys[pick(m.island_cdf[static_cast<size_t>(island)], rng.uniform())];

  const dtMeshTile* tile = nullptr;
  const dtPoly* poly = nullptr;
  m.mesh->getTileAndPolyByRefUnsafe(m.poly_ref[static_cast<size_t>(pi)], &tile, &poly);
  std::vector<detail::Triangle> tris;
  detail::poly_triangles(tile, poly, tris);
  std::vector<double> tcdf;
  double acc = 0.0;
  for (const auto& t : tris) {
    acc += detail::triangle_area(t);
    tcdf.push_back(acc);
  }
  const detail::Triangle& t = tris[pick(tcdf, rng.uniform())];
  // Uniform point in a triangle: sqrt-warped barycentrics.
  const double r1 = std::sqrt(rng.uniform());
  const double r2 = rng.uniform();
  const Vec3d p = (1.0 - r1) * t[0].cast<double>() + r1 * (1.0 - r2) * t[1].cast<double>() +
                  r1 * r2 * t[2].cast<double>();
  return p.cast<float>();
}

}  // namespace beyond
