#pragma once
/// @file Pinhole camera model for the agent's sensors: the sensor specification (resolution, field
/// of view, mounting height, depth range), its presets and JSON round trip, the camera pose, and
/// the per-pixel ray directions. Units: metres, degrees in specs and the CLI, radians in
/// CameraPose. Y is up; the camera looks along -Z at yaw 0 and tilt 0 (Habitat's convention).
///
/// Camera space: x right, y up, -z forward (OpenGL / Habitat). Pixel (col, row) has row 0 at the
/// top of the image; its centre is at (col + 0.5, row + 0.5). Images are row-major.
#include <beyond/core/io.hpp>
#include <beyond/core/math.hpp>
#include <beyond/core/params.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// A sonar-like proximity sensor: a horizontal fan of rays at a fixed height above the agent's
/// base, reading the distance to the nearest surface within a range.
struct ProximitySpec {
  int rays = 19;           ///< rays in the fan, >= 1 (1 = straight ahead only)
  double fov_deg = 180.0;  ///< angle the fan spans, centred on the heading (degrees, [0, 360])
  double height = 0.25;    ///< height of the fan above the agent's base (m)
  double max_range = 4.0;  ///< readings are clipped to this; nothing within it reads max_range (m)

  /// Throws InputError(source, "proximity.<field>", ...) for the first out-of-range field, in
  /// the format of ParamTable.
  void validate(const std::string& source = "sensor spec") const;
  bool operator==(const ProximitySpec& o) const;
  bool operator!=(const ProximitySpec& o) const { return !(*this == o); }
};

/// An agent's camera (RGB, depth and semantic share it, as in Habitat's ObjectNav setups) and
/// proximity sensor.
///
/// Depth follows habitat-lab's HabitatSimDepthSensor: the raw value is the planar z-depth (the
/// distance along the optical axis, not the ray length); a pixel that sees nothing reads 0
/// (habitat- sim patches the far plane to 0); then the value is clipped to [min_depth, max_depth]
/// (so nearer than min_depth, and nothing at all, read min_depth; beyond max_depth reads
/// max_depth); then, when normalize_depth is set, mapped to [0, 1] by (d - min_depth) / (max_depth
/// - min_depth).
struct SensorSpec {
  std::string name = "fast";  ///< preset name or a user label
  int width = 128;            ///< pixels, [1, 8192]
  int height = 128;           ///< pixels, [1, 8192]
  double hfov_deg = 79.0;     ///< horizontal field of view (degrees, (0, 170])
  /// Vertical field of view (degrees, (0, 170]). Unset: square pixels, i.e.
  /// tan(vfov/2) = tan(hfov/2) * height / width (Habitat's pinhole camera).
  std::optional<double> vfov_deg;
  double sensor_height = 0.88;   ///< camera height above the agent's base (m, [0, 10])
  double min_depth = 0.5;        ///< depth clip, near (m, >= 0)
  double max_depth = 5.0;        ///< depth clip, far (m, > min_depth)
  bool normalize_depth = false;  ///< depth in [0, 1] instead of metres (see above)
  /// RGB: multiply the surface colour by a head-light term 0.25 + 0.75 |cos(angle of incidence)|.
  /// Off: the flat (unlit) colour, as Habitat renders MP3D/Gibson meshes.
  bool rgb_shading = false;
  ProximitySpec proximity;  ///< the sonar-like reading

  /// tan(hfov / 2) and tan(vfov / 2) (the latter from vfov_deg or square pixels).
  double tan_half_hfov() const;
  double tan_half_vfov() const;
  /// Throws InputError(source, field, ...) naming the first out-of-range field, in the format of
  /// ParamTable: the ranges of the table, then name not empty, a square-pixel vfov within 170
  /// degrees, max_depth > min_depth and the proximity fields.
  void validate(const std::string& source = "sensor spec") const;
  bool operator==(const SensorSpec& o) const;
  bool operator!=(const SensorSpec& o) const { return !(*this == o); }
};

/// The preset names, sorted:
///  - "fast": 128x128, HFOV 79°, camera at 0.88 m, depth 0.5-5.0 m in metres (batch runs);
///  - "habitat-mp3d-2020": the ObjectNav challenge 2020 camera: 640x480, HFOV 79°, camera at
///    0.88 m, depth 0.5-5.0 m, normalised to [0, 1] (habitat-lab's default, not overridden by the
///    challenge config);
///  - "vribot": the thesis robot's Kinect v1: 640x480, HFOV 58°, VFOV 43°, camera at 0.95 m,
///    depth 0.8-4.0 m (the Kinect v1 default-mode range) in metres.
/// All use the default ProximitySpec.
std::vector<std::string> sensor_preset_names();
/// The preset called `name`; throws UsageError listing the valid names.
SensorSpec sensor_preset(const std::string& name);

/// The parameter tables (keys, units, ranges, docs) of SensorSpec's scalar fields ("name" and
/// "proximity" are read beside it) and of ProximitySpec, declared once in camera.cpp.
const ParamTable<SensorSpec>& sensor_spec_params();
const ParamTable<ProximitySpec>& proximity_spec_params();

/// Every field; "vfov_deg" is null when unset.
json to_json(const SensorSpec& s);
/// Reads an object with the keys of SensorSpec ("vfov_deg" may be null or absent = unset;
/// "proximity" an object with the keys of ProximitySpec). Missing keys keep the "fast" preset's
/// value; unknown keys or bad values throw InputError(source, field, ...), e.g.
/// `spec.json: hfov_deg: 180 is out of range (expected a number in (0, 170])`.
SensorSpec sensor_spec_from_json(const json& j, const std::string& source = "<json>");

/// Where the agent is and where its camera points.
struct CameraPose {
  Vec3f position = Vec3f::Zero();  ///< the agent's base on the floor (m); camera at + sensor_height
  float yaw = 0.f;   ///< radians, rotation about +Y; 0 looks along -Z, +pi/2 along -X (a left turn)
  float tilt = 0.f;  ///< radians, rotation about the camera's x axis; positive looks up
};

/// World-from-camera rotation: R = Ry(yaw) * Rx(tilt), so world = R * camera-space vector.
Eigen::Matrix3f camera_rotation(const CameraPose& pose);
/// The camera centre in the world: pose.position + (0, sensor_height, 0).
Vec3f camera_center(const CameraPose& pose, const SensorSpec& spec);

/// A pinhole camera for one SensorSpec: intrinsics and the camera-space ray direction of every
/// pixel, precomputed once and grouped in 4x4 pixel tiles (the order sensors trace them in).
/// Directions have z = -1 exactly, so a ray's parameter t along R * direction is its z-depth.
/// Immutable after construction; safe to share between threads.
class Camera {
 public:
  /// Throws InputError (source "sensor spec") when spec.validate() fails.
  explicit Camera(const SensorSpec& spec);

  const SensorSpec& spec() const { return spec_; }
  int width() const { return spec_.width; }
  int height() const { return spec_.height; }
  /// Focal lengths in pixels: fx = (width / 2) / tan(hfov / 2), fy likewise with the vfov.
  double fx() const { return fx_; }
  double fy() const { return fy_; }

  /// Camera-space direction through the centre of pixel (col, row): (x, y, -1).
  Vec3f direction(int col, int row) const;
  /// Projects a camera-space point to continuous pixel coordinates (col, row) (pixel (c, r) spans
  /// [c, c+1) x [r, r+1)); nullopt when the point is not in front of the camera (z >= 0). The
  /// result may lie outside the image.
  std::optional<Vec2d> project(const Vec3d& camera_point) const;

  /// Tiling: tile k covers up to 16 pixels (a 4x4 block, clipped at the right and bottom edges),
  /// tiles in row-major order. Lanes [0, tile_count(k)) are that tile's pixels in row-major order
  /// within the block; lane i's camera-space direction is (tile_dir_x(k)[i], tile_dir_y(k)[i], -1)
  /// (== direction(col, row)). Lanes past tile_count repeat the tile's first direction.
  int num_tiles() const { return static_cast<int>(tile_count_.size()); }
  int tile_count(int tile) const { return tile_count_[static_cast<size_t>(tile)]; }
  const float* tile_dir_x(int tile) const { return &tile_x_[16 * static_cast<size_t>(tile)]; }
  const float* tile_dir_y(int tile) const { return &tile_y_[16 * static_cast<size_t>(tile)]; }
  /// 16 row-major pixel indices of tile k (-1 past tile_count).
  const int32_t* tile_pixels(int tile) const {
    return &tile_pixel_[16 * static_cast<size_t>(tile)];
  }

 private:
  SensorSpec spec_;
  double fx_ = 1, fy_ = 1;
  std::vector<float> tile_x_, tile_y_;
  std::vector<int32_t> tile_pixel_;
  std::vector<int> tile_count_;
};

}  // namespace beyond
