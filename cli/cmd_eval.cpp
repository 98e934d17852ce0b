// beyond eval: run a pipeline over ObjectNav or PointNav episodes; results JSONL + manifest in
// RUN_DIR. Also lists the built-in pipelines and describes one (modules and parameters).
#include "beyond_revision.hpp"
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/params.hpp>
#include <beyond/eval/runner.hpp>

#include <iostream>
#include <sstream>

namespace {

struct Options {
  std::string episodes, pipeline, out, scenes_dir = "datasets", shard = "0/1", classes,
                                       sensor = "fast", body = "habitat-mp3d-2020", agent,
                                       cache = ".cache/navmesh", record, describe;
  std::string agent_cmd;  ///< --agent-cmd: params.command of an external pipeline
  int threads = 0;
  int max_episodes = 0;
  bool resume = false;
  bool json_out = false;
  bool list = false;
  bool body_given = false, agent_given = false;
  uint64_t seed = 1;
  beyond::cli::SceneLoadArgs load;  ///< as gen-episodes was given
};

std::string body_preset(const Options& o) {
  if (!o.agent_given) return o.body;
  if (o.body_given) throw beyond::UsageError("--agent is the old name of --body: give only --body");
  beyond::log_warn("--agent is deprecated; use --body");
  return o.agent;
}

/// The preset `name`, with --agent-cmd as its params.command (external pipelines only).
beyond::PipelinePreset pipeline_of(const std::string& name, const std::string& agent_cmd,
                                   bool need_command) {
  using namespace beyond;
  PipelinePreset p = resolve_pipeline(name);
  if (!agent_cmd.empty()) {
    if (p.agent != "external")
      throw UsageError(
          "--agent-cmd is for external pipelines (--pipeline external, or a preset "
          "extending it), not " +
          name + " (agent " + p.agent + ")");
    p.params["command"] = agent_cmd;
  }
  const bool has_command = p.params.contains("command") && p.params["command"].is_string() &&
                           !p.params["command"].get<std::string>().empty();
  if (need_command && p.agent == "external" && !has_command)
    throw UsageError("pipeline " + name +
                     ": an external agent needs its command: --agent-cmd CMD (or params.command "
                     "in a preset file)");
  return p;
}

int list_pipelines(bool as_json) {
  using namespace beyond;
  ordered_json j = ordered_json::array();
  for (const std::string& name : builtin_pipelines()) {
    const PipelinePreset p = resolve_pipeline(name);
    j.push_back({{"name", name}, {"agent", p.agent}, {"description", p.description}});
  }
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  for (const auto& p : j)
    std::cout << p["name"].get<std::string>() << "\t" << p["description"].get<std::string>()
              << "\n";
  std::cout << "(beyond eval --describe NAME_OR_FILE shows one's modules and parameters)\n";
  return kExitOk;
}

void print_params(const beyond::ordered_json& params, const std::string& indent) {
  for (const auto& p : params) {
    const std::string key = p["key"].get<std::string>();
    const auto& value = p["default"];
    if (p["type"] == "module") {
      std::cout << indent << key << ": " << value["type"].get<std::string>() << "  ("
                << p["doc"].get<std::string>() << "; " << p["range"].get<std::string>() << ")\n";
      print_params(value["params"], indent + "    ");
      continue;
    }
    std::string unit = p.contains("unit") ? " " + p["unit"].get<std::string>() : "";
    std::cout << indent << key << " = " << value.dump() << unit << "  "
              << p["range"].get<std::string>() << "  " << p["doc"].get<std::string>() << "\n";
  }
}

int describe(const std::string& name, const std::string& agent_cmd, bool as_json) {
  using namespace beyond;
  const ordered_json d = describe_pipeline(pipeline_of(name, agent_cmd, false));
  if (as_json) {
    std::cout << d.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << d["pipeline"].get<std::string>() << ": " << d["description"].get<std::string>()
            << "\n"
            << "agent: " << d["agent"].get<std::string>() << " ("
            << d["agent_description"].get<std::string>() << ")\n"
            << "privileged: " << (d["privileged"].get<bool>() ? "yes" : "no")
            << "   sensors: " << d["needs"]["sensors"].dump() << "\n"
            << "actuation: " << d["actuation"].dump() << "\n"
            << "params:\n";
  print_params(d["params"], "  ");
  return kExitOk;
}

int run(const Options& a) {
  using namespace beyond;
  if (a.list) return list_pipelines(a.json_out);
  if (!a.describe.empty()) return describe(a.describe, a.agent_cmd, a.json_out);
  for (const auto& [flag, value] :
       {std::make_pair("--episodes", &a.episodes), std::make_pair("--pipeline", &a.pipeline),
        std::make_pair("--out", &a.out)})
    if (value->empty()) throw UsageError(std::string(flag) + " is required (see --help)");
  EvalOptions o;
  o.episodes = a.episodes;
  o.scenes_dir = a.scenes_dir;
  o.out_dir = a.out;
  o.pipeline = pipeline_of(a.pipeline, a.agent_cmd, true);
  o.sensor = sensor_preset(a.sensor);
  o.agent = agent_preset(body_preset(a));
  o.cache_dir = a.cache;
  o.scene_load = a.load.choice();
  o.threads = a.threads;
  o.resume = a.resume;
  o.shard = parse_shard(a.shard);
  o.max_episodes = a.max_episodes;
  o.seed = a.seed;
  o.tool_version = std::string(BEYOND_VERSION) + " (git " + BEYOND_REVISION + ")";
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

beyond::cli::Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--episodes", o->episodes, "Episode dataset folder or file (required)");
  sub.add_option("--pipeline", o->pipeline,
                 "Pipeline (required): a built-in preset (see --list-pipelines) or a preset "
                 "JSON file (lib/agents/PRESETS.md)");
  sub.add_option("--out", o->out, "Run folder (results.jsonl, manifest.json) (required)");
  sub.add_option("--agent-cmd", o->agent_cmd,
                 "External pipelines: the agent's command line, run by /bin/sh -c, one process "
                 "per worker (docs/agent-protocol.md)");
  sub.add_flag("--list-pipelines", o->list, "List the built-in pipelines and exit");
  sub.add_option("--describe", o->describe,
                 "Print a pipeline's modules and parameters (defaults, ranges) and exit");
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
  sub.add_option("--sensor", o->sensor, "Sensor preset: fast, habitat-mp3d-2020, vribot")
      ->capture_default_str();
  CLI::Option* body = sub.add_option("--body", o->body,
                                     "Body preset the navmesh is built for: "
                                     "habitat-mp3d-2020, locobot, vribot, default")
                          ->capture_default_str();
  CLI::Option* agent = sub.add_option("--agent", o->agent, "Deprecated: use --body");
  sub.add_option("--cache", o->cache, "Navmesh cache folder")->capture_default_str();
  sub.add_option("--seed", o->seed, "Run seed")->capture_default_str();
  sub.add_option("--record", o->record,
                 "trajectories: add each episode's positions, yaws and actions to its line");
  sub.add_flag("--json", o->json_out, "Print the summary (or listing) as JSON");
  beyond::cli::add_scene_load_options(sub, o->load);
  sub.footer(
      "Exit codes: 0 ok, 2 bad input or usage (one line naming the file and field), 3 a "
      "runtime failure.");
  return [o, body, agent] {
    o->body_given = body->count() > 0;
    o->agent_given = agent->count() > 0;
    return run(*o);
  };
}

}  // namespace

BEYOND_COMMAND(eval, "eval",
               "Evaluate a pipeline on ObjectNav or PointNav episodes (results JSONL + manifest)",
               setup);
