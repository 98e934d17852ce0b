// Camera sensor throughput on a generated demo house (generate_house("bench", derive_seed(1, 0))).
//
// Measured, at 128x128 (the "fast" preset) and 640x480 (the Habitat preset's size), HFOV 79:
//  - BM_RenderDepthSemantic: render() of depth + semantic (object id and category) frames, 1 and
//    2 threads; each thread renders its own frames from a cycle of poses, all sharing one
//    RayScene and SceneAppearance. fps = frames per second over all threads (wall clock).
//  - BM_EmbreeCeiling: the same rays (same poses, same 4x4 tiles, same directions) traced with bare
//    rtcIntersect16 and the coherent flag on the RayScene's own Embree scene, and nothing else:
//    per packet only the ray fields Embree needs are written, and the hits are not read.
//  - BM_RenderRgbColours / BM_RenderRgbTextured: shaded RGB frames of the house (vertex colours)
//    and of the same house generated with textures (structure textured, 64 x 64 texels a metre,
//    nearest texel).
// At exit the run prints render fps / ceiling fps per size and thread count, and textured RGB
// against vertex-colour RGB and against depth + semantic (medians when run with repetitions). On a
// shared machine run
//   bench_sensors --benchmark_repetitions=9 --benchmark_enable_random_interleaving=true
// so that load changes hit the render and the ceiling runs alike.
#include <beyond/core/rng.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/procgen.hpp>

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "bench_common.hpp"

using namespace beyond;

namespace {

struct World {
  Scene scene;
  std::unique_ptr<RayScene> rays;
  std::unique_ptr<SceneAppearance> look;
  std::vector<CameraPose> poses;
  /// The same house generated with textures (HouseSettings::textures: floors, walls and ceilings;
  /// the geometry is the same, so it shares `rays`).
  std::unique_ptr<SceneAppearance> textured_look;
};

const World& world() {
  static const World w = [] {
    World x;
    x.scene = bench::bench_house();
    x.rays = std::make_unique<RayScene>(x.scene);
    x.look = std::make_unique<SceneAppearance>(x.scene);
    x.poses = bench::room_poses(x.scene);
    HouseSettings textured;
    textured.textures = true;
    x.textured_look =
        std::make_unique<SceneAppearance>(generate_house("bench", derive_seed(1, 0), textured));
    return x;
  }();
  return w;
}

SensorSpec bench_spec(int w, int h) {
  SensorSpec s = sensor_preset("fast");
  s.width = w;
  s.height = h;
  return s;
}

void BM_RenderDepthSemantic(benchmark::State& state) {
  const World& w = world();
  const Camera camera(
      bench_spec(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  Frame frame;
  size_t i = static_cast<size_t>(state.thread_index());
  for (auto _ : state) {
    render(*w.rays, *w.look, camera, w.poses[i % w.poses.size()], kSensorDepth | kSensorSemantic,
           frame);
    benchmark::DoNotOptimize(frame.depth.data());
    benchmark::DoNotOptimize(frame.object_id.data());
    i += static_cast<size_t>(state.threads());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * camera.width() * camera.height() * 1e-6,
      benchmark::Counter::kIsRate);
}

/// RGB (shaded, as the RGB sensor presets) of the vertex-coloured house (range(2) == 0) or of its
/// textured copy (1).
void render_rgb(benchmark::State& state, bool with_textures) {
  const World& w = world();
  SensorSpec spec = bench_spec(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  spec.rgb_shading = true;
  const Camera camera(spec);
  const SceneAppearance& look = with_textures ? *w.textured_look : *w.look;
  Frame frame;
  size_t i = static_cast<size_t>(state.thread_index());
  for (auto _ : state) {
    render(*w.rays, look, camera, w.poses[i % w.poses.size()], kSensorRgb, frame);
    benchmark::DoNotOptimize(frame.rgb.data());
    i += static_cast<size_t>(state.threads());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_RenderRgbColours(benchmark::State& state) {
  render_rgb(state, false);
}
void BM_RenderRgbTextured(benchmark::State& state) {
  render_rgb(state, true);
}

void BM_EmbreeCeiling(benchmark::State& state) {
  const World& w = world();
  const Camera camera(
      bench_spec(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
  RTCScene scene = w.rays->embree_scene();
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const float inf = std::numeric_limits<float>::infinity();
  size_t i = static_cast<size_t>(state.thread_index());
  for (auto _ : state) {
    const CameraPose& pose = w.poses[i % w.poses.size()];
    const Eigen::Matrix3f rot = camera_rotation(pose);
    const Vec3f o = camera_center(pose, camera.spec());
    for (int k = 0; k < camera.num_tiles(); ++k) {
      const int count = camera.tile_count(k);
      const float* x = camera.tile_dir_x(k);
      const float* y = camera.tile_dir_y(k);
      for (int l = 0; l < 16; ++l) {
        valid[l] = l < count ? -1 : 0;
        const Vec3f d = rot * Vec3f(x[l], y[l], -1.f);
        rh.ray.org_x[l] = o.x();
        rh.ray.org_y[l] = o.y();
        rh.ray.org_z[l] = o.z();
        rh.ray.dir_x[l] = d.x();
        rh.ray.dir_y[l] = d.y();
        rh.ray.dir_z[l] = d.z();
        rh.ray.tnear[l] = 0.f;
        rh.ray.tfar[l] = inf;
        rh.ray.time[l] = 0.f;
        rh.ray.mask[l] = 0xFFFFFFFFu;
        rh.ray.id[l] = static_cast<unsigned>(l);
        rh.ray.flags[l] = 0;
        rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene, &ctx, &rh);
      benchmark::DoNotOptimize(rh.hit.primID[0]);
    }
    i += static_cast<size_t>(state.threads());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * camera.width() * camera.height() * 1e-6,
      benchmark::Counter::kIsRate);
}

/// Every benchmark here: 128 x 128 and 640 x 480, on 1 and 2 threads, wall-clock rates.
void sizes_and_threads(benchmark::internal::Benchmark* b) {
  b->Args({128, 128})->Args({640, 480})->Threads(1)->Threads(2)->UseRealTime();
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_RenderDepthSemantic)->Apply(sizes_and_threads);
BENCHMARK(BM_RenderRgbColours)->Apply(sizes_and_threads);
BENCHMARK(BM_RenderRgbTextured)->Apply(sizes_and_threads);
BENCHMARK(BM_EmbreeCeiling)->Apply(sizes_and_threads);

/// Console output plus, at the end, render fps / ceiling fps for each size and thread count.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // With --benchmark_repetitions the medians are used, else the single run.
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      const auto it = r.counters.find("fps");
      if (it == r.counters.end()) continue;
      const std::string name = r.run_name.str();
      const std::string family = name.substr(0, name.find('/'));
      const std::string key = name.substr(name.find('/'));  // "/128/128/real_time/threads:1"
      auto& table = fps_[family];
      if (median || medians_.count(name) == 0) table[key] = it->second.value;
      if (median) medians_.insert(name);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    ratios("BM_RenderDepthSemantic", "BM_EmbreeCeiling",
           "render / bare rtcIntersect16 ceiling (same rays, same run)");
    ratios("BM_RenderRgbTextured", "BM_RenderRgbColours",
           "textured RGB / vertex-colour RGB (shaded, same rays, same run)");
    ratios("BM_RenderRgbTextured", "BM_RenderDepthSemantic",
           "textured RGB / depth + semantic (same rays, same run)");
    std::printf("  (%zu poses, %zu triangles)\n", world().poses.size(),
                world().scene.num_triangles());
  }

 private:
  void ratios(const std::string& a, const std::string& b, const char* title) const {
    const auto ta = fps_.find(a), tb = fps_.find(b);
    if (ta == fps_.end() || tb == fps_.end()) return;
    std::printf("\n%s:\n", title);
    for (const auto& [key, fps] : ta->second) {
      const auto c = tb->second.find(key);
      if (c == tb->second.end() || !(c->second > 0)) continue;
      std::printf("  %-36s %9.1f fps / %9.1f fps  ratio %5.1f %%\n", key.c_str(), fps, c->second,
                  100.0 * fps / c->second);
    }
  }
  std::map<std::string, std::map<std::string, double>> fps_;
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  world();  // build the house and the ray scene before any timing
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
