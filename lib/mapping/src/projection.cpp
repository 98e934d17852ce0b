#include <beyond/core/error.hpp>
#include <beyond/mapping/projection.hpp>

#include <cmath>
#include <type_traits>

namespace beyond {

DepthProjector::DepthProjector(const SensorSpec& spec) : camera_(spec) {
  const int w = camera_.width(), h = camera_.height();
  dir_x_.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
  dir_y_.resize(dir_x_.size());
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const Vec3f d = camera_.direction(col, row);
      const size_t i = static_cast<size_t>(row) * static_cast<size_t>(w) + static_cast<size_t>(col);
      dir_x_[i] = d.x();
      dir_y_[i] = d.y();
    }
}

namespace {
Eigen::Matrix3d rotation(const MapPose& p) {
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw);
  const double ct = std::cos(p.tilt), st = std::sin(p.tilt);
  Eigen::Matrix3d ry, rx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  rx << 1, 0, 0, 0, ct, -st, 0, st, ct;
  return ry * rx;
}
bool finite_pose(const MapPose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.yaw) &&
         std::isfinite(p.tilt);
}
}  // namespace

Vec3d DepthProjector::to_map(const Vec3d& camera_point, const MapPose& pose) const {
  return rotation(pose) * camera_point + Vec3d(pose.x, pose.y + spec().sensor_height, pose.z);
}

void DepthProjector::project(const Frame& frame, const MapPose& pose, PointCloud& out) const {
  const SensorSpec& s = spec();
  const size_t n = dir_x_.size();
  if (frame.width != s.width || frame.height != s.height)
    throw UsageError("depth projection: frame is " + std::to_string(frame.width) + "x" +
                     std::to_string(frame.height) + ", sensor is " + std::to_string(s.width) + "x" +
                     std::to_string(s.height));
  if (frame.depth.size() != n) throw UsageError("depth projection: the frame has no depth image");
  if (!finite_pose(pose)) throw UsageError("depth projection: pose is not finite");

  out.pose = pose;
  out.width = s.width;
  out.height = s.height;
  out.max_depth = s.max_depth;
  out.camera = Vec3d(pose.x, pose.y + s.sensor_height, pose.z);
  out.points.resize(n);

  const Eigen::Matrix3d r = rotation(pose);
  // Rows of R as floats: world = R * (d * (dx, dy, -1)) + camera.
  const float r00 = static_cast<float>(r(0, 0)), r01 = static_cast<float>(r(0, 1)),
              r02 = static_cast<float>(r(0, 2));
  const float r10 = static_cast<float>(r(1, 0)), r11 = static_cast<float>(r(1, 1)),
              r12 = static_cast<float>(r(1, 2));
  const float r20 = static_cast<float>(r(2, 0)), r21 = static_cast<float>(r(2, 1)),
              r22 = static_cast<float>(r(2, 2));
  const float cx = static_cast<float>(out.camera.x()), cy = static_cast<float>(out.camera.y()),
              cz = static_cast<float>(out.camera.z());
  const float dmin = static_cast<float>(s.min_depth), dmax = static_cast<float>(s.max_depth);
  const float span = dmax - dmin;
  // A value within this of a clip bound counts as clipped (render writes the bound exactly).
  const float eps_m = 1e-5f * std::max(1.f, dmax);
  const float* depth = frame.depth.data();
  MapPoint* pts = out.points.data();
  const float* dx = dir_x_.data();
  const float* dy = dir_y_.data();
  // Branch-free per pixel (selects, no jumps), one loop per depth encoding.
  auto run = [&](auto normalized) {
    for (size_t i = 0; i < n; ++i) {
      const float v = depth[i];
      float d;
      bool near, far;
      if constexpr (decltype(normalized)::value) {
        d = dmin + v * span;
        near = v <= 1e-6f;
        far = !near && v >= 1.f - 1e-6f;
      } else {
        d = v;
        near = v <= dmin + eps_m;
        far = !near && v >= dmax - eps_m;
      }
      const bool finite = std::isfinite(d);
      d = finite ? d : dmin;
      const uint8_t flags = !finite || near ? kPointClippedNear
                            : far           ? kPointClippedFar
                                            : kPointValid;
      const float x = dx[i] * d, y = dy[i] * d, z = -d;
      MapPoint& p = pts[i];
      p.x = r00 * x + r01 * y + r02 * z + cx;
      p.y = r10 * x + r11 * y + r12 * z + cy;
      p.z = r20 * x + r21 * y + r22 * z + cz;
      p.depth = d;
      p.pixel = static_cast<int32_t>(i);
      p.flags = flags;
    }
  };
  if (s.normalize_depth)
    run(std::true_type{});
  else
    run(std::false_type{});
}

Vec3d map_to_world(const Vec3d& map_point, const Vec3d& start_position, double start_yaw) {
  const double c = std::cos(start_yaw), s = std::sin(start_yaw);
  const Vec3d& m = map_point;
  return start_position + Vec3d(c * m.x() + s * m.z(), m.y(), -s * m.x() + c * m.z());
}

Vec3d world_to_map(const Vec3d& world_point, const Vec3d& start_position, double start_yaw) {
  const double c = std::cos(start_yaw), s = std::sin(start_yaw);
  const Vec3d d = world_point - start_position;
  return Vec3d(c * d.x() - s * d.z(), d.y(), s * d.x() + c * d.z());
}

}  // namespace beyond
