#include <beyond/core/error.hpp>
#include <beyond/core/sanitize.hpp>
#include <beyond/render/ray_scene.hpp>

#include <embree3/rtcore.h>

#include "embree_trace.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>

namespace beyond {

namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error code";
}

bool valid_ray(const Vec3f& origin, const Vec3f& dir, float tnear, float tfar) {
  // Comparisons are written so that NaN fails them.
  return origin.allFinite() && dir.allFinite() && dir.squaredNorm() > 0.f && tnear >= 0.f &&
         tfar >= tnear;
}

using render_detail::trace;

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int32_t> triangle_object;
  const float* vertices = nullptr;    ///< Embree's vertex buffer (x, y, z per vertex)
  const unsigned* indices = nullptr;  ///< Embree's index buffer (3 per triangle)
  int width = 1;

  std::mutex error_mutex;
  std::string first_error;  ///< first message the Embree error callback delivered

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  static void on_error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->error_mutex);
    if (self->first_error.empty())
      self->first_error =
          std::string(error_name(code)) + ": " + (message && *message ? message : "(no message)");
  }

  /// Throws the first error Embree reported (through the callback or the device error code).
  void check(const char* where) {
    std::string message;
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      message = first_error;
    }
    const RTCError code = rtcGetDeviceError(device);
    if (message.empty() && code != RTC_ERROR_NONE) message = error_name(code);
    if (!message.empty()) throw Error(std::string("Embree: ") + where + ": " + message);
  }

  /// Completes a hit from Embree's geomID/primID. t and the normal are recomputed here, in double
  /// from the stored vertices, so that they are the same bits whichever Embree kernel (single ray,
  /// packet width, CPU ISA) found the triangle; Embree's own t differs in the last bits between
  /// ISAs.
  Hit make_hit(unsigned geom_id, unsigned prim_id, float embree_t, const Ray& r) const {
    Hit h;
    if (geom_id == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.triangle = static_cast<int>(prim_id);
    h.object_id = triangle_object[prim_id];
    const unsigned* tri = indices + 3 * static_cast<size_t>(prim_id);
    auto vertex = [&](int k) {
      const float* v = vertices + 3 * static_cast<size_t>(tri[k]);
      return Vec3d(v[0], v[1], v[2]);
    };
    const Vec3d a = vertex(0);
    const Vec3d n = (vertex(1) - a).cross(vertex(2) - a);
    const Vec3d d = r.dir.cast<double>();
    const double nd = n.dot(d);
    const double len = n.norm();
    h.t = embree_t;
    if (nd != 0.0 && len > 0.0 && std::isfinite(len)) {
      const double t = n.dot(a - r.origin.cast<double>()) / nd;
      if (std::isfinite(t))
        h.t = std::min(std::max(static_cast<float>(t), r.tnear), r.tfar);  // keep it in range
      h.normal = (nd > 0.0 ? Vec3d(-n / len) : Vec3d(n / len)).cast<float>();
    } else {
      // Edge-on or degenerate (Embree should not report these): face the ray.
      h.normal = -r.dir.normalized();
    }
    return h;
  }

  /// Traces lanes [0, count) of rays (count <= W) as one W-wide packet into hits[0, count).
  template <int W, class RayHitW>
  void trace_packet(const Ray* rays, int count, Hit* hits, bool coherent) const {
    alignas(64) RayHitW rh;
    alignas(64) int valid[W];
    std::memset(static_cast<void*>(&rh), 0, sizeof(rh));
    bool any = false;
    for (int i = 0; i < W; ++i) {
      valid[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      if (i >= count) continue;
      const Ray& r = rays[i];
      if (!valid_ray(r.origin, r.dir, r.tnear, r.tfar)) continue;
      valid[i] = -1;
      any = true;
      rh.ray.org_x[i] = r.origin.x();
      rh.ray.org_y[i] = r.origin.y();
      rh.ray.org_z[i] = r.origin.z();
      rh.ray.dir_x[i] = r.dir.x();
      rh.ray.dir_y[i] = r.dir.y();
      rh.ray.dir_z[i] = r.dir.z();
      rh.ray.tnear[i] = r.tnear;
      rh.ray.tfar[i] = r.tfar;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
    }
    if (any) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      trace(valid, scene, &ctx, &rh);
    }
    for (int i = 0; i < count; ++i) {
      if (!valid[i]) {
        hits[i] = Hit{};
        continue;
      }
      hits[i] = make_hit(rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i], rays[i]);
    }
  }

  Hit trace_one(const Ray& r, bool coherent) const {
    if (!valid_ray(r.origin, r.dir, r.tnear, r.tfar)) return Hit{};
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit rh;
    rh.ray.org_x = r.origin.x();
    rh.ray.org_y = r.origin.y();
    rh.ray.org_z = r.origin.z();
    rh.ray.tnear = r.tnear;
    rh.ray.dir_x = r.dir.x();
    rh.ray.dir_y = r.dir.y();
    rh.ray.dir_z = r.dir.z();
    rh.ray.time = 0.f;
    rh.ray.tfar = r.tfar;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
    return make_hit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar, r);
  }

  /// Traces count (<= 16) rays in chunks of the chosen width.
  void trace_chunk(const Ray* rays, int count, Hit* hits, bool coherent) const {
    switch (width) {
      case 16:
        trace_packet<16, RTCRayHit16>(rays, count, hits, coherent);
        return;
      case 8:
        for (int off = 0; off < count; off += 8)
          trace_packet<8, RTCRayHit8>(rays + off, std::min(8, count - off), hits + off, coherent);
        return;
      case 4:
        for (int off = 0; off < count; off += 4)
          trace_packet<4, RTCRayHit4>(rays + off, std::min(4, count - off), hits + off, coherent);
        return;
      default:
        for (int i = 0; i < count; ++i) hits[i] = trace_one(rays[i], coherent);
    }
  }
};

RayScene::RayScene(const Scene& scene, const RaySceneOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const size_t nv = scene.positions.size();
  const size_t nt = scene.triangles.size();
  if (scene.triangle_object.size() != nt)
    throw InputError(scene.id, "triangle_object",
                     "has " + std::to_string(scene.triangle_object.size()) + " entries for " +
                         std::to_string(nt) + " triangles");
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (scene.triangles[t][k] < 0 || static_cast<size_t>(scene.triangles[t][k]) >= nv)
        throw InputError(scene.id, "triangle " + std::to_string(t), "vertex index out of range");

  Impl& m = *impl_;
#ifdef BEYOND_TSAN
  // Under TSan Embree builds its BVHs on the calling thread: its own TBB threads hand memory
  // over inside libtbb and libembree, neither instrumented, which TSan reports as races.
  const std::string config = options.device_config.empty() ? "threads=1" : options.device_config;
#else
  const std::string& config = options.device_config;
#endif
  m.device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!m.device)
    throw Error(std::string("Embree: rtcNewDevice(\"") + config +
                "\") failed: " + error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(m.device, &Impl::on_error, &m);

  m.scene = rtcNewScene(m.device);
  m.check("rtcNewScene");
  rtcSetSceneFlags(m.scene, options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(m.scene,
                          options.high_quality ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
  m.check("scene setup");

  m.triangle_object = scene.triangle_object;
  if (nt > 0) {
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    m.check("rtcNewGeometry");
    // Embree-owned copies: Embree pads vertex buffers for its 16-byte loads, which a
    // std::vector<Vec3f> (12-byte elements, no slack) would not guarantee.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    if (!v || !idx) {
      rtcReleaseGeometry(geom);
      m.check("rtcSetNewGeometryBuffer");
      throw Error("Embree: rtcSetNewGeometryBuffer returned no buffer");
    }
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<size_t>(k)] = scene.positions[i][k];
    for (size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        idx[3 * t + static_cast<size_t>(k)] = static_cast<unsigned>(scene.triangles[t][k]);
    m.vertices = v;
    m.indices = idx;
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(m.scene, geom, 0);
    rtcReleaseGeometry(geom);  // the scene holds it
    m.check("geometry");
  }
  rtcCommitScene(m.scene);
  m.check("rtcCommitScene");

  const int cap = options.max_packet_width;
  auto native = [&](RTCDeviceProperty p) { return rtcGetDeviceProperty(m.device, p) != 0; };
  if (cap >= 16 && native(RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED))
    m.width = 16;
  else if (cap >= 8 && native(RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED))
    m.width = 8;
  else if (cap >= 4 && native(RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED))
    m.width = 4;
  else
    m.width = 1;
  m.check("rtcGetDeviceProperty");
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

const RayScene::Impl& RayScene::impl() const {
  if (!impl_) throw Error("RayScene: used after being moved from");
  return *impl_;
}

Hit RayScene::intersect(const Vec3f& origin, const Vec3f& dir, float tnear, float tfar) const {
  Ray r;
  r.origin = origin;
  r.dir = dir;
  r.tnear = tnear;
  r.tfar = tfar;
  return impl().trace_one(r, false);
}

bool RayScene::occluded(const Vec3f& origin, const Vec3f& dir, float tnear, float tfar) const {
  const Impl& m = impl();
  if (!valid_ray(origin, dir, tnear, tfar)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.tnear = tnear;
  ray.dir_x = dir.x();
  ray.dir_y = dir.y();
  ray.dir_z = dir.z();
  ray.time = 0.f;
  ray.tfar = tfar;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(m.scene, &ctx, &ray);
  // Embree sets tfar to -inf when the ray is occluded.
  return ray.tfar < 0.f;
}

void RayScene::intersect16(const RayPacket16& packet, HitPacket16& out) const {
  const Impl& m = impl();
  if (packet.count < 0 || packet.count > 16)
    throw UsageError("RayPacket16::count must be in [0, 16], got " + std::to_string(packet.count));
  m.trace_chunk(packet.rays.data(), packet.count, out.hits.data(), true);
  for (int i = packet.count; i < 16; ++i) out.hits[static_cast<size_t>(i)] = Hit{};
}

void RayScene::intersect_batch(const Ray* rays, size_t n, Hit* hits, bool coherent) const {
  const Impl& m = impl();
  for (size_t off = 0; off < n; off += 16) {
    const int count = static_cast<int>(std::min<size_t>(16, n - off));
    m.trace_chunk(rays + off, count, hits + off, coherent);
  }
}

void RayScene::intersect_batch(const std::vector<Ray>& rays, std::vector<Hit>& hits,
                               bool coherent) const {
  hits.resize(rays.size());
  intersect_batch(rays.data(), rays.size(), hits.data(), coherent);
}

int RayScene::packet_width() const {
  return impl().width;
}

size_t RayScene::num_triangles() const {
  return impl().triangle_object.size();
}

RTCSceneTy* RayScene::embree_scene() const {
  return impl().scene;
}

}  // namespace beyond
