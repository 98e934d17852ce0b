// MeshLocator: point -> triangle + barycentric through a static AABB tree (BVH) over the
// triangles. Own tree rather than CGAL's AABB_tree: no allocation and no interval-arithmetic
// filters per query (it is on the hot path of every distance query).
#include <beyond/core/error.hpp>
#include <beyond/nav/geodesic.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>

namespace beyond {
// Named, not anonymous: MeshLocator::Impl holds these types (a unity build would warn).
namespace locator_detail {

// m², projected (XZ) area below which a triangle is skipped
constexpr double kMinProjectedArea = 1e-12;
constexpr double kSnap = 1e-9;  // barycentric weights below this become exactly 0
constexpr int kLeafSize = 4;

double cross2(double ax, double az, double bx, double bz) {
  return ax * bz - az * bx;
}

/// Zeroes tiny weights and renormalises, so a point on an edge or a vertex is marked as such.
Vec3d snap_barycentric(Vec3d w) {
  for (int i = 0; i < 3; ++i) {
    if (w[i] < kSnap) w[i] = 0.0;
  }
  const double sum = w.sum();
  if (sum <= 0.0) return Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3);  // cannot happen for a valid triangle
  w /= sum;
  for (int i = 0; i < 3; ++i) {
    if (w[i] > 1.0 - kSnap) {
      w = Vec3d::Zero();
      w[i] = 1.0;
      break;
    }
  }
  return w;
}

struct Node {
  Aabb box;
  int first = 0;  // leaf: first index into `order`; inner: index of the left child
  int count = 0;  // leaf: number of triangles; inner: 0
  int right = 0;  // inner: index of the right child
};

}  // namespace locator_detail
using namespace locator_detail;

struct MeshLocator::Impl {
  TriMesh mesh;
  std::vector<int> order;  // triangle indices (non-degenerate only), grouped by leaf
  std::vector<Aabb> tri_box;
  std::vector<Node> nodes;

  int build(int first, int count, std::vector<Vec3f>& centre);
};

int MeshLocator::Impl::build(int first, int count, std::vector<Vec3f>& centre) {
  const int id = static_cast<int>(nodes.size());
  nodes.emplace_back();
  Aabb box, cbox;
  for (int i = first; i < first + count; ++i) {
    box.extend(tri_box[order[i]]);
    cbox.extend(centre[order[i]]);
  }
  nodes[id].box = box;
  if (count <= kLeafSize) {
    nodes[id].first = first;
    nodes[id].count = count;
    return id;
  }
  const Vec3f ext = cbox.size();
  const int axis = ext.x() >= ext.y() && ext.x() >= ext.z() ? 0 : (ext.y() >= ext.z() ? 1 : 2);
  const int mid = first + count / 2;
  // Ties broken by index so the tree does not depend on the standard library's nth_element.
  std::nth_element(
      order.begin() + first, order.begin() + mid, order.begin() + first + count, [&](int a, int b) {
        return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
      });
  const int left = build(first, mid - first, centre);
  const int right = build(mid, first + count - mid, centre);
  nodes[id].first = left;
  nodes[id].count = 0;
  nodes[id].right = right;
  return id;
}

MeshLocator::MeshLocator(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.mesh = mesh;
  const int nv = static_cast<int>(mesh.positions.size());
  m.tri_box.resize(mesh.triangles.size());
  std::vector<Vec3f> centre(mesh.triangles.size(), Vec3f::Zero());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= nv) {
        throw Error("MeshLocator: triangle " + std::to_string(t) + " has vertex index " +
                    std::to_string(tri[k]) + " out of range [0, " + std::to_string(nv) + ")");
      }
    }
    const Vec3d a = mesh.positions[tri[0]].cast<double>();
    const Vec3d b = mesh.positions[tri[1]].cast<double>();
    const Vec3d c = mesh.positions[tri[2]].cast<double>();
    const double area_xz =
        0.5 * std::abs(cross2(b.x() - a.x(), b.z() - a.z(), c.x() - a.x(), c.z() - a.z()));
    if (!(area_xz >= kMinProjectedArea)) continue;
    for (int k = 0; k < 3; ++k) m.tri_box[t].extend(mesh.positions[tri[k]]);
    centre[t] = m.tri_box[t].center();
    m.order.push_back(static_cast<int>(t));
  }
  if (!m.order.empty()) {
    m.nodes.reserve(2 * m.order.size() / kLeafSize + 2);
    m.build(0, static_cast<int>(m.order.size()), centre);
  }
}

MeshLocator::~MeshLocator() = default;
MeshLocator::MeshLocator(MeshLocator&&) noexcept = default;
MeshLocator& MeshLocator::operator=(MeshLocator&&) noexcept = default;

const TriMesh& MeshLocator::mesh() const {
  return impl_->mesh;
}

std::optional<MeshLocation> MeshLocator::locate(const Vec3f& pf, const LocateOptions& opt) const {
  const Impl& m = *impl_;
  if (m.nodes.empty() || !pf.allFinite()) return std::nullopt;
  const Vec3d p = pf.cast<double>();
  const double h = std::max(0.0, static_cast<double>(opt.max_horizontal));
  const double v = std::max(0.0, static_cast<double>(opt.max_vertical));
  const float pad = 1e-5f;
  const Vec3f half(static_cast<float>(h) + pad, static_cast<float>(v) + pad,
                   static_cast<float>(h) + pad);
  const Aabb query(pf - half, pf + half);

  std::optional<MeshLocation> best;
  double best_score = 0.0;
  auto test_triangle = [&](int t) {
    const Vec3i& tri = m.mesh.triangles[t];
    const std::array<Vec3d, 3> q = {m.mesh.positions[tri[0]].cast<double>(),
                                    m.mesh.positions[tri[1]].cast<double>(),
                                    m.mesh.positions[tri[2]].cast<double>()};
    // Barycentric weights of p's XZ projection.
    const double area =
        cross2(q[1].x() - q[0].x(), q[1].z() - q[0].z(), q[2].x() - q[0].x(), q[2].z() - q[0].z());
    Vec3d w;
    for (int k = 0; k < 3; ++k) {
      const Vec3d& u = q[(k + 1) % 3];
      const Vec3d& s = q[(k + 2) % 3];
      w[k] = cross2(u.x() - p.x(), u.z() - p.z(), s.x() - p.x(), s.z() - p.z()) / area;
    }
    if (w.minCoeff() < 0.0) {
      // Outside in XZ: the closest point lies on one of the edges.
      double best_d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const Vec3d& u = q[k];
        const Vec3d& s = q[(k + 1) % 3];
        const double ex = s.x() - u.x(), ez = s.z() - u.z();
        const double len2 = ex * ex + ez * ez;
        double tt = len2 > 0.0 ? ((p.x() - u.x()) * ex + (p.z() - u.z()) * ez) / len2 : 0.0;
        tt = std::clamp(tt, 0.0, 1.0);
        const double dx = u.x() + tt * ex - p.x(), dz = u.z() + tt * ez - p.z();
        const double d2 = dx * dx + dz * dz;
        if (k == 0 || d2 < best_d2) {
          best_d2 = d2;
          w = Vec3d::Zero();
          w[k] = 1.0 - tt;
          w[(k + 1) % 3] = tt;
        }
      }
    }
    w = snap_barycentric(w);
    const Vec3d pt = w[0] * q[0] + w[1] * q[1] + w[2] * q[2];
    const double dx = pt.x() - p.x(), dz = pt.z() - p.z(), dy = pt.y() - p.y();
    const double dh2 = dx * dx + dz * dz;
    if (dh2 > (h + 1e-9) * (h + 1e-9) || std::abs(dy) > v + 1e-9) return;
    const double score = dh2 + dy * dy;
    if (!best || score < best_score || (score == best_score && t < best->triangle)) {
      best = MeshLocation{t, w, pt};
      best_score = score;
    }
  };

  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = m.nodes[stack[--top]];
    if (!n.box.overlaps(query)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        if (m.tri_box[m.order[i]].overlaps(query)) test_triangle(m.order[i]);
      }
    } else {
      stack[top++] = n.first;
      stack[top++] = n.right;
    }
  }
  return best;
}

}  // namespace beyond
