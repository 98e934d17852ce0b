// `beyond train goal-net` (train_goal_net.hpp): rounds of teacher rollouts, the optimiser loop,
// validation, checkpoints, resume, the log, the curve and the card.
#include "goal_net_module.hpp"
#include "train_util.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/learn/train_goal_net.hpp>
#include <beyond/report/plots.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

namespace beyond {

namespace {

struct Batch {
  torch::Tensor map, yaw, cls, target;
};

/// The batch of samples idx; with `rng`, each sample under a random symmetry of the square map
/// (the 8 rotations and reflections: the houses have no preferred orientation).
Batch make_batch(const std::vector<GoalSample>& samples, const std::vector<size_t>& idx,
                 const GoalNetConfig& c, Rng* rng = nullptr) {
  const int64_t b = static_cast<int64_t>(idx.size());
  const int64_t per = static_cast<int64_t>(c.channels) * c.input_size * c.input_size;
  Batch out;
  out.map = torch::zeros({b, c.channels, c.input_size, c.input_size}, torch::kFloat32);
  out.yaw = torch::zeros({b, 1}, torch::kFloat32);
  out.cls = torch::zeros({b}, torch::kInt64);
  out.target = torch::zeros({b, 2}, torch::kFloat32);
  float* m = out.map.data_ptr<float>();
  auto y = out.yaw.accessor<float, 2>();
  auto k = out.cls.accessor<int64_t, 1>();
  auto t = out.target.accessor<float, 2>();
  for (int64_t i = 0; i < b; ++i) {
    const GoalSample& s = samples[idx[static_cast<size_t>(i)]];
    if (s.map.channels != c.channels || s.map.size != c.input_size)
      throw UsageError("goal-net samples of " + std::to_string(s.map.channels) + "x" +
                       std::to_string(s.map.size) + "^2 do not fit config " + c.name);
    const int sym = rng != nullptr ? static_cast<int>(rng->below(8)) : 0;
    const GoalSample a =
        sym != 0 ? transformed(s, sym, c.heading_channel(), c.trail_channel()) : GoalSample{};
    const GoalSample& x = sym != 0 ? a : s;
    x.map.to_dense(m + i * per);
    y[i][0] = x.yaw;
    k[i] = std::clamp<int64_t>(x.class_index, 0, static_cast<int64_t>(c.classes.size()));
    t[i][0] = x.u;
    t[i][1] = x.v;
  }
  // Channels-last: oneDNN's convolutions train about 2x faster on it than on NCHW here.
  out.map = out.map.contiguous(at::MemoryFormat::ChannelsLast);
  return out;
}

/// The heatmap head's target: per sample a Gaussian of sigma one cell around the target's cell,
/// normalised to sum 1 ([B, S * S]).
torch::Tensor heatmap_target(const torch::Tensor& target_uv, int size) {
  const int64_t b = target_uv.size(0);
  auto out = torch::zeros({b, static_cast<int64_t>(size) * size}, torch::kFloat32);
  auto t = target_uv.accessor<float, 2>();
  float* o = out.data_ptr<float>();
  for (int64_t i = 0; i < b; ++i) {
    const Cell c = uv_cell(Vec2d(t[i][0], t[i][1]), size);
    float* row = o + i * size * size;
    double sum = 0.0;
    for (int dr = -2; dr <= 2; ++dr)
      for (int dc = -2; dc <= 2; ++dc) {
        const int r = c.row + dr, k = c.col + dc;
        if (r < 0 || r >= size || k < 0 || k >= size) continue;
        const float w = static_cast<float>(std::exp(-0.5 * (dr * dr + dc * dc)));
        row[r * size + k] = w;
        sum += w;
      }
    for (int j = 0; j < size * size; ++j) row[j] = static_cast<float>(row[j] / sum);
  }
  return out;
}

/// The training loss of a batch from the network's output: MSE of (u, v) for the regression head,
/// the cross-entropy against heatmap_target for the heatmap head.
torch::Tensor output_loss(const torch::Tensor& out, const GoalNetConfig& c, const Batch& b) {
  if (!c.heatmap()) return torch::mse_loss(out, b.target);
  return -(heatmap_target(b.target, c.input_size) * torch::log_softmax(out, 1)).sum(1).mean();
}

/// output_loss of the batch's forward pass.
torch::Tensor batch_loss(GoalNetModule& net, const GoalNetConfig& c, const Batch& b) {
  return output_loss(net->forward(b.map, b.yaw, b.cls), c, b);
}

std::unique_ptr<torch::optim::Optimizer> make_optimizer(GoalNetModule& net, const GoalNetConfig& c,
                                                        double lr) {
  if (c.optimizer == "sgd")
    return std::make_unique<torch::optim::SGD>(net->parameters(), torch::optim::SGDOptions(lr));
  return std::make_unique<torch::optim::Adam>(net->parameters(), torch::optim::AdamOptions(lr));
}

}  // namespace

std::pair<double, double> evaluate_goal_net(GoalNet& gn, const std::vector<GoalSample>& samples) {
  if (samples.empty()) return {0.0, 0.0};
  GoalNet::Impl& im = gn.impl();
  const GoalNetConfig& c = im.config;
  torch::NoGradGuard no_grad;
  im.net->eval();
  double se = 0.0, err = 0.0;
  for (size_t i = 0; i < samples.size(); i += 32) {
    std::vector<size_t> idx;
    for (size_t j = i; j < std::min(samples.size(), i + 32); ++j) idx.push_back(j);
    const Batch b = make_batch(samples, idx, c);
    const auto out = im.net->forward(b.map, b.yaw, b.cls);  // once for the loss and the goal
    const auto d = (c.heatmap() ? im.net->cell_uv(out) : out) - b.target;
    if (c.heatmap())
      se += output_loss(out, c, b).item<double>() * static_cast<double>(idx.size());
    else
      se += d.pow(2).sum().item<double>() / 2.0;
    err += d.pow(2).sum(1).sqrt().sum().item<double>();
  }
  const double n = static_cast<double>(samples.size());
  return {se / n, err / n * c.map_size * c.map_resolution};
}

namespace {

/// The config of the options, and every check made before OUT is touched.
GoalNetConfig checked_config(const GoalNetTrainOptions& o) {
  GoalNetConfig config = GoalNetConfig::preset(o.config);
  if (o.lr) config.lr = *o.lr;
  if (o.batch) config.batch = *o.batch;
  config.validate("train goal-net");
  if (o.steps < 1) throw UsageError("--steps must be >= 1");
  if (o.rounds < 1 || o.rounds > 10) throw UsageError("--rounds must be in [1, 10]");
  if (o.threads < 1) throw UsageError("--threads must be >= 1");
  if (!fs::exists(o.episodes)) throw InputError(o.episodes.string(), "", "no such episode dataset");
  return config;
}

/// Round r's samples, appended to `train` (and, for round 0, the validation samples into
/// `val`): read from OUT/rounds/<r>/ when a previous run wrote them, else rolled now with the
/// current weights (the oracle drives round 0) and written. Returns the round's record.
json round_samples(const GoalNetTrainOptions& o, const GoalNetConfig& config, GoalNet& gn, int r,
                   std::vector<GoalSample>& train, std::vector<GoalSample>& val) {
  const double beta = r == 0 ? 1.0 : std::pow(0.5, r);
  const fs::path rdir = o.out / "rounds" / std::to_string(r);
  const fs::path tfile = rdir / "samples.bin", vfile = rdir / "val.bin";
  json rinfo{{"round", r}, {"beta", beta}};
  if (fs::exists(tfile) && fs::exists(vfile)) {
    auto t = read_samples(tfile);
    auto v = read_samples(vfile);
    rinfo["samples"] = t.size();
    train.insert(train.end(), t.begin(), t.end());
    if (r == 0) val = std::move(v);
    if (fs::exists(rdir / "round.json")) rinfo = read_json(rdir / "round.json");
    return rinfo;
  }
  log_info("goal-net round " + std::to_string(r) + ": rolling episodes (beta " +
           std::to_string(beta) + ")");
  gn.impl().net->eval();
  RoundSamples rs = roll_goal_samples(o, config, r == 0 ? nullptr : &gn, beta, rdir / "run",
                                      derive_seed(o.seed, "round/" + std::to_string(r)));
  at::set_num_threads(o.threads);
  write_samples(vfile, rs.val);
  rinfo["samples"] = rs.train.size();
  rinfo["val_samples"] = rs.val.size();
  rinfo["episodes"] = rs.episodes;
  rinfo["driven_success"] = rs.success;
  write_json(rdir / "round.json", rinfo);
  write_samples(tfile, rs.train);
  train.insert(train.end(), rs.train.begin(), rs.train.end());
  if (r == 0) val = std::move(rs.val);
  return rinfo;
}

}  // namespace

GoalNetTrainResult train_goal_net(const GoalNetTrainOptions& o) {
  if (o.config == "potential" || o.config == "tiny-potential") return train_potential_net(o);
  const auto t0 = std::chrono::steady_clock::now();
  const GoalNetConfig config = checked_config(o);
  const Checkpoint ck{o.out / "checkpoint"};
  const bool resuming = open_out_dir(o, ck);
  const fs::path log = o.out / "train_log.jsonl";

  at::set_num_threads(o.threads);
  GoalNet gn(config, o.seed);
  GoalNet::Impl& im = gn.impl();
  auto opt = make_optimizer(im.net, config, config.lr);
  int step = 0;
  if (resuming) {
    step = load_checkpoint(ck, im.net.ptr(), *opt);
    truncate_log(log, step);
    log_info("resuming goal-net training at step " + std::to_string(step));
  } else {
    fs::remove(log);
  }

  std::vector<GoalSample> train, val;
  json rounds = json::array();
  Progress progress("train goal-net", static_cast<uint64_t>(o.steps));
  progress.add(static_cast<uint64_t>(step));
  TrainLoop loop{o, ck, log, progress, t0};
  for (int r = 0; r < o.rounds; ++r) {
    const int end_r = static_cast<int>(static_cast<int64_t>(o.steps) * (r + 1) / o.rounds);
    const json rinfo = round_samples(o, config, gn, r, train, val);
    rounds.push_back(rinfo);
    if (train.empty()) throw Error("goal-net round " + std::to_string(r) + ": no samples");
    im.net->train();
    at::set_num_threads(o.threads);
    const StepFn train_step = [&](Rng& rng) {
      std::vector<size_t> idx(static_cast<size_t>(config.batch));
      for (size_t& i : idx) i = rng.below(train.size());
      const Batch b = make_batch(train, idx, config, o.augment ? &rng : nullptr);
      return batch_loss(im.net, config, b);
    };
    const ValFn validate = [&] {
      const auto v = evaluate_goal_net(gn, val);
      im.net->train();
      return v;
    };
    run_steps(loop, step, end_r, r, train_step, validate, im.net.ptr(), *opt);
  }
  progress.finish();
  const GoalNetTrainResult res =
      finish_training(loop, step, train.size(), val.size(), evaluate_goal_net(gn, val));
  const std::string loss_name = config.heatmap() ? "cross_entropy" : "mse";
  gn.save(o.out, model_card(o, res, rounds, json::object(),
                            {{loss_name, res.val_loss}, {"mean_goal_error_m", res.val_error_m}}));
  plot_log(log, o.out / "loss", "goal-net training",
           config.heatmap() ? "cross-entropy (target cell, sigma 1 cell)"
                            : "MSE (normalised map coordinates)");
  return res;
}

}  // namespace beyond
