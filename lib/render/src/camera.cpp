#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/render/camera.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

namespace {

double deg2rad(double d) {
  return d * kPi / 180.0;
}

constexpr double kMaxDepth = 1000.0;  ///< upper end of the depth clip ranges (m)

SensorSpec make_preset(const char* name, int w, int h, double hfov, std::optional<double> vfov,
                       double sensor_height, double min_d, double max_d, bool normalize) {
  SensorSpec s;
  s.name = name;
  s.width = w;
  s.height = h;
  s.hfov_deg = hfov;
  s.vfov_deg = vfov;
  s.sensor_height = sensor_height;
  s.min_depth = min_d;
  s.max_depth = max_d;
  s.normalize_depth = normalize;
  return s;
}

const std::vector<SensorSpec>& presets() {
  // Sorted by name. Sources: habitat-challenge 2020 ObjectNav config (640x480, HFOV 79, sensor
  // at 0.88 m, depth 0.5-5.0; normalize_depth is habitat-lab's default, true); the thesis'
  // VRIBot Kinect v1 (640x480, 58 x 43 degrees; ~0.95 m, as the "vribot" agent preset; the
  // Kinect v1 default-mode range 0.8-4.0 m).
  static const std::vector<SensorSpec> p = {
      make_preset("fast", 128, 128, 79.0, std::nullopt, 0.88, 0.5, 5.0, false),
      make_preset("habitat-mp3d-2020", 640, 480, 79.0, std::nullopt, 0.88, 0.5, 5.0, true),
      make_preset("vribot", 640, 480, 58.0, 43.0, 0.95, 0.8, 4.0, false),
  };
  return p;
}

/// The largest image height whose square-pixel vertical field of view stays within 170 degrees,
/// computed as tan_half_vfov() does.
int max_square_pixel_height(const SensorSpec& s) {
  const double limit = std::tan(deg2rad(85.0));
  auto fits = [&](int h) {
    return s.tan_half_hfov() * static_cast<double>(h) / static_cast<double>(s.width) <= limit;
  };
  int h = static_cast<int>(
      std::min(8192.0, std::floor(limit * static_cast<double>(s.width) / s.tan_half_hfov())));
  while (h > 0 && !fits(h)) --h;
  while (h < 8192 && fits(h + 1)) ++h;
  return h;
}

}  // namespace

const ParamTable<ProximitySpec>& proximity_spec_params() {
  using P = ProximitySpec;
  static const ParamTable<P> table = [] {
    ParamTable<P> t;
    t.integer("rays", &P::rays, 1, 4096, "", "rays in the fan (1 = straight ahead only)")
        .number("fov_deg", &P::fov_deg, 0.0, 360.0, "deg",
                "angle the fan spans, centred on the heading")
        .number("height", &P::height, 0.0, 10.0, "m", "height of the fan above the agent's base")
        .number("max_range", &P::max_range, 0.0, kMaxDepth, "m",
                "readings are clipped to this; nothing within it reads max_range", true);
    return t;
  }();
  return table;
}

const ParamTable<SensorSpec>& sensor_spec_params() {
  using S = SensorSpec;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.integer("width", &S::width, 1, 8192, "px", "image width")
        .integer("height", &S::height, 1, 8192, "px", "image height")
        .number("hfov_deg", &S::hfov_deg, 0.0, 170.0, "deg", "horizontal field of view", true)
        .optional_number("vfov_deg", &S::vfov_deg, 0.0, 170.0, "deg",
                         "vertical field of view; null: square pixels", true)
        .number("sensor_height", &S::sensor_height, 0.0, 10.0, "m",
                "camera height above the agent's base")
        .number("min_depth", &S::min_depth, 0.0, kMaxDepth, "m", "depth clip, near")
        .number("max_depth", &S::max_depth, 0.0, kMaxDepth, "m",
                "depth clip, far (above min_depth)", true)
        .boolean("normalize_depth", &S::normalize_depth, "depth in [0, 1] instead of metres")
        .boolean("rgb_shading", &S::rgb_shading, "RGB: head-light shading instead of flat colour");
    return t;
  }();
  return table;
}

// --- ProximitySpec ------------------------------------------------------------------------------

void ProximitySpec::validate(const std::string& source) const {
  proximity_spec_params().validate(*this, source, "proximity.");
}

bool ProximitySpec::operator==(const ProximitySpec& o) const {
  return rays == o.rays && fov_deg == o.fov_deg && height == o.height && max_range == o.max_range;
}

// --- SensorSpec ---------------------------------------------------------------------------------

double SensorSpec::tan_half_hfov() const {
  return std::tan(deg2rad(hfov_deg) / 2);
}

double SensorSpec::tan_half_vfov() const {
  if (vfov_deg) return std::tan(deg2rad(*vfov_deg) / 2);
  return tan_half_hfov() * static_cast<double>(height) / static_cast<double>(width);
}

void SensorSpec::validate(const std::string& source) const {
  using params_detail::fail;
  using params_detail::fmt_number;
  if (name.empty()) fail(source, "name", "\"\" is empty", "a non-empty string");
  sensor_spec_params().validate(*this, source, "");
  // A square-pixel vfov can pass 170 degrees for tall images; keep it finite and below 180.
  const double tv = tan_half_vfov();
  if (!(tv > 0.0) || !std::isfinite(tv) || tv > std::tan(deg2rad(85.0)))
    fail(source, "height",
         std::to_string(height) + " makes the square-pixel vertical field of view exceed 170 deg",
         "vfov_deg set, or a height in [1, " + std::to_string(max_square_pixel_height(*this)) +
             "] for width " + std::to_string(width) + " and hfov_deg " + fmt_number(hfov_deg));
  if (!(max_depth > min_depth))
    fail(source, "max_depth", fmt_number(max_depth) + " is not above min_depth",
         "a number in " + params_detail::interval(min_depth, kMaxDepth, true, false));
  proximity.validate(source);
}

bool SensorSpec::operator==(const SensorSpec& o) const {
  return name == o.name && width == o.width && height == o.height && hfov_deg == o.hfov_deg &&
         vfov_deg == o.vfov_deg && sensor_height == o.sensor_height && min_depth == o.min_depth &&
         max_depth == o.max_depth && normalize_depth == o.normalize_depth &&
         rgb_shading == o.rgb_shading && proximity == o.proximity;
}

std::vector<std::string> sensor_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : presets()) names.push_back(p.name);
  return names;
}

SensorSpec sensor_preset(const std::string& name) {
  for (const auto& p : presets())
    if (p.name == name) return p;
  std::string valid;
  for (const auto& n : sensor_preset_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw UsageError("unknown sensor preset '" + name + "' (valid: " + valid + ")");
}

json to_json(const SensorSpec& s) {
  json j = sensor_spec_params().to_json(s);
  j["name"] = s.name;
  j["proximity"] = proximity_spec_params().to_json(s.proximity);
  return j;
}

SensorSpec sensor_spec_from_json(const json& j, const std::string& source) {
  const json scalars = sensor_spec_params().table_part(j, source, "", {"name", "proximity"});
  SensorSpec s = sensor_preset("fast");
  if (j.contains("name"))
    s.name = params_detail::read_string(j["name"], source, "name", "a non-empty string");
  sensor_spec_params().read(scalars, source, "", s);
  if (j.contains("proximity"))
    proximity_spec_params().read(j["proximity"], source, "proximity.", s.proximity);
  s.validate(source);
  return s;
}

// --- pose ---------------------------------------------------------------------------------------

Eigen::Matrix3f camera_rotation(const CameraPose& pose) {
  // Computed in double so that the same pose gives the same matrix bits everywhere.
  const double cy = std::cos(static_cast<double>(pose.yaw));
  const double sy = std::sin(static_cast<double>(pose.yaw));
  const double ct = std::cos(static_cast<double>(pose.tilt));
  const double st = std::sin(static_cast<double>(pose.tilt));
  Eigen::Matrix3d ry, rx;
  ry << cy, 0, sy, 0, 1, 0, -sy, 0, cy;
  rx << 1, 0, 0, 0, ct, -st, 0, st, ct;
  return (ry * rx).cast<float>();
}

Vec3f camera_center(const CameraPose& pose, const SensorSpec& spec) {
  return pose.position + Vec3f(0.f, static_cast<float>(spec.sensor_height), 0.f);
}

// --- Camera -------------------------------------------------------------------------------------

Camera::Camera(const SensorSpec& spec) : spec_(spec) {
  spec_.validate("sensor spec");
  const int w = spec_.width, h = spec_.height;
  fx_ = (w / 2.0) / spec_.tan_half_hfov();
  fy_ = (h / 2.0) / spec_.tan_half_vfov();
  const int tiles_x = (w + 3) / 4, tiles_y = (h + 3) / 4;
  const size_t n_tiles = static_cast<size_t>(tiles_x) * static_cast<size_t>(tiles_y);
  tile_x_.assign(16 * n_tiles, 0.f);
  tile_y_.assign(16 * n_tiles, 0.f);
  tile_pixel_.assign(16 * n_tiles, -1);
  tile_count_.assign(n_tiles, 0);
  size_t k = 0;
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx, ++k) {
      int lane = 0;
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) {
          const int col = 4 * tx + dx, row = 4 * ty + dy;
          if (col >= w || row >= h) continue;
          const Vec3f d = direction(col, row);
          tile_x_[16 * k + static_cast<size_t>(lane)] = d.x();
          tile_y_[16 * k + static_cast<size_t>(lane)] = d.y();
          tile_pixel_[16 * k + static_cast<size_t>(lane)] = row * w + col;
          ++lane;
        }
      tile_count_[k] = lane;
      for (int l = lane; l < 16; ++l) {  // unused lanes: a valid, finite direction
        tile_x_[16 * k + static_cast<size_t>(l)] = tile_x_[16 * k];
        tile_y_[16 * k + static_cast<size_t>(l)] = tile_y_[16 * k];
      }
    }
}

Vec3f Camera::direction(int col, int row) const {
  const double x = (col + 0.5 - spec_.width / 2.0) / fx_;
  const double y = (spec_.height / 2.0 - (row + 0.5)) / fy_;
  return Vec3f(static_cast<float>(x), static_cast<float>(y), -1.f);
}

std::optional<Vec2d> Camera::project(const Vec3d& p) const {
  if (!(p.z() < 0.0)) return std::nullopt;
  const double depth = -p.z();
  return Vec2d(spec_.width / 2.0 + fx_ * p.x() / depth, spec_.height / 2.0 - fy_ * p.y() / depth);
}

}  // namespace beyond
