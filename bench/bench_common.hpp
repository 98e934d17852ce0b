#pragma once
// Helpers shared by the bench/*.cpp executables.
#include <beyond/core/rng.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/render/camera.hpp>
#include <beyond/scene/procgen.hpp>
#include <beyond/scene/scene.hpp>

#include <cmath>
#include <vector>

namespace beyond::bench {

/// `beyond eval` (run_eval) of `pipeline` on `episodes`, scenes under `scenes_dir`, into
/// `out_dir` (emptied first), navmeshes cached in `cache_dir`, no progress line.
inline EvalSummary eval_run(const fs::path& episodes, const fs::path& scenes_dir,
                            const fs::path& out_dir, const fs::path& cache_dir,
                            const std::string& pipeline, int threads, int max_episodes) {
  EvalOptions o;
  o.episodes = episodes;
  o.scenes_dir = scenes_dir;
  o.out_dir = out_dir;
  fs::remove_all(o.out_dir);
  o.pipeline = resolve_pipeline(pipeline);
  o.cache_dir = cache_dir;
  o.threads = threads;
  o.max_episodes = max_episodes;
  o.progress = false;
  return run_eval(o);
}

/// Agent steps per second of a run's episode loops (EvalSummary::episode_seconds).
inline double loop_steps_per_s(const EvalSummary& s) {
  return s.episode_seconds > 0 ? static_cast<double>(s.steps) / s.episode_seconds : 0.0;
}

/// The generated demo house the sensor and mapping benches share.
inline Scene bench_house() {
  return generate_house("bench", derive_seed(1, 0));
}

/// A free floor point of each room (away from furniture), yaws spread around the circle.
inline std::vector<CameraPose> room_poses(const Scene& s) {
  std::vector<CameraPose> poses;
  int k = 0;
  for (const Room& r : s.rooms) {
    if (r.footprint.empty()) continue;
    Vec2f lo = r.footprint[0], hi = r.footprint[0];
    for (const Vec2f& p : r.footprint) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    bool placed = false;
    for (int gy = 1; gy < 6 && !placed; ++gy)
      for (int gx = 1; gx < 6 && !placed; ++gx) {
        const float x = lo.x() + (hi.x() - lo.x()) * static_cast<float>(gx) / 6.f;
        const float z = lo.y() + (hi.y() - lo.y()) * static_cast<float>(gy) / 6.f;
        bool free = true;
        for (const SceneObject& o : s.objects)
          if (x > o.box.lo.x() - 0.4f && x < o.box.hi.x() + 0.4f && z > o.box.lo.z() - 0.4f &&
              z < o.box.hi.z() + 0.4f)
            free = false;
        if (!free) continue;
        CameraPose p;
        p.position = Vec3f(x, s.floors.empty() ? 0.f : s.floors[0].y, z);
        p.yaw = static_cast<float>(std::fmod(1.1 * k++, 2 * 3.14159265358979323846));
        poses.push_back(p);
        placed = true;
      }
  }
  return poses;
}

}  // namespace beyond::bench
