#pragma once
/// @file Depth -> 3-D points in the map frame: the projection every map of lib/mapping shares.
///
/// A pixel (col, row) with planar z-depth d (metres; a normalised depth is first mapped back to
/// metres with the SensorSpec's min/max) is the camera-space point d * (x, y, -1), where (x, y, -1)
/// is Camera::direction(col, row) (intrinsics from hfov, vfov, width, height). It goes to the map
/// frame as p = Ry(yaw) * Rx(tilt) * (d * dir) + (pose.x, pose.y + sensor_height, pose.z), the
/// same rotation render() uses (camera_rotation), with MapPose in place of CameraPose. So a
/// Frame rendered at world pose P and projected with the MapPose of P relative to the episode
/// start gives the world points expressed in the start frame.
///
/// Habitat's depth clipping (SensorSpec): a pixel that saw nothing, or something nearer than
/// min_depth, reads min_depth; one farther than max_depth reads max_depth. Such clipped pixels are
/// kept in the cloud but flagged (kPointClippedNear / kPointClippedFar), so each map decides:
/// SemanticMap ignores both, OccupancyMap uses a far-clipped pixel as "free up to max_depth along
/// this ray" and ignores near-clipped ones.
///
/// Example (one step of an agent; the maps are in semantic_map.hpp / occupancy_map.hpp):
///   DepthProjector projector(info.sensor);       // once per episode (or per sensor)
///   PointCloud cloud;                            // reused: no allocation once sized
///   MapPose pose = to_map_pose(obs.gps_compass, tilt);  // the start frame is the map frame
///   projector.project(*obs.frame, pose, cloud);  // every pixel -> cloud.points
///   semantic.update(cloud, *obs.frame, labels);
///   occupancy.update(cloud);
#include <beyond/mapping/grid.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/task/simulator.hpp>

#include <cstdint>
#include <vector>

namespace beyond {

/// Flags of a projected point.
enum PointFlags : uint8_t {
  kPointValid = 0,              ///< a real return inside the sensor's depth range
  kPointClippedNear = 1u << 0,  ///< depth read min_depth: too near, or nothing hit
  kPointClippedFar = 1u << 1,   ///< depth read max_depth: the surface is at or beyond max_depth
};

/// One pixel's point in the map frame.
struct MapPoint {
  float x = 0.f, y = 0.f, z = 0.f;  ///< map frame (m)
  float depth = 0.f;                ///< planar z-depth (m), after undoing normalisation
  int32_t pixel = 0;                ///< row-major pixel index into the Frame's images
  uint8_t flags = kPointValid;      ///< PointFlags
};

/// The points of one Frame, with the pose they were projected from.
struct PointCloud {
  std::vector<MapPoint> points;  ///< one per pixel (every pixel, flagged; see PointFlags)
  MapPose pose;                  ///< the agent pose of the projection
  Vec3d camera = Vec3d::Zero();  ///< the camera centre in the map frame
  double max_depth = 5.0;        ///< the sensor's max_depth (m)
  int width = 0, height = 0;     ///< the Frame's size
};

/// Projects depth Frames of one SensorSpec. Immutable after construction; share between threads.
class DepthProjector {
 public:
  /// Throws InputError (source "sensor spec") for an invalid spec.
  explicit DepthProjector(const SensorSpec& spec);

  const SensorSpec& spec() const { return camera_.spec(); }
  const Camera& camera() const { return camera_; }

  /// Fills `out` with one MapPoint per pixel of frame.depth (reusing its capacity).
  /// @throws UsageError when the frame has no depth or its size differs from the spec's, or the
  ///         pose is not finite.
  void project(const Frame& frame, const MapPose& pose, PointCloud& out) const;

  /// The map point of one camera-space point (for tests and callers with their own points).
  Vec3d to_map(const Vec3d& camera_point, const MapPose& pose) const;

 private:
  Camera camera_;
  std::vector<float> dir_x_, dir_y_;  ///< per row-major pixel: camera-space direction (x, y, -1)
};

/// The MapPose of an EpisodicPose (Observation::gps_compass: the same frame) with a camera tilt
/// (radians, > 0 up; the agent tracks its LOOK_UP / LOOK_DOWN actions itself).
inline MapPose to_map_pose(const EpisodicPose& p, double tilt = 0.0) {
  return MapPose{p.x, p.y, p.z, p.yaw, tilt};
}

/// World-from-map transform: the map frame of an episode that started at world position
/// `start_position` (the agent's base) with world yaw `start_yaw`. For tests and privileged
/// agents; normal agents use gps_compass directly.
///   world = start_position + Ry(start_yaw) * map,   map yaw = world yaw - start_yaw.
Vec3d map_to_world(const Vec3d& map_point, const Vec3d& start_position, double start_yaw);
Vec3d world_to_map(const Vec3d& world_point, const Vec3d& start_position, double start_yaw);

}  // namespace beyond
