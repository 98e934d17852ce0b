#pragma once
// Internal: what the goal-net and potential-net trainers share (checkpoints, the log, the curve).
#include <beyond/core/io.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/learn/train_goal_net.hpp>

#include <torch/torch.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

namespace beyond {

/// OUT/checkpoint/: model.<step>.pt, optim.<step>.pt and state.json naming them.
struct Checkpoint {
  fs::path dir;
  fs::path state() const { return dir / "state.json"; }
};
/// Writes the weights and optimiser state of `step`; state.json is replaced last (atomically), so
/// a kill at any moment leaves a consistent checkpoint; the previous files are removed.
void save_checkpoint(const Checkpoint& ck, const std::shared_ptr<torch::nn::Module>& net,
                     torch::optim::Optimizer& opt, int step);
/// Restores them; returns the step. InputError naming state.json when they cannot be read.
int load_checkpoint(const Checkpoint& ck, const std::shared_ptr<torch::nn::Module>& net,
                    torch::optim::Optimizer& opt);
/// Creates OUT; true when resuming from its checkpoint (--resume and one exists). UsageError when
/// OUT holds anything and --resume is not given.
bool open_out_dir(const GoalNetTrainOptions& o, const Checkpoint& ck);
/// Appends one JSON line (Error when it cannot).
void append_line(const fs::path& path, const json& j);
/// Keeps the log's lines up to (and including) `step` (a resumed run drops later ones).
void truncate_log(const fs::path& path, int step);
/// The log's loss and val_loss against step, by gnuplot into stem.png/.svg (a warning, no plot,
/// when gnuplot is missing).
void plot_log(const fs::path& log, const fs::path& stem, const std::string& title,
              const std::string& ylabel);

/// The optimiser loop's state across rounds: the options, OUT's checkpoint and log, the progress
/// line, the start time, the current log interval and the last interval's mean loss.
struct TrainLoop {
  const GoalNetTrainOptions& o;
  Checkpoint ck;
  fs::path log;
  Progress& progress;
  std::chrono::steady_clock::time_point t0;
  double interval_loss = 0.0;
  int interval_n = 0;
  double last_loss = 0.0;
};
/// One step's loss (a scalar tensor with its graph) from the step's generator.
using StepFn = std::function<torch::Tensor(Rng&)>;
/// The validation (loss, error in m).
using ValFn = std::function<std::pair<double, double>()>;
/// Steps [step, end) of round `round`: each step's generator is derive_seed(seed, step) (so a
/// resumed run gives the weights of an uninterrupted one); zero_grad, backward, the optimiser;
/// a log line every log_every steps and at `end` (with the validation every val_every steps and
/// at the last step), a checkpoint every checkpoint_every steps and at `end`. `step` ends at end.
void run_steps(TrainLoop& loop, int& step, int end, int round, const StepFn& train_step,
               const ValFn& validate, const std::shared_ptr<torch::nn::Module>& net,
               torch::optim::Optimizer& opt);

/// The result after the last step: its steps, the last interval's loss, the sample counts, the
/// final validation (loss, error) and the wall time since loop.t0.
GoalNetTrainResult finish_training(const TrainLoop& loop, int step, size_t train_samples,
                                   size_t val_samples, std::pair<double, double> validation);
/// The trainer's part of a model card: who trained it, the data (`data_extra` merged in), the
/// steps, seed, threads, wall time, `validation`, sensor and body.
json model_card(const GoalNetTrainOptions& o, const GoalNetTrainResult& res, const json& rounds,
                const json& data_extra, const json& validation);

}  // namespace beyond
