// Mapping and planning costs (lib/mapping) on a generated demo house
// (generate_house("bench", derive_seed(1, 0)), the bench_sensors house).
//
//  - BM_Project/W/H: DepthProjector::project of one W x H depth frame (us per frame).
//  - BM_SemanticUpdate/W/H/S: SemanticMap::update (S x S cells of 0.1 m, 32 channels) from a
//    projected frame, labels = the scene's categories spread over the 30 semantic channels, plus
//    mark_visited. The cost should follow W x H, not S.
//  - BM_OccupancyUpdate/W/H/S: OccupancyMap::update (S x S cells of 0.1 m).
//  - BM_AStar512 / BM_FastMarching512 / BM_Inflate512: on a 512 x 512 grid of rooms (walls every
//    32 cells with 6-cell doors at seeded positions, 3% seeded clutter), corner to corner;
//    BM_FastMarchingStopAtStart512/k: the field from the goal (506, 506) stopped once (k, k) is
//    final (the per-step cost of planning to a goal set from the agent's cell).
// Frames are rendered once up front from a cycle of poses (one per room, yaws spread), projected
// into the start frame of the first pose; the benchmark loop cycles through them.
//   bench_mapping --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <beyond/core/rng.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/planners.hpp>
#include <beyond/mapping/projection.hpp>
#include <beyond/mapping/semantic_map.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/scene/procgen.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "bench_common.hpp"

using namespace beyond;

namespace {

struct Frames {
  SensorSpec spec;
  std::vector<Frame> frames;
  std::vector<PointCloud> clouds;
  LabelChannels labels;
};

const Frames& frames(int w, int h) {
  static std::map<std::pair<int, int>, std::unique_ptr<Frames>> cache;
  auto& slot = cache[{w, h}];
  if (slot) return *slot;
  static const Scene scene = bench::bench_house();
  static const RayScene rays(scene);
  static const SceneAppearance look(scene);
  static const std::vector<CameraPose> poses = bench::room_poses(scene);
  slot = std::make_unique<Frames>();
  Frames& f = *slot;
  f.spec = sensor_preset("fast");
  f.spec.width = w;
  f.spec.height = h;
  const Camera camera(f.spec);
  const DepthProjector proj(f.spec);
  const Vec3d start = poses[0].position.cast<double>();
  const double start_yaw = poses[0].yaw;
  for (const CameraPose& p : poses) {
    f.frames.emplace_back();
    render(rays, look, camera, p, kSensorDepth | kSensorSemantic, f.frames.back());
    const Vec3d m = world_to_map(p.position.cast<double>(), start, start_yaw);
    f.clouds.emplace_back();
    proj.project(f.frames.back(), MapPose{m.x(), m.y(), m.z(), p.yaw - start_yaw, 0.0},
                 f.clouds.back());
  }
  const size_t n = look.categories().size();
  f.labels.channel.resize(n);
  f.labels.confidence.assign(n, 1.f);
  for (size_t i = 0; i < n; ++i) f.labels.channel[i] = static_cast<int>(i % 30);
  return f;
}

void BM_Project(benchmark::State& state) {
  const Frames& f = frames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const DepthProjector proj(f.spec);
  PointCloud cloud;
  size_t i = 0;
  for (auto _ : state) {
    proj.project(f.frames[i % f.frames.size()], f.clouds[i % f.clouds.size()].pose, cloud);
    benchmark::DoNotOptimize(cloud.points.data());
    ++i;
  }
}

void BM_SemanticUpdate(benchmark::State& state) {
  const Frames& f = frames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  SemanticMapConfig cfg;
  cfg.grid.size = static_cast<int>(state.range(2));
  SemanticMap map(cfg);
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i % f.frames.size();
    map.update(f.clouds[k], f.frames[k], f.labels);
    map.mark_visited(f.clouds[k].pose);
    ++i;
  }
  benchmark::DoNotOptimize(map.data().data());
}

void BM_OccupancyUpdate(benchmark::State& state) {
  const Frames& f = frames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  OccupancyConfig cfg;
  cfg.grid.size = static_cast<int>(state.range(2));
  OccupancyMap map(cfg);
  size_t i = 0;
  for (auto _ : state) {
    map.update(f.clouds[i % f.clouds.size()]);
    ++i;
  }
  benchmark::DoNotOptimize(map.cells().data());
}

const Grid<uint8_t>& rooms512() {
  static const Grid<uint8_t> g = [] {
    const int n = 512;
    Grid<uint8_t> x(n, n, 0);
    Rng rng(derive_seed(7, 0));
    for (int k = 32; k < n; k += 32)
      for (int seg = 0; seg < n; seg += 32) {
        const int door = seg + 4 + static_cast<int>(rng.range(0, 20));
        for (int t = seg; t < std::min(n, seg + 32); ++t) {
          if (t >= door && t < door + 6) continue;
          x(k, t) = 1;  // horizontal wall
          x(t, k) = 1;  // vertical wall
        }
      }
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        if (rng.uniform() < 0.03) x(r, c) = 1;
    x(5, 5) = 0;
    x(n - 6, n - 6) = 0;
    return x;
  }();
  return g;
}

void BM_AStar512(benchmark::State& state) {
  const Grid<uint8_t>& g = rooms512();
  AStar astar;
  size_t len = 0;
  for (auto _ : state) {
    auto p = astar.plan(g, {5, 5}, {506, 506});
    if (!p) state.SkipWithError("no path");
    len = p ? p->size() : 0;
  }
  state.counters["path_cells"] = static_cast<double>(len);
  state.counters["expanded"] = static_cast<double>(astar.last_expanded());
}

void BM_FastMarching512(benchmark::State& state) {
  const Grid<uint8_t>& g = rooms512();
  Grid<float> field;
  for (auto _ : state) {
    fast_marching(g, {{506, 506}}, field);
    benchmark::DoNotOptimize(field.data.data());
  }
  state.counters["T(start)"] = field(5, 5);
}

void BM_FastMarchingStopAtStart512(benchmark::State& state) {
  const Grid<uint8_t>& g = rooms512();
  Grid<float> field;
  FastMarching fm;
  const Cell start{static_cast<int>(state.range(0)), static_cast<int>(state.range(0))};
  for (auto _ : state) {
    fm.run(g, {{506, 506}}, field, &start);
    benchmark::DoNotOptimize(field.data.data());
  }
  state.counters["settled"] = static_cast<double>(fm.last_settled());
}

void BM_FastMarchingDescend512(benchmark::State& state) {
  const Grid<uint8_t>& g = rooms512();
  Grid<float> field;
  fast_marching(g, {{506, 506}}, field);
  size_t len = 0;
  for (auto _ : state) {
    auto p = descend(field, g, {5, 5});
    len = p ? p->size() : 0;
  }
  state.counters["path_cells"] = static_cast<double>(len);
}

void BM_Inflate512(benchmark::State& state) {
  const Grid<uint8_t>& g = rooms512();
  Grid<uint8_t> out;
  for (auto _ : state) {
    inflate(g, static_cast<double>(state.range(0)), out);
    benchmark::DoNotOptimize(out.data.data());
  }
}

}  // namespace

BENCHMARK(BM_Project)->Args({128, 128})->Args({640, 480})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SemanticUpdate)
    ->ArgsProduct({{128}, {128}, {128, 256, 512, 1024}})
    ->ArgsProduct({{640}, {480}, {128, 256, 512, 1024}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OccupancyUpdate)
    ->ArgsProduct({{128}, {128}, {128, 256, 512, 1024}})
    ->ArgsProduct({{640}, {480}, {128, 256, 512, 1024}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AStar512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastMarching512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastMarchingStopAtStart512)->Arg(5)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastMarchingDescend512)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Inflate512)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
