#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/render/sensors.hpp>

#include <embree3/rtcore.h>

#include "embree_trace.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace beyond {

namespace {

/// Object ids below this get a dense id -> category table; larger ones a sorted sparse list.
constexpr int64_t kDenseIdLimit = int64_t{1} << 20;
/// Colour of scenes that have none (linear).
const Vec3f kDefaultGrey(0.5f, 0.5f, 0.5f);

/// linear -> sRGB 8-bit for 65536 evenly spaced linear values (well under half an 8-bit level
/// from the exact curve everywhere).
const std::array<uint8_t, 65536>& srgb_table() {
  static const std::array<uint8_t, 65536> table = [] {
    std::array<uint8_t, 65536> t{};
    for (size_t i = 0; i < t.size(); ++i) {
      const double c = static_cast<double>(i) / 65535.0;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      t[i] = static_cast<uint8_t>(std::lround(std::min(1.0, std::max(0.0, s)) * 255.0));
    }
    return t;
  }();
  return table;
}

}  // namespace

uint8_t linear_to_srgb8(float linear) {
  // NaN fails both comparisons and reads 0.
  if (!(linear > 0.f)) return 0;
  if (linear >= 1.f) return 255;
  return srgb_table()[static_cast<size_t>(linear * 65535.f + 0.5f)];
}

void semantic_color(int32_t object_id, uint8_t rgb[3]) {
  if (object_id <= 0) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  // Hue by the golden ratio (neighbouring ids far apart on the colour wheel); saturation and value
  // cycle over a few levels so that ids with similar hues still differ.
  const double golden = 0.6180339887498949;
  const double hue = std::fmod(static_cast<double>(object_id) * golden, 1.0) * 6.0;
  const double sat = 0.55 + 0.15 * static_cast<double>(object_id % 3);
  const double val = 0.75 + 0.1 * static_cast<double>((object_id / 3) % 3);
  const int sector = std::min(5, static_cast<int>(hue));
  const double f = hue - sector;
  const double p = val * (1 - sat), q = val * (1 - sat * f), t = val * (1 - sat * (1 - f));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = val, g = t, b = p;
      break;
    case 1:
      r = q, g = val, b = p;
      break;
    case 2:
      r = p, g = val, b = t;
      break;
    case 3:
      r = p, g = q, b = val;
      break;
    case 4:
      r = t, g = p, b = val;
      break;
    default:
      r = val, g = p, b = q;
      break;
  }
  rgb[0] = static_cast<uint8_t>(std::lround(r * 255));
  rgb[1] = static_cast<uint8_t>(std::lround(g * 255));
  rgb[2] = static_cast<uint8_t>(std::lround(b * 255));
}

// --- SceneAppearance ----------------------------------------------------------------------------

namespace {

/// 8-bit sRGB -> linear [0, 1] (the IEC 61966-2-1 curve).
float srgb8_to_linear(uint8_t v) {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[static_cast<size_t>(i)] =
          static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table[v];
}

}  // namespace

/// The nearest texel at texture coordinate uv ((0, 0) the bottom-left corner; both wrap), linear.
Vec3f SceneAppearance::texel(const Texture& x, const Vec2f& uv) {
  float fu = uv.x() - std::floor(uv.x()), fv = uv.y() - std::floor(uv.y());
  if (!std::isfinite(fu) || !std::isfinite(fv)) fu = fv = 0.f;
  const int col =
      std::min(x.width - 1, std::max(0, static_cast<int>(fu * static_cast<float>(x.width))));
  const int row = std::min(
      x.height - 1, std::max(0, static_cast<int>((1.f - fv) * static_cast<float>(x.height))));
  const uint8_t* p = &x.rgb[3 * (static_cast<size_t>(row) * static_cast<size_t>(x.width) +
                                 static_cast<size_t>(col))];
  return Vec3f(srgb8_to_linear(p[0]), srgb8_to_linear(p[1]), srgb8_to_linear(p[2]));
}

SceneAppearance::SceneAppearance(const Scene& scene)
    : positions_(scene.positions), triangles_(scene.triangles), colors_(scene.colors) {
  const size_t nv = scene.positions.size();
  if (scene.triangle_object.size() != scene.triangles.size())
    throw InputError(scene.id, "triangle_object",
                     "has " + std::to_string(scene.triangle_object.size()) + " entries for " +
                         std::to_string(scene.triangles.size()) + " triangles");
  if (!colors_.empty() && colors_.size() != nv)
    throw InputError(scene.id, "colors",
                     "has " + std::to_string(colors_.size()) + " entries for " +
                         std::to_string(nv) + " vertices");
  for (size_t t = 0; t < triangles_.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles_[t][k] < 0 || static_cast<size_t>(triangles_[t][k]) >= nv)
        throw InputError(scene.id, "triangle " + std::to_string(t), "vertex index out of range");

  if (!scene.triangle_texture.empty()) {
    scene.validate_textures(scene.id);
    textures_ = scene.textures;
    uvs_ = scene.uvs;
    tri_texture_ = scene.triangle_texture;
  }

  for (const auto& o : scene.objects) categories_.push_back(o.category);
  std::sort(categories_.begin(), categories_.end());
  categories_.erase(std::unique(categories_.begin(), categories_.end()), categories_.end());

  int64_t max_dense = 0;
  for (const auto& o : scene.objects)
    if (o.id > 0 && o.id < kDenseIdLimit) max_dense = std::max<int64_t>(max_dense, o.id);
  dense_.assign(static_cast<size_t>(max_dense) + 1, -1);
  for (const auto& o : scene.objects) {
    if (o.id <= 0) continue;
    const auto it = std::lower_bound(categories_.begin(), categories_.end(), o.category);
    const auto cat = static_cast<int32_t>(it - categories_.begin());
    if (o.id < kDenseIdLimit)
      dense_[static_cast<size_t>(o.id)] = cat;
    else
      sparse_.emplace_back(o.id, cat);
  }
  std::sort(sparse_.begin(), sparse_.end());

  info_.resize(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    TriangleInfo& ti = info_[t];
    const Vec3i& tri = triangles_[t];
    // As RayScene::Impl::make_hit: vertices widened to double, cross product of the edges.
    const Vec3d a = positions_[static_cast<size_t>(tri[0])].cast<double>();
    const Vec3d n = (positions_[static_cast<size_t>(tri[1])].cast<double>() - a)
                        .cross(positions_[static_cast<size_t>(tri[2])].cast<double>() - a);
    const double len = n.norm();
    ti.normal = len > 0.0 && std::isfinite(len) ? n : Vec3d::Zero();
    ti.a = positions_[static_cast<size_t>(tri[0])];
    ti.object_id = scene.triangle_object[t];
    ti.category = category_of(ti.object_id);
  }
}

float SceneAppearance::plane_t(int tri, const Vec3f& origin, const Vec3f& dir,
                               float fallback) const {
  const TriangleInfo& ti = info_[static_cast<size_t>(tri)];
  const Vec3d d = dir.cast<double>();
  const double nd = ti.normal.dot(d);
  if (nd == 0.0) return fallback;
  const double t = ti.normal.dot(ti.a.cast<double>() - origin.cast<double>()) / nd;
  if (!std::isfinite(t)) return fallback;
  return std::max(static_cast<float>(t), 0.f);
}

int SceneAppearance::category_index(const std::string& name) const {
  const auto it = std::lower_bound(categories_.begin(), categories_.end(), name);
  return it != categories_.end() && *it == name ? static_cast<int>(it - categories_.begin()) : -1;
}

int32_t SceneAppearance::sparse_category(int32_t object_id) const {
  const auto it = std::lower_bound(sparse_.begin(), sparse_.end(),
                                   std::make_pair(object_id, std::numeric_limits<int32_t>::min()));
  return it != sparse_.end() && it->first == object_id ? it->second : -1;
}

Vec3f SceneAppearance::color_at(int tri, const Vec3f& point) const {
  if (tri < 0 || static_cast<size_t>(tri) >= triangles_.size()) return kDefaultGrey;
  const int32_t tex = tri_texture_.empty() ? -1 : tri_texture_[static_cast<size_t>(tri)];
  if (colors_.empty() && tex < 0) return kDefaultGrey;
  const Vec3i& t = triangles_[static_cast<size_t>(tri)];
  const Vec3f& a = positions_[static_cast<size_t>(t[0])];
  const Vec3f v0 = positions_[static_cast<size_t>(t[1])] - a;
  const Vec3f v1 = positions_[static_cast<size_t>(t[2])] - a;
  const Vec3f v2 = point - a;
  const float d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const float d20 = v2.dot(v0), d21 = v2.dot(v1);
  const float den = d00 * d11 - d01 * d01;
  // A degenerate triangle reads at its centroid: the mean of its vertex colours.
  float v = 1.f / 3.f, w = 1.f / 3.f;
  bool degenerate = true;
  if (den > 0.f && std::isfinite(den)) {
    const float bv = (d11 * d20 - d01 * d21) / den;
    const float bw = (d00 * d21 - d01 * d20) / den;
    if (std::isfinite(bv) && std::isfinite(bw)) {
      degenerate = false;
      v = std::max(0.f, bv);
      w = std::max(0.f, bw);
      if (v + w > 1.f) {
        const float s = v + w;
        v /= s;
        w /= s;
      }
    }
  }
  const float u = 1.f - v - w;
  Vec3f c = Vec3f::Ones();
  if (!colors_.empty()) {
    const Vec3f& ca = colors_[static_cast<size_t>(t[0])];
    const Vec3f& cb = colors_[static_cast<size_t>(t[1])];
    const Vec3f& cc = colors_[static_cast<size_t>(t[2])];
    c = degenerate ? Vec3f((ca + cb + cc) / 3.f) : Vec3f(u * ca + v * cb + w * cc);
  }
  if (tex < 0) return c;
  const Vec2f uv = u * uvs_[static_cast<size_t>(t[0])] + v * uvs_[static_cast<size_t>(t[1])] +
                   w * uvs_[static_cast<size_t>(t[2])];
  return c.cwiseProduct(texel(textures_[static_cast<size_t>(tex)], uv));
}

// --- rendering ----------------------------------------------------------------------------------

namespace {

constexpr int kMiss = -1;

/// One tile's rays and hits, structure-of-arrays: lane i is the ray origin + t * (dx, dy, dz)[i]
/// whose closest hit is triangle tri[i] (kMiss: nothing), seen at pixel pixels[i]; embree_t[i] is
/// only used where the triangle's plane cannot give t.
struct TileRays {
  alignas(64) float dx[16];
  alignas(64) float dy[16];
  alignas(64) float dz[16];
  alignas(64) float embree_t[16];
  alignas(64) int tri[16];
  const int32_t* pixels = nullptr;
  int count = 0;

  /// World directions of a camera tile: rot * (x, y, -1), written out so that the packet and the
  /// single-ray paths compute the very same bits (and the loop vectorises).
  void set_directions(const Eigen::Matrix3f& rot, const float* x, const float* y) {
    const float r00 = rot(0, 0), r01 = rot(0, 1), r02 = rot(0, 2);
    const float r10 = rot(1, 0), r11 = rot(1, 1), r12 = rot(1, 2);
    const float r20 = rot(2, 0), r21 = rot(2, 1), r22 = rot(2, 2);
    for (int i = 0; i < 16; ++i) {
      dx[i] = r00 * x[i] + r01 * y[i] - r02;
      dy[i] = r10 * x[i] + r11 * y[i] - r12;
      dz[i] = r20 * x[i] + r21 * y[i] - r22;
    }
  }
};

/// Per-frame constants of the pixel outputs; writes one tile at a time.
struct TileWriter {
  const SceneAppearance& look;
  Frame& out;
  bool depth, semantic, rgb, shading, normalize;
  float dmin, dmax;
  Vec3f origin;
  int width;  ///< image width (pixels), for the row stores of full tiles

  void write(const TileRays& r) const {
    if (r.count == 16)
      write_lanes<true>(r);
    else
      write_lanes<false>(r);
  }

 private:
  /// Stores lane values v[0, count) at the tile's pixels of `image`. A full tile is a 4x4 block
  /// whose lanes are its pixels in row-major order: four 4-value row copies.
  template <bool kFull, class T>
  void store(std::vector<T>& image, const T* v, const TileRays& r) const {
    if (kFull) {
      const auto base = static_cast<size_t>(r.pixels[0]);
      for (size_t row = 0; row < 4; ++row)
        std::memcpy(&image[base + row * static_cast<size_t>(width)], v + 4 * row, 4 * sizeof(T));
    } else {
      for (int i = 0; i < r.count; ++i) image[static_cast<size_t>(r.pixels[i])] = v[i];
    }
  }

  template <bool kFull>
  void write_lanes(const TileRays& r) const {
    const int count = kFull ? 16 : r.count;
    const bool need_t = depth || rgb;
    // One pass over the hit triangles: semantic values, and the parts of t as
    // SceneAppearance::plane_t (and RayScene's Hit::t) computes it, n.(a - o) / n.d in double.
    // The numerator depends only on the triangle (one origin per frame), and neighbouring lanes
    // mostly hit the same triangle, so it is computed once per run of equal triangles.
    const Vec3d o = origin.cast<double>();
    alignas(64) int32_t id[16], cat[16];
    alignas(64) double num[16], den[16], q[16];
    alignas(64) float t[16];
    int last = kMiss;
    double last_num = 0.0;
    for (int i = 0; i < count; ++i) {
      const int tri = r.tri[i];
      num[i] = 0.0;
      den[i] = 1.0;
      if (tri == kMiss) {
        id[i] = 0;  // Habitat's semantic background
        cat[i] = -1;
        continue;
      }
      const SceneAppearance::TriangleInfo& ti = look.triangle_info(tri);
      id[i] = ti.object_id;
      cat[i] = ti.category;
      if (!need_t) continue;
      if (tri != last) {
        last = tri;
        last_num = ti.normal.dot(ti.a.cast<double>() - o);
      }
      num[i] = last_num;
      den[i] = ti.normal.dot(Vec3f(r.dx[i], r.dy[i], r.dz[i]).cast<double>());
    }
    if (semantic) {
      store<kFull>(out.object_id, id, r);
      store<kFull>(out.category, cat, r);
    }
    if (!need_t) return;

    for (int i = 0; i < count; ++i) q[i] = num[i] / den[i];
    for (int i = 0; i < count; ++i) {
      if (r.tri[i] == kMiss)
        t[i] = 0.f;  // habitat-lab: nothing hit reads 0 before clipping
      else if (den[i] == 0.0 || !std::isfinite(q[i]))
        t[i] = r.embree_t[i];
      else
        t[i] = std::max(static_cast<float>(q[i]), 0.f);
    }

    if (depth) {
      // t is the z-depth: the camera-space direction has z = -1. Clip, then normalise.
      alignas(64) float d[16];
      for (int i = 0; i < count; ++i) {
        d[i] = std::min(std::max(t[i], dmin), dmax);
        if (normalize) d[i] = (d[i] - dmin) / (dmax - dmin);
      }
      store<kFull>(out.depth, d, r);
    }
    if (rgb) {
      for (int i = 0; i < count; ++i) {
        uint8_t* px = &out.rgb[3 * static_cast<size_t>(r.pixels[i])];
        if (r.tri[i] == kMiss) {
          px[0] = px[1] = px[2] = 0;
          continue;
        }
        const Vec3f dir(r.dx[i], r.dy[i], r.dz[i]);
        Vec3f c = look.color_at(r.tri[i], origin + t[i] * dir);
        if (shading) {
          const Vec3d& n = look.triangle_info(r.tri[i]).normal;
          const double nlen = n.norm(), dlen = static_cast<double>(dir.norm());
          const double cosine =
              nlen > 0.0 && dlen > 0.0 ? std::abs(n.dot(dir.cast<double>())) / (nlen * dlen) : 1.0;
          c *= static_cast<float>(0.25 + 0.75 * std::min(1.0, cosine));
        }
        px[0] = linear_to_srgb8(c.x());
        px[1] = linear_to_srgb8(c.y());
        px[2] = linear_to_srgb8(c.z());
      }
    }
  }
};

template <class T>
void size_buffer(std::vector<T>& v, bool wanted, size_t n) {
  if (wanted)
    v.resize(n);
  else
    v.clear();
}

using render_detail::trace;

/// Traces every tile of the camera as 16 / W coherent W-wide packets.
template <int W, class RayHitW>
void trace_tiles(RTCScene scene, const Camera& camera, const Eigen::Matrix3f& rot,
                 const Vec3f& origin, const TileWriter& writer) {
  constexpr int kPackets = 16 / W;
  alignas(64) RayHitW rh[kPackets];
  alignas(64) int valid[16];
  // Fields Embree reads but never writes: set once per frame.
  for (int k = 0; k < kPackets; ++k)
    for (int l = 0; l < W; ++l) {
      rh[k].ray.org_x[l] = origin.x();
      rh[k].ray.org_y[l] = origin.y();
      rh[k].ray.org_z[l] = origin.z();
      rh[k].ray.tnear[l] = 0.f;
      rh[k].ray.time[l] = 0.f;
      rh[k].ray.mask[l] = 0xFFFFFFFFu;
      rh[k].ray.id[l] = static_cast<unsigned>(l);
      rh[k].ray.flags[l] = 0;
    }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  TileRays r;
  const int tiles = camera.num_tiles();
  for (int tile = 0; tile < tiles; ++tile) {
    r.count = camera.tile_count(tile);
    r.pixels = camera.tile_pixels(tile);
    r.set_directions(rot, camera.tile_dir_x(tile), camera.tile_dir_y(tile));
    for (int i = 0; i < 16; ++i) valid[i] = i < r.count ? -1 : 0;
    for (int k = 0; k < kPackets; ++k) {
      std::memcpy(rh[k].ray.dir_x, r.dx + k * W, sizeof(float) * W);
      std::memcpy(rh[k].ray.dir_y, r.dy + k * W, sizeof(float) * W);
      std::memcpy(rh[k].ray.dir_z, r.dz + k * W, sizeof(float) * W);
      for (int l = 0; l < W; ++l) {
        rh[k].ray.tfar[l] = std::numeric_limits<float>::infinity();
        rh[k].hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
        rh[k].hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
      }
    }
    for (int k = 0; k * W < r.count; ++k) trace(valid + k * W, scene, &ctx, &rh[k]);
    for (int i = 0; i < r.count; ++i) {
      const int k = i / W, l = i % W;
      const bool hit = rh[k].hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
      r.tri[i] = hit ? static_cast<int>(rh[k].hit.primID[l]) : kMiss;
      r.embree_t[i] = rh[k].ray.tfar[l];
    }
    writer.write(r);
  }
}

/// The reference: one RayScene::intersect per pixel, same rays, same tile order.
void trace_single(const RayScene& rays, const Camera& camera, const Eigen::Matrix3f& rot,
                  const Vec3f& origin, const TileWriter& writer) {
  TileRays r;
  const int tiles = camera.num_tiles();
  for (int tile = 0; tile < tiles; ++tile) {
    r.count = camera.tile_count(tile);
    r.pixels = camera.tile_pixels(tile);
    r.set_directions(rot, camera.tile_dir_x(tile), camera.tile_dir_y(tile));
    for (int i = 0; i < r.count; ++i) {
      const Hit h = rays.intersect(origin, Vec3f(r.dx[i], r.dy[i], r.dz[i]));
      r.tri[i] = h.hit ? h.triangle : kMiss;
      r.embree_t[i] = h.t;
    }
    writer.write(r);
  }
}

}  // namespace

void render(const RayScene& rays, const SceneAppearance& look, const Camera& camera,
            const CameraPose& pose, SensorMask mask, Frame& out, bool packet) {
  if (rays.num_triangles() != look.num_triangles())
    throw UsageError("render: the RayScene has " + std::to_string(rays.num_triangles()) +
                     " triangles but the SceneAppearance " + std::to_string(look.num_triangles()) +
                     " (built from different scenes)");
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw) || !std::isfinite(pose.tilt))
    throw UsageError("render: the camera pose is not finite");
  const SensorSpec& spec = camera.spec();
  const bool want_depth = (mask & kSensorDepth) != 0;
  const bool want_semantic = (mask & kSensorSemantic) != 0;
  const bool want_rgb = (mask & kSensorRgb) != 0;
  const bool want_proximity = (mask & kSensorProximity) != 0;

  out.width = camera.width();
  out.height = camera.height();
  const size_t n = out.num_pixels();
  size_buffer(out.depth, want_depth, n);
  size_buffer(out.object_id, want_semantic, n);
  size_buffer(out.category, want_semantic, n);
  size_buffer(out.rgb, want_rgb, 3 * n);

  if (want_depth || want_semantic || want_rgb) {
    const Eigen::Matrix3f rot = camera_rotation(pose);
    const Vec3f origin = camera_center(pose, spec);
    const TileWriter writer{look,
                            out,
                            want_depth,
                            want_semantic,
                            want_rgb,
                            spec.rgb_shading,
                            spec.normalize_depth,
                            static_cast<float>(spec.min_depth),
                            static_cast<float>(spec.max_depth),
                            origin,
                            camera.width()};
    RTCScene scene = rays.embree_scene();
    switch (packet ? rays.packet_width() : 1) {
      case 16:
        trace_tiles<16, RTCRayHit16>(scene, camera, rot, origin, writer);
        break;
      case 8:
        trace_tiles<8, RTCRayHit8>(scene, camera, rot, origin, writer);
        break;
      case 4:
        trace_tiles<4, RTCRayHit4>(scene, camera, rot, origin, writer);
        break;
      default:
        trace_single(rays, camera, rot, origin, writer);
    }
  }

  if (want_proximity) {
    out.proximity = read_proximity(rays, spec.proximity, pose, out.proximity_rays);
  } else {
    out.proximity = 0.f;
    out.proximity_rays.clear();
  }
  out.filled = static_cast<SensorMask>(mask & kSensorAll);
}

float read_proximity(const RayScene& rays, const ProximitySpec& spec, const CameraPose& pose,
                     std::vector<float>& ray_distances) {
  // Full validation (with its message strings) only when a quick check fails: no allocation on
  // the per-frame path.
  const bool ok = spec.rays >= 1 && spec.rays <= 4096 && spec.fov_deg >= 0.0 &&
                  spec.fov_deg <= 360.0 && spec.height >= 0.0 && spec.height <= 10.0 &&
                  spec.max_range > 0.0 && spec.max_range <= 1000.0;
  if (!ok) spec.validate("proximity spec");
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw))
    throw UsageError("read_proximity: the pose is not finite");
  const int n = spec.rays;
  ray_distances.resize(static_cast<size_t>(n));
  const float range = static_cast<float>(spec.max_range);
  const Vec3f origin = pose.position + Vec3f(0.f, static_cast<float>(spec.height), 0.f);
  const double fov = spec.fov_deg * kPi / 180.0;
  RayPacket16 rp;
  HitPacket16 hp;
  float nearest = range;
  for (int start = 0; start < n; start += 16) {
    const int count = std::min(16, n - start);
    for (int l = 0; l < count; ++l) {
      const int i = start + l;
      const double a = static_cast<double>(pose.yaw) + (n == 1 ? 0.0 : fov / 2 - i * fov / (n - 1));
      Ray& r = rp.rays[static_cast<size_t>(l)];
      r.origin = origin;
      r.dir = Vec3f(static_cast<float>(-std::sin(a)), 0.f, static_cast<float>(-std::cos(a)));
      r.tnear = 0.f;
      r.tfar = range;
    }
    rp.count = count;
    rays.intersect16(rp, hp);
    for (int l = 0; l < count; ++l) {
      const Hit& h = hp.hits[static_cast<size_t>(l)];
      const float d = h.hit ? std::min(std::max(h.t, 0.f), range) : range;
      ray_distances[static_cast<size_t>(start + l)] = d;
      nearest = std::min(nearest, d);
    }
  }
  return nearest;
}

void depth_to_gray8(const Frame& frame, const SensorSpec& spec, std::vector<uint8_t>& out) {
  out.resize(frame.depth.size());
  const double lo = spec.normalize_depth ? 0.0 : spec.min_depth;
  const double hi = spec.normalize_depth ? 1.0 : spec.max_depth;
  for (size_t i = 0; i < frame.depth.size(); ++i) {
    const double v = (static_cast<double>(frame.depth[i]) - lo) / (hi - lo);
    out[i] = static_cast<uint8_t>(std::lround(std::min(1.0, std::max(0.0, v)) * 255.0));
  }
}

void semantic_to_rgb8(const Frame& frame, std::vector<uint8_t>& out) {
  out.resize(3 * frame.object_id.size());
  for (size_t i = 0; i < frame.object_id.size(); ++i)
    semantic_color(frame.object_id[i], &out[3 * i]);
}

}  // namespace beyond
