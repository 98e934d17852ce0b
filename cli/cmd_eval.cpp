// beyond eval: run a pipeline over ObjectNav or PointNav episodes; results JSONL + manifest in
// RUN_DIR.
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/eval/runner.hpp>

#include <iostream>
#include <sstream>

namespace {

struct Options {
  std::string episodes, pipeline, out, scenes_dir = "datasets", shard = "0/1", classes,
                                       sensor = "fast", agent = "habitat-mp3d-2020",
                                       cache = ".cache/navmesh", record;
  int threads = 0;
  int max_episodes = 0;
  bool resume = false;
  bool json_out = false;
  uint64_t seed = 1;
};

int run(const Options& a) {
  using namespace beyond;
  EvalOptions o;
  o.episodes = a.episodes;
  o.scenes_dir = a.scenes_dir;
  o.out_dir = a.out;
  o.pipeline = resolve_pipeline(a.pipeline);
  o.sensor = sensor_preset(a.sensor);
  o.agent = agent_preset(a.agent);
  o.cache_dir = a.cache;
  o.threads = a.threads;
  o.resume = a.resume;
  o.shard = parse_shard(a.shard);
  o.max_episodes = a.max_episodes;
  o.seed = a.seed;
  o.tool_version = BEYOND_VERSION;
  if (!a.record.empty()) {
    if (a.record != "trajectories")
      throw UsageError("--record: unknown value \"" + a.record + "\" (valid: trajectories)");
    o.record_trajectories = true;
  }
  std::stringstream ss(a.classes);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) o.classes.push_back(c);
  const EvalSummary s = run_eval(o);
  if (a.json_out) {
    std::cout << s.to_json().dump(2) << "\n";
  } else {
    std::cout << s.table();
    std::cout << s.ran << " episode(s) run, " << s.skipped << " already done, of " << s.selected
              << " -> " << a.out << "/results.jsonl\n";
  }
  return kExitOk;
}

}  // namespace

BEYOND_COMMAND(
    eval, "eval",
    "Evaluate a pipeline on ObjectNav or PointNav episodes (results JSONL + manifest)",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--episodes", o->episodes, "Episode dataset folder or file")->required();
      sub.add_option("--pipeline", o->pipeline,
                     "Pipeline: a built-in preset (beyond-oracle, exchangeable, forward-only, "
                     "frontier, oracle, random) or a preset JSON file (lib/agents/PRESETS.md)")
          ->required();
      sub.add_option("--out", o->out, "Run folder (results.jsonl, manifest.json)")->required();
      sub.add_option("--scenes-dir", o->scenes_dir, "Folder scene_ids are relative to")
          ->capture_default_str();
      sub.add_option("--threads", o->threads, "Worker threads (0 = all cores)")
          ->check(CLI::Range(0, 1024));
      sub.add_flag("--resume", o->resume, "Continue a run in --out");
      sub.add_option("--shard", o->shard, "K/N: this shard of the sorted episodes")
          ->capture_default_str();
      sub.add_option("--max-episodes", o->max_episodes,
                     "At most this many, spread evenly over scenes and classes (0 = all)")
          ->check(CLI::Range(0, 1 << 30));
      sub.add_option("--classes", o->classes, "Only these categories (a,b,...)");
      sub.add_option("--sensor", o->sensor, "Sensor preset")->capture_default_str();
      sub.add_option("--agent", o->agent, "Agent body preset (navmesh)")->capture_default_str();
      sub.add_option("--cache", o->cache, "Navmesh cache folder")->capture_default_str();
      sub.add_option("--seed", o->seed, "Run seed")->capture_default_str();
      sub.add_option("--record", o->record,
                     "trajectories: add each episode's positions, yaws and actions to its line");
      sub.add_flag("--json", o->json_out, "Print the summary as JSON");
      return [o] { return run(*o); };
    });
