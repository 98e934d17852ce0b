// The external agent protocol's cost (docs/agent-protocol.md): agent steps per second of
// `beyond eval` (run_eval, 1 worker) with a trivial Python agent (the client's RandomAgent,
// python/beyond_agent.py, Debian's python3) against the built-in `random` in the same run, at
// 128x128 (sensor preset "fast") and 640x480 ("habitat-mp3d-2020"), and their ratio.
//
// Two pairs per resolution:
//  - no images: the built-in `random` against the Python RandomAgent asking for no sensor (the
//    evaluator renders the semantic image for First Target Observation in both): the cost of the
//    messages alone;
//  - rgb + depth + semantic: a C++ random agent asking for the three images (through
//    EvalOptions::agent_factory) against the Python RandomAgent asking for them: the cost of
//    sending the images (0.21 MB a step at 128x128, 2.8 MB at 640x480) and reading them in numpy.
//
// First the protocol alone: act() round trips with a frame of each size, no rendering.
// Steps/s count only the episode loops (EvalSummary::episode_seconds: rendering, agent, task),
// which include the Python agent's start (the interpreter and numpy, once per worker and scene);
// "excl. start" subtracts that start, measured on its own.
//
// Each run is repeated (--repeat, default 2, the two agents alternating) and the fastest kept:
// the machine's other load only ever slows a run down.
//
// Usage: bench_external [--episodes-per-class N] [--repeat R] [--python PATH] [--keep DIR]
#include <beyond/agents/external.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/procgen.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../tests/common/generation.hpp"

using namespace beyond;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Habitat's RandomAgent (as the built-in `random`) asking for `sensors`.
class RandomWithSensors : public Agent {
 public:
  explicit RandomWithSensors(SensorMask sensors) : sensors_(sensors) {}
  void reset(const EpisodeInfo&, uint64_t seed) override { rng_ = Rng(seed); }
  Action act(const Observation&) override {
    return action_from_int(static_cast<int>(rng_.below(4)));
  }
  AgentNeeds needs() const override { return {sensors_, false, true}; }

 private:
  SensorMask sensors_;
  Rng rng_{0};
};

struct Result {
  long long steps = 0;
  int episodes = 0;
  double seconds = 0;
  double rate() const { return seconds > 0 ? static_cast<double>(steps) / seconds : 0; }
};

/// One run_eval on 1 thread. `command` empty: the built-in random, with `images` through the
/// agent factory when set; else the external pipeline with that command.
Result run(const fs::path& dir, const std::string& sensor, const std::string& command, bool images,
           const std::string& name) {
  EvalOptions o;
  o.episodes = dir / "episodes" / "all";
  o.scenes_dir = dir;
  o.out_dir = dir / "runs" / name;
  fs::remove_all(o.out_dir);
  o.cache_dir = dir / "cache";
  o.sensor = sensor_preset(sensor);
  o.threads = 1;
  o.progress = false;
  if (command.empty()) {
    o.pipeline = resolve_pipeline("random");
    if (images)
      o.agent_factory = [](const PipelinePreset&) {
        return std::make_unique<RandomWithSensors>(kSensorRgb | kSensorDepth | kSensorSemantic);
      };
  } else {
    o.pipeline = resolve_pipeline("external");
    o.pipeline.params["command"] = command;
  }
  const EvalSummary s = run_eval(o);
  return {s.steps, s.ran, s.episode_seconds};
}

/// The mean time of a Python agent's start: spawn, hello, close (s).
double start_seconds(const std::string& command) {
  ExternalAgentConfig c;
  c.command = command;
  const int n = 3;
  const double t0 = now_s();
  for (int i = 0; i < n; ++i) {
    ExternalAgent a(c);
    (void)a.needs();
  }
  return (now_s() - t0) / n;
}

/// The protocol alone: the mean time of one act() round trip (µs) of the Python agent `command`
/// with a frame of `sensor`'s size holding rgb, depth and semantic, no rendering and no task.
double round_trip_us(const std::string& command, const std::string& sensor, int n) {
  ExternalAgentConfig c;
  c.command = command;
  ExternalAgent a(c);
  (void)a.needs();
  EpisodeInfo info;
  info.sensor = sensor_preset(sensor);
  a.reset(info, 1);
  Frame f;
  f.width = info.sensor.width;
  f.height = info.sensor.height;
  f.filled = kSensorRgb | kSensorDepth | kSensorSemantic;
  f.rgb.assign(f.num_pixels() * 3, 7);
  f.depth.assign(f.num_pixels(), 1.5f);
  f.category.assign(f.num_pixels(), -1);
  Observation obs;
  obs.frame = &f;
  (void)a.act(obs);  // warm-up
  const double t0 = now_s();
  for (int i = 0; i < n; ++i) {
    obs.step = i + 1;
    (void)a.act(obs);
  }
  return (now_s() - t0) / n * 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  int per_class = 48;
  int repeat = 2;
  std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string keep;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--episodes-per-class"))
      per_class = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat"))
      repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--python"))
      python = argv[i + 1];
    else if (!std::strcmp(argv[i], "--keep"))
      keep = argv[i + 1];
  }
  const fs::path dir = keep.empty() ? fs::temp_directory_path() /
                                          ("beyond_bench_external_" + std::to_string(::getpid()))
                                    : fs::path(keep);
  fs::create_directories(dir);

  // The trivial agent: the client's RandomAgent asking for the sensors of its argument.
  const fs::path script = dir / "trivial_agent.py";
  write_file_atomic(script, "import sys\nsys.path.insert(0, " +
                                json((fs::path(BEYOND_SOURCE_DIR) / "python").string()).dump() +
                                ")\nfrom beyond_agent import RandomAgent, run\n"
                                "class Trivial(RandomAgent):\n"
                                "    sensors = tuple(s for s in sys.argv[1].split(',') if s)\n"
                                "    name = 'trivial'\n"
                                "sys.exit(run(Trivial()))\n");
  const std::string none = python + " -B " + script.string() + " ''";
  const std::string all = python + " -B " + script.string() + " rgb,depth,semantic";

  const double t_gen = now_s();
  if (!fs::exists(dir / "scenes" / "bench_house.glb"))
    save_scene(generate_house("bench_house", 11), dir / "scenes");
  if (!fs::exists(dir / "episodes" / "all")) {
    json j = json::parse(R"({"classes": ["chair", "potted plant", "couch", "bed", "dining table",
                                          "toilet", "tv", "refrigerator"],
                             "max_retries": 4000,
                             "bins": [{"name": "all", "geodesic_min": 1, "geodesic_max": 8}]})");
    j["episodes_per_class"] = per_class;
    test::write_house_episodes(dir, "bench_house.glb", j, "bench-spec", 3);
  }
  std::printf("setup (house, navmesh, episodes): %.1f s in %s\n", now_s() - t_gen,
              dir.string().c_str());
  double start = 0;
  try {
    start = start_seconds(none);
  } catch (const AgentFailure& e) {
    std::fprintf(stderr, "bench_external: %s (it needs python3 with numpy: make deps)\n", e.what());
    if (keep.empty()) fs::remove_all(dir);
    return 1;
  }
  std::printf("python agent start (interpreter + numpy, hello, close): %.0f ms (%s)\n\n",
              start * 1e3, python.c_str());

  for (const char* sensor : {"fast", "habitat-mp3d-2020"}) {
    const SensorSpec spec = sensor_preset(sensor);
    const double mb = spec.width * spec.height * 11 / 1e6;  // 3 + 4 + 4 bytes a pixel
    const double empty = round_trip_us(none, sensor, 2000);
    const double full = round_trip_us(all, sensor, 300);
    std::printf(
        "protocol alone at %dx%d: act() round trip %.0f us without images, %.0f us with rgb + "
        "depth + semantic (%.2f MB, %.0f MB/s)\n",
        spec.width, spec.height, empty, full, mb, full > 0 ? mb / (full * 1e-6) : 0.0);
  }
  std::printf("\n");

  std::printf("%-18s %-13s %-26s %8s %7s %8s %9s %12s\n", "sensor", "images", "agent", "episodes",
              "steps", "loop_s", "steps/s", "excl. start");
  for (const char* sensor : {"fast", "habitat-mp3d-2020"}) {
    for (bool images : {false, true}) {
      const std::string tag = std::string(sensor) + (images ? "-images" : "-none");
      Result builtin, py;
      for (int r = 0; r < repeat; ++r) {
        const Result b = run(dir, sensor, "", images, "builtin-" + tag);
        const Result p = run(dir, sensor, images ? all : none, images, "python-" + tag);
        if (r == 0 || b.seconds < builtin.seconds) builtin = b;
        if (r == 0 || p.seconds < py.seconds) py = p;
      }
      const double py_excl = py.seconds > start ? py.steps / (py.seconds - start) : 0;
      const char* what = images ? "rgb+depth+sem" : "none";
      std::printf("%-18s %-13s %-26s %8d %7lld %8.2f %9.0f %12s\n", sensor, what,
                  images ? "C++ random (same sensors)" : "built-in random", builtin.episodes,
                  builtin.steps, builtin.seconds, builtin.rate(), "");
      std::printf("%-18s %-13s %-26s %8d %7lld %8.2f %9.0f %12.0f\n", sensor, what,
                  "Python RandomAgent", py.episodes, py.steps, py.seconds, py.rate(), py_excl);
      std::printf("%-18s %-13s ratio python/C++: %.3f (excl. start %.3f)\n\n", sensor, what,
                  builtin.rate() > 0 ? py.rate() / builtin.rate() : 0.0,
                  builtin.rate() > 0 ? py_excl / builtin.rate() : 0.0);
    }
  }
  if (keep.empty()) fs::remove_all(dir);
  return 0;
}
