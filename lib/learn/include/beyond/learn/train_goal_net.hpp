#pragma once
/// @file `beyond train goal-net`: the goal network trained from scratch in the simulator.
///
/// Data (no downloads): the episodes of `episodes` (generated on train-split houses) are rolled
/// by a teacher agent through the evaluator (run_eval with an agent factory: the same sensors,
/// the same map as the pipelines). At every `record_every`-th step it records (the agent's
/// semantic map max-pooled to the config's input, the target class, the heading) -> the target:
/// the goal point nearest by geodesic distance from the agent's position (the exact field's
/// nearest source, PrivilegedHandle::nearest_goal_point), in map coordinates.
/// Rounds (DAgger, as the thesis' code effectively did): round 0 the oracle drives (beta = 1);
/// round i >= 1 each step is the oracle's action with probability beta_i = 0.5^i, else the
/// learner's (its predicted goal, the temporal rule, the navmesh follower: the `beyond`
/// pipeline); the oracle only labels. Samples of all rounds so far are aggregated.
/// Validation: the episodes whose seed is 0 mod 10 are held out (their round-0 samples), never
/// trained on; validation loss and the mean goal error in metres are logged.
///
/// Output directory OUT: model.pt + model.pt.json (goal_net.hpp; the card adds data, rounds, steps,
/// seed, threads, wall time, validation figures), train_log.jsonl (one line per log interval:
/// step, round, loss, and val_loss / val_error_m when measured), loss.png/.svg (gnuplot; skipped
/// with a warning when gnuplot is missing), rounds/<r>/ (the round's evaluator run and
/// samples.bin), checkpoint/ (weights, optimiser state, step; written atomically every
/// checkpoint_every steps and at the end of every round).
/// Resume: with `resume`, training continues from checkpoint/ (identical to an uninterrupted run:
/// each step's batch is drawn from derive_seed(seed, step), the optimiser state is restored);
/// without it, an OUT that holds anything is refused (UsageError).
/// Determinism: with the same inputs and seed, the same weights for the same `threads`; with
/// threads = 1 bit-identical across runs (tested on the tiny config).
#include <beyond/core/io.hpp>
#include <beyond/learn/goal_net.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/render/camera.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace beyond {

struct GoalNetTrainOptions {
  fs::path episodes;                 ///< episode dataset on train-split scenes
  fs::path scenes_dir = "datasets";  ///< scene path = scenes_dir / scene_id
  fs::path out;                      ///< OUT (see the file comment)
  std::string config = "small";      ///< GoalNetConfig::preset name
  int steps = 3000;                  ///< optimiser steps in all
  int rounds = 3;                    ///< data rounds: 1 = oracle-driven only
  int threads = 2;                   ///< torch threads when training; evaluator workers for data
  uint64_t seed = 1;
  bool resume = false;
  int max_episodes = 0;  ///< episodes rolled per round (0 = all, else spread over the dataset)
  int record_every = 2;  ///< record a sample every this many steps of an episode
  /// Each training sample under a random one of the square map's 8 symmetries (rotations by 90
  /// degrees and reflections, with the heading channel, the yaw input and the target moved
  /// alike): the houses have no preferred orientation. Validation samples are never augmented.
  bool augment = true;
  std::optional<double> lr;  ///< default: the config's
  std::optional<int> batch;  ///< default: the config's
  int log_every = 25;
  int val_every = 250;
  int checkpoint_every = 100;
  SensorSpec sensor = sensor_preset("fast");
  AgentSpec agent = agent_preset("habitat-mp3d-2020");
  fs::path cache_dir = ".cache/navmesh";
  bool progress = true;
  std::string tool_version = "unknown";
};

struct GoalNetTrainResult {
  int steps = 0;
  size_t train_samples = 0, val_samples = 0;
  double loss = 0.0;         ///< mean training loss of the last log interval
  double val_loss = 0.0;     ///< final validation loss: MSE (regression head, normalised map
                             ///< coordinates) or cross-entropy (heatmap head)
  double val_error_m = 0.0;  ///< final mean goal error on validation samples (m)
  double seconds = 0.0;
};

/// Trains (or resumes) and writes OUT. InputError / UsageError for bad inputs before OUT is
/// touched (unknown config, missing episodes, OUT not empty without resume).
GoalNetTrainResult train_goal_net(const GoalNetTrainOptions& options);

/// Validation loss (as GoalNetTrainResult::val_loss) and mean goal error (m) of `net` on
/// `samples` (eval mode, batches of 32).
std::pair<double, double> evaluate_goal_net(GoalNet& net, const std::vector<GoalSample>& samples);

/// The teacher's rollouts of one round (see the file comment): samples sorted by (episode, step),
/// split into training and held-out validation samples. `learner` = nullptr: the oracle drives.
struct RoundSamples {
  std::vector<GoalSample> train, val;
  int episodes = 0;
  double success = 0.0;  ///< success of the driven episodes (mixing oracle and learner)
};
RoundSamples roll_goal_samples(const GoalNetTrainOptions& options, const GoalNetConfig& config,
                               const GoalNet* learner, double beta, const fs::path& run_dir,
                               uint64_t seed);

}  // namespace beyond
