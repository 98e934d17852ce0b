// beyond train goal-net: trains BEyond's goal network from scratch in the simulator
// (lib/learn/include/beyond/learn/train_goal_net.hpp).
#include "beyond_revision.hpp"
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/learn/train_goal_net.hpp>

#include <iostream>
#include <memory>

namespace {

struct Options {
  beyond::GoalNetTrainOptions train;
  std::string episodes, scenes_dir = "datasets", out, sensor = "fast", body = "habitat-mp3d-2020";
  double lr = 0;
  int batch = 0;
  bool json = false;
  bool no_augment = false;
};

int run_goal_net(Options& a) {
  using namespace beyond;
  GoalNetTrainOptions& o = a.train;
  o.episodes = a.episodes;
  o.scenes_dir = a.scenes_dir;
  o.out = a.out;
  o.sensor = sensor_preset(a.sensor);
  o.agent = agent_preset(a.body);
  if (a.lr > 0) o.lr = a.lr;
  if (a.batch > 0) o.batch = a.batch;
  o.augment = !a.no_augment;
  o.tool_version = std::string(BEYOND_VERSION) + " (git " + BEYOND_REVISION + ")";
  const GoalNetTrainResult r = train_goal_net(o);
  const json j{
      {"model", o.out.string()},      {"steps", r.steps},    {"train_samples", r.train_samples},
      {"val_samples", r.val_samples}, {"loss", r.loss},      {"val_loss", r.val_loss},
      {"val_error_m", r.val_error_m}, {"seconds", r.seconds}};
  if (a.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "trained " << o.out.string() << ": " << r.steps << " steps on " << r.train_samples
              << " samples, validation "
              << (o.config == "small" || o.config == "tiny-heatmap" ? "cross-entropy " : "MSE ")
              << r.val_loss
              << (o.config.find("potential") != std::string::npos
                      ? ", mean error of the distance to the object "
                      : ", mean goal error ")
              << r.val_error_m << " m (" << r.val_samples << " held-out samples), " << r.seconds
              << " s\n";
  }
  return kExitOk;
}

beyond::cli::Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.require_subcommand(1);
  CLI::App* g = sub.add_subcommand(
      "goal-net",
      "BEyond's goal network: teacher rollouts (oracle, then DAgger rounds) on the "
      "episodes of train-split houses, then the optimiser");
  g->add_option("--episodes", o->episodes,
                "Episode dataset on train-split scenes (beyond gen-episodes --split train)")
      ->required();
  g->add_option("--scenes-dir", o->scenes_dir, "Folder scene_ids are relative to")
      ->capture_default_str();
  g->add_option("--out", o->out, "Model folder: model.pt, model.pt.json, train_log.jsonl, loss.png")
      ->required();
  g->add_option("--config", o->train.config,
                "thesis (512 input, BatchNorm), small (ours, shipped: the heatmap head on 128), "
                "small-regression (the thesis' network on 128), tiny, tiny-heatmap; potential "
                "(PONI's object potential UNet, one frontier-driven round), tiny-potential")
      ->capture_default_str()
      ->check(CLI::IsMember({"thesis", "small", "small-regression", "tiny", "tiny-heatmap",
                             "potential", "tiny-potential"}));
  g->add_option("--steps", o->train.steps, "Optimiser steps in all")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  g->add_option("--rounds", o->train.rounds, "Data rounds: 1 oracle-driven, then DAgger (0.5^i)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10));
  g->add_option("--max-episodes", o->train.max_episodes, "Episodes rolled per round (0 = all)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000000));
  g->add_option("--record-every", o->train.record_every, "A sample every this many steps")
      ->capture_default_str()
      ->check(CLI::Range(1, 500));
  g->add_option("--threads", o->train.threads, "Torch threads; evaluator workers for the data")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  g->add_option("--seed", o->train.seed, "Seed of everything")->capture_default_str();
  g->add_option("--lr", o->lr, "Learning rate (default: the config's)")
      ->check(CLI::Range(1e-9, 10.0));
  g->add_option("--batch", o->batch, "Batch size (default: the config's)")
      ->check(CLI::Range(1, 4096));
  g->add_option("--checkpoint-every", o->train.checkpoint_every, "Steps between checkpoints")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  g->add_option("--val-every", o->train.val_every, "Steps between validation losses")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  g->add_option("--log-every", o->train.log_every, "Steps between log lines")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  g->add_option("--sensor", o->sensor, "Sensor preset of the rollouts")->capture_default_str();
  g->add_option("--body", o->body, "Body preset (navmesh) of the rollouts")->capture_default_str();
  g->add_flag("--resume", o->train.resume, "Continue the training in --out from its checkpoint");
  g->add_flag("--no-augment", o->no_augment,
              "Train on the samples as recorded (default: each under a random rotation/reflection "
              "of the map)");
  g->add_flag("--json", o->json, "Print the result as JSON");
  g->footer("Exit codes: 0 ok, 2 bad input or usage, 3 a runtime failure.");
  return [o, g] {
    if (g->parsed()) return run_goal_net(*o);
    return static_cast<int>(beyond::kExitBadInput);
  };
}

}  // namespace

BEYOND_COMMAND(train, "train", "Train a learned module (goal-net) from scratch in the simulator",
               setup);
