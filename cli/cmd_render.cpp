// beyond render: renders one sensor frame (depth, semantic or RGB) of a scene from an agent pose
// and writes it as PNG (for viewing) or NumPy .npy (raw values, for comparison with outside
// tools).
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/text.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/render/image_io.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/io.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>
#include <utility>

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* const kDefaultSensor = "habitat-mp3d-2020";

struct Options {
  std::string scene;
  std::string sensor = kDefaultSensor;  ///< sensor preset
  std::string image = "depth";          ///< depth, semantic or rgb
  std::string agent;                    ///< deprecated name of --sensor
  bool sensor_given = false, image_given = false, agent_given = false;
  std::string pose;
  std::string out;
  int width = 0;
  int height = 0;
  bool normalize_depth = false;
  bool metric_depth = false;
  bool shade = false;
};

/// "x,y,z,yaw[,tilt]": metres and degrees, all finite.
beyond::CameraPose parse_pose(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  const std::string usage =
      "--pose: expected x,y,z,yaw[,tilt] (metres, degrees), got '" + text + "'";
  while (std::getline(ss, item, ',')) {
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(d))
      throw beyond::UsageError(usage);
    v.push_back(d);
  }
  if (!text.empty() && text.back() == ',') throw beyond::UsageError(usage);
  if (v.size() != 4 && v.size() != 5) throw beyond::UsageError(usage);
  beyond::CameraPose p;
  p.position =
      beyond::Vec3f(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
  p.yaw = static_cast<float>(v[3] * kPi / 180.0);
  p.tilt = v.size() == 5 ? static_cast<float>(v[4] * kPi / 180.0) : 0.f;
  if (std::abs(v.size() == 5 ? v[4] : 0.0) > 90.0)
    throw beyond::UsageError("--pose: tilt must be in [-90, 90] degrees");
  return p;
}

std::string lower_extension(const std::string& path) {
  return beyond::lower_ascii(beyond::fs::path(path).extension().string());
}

bool is_image_kind(const std::string& s) {
  return s == "depth" || s == "semantic" || s == "rgb";
}

/// The sensor preset and the image kind from --sensor and --image, or from their deprecated
/// forms (with a warning): --agent PRESET, and --sensor depth|semantic|rgb for the image kind.
std::pair<std::string, std::string> preset_and_image(const Options& o) {
  using beyond::UsageError;
  std::string preset = o.sensor, image = o.image;
  bool preset_given = o.sensor_given;
  if (o.sensor_given && is_image_kind(o.sensor)) {
    if (o.image_given)
      throw UsageError("--sensor " + o.sensor + " is the old form of --image: give only --image");
    beyond::log_warn("--sensor " + o.sensor + " is deprecated (--sensor is the sensor preset); " +
                     "use --image " + o.sensor);
    image = o.sensor;
    preset = kDefaultSensor;
    preset_given = false;
  }
  if (o.agent_given) {
    if (preset_given) throw UsageError("--agent is the old name of --sensor: give only --sensor");
    beyond::log_warn("--agent is deprecated; use --sensor");
    preset = o.agent;
  }
  return {preset, image};
}

int run(const Options& o) {
  using namespace beyond;
  const auto [preset, image] = preset_and_image(o);
  SensorSpec spec = sensor_preset(preset);
  if (o.width != 0) spec.width = o.width;
  if (o.height != 0) spec.height = o.height;
  if (o.normalize_depth && o.metric_depth)
    throw UsageError("--normalize-depth and --metric-depth exclude each other");
  if (o.normalize_depth) spec.normalize_depth = true;
  if (o.metric_depth) spec.normalize_depth = false;
  if (o.shade) spec.rgb_shading = true;
  try {
    spec.validate("sensor spec");
  } catch (const InputError& e) {
    throw UsageError(std::string("--width/--height: ") + e.what());
  }
  const CameraPose pose = parse_pose(o.pose);
  const std::string ext = lower_extension(o.out);
  if (ext != ".png" && ext != ".npy")
    throw UsageError("--out: the file name must end in .png or .npy, got '" + o.out + "'");

  const Scene scene = load_scene(o.scene);
  const RayScene rays(scene);
  const SceneAppearance look(scene);
  const Camera camera(spec);
  const SensorMask mask = image == "depth"      ? kSensorDepth
                          : image == "semantic" ? kSensorSemantic
                                                : kSensorRgb;
  Frame frame;
  render(rays, look, camera, pose, mask | kSensorProximity, frame);
  const int w = frame.width, h = frame.height;

  if (ext == ".npy") {
    if (mask == kSensorDepth) write_npy(o.out, frame.depth, {h, w});
    if (mask == kSensorSemantic) write_npy(o.out, frame.object_id, {h, w});
    if (mask == kSensorRgb) write_npy(o.out, frame.rgb, {h, w, 3});
  } else {
    std::vector<uint8_t> pixels;
    if (mask == kSensorDepth) {
      depth_to_gray8(frame, spec, pixels);
      write_png(o.out, pixels, w, h, 1);
    } else if (mask == kSensorSemantic) {
      semantic_to_rgb8(frame, pixels);
      write_png(o.out, pixels, w, h, 3);
    } else {
      write_png(o.out, frame.rgb, w, h, 3);
    }
  }

  std::cout << "scene      " << scene.id << "\n"
            << "sensor     " << image << " " << w << "x" << h << " (preset " << spec.name
            << ", HFOV " << spec.hfov_deg << " deg, camera at " << spec.sensor_height << " m)\n";
  if (mask == kSensorDepth) {
    const auto mm = std::minmax_element(frame.depth.begin(), frame.depth.end());
    std::cout << "depth      " << *mm.first << " .. " << *mm.second
              << (spec.normalize_depth ? " (normalised)" : " m") << "\n";
  } else if (mask == kSensorSemantic) {
    std::set<int32_t> ids(frame.object_id.begin(), frame.object_id.end());
    ids.erase(0);
    std::cout << "objects    " << ids.size() << " visible\n";
  }
  std::cout << "proximity  " << frame.proximity << " m\n"
            << "wrote      " << o.out << "\n";
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(
    render, "render", "Render one depth, semantic or RGB frame of a scene from an agent pose",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--scene,scene", o->scene, "Scene file or Replica-layout folder")->required();
      CLI::Option* sensor =
          sub.add_option("--sensor", o->sensor, "Sensor preset: fast, habitat-mp3d-2020, vribot")
              ->capture_default_str();
      CLI::Option* image = sub.add_option("--image", o->image, "depth, semantic or rgb")
                               ->check(CLI::IsMember({"depth", "semantic", "rgb"}))
                               ->capture_default_str();
      CLI::Option* agent = sub.add_option("--agent", o->agent, "Deprecated: use --sensor");
      sub.add_option("--pose", o->pose,
                     "x,y,z,yaw[,tilt]: the agent's base on the floor (m); yaw about +Y "
                     "in degrees (0 looks along -Z); tilt in degrees, positive up")
          ->required();
      sub.add_option("--out", o->out,
                     "Output file: .png (for viewing) or .npy (depth float32, semantic "
                     "int32 object ids, rgb uint8 HxWx3)")
          ->required();
      sub.add_option("--width", o->width, "Override the preset's image width");
      sub.add_option("--height", o->height, "Override the preset's image height");
      sub.add_flag("--normalize-depth", o->normalize_depth, "Depth in [0, 1]");
      sub.add_flag("--metric-depth", o->metric_depth, "Depth in metres");
      sub.add_flag("--shade", o->shade, "RGB: head-light shading");
      return [=] {
        o->sensor_given = sensor->count() > 0;
        o->image_given = image->count() > 0;
        o->agent_given = agent->count() > 0;
        return run(*o);
      };
    });
