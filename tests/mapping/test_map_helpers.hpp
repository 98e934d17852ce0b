#pragma once
// Shared helpers of the mapping tests: render a hand-built scene from a world pose and turn it
// into a map-frame point cloud relative to an episode start.
#include <beyond/mapping/projection.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>

#include "../common/test_scenes.hpp"

namespace beyond::test {

struct Start {
  Vec3d position = Vec3d::Zero();
  double yaw = 0.0;
};

/// MapPose of world pose (position, yaw, tilt) in the frame of `start`.
inline MapPose map_pose(const Start& start, const Vec3d& position, double yaw, double tilt = 0) {
  const Vec3d m = world_to_map(position, start.position, start.yaw);
  return MapPose{m.x(), m.y(), m.z(), yaw - start.yaw, tilt};
}

/// Renders depth + semantics of `scene` at the world pose.
inline Frame render_at(const Scene& scene, const SensorSpec& spec, const Vec3d& position,
                       double yaw, double tilt = 0) {
  const RayScene rays(scene);
  const SceneAppearance look(scene);
  const Camera camera(spec);
  CameraPose pose;
  pose.position = position.cast<float>();
  pose.yaw = static_cast<float>(yaw);
  pose.tilt = static_cast<float>(tilt);
  Frame f;
  render(rays, look, camera, pose, kSensorDepth | kSensorSemantic, f);
  return f;
}

}  // namespace beyond::test
