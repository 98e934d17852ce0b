#pragma once
/// @file The agent's sensors: depth, semantic (object id and category per pixel), RGB and a
/// sonar-like proximity reading, rendered by ray casting against a RayScene.
///
/// Throughput: pixels are traced in 4x4 tiles as coherent 16-ray packets: rtcIntersect16 with the
/// coherent flag on the RayScene's Embree scene (or 2x8 / 4x4 / 16 single rays where the device
/// has no native 16-wide packets, as RayScene::packet_width() says). The hits are completed here
/// from per-triangle records rather than through RayScene::intersect16, whose general-purpose hit
/// completion (validity checks, unit normals) cost as much as the traversal itself in measurements.
/// The RayScene and SceneAppearance are shared read-only by all threads; render() allocates
/// nothing once the caller's Frame has grown to the camera's size (its buffers are reused frame
/// after frame). One render() call runs on the calling thread; render different frames on
/// different threads for parallelism.
///
/// Determinism: Embree only chooses the triangle; depth is recomputed from that triangle's plane
/// in double exactly as RayScene does for Hit::t, so the output bytes are the same on every
/// machine, ISA, packet width and thread count.
#include <beyond/render/camera.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/scene/scene.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace beyond {

/// Which outputs render() fills (bit flags).
enum SensorMask : unsigned {
  kSensorNone = 0,
  kSensorDepth = 1u << 0,      ///< Frame::depth
  kSensorSemantic = 1u << 1,   ///< Frame::object_id and Frame::category
  kSensorRgb = 1u << 2,        ///< Frame::rgb
  kSensorProximity = 1u << 3,  ///< Frame::proximity and Frame::proximity_rays
  kSensorAll = 15u,
};
inline SensorMask operator|(SensorMask a, SensorMask b) {
  return static_cast<SensorMask>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}

/// One observation. Images are row-major, row 0 at the top, width * height pixels. Buffers of
/// outputs not requested are emptied (clear(): capacity kept), so a stale image never survives.
struct Frame {
  int width = 0;
  int height = 0;
  SensorMask filled = kSensorNone;  ///< what the last render() wrote
  /// Depth per pixel: metres in [min_depth, max_depth], or [0, 1] when normalize_depth (see
  /// SensorSpec for Habitat's clipping rules).
  std::vector<float> depth;
  /// Object id of the surface seen per pixel: Scene::triangle_object of the hit triangle
  /// (0 = structure); 0 too where nothing is hit (Habitat's semantic background).
  std::vector<int32_t> object_id;
  /// Category index per pixel into SceneAppearance::categories(); -1 for structure, nothing hit,
  /// or an id with no SceneObject.
  std::vector<int32_t> category;
  /// 8-bit sRGB, 3 bytes per pixel (r, g, b); black where nothing is hit.
  std::vector<uint8_t> rgb;
  /// Proximity: the smallest of proximity_rays (m, in [0, max_range]).
  float proximity = 0.f;
  /// Distance along each proximity ray, left to right (m, in [0, max_range]; max_range = clear).
  std::vector<float> proximity_rays;

  size_t num_pixels() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
};

/// What the sensors need of a Scene besides its geometry, copied at construction so that the
/// Scene may go away: triangle vertex indices, positions, linear colours, texture coordinates and
/// textures (for RGB), and the object id -> category index table. Immutable; share it between
/// threads.
class SceneAppearance {
 public:
  /// Scenes without colours render a uniform grey (linear 0.5). Throws InputError (file =
  /// scene.id) when triangle_object or colors have the wrong size.
  explicit SceneAppearance(const Scene& scene);

  /// The scene's object categories, sorted and unique (the values Frame::category indexes).
  const std::vector<std::string>& categories() const { return categories_; }
  /// Index of `name` in categories(), -1 when no object has it.
  int category_index(const std::string& name) const;
  /// Category index of an object id (-1 for 0, negative or unknown ids).
  int32_t category_of(int32_t object_id) const {
    if (object_id <= 0) return -1;
    if (static_cast<size_t>(object_id) < dense_.size())
      return dense_[static_cast<size_t>(object_id)];
    return sparse_category(object_id);
  }
  size_t num_triangles() const { return triangles_.size(); }
  bool has_colors() const { return !colors_.empty(); }

  /// What the sensors read of a hit triangle (one record per triangle, index = Embree primID).
  struct TriangleInfo {
    Vec3d normal = Vec3d::Zero();  ///< (b - a) x (c - a) in double, unnormalised; 0 if degenerate
    Vec3f a = Vec3f::Zero();       ///< first vertex
    int32_t object_id = 0;         ///< Scene::triangle_object
    int32_t category = -1;         ///< category_of(object_id)
  };
  const TriangleInfo& triangle_info(int tri) const { return info_[static_cast<size_t>(tri)]; }
  /// The ray parameter where origin + t * dir meets triangle `tri`'s plane, computed exactly as
  /// RayScene computes Hit::t (double, clamped to [0, +inf)); `fallback` when the ray is parallel
  /// to the plane or the triangle is degenerate.
  float plane_t(int tri, const Vec3f& origin, const Vec3f& dir, float fallback) const;

  /// Linear RGB of triangle `tri` at `point` (a point on it): its vertex colours interpolated
  /// with barycentric weights clamped to the triangle; for a textured triangle, the nearest texel
  /// at the interpolated texture coordinates (wrapping around), times those colours when the
  /// scene has them.
  Vec3f color_at(int tri, const Vec3f& point) const;
  bool has_textures() const { return !tri_texture_.empty(); }

 private:
  int32_t sparse_category(int32_t object_id) const;
  std::vector<Vec3f> positions_;
  std::vector<Vec3i> triangles_;
  std::vector<Vec3f> colors_;
  std::vector<Vec2f> uvs_;            ///< only when some triangle is textured
  std::vector<int32_t> tri_texture_;  ///< Scene::triangle_texture (empty: none)
  std::vector<Texture> textures_;     ///< Scene::textures (8-bit sRGB, 3 bytes a texel)
  static Vec3f texel(const Texture& x, const Vec2f& uv);
  std::vector<TriangleInfo> info_;
  std::vector<std::string> categories_;
  std::vector<int32_t> dense_;  ///< category index by object id, for ids below a size limit
  std::vector<std::pair<int32_t, int32_t>> sparse_;  ///< (id, category) for larger ids, sorted
};

/// Renders the outputs in `mask` for `camera` at `pose` into `out` (resizing its buffers to the
/// camera's size; no allocation when they already have the capacity).
/// @param rays   built from the same Scene as `look`
/// @param look   SceneAppearance of that Scene
/// @param packet when false, traces one ray at a time with RayScene::intersect (the reference the
///               tests compare the packet path against; same output bytes, slower)
/// @throws UsageError when rays and look have different triangle counts or the pose is not
///         finite.
void render(const RayScene& rays, const SceneAppearance& look, const Camera& camera,
            const CameraPose& pose, SensorMask mask, Frame& out, bool packet = true);

/// The proximity reading alone: fills `ray_distances` (resized to spec.rays; left to right) and
/// returns their minimum. Ray i points at yaw + fov/2 - i * fov / (rays - 1) (the heading when
/// rays == 1), horizontally from pose.position + (0, height, 0); tilt is ignored (the sensor is
/// mounted on the body). Distances are measured from the agent's vertical axis. Traced with
/// RayScene::intersect16; allocates nothing once ray_distances has the capacity.
/// @throws InputError for an out-of-range spec, UsageError for a non-finite pose.
float read_proximity(const RayScene& rays, const ProximitySpec& spec, const CameraPose& pose,
                     std::vector<float>& ray_distances);

/// Linear [0, 1] -> 8-bit sRGB (values outside [0, 1] are clamped; NaN reads 0).
uint8_t linear_to_srgb8(float linear);

/// The fixed semantic palette: colour of an object id for viewing (0 and negative ids = black;
/// other ids a deterministic, well-spread colour).
void semantic_color(int32_t object_id, uint8_t rgb[3]);

/// Viewing helpers (fill `out`, reusing its capacity): grey 8-bit images, one byte per pixel.
/// depth_to_gray8 maps [min, max] (metres, or [0, 1] when normalised) to 0..255, near = dark.
void depth_to_gray8(const Frame& frame, const SensorSpec& spec, std::vector<uint8_t>& out);
/// semantic_to_rgb8 colours Frame::object_id with semantic_color, 3 bytes per pixel.
void semantic_to_rgb8(const Frame& frame, std::vector<uint8_t>& out);

}  // namespace beyond
