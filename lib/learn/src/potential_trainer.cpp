// `beyond train goal-net --config potential` (potential_net.hpp): the frontier-driven teacher,
// its samples, the masked-MSE optimiser loop and the card.
#include "goal_net_module.hpp"
#include "potential_net_module.hpp"
#include "teacher.hpp"
#include "train_util.hpp"

#include <beyond/agents/modular_agent.hpp>
#include <beyond/core/error.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/learn/train_goal_net.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace beyond {

namespace {

struct PotentialSink {
  std::mutex mutex;
  std::vector<PotentialSample> train, val;
};

/// The driver: the `frontier` pipeline with the learned pipelines' fixed class channels.
PipelinePreset driver_preset(const PotentialNetConfig& c) {
  return pipeline_from_json(
      json{{"agent", "frontier"},
           {"privileged", false},
           {"params",
            {{"map",
              {{"size", c.map_size}, {"resolution", c.map_resolution}, {"channels", "fixed"}}}}}},
      "potential-net teacher");
}

/// Explores with the frontier driver and records, every record_every steps while the target is
/// unseen, the input and the exact potential of the target class on the frontier output cells.
class PotentialTeacher : public Agent {
 public:
  PotentialTeacher(const PotentialNetConfig& config, int record_every, PotentialSink& sink)
      : config_(config), record_every_(record_every), sink_(&sink) {
    driver_ = make_agent(driver_preset(config));
    modular_ = dynamic_cast<ModularAgent*>(driver_.get());
    if (modular_ == nullptr) throw Error("potential-net teacher: the driver is not modular");
  }

  AgentNeeds needs() const override {
    AgentNeeds n = driver_->needs();
    n.privileged = true;
    return n;
  }

  void reset(const EpisodeInfo& info, uint64_t seed) override {
    driver_->reset(info, seed);
    key_ = seed;
    const auto& cl = config_.classes;
    const auto it = std::find(cl.begin(), cl.end(), info.target_category);
    class_ = it == cl.end() ? -1 : static_cast<int>(it - cl.begin());
  }

  Action act(const Observation& obs) override {
    Observation own = obs;
    own.privileged = nullptr;  // the driver explores on its own map
    const Action a = driver_->act(own);
    if (obs.privileged == nullptr)
      throw UsageError("the potential-net teacher needs the privileged handle");
    if (class_ >= 0 && obs.step % record_every_ == 0 && !modular_->target_seen())
      record(obs, *obs.privileged);
    return a;
  }

 private:
  void record(const Observation& obs, const PrivilegedHandle& h) {
    const OccupancyMap& occ = modular_->occupancy_map();
    PotentialSample s;
    s.episode = key_;
    s.step = obs.step;
    s.class_index = class_;
    label_frontier_potentials(
        occ, config_,
        [&](const Vec2d& xz) -> std::optional<double> {
          const Vec3d world = from_start_frame(h.start(), Vec3d(xz.x(), obs.gps_compass.y, xz.y()));
          const GeodesicResult r = h.distance_from(world.cast<float>());
          return r.ok() ? std::optional<double>(r.distance) : std::nullopt;
        },
        s);
    if (s.cells.empty()) return;
    potential_input(modular_->semantic_map(), occ, config_, input_);
    s.map = SparseMap::from_dense(input_);
    std::lock_guard<std::mutex> lock(sink_->mutex);
    (key_ % 10 == 0 ? sink_->val : sink_->train).push_back(std::move(s));
  }

  PotentialNetConfig config_;
  int record_every_;
  PotentialSink* sink_;
  std::unique_ptr<Agent> driver_;
  ModularAgent* modular_ = nullptr;
  uint64_t key_ = 0;
  int class_ = -1;
  MapInput input_;
};

bool sample_order(const PotentialSample& a, const PotentialSample& b) {
  return a.episode != b.episode ? a.episode < b.episode : a.step < b.step;
}

struct PotentialRound {
  std::vector<PotentialSample> train, val;
  int episodes = 0;
  double success = 0.0;
};

PotentialRound roll_potential_samples(const GoalNetTrainOptions& o, const PotentialNetConfig& c,
                                      const fs::path& run_dir, uint64_t seed) {
  PotentialSink sink;
  const TeacherRun run =
      run_teacher(o, run_dir, seed, "potential-net-teacher",
                  "potential-net teacher: frontier exploration, exact potentials",
                  [&]() -> std::unique_ptr<Agent> {
                    return std::make_unique<PotentialTeacher>(c, o.record_every, sink);
                  });
  PotentialRound out;
  out.train = std::move(sink.train);
  out.val = std::move(sink.val);
  std::sort(out.train.begin(), out.train.end(), sample_order);
  std::sort(out.val.begin(), out.val.end(), sample_order);
  out.episodes = run.episodes;
  out.success = run.success;
  return out;
}

struct PotentialBatch {
  torch::Tensor map, cls, target, mask;
};

PotentialBatch potential_batch(const std::vector<PotentialSample>& samples,
                               const std::vector<size_t>& idx, const PotentialNetConfig& c,
                               Rng* rng) {
  const int64_t b = static_cast<int64_t>(idx.size());
  const int64_t s = c.input_size, so = c.output_size();
  const int64_t per = static_cast<int64_t>(c.channels()) * s * s;
  PotentialBatch out;
  out.map = torch::zeros({b, c.channels(), s, s}, torch::kFloat32);
  out.cls = torch::zeros({b, 1, so, so}, torch::kInt64);
  out.target = torch::zeros({b, so, so}, torch::kFloat32);
  out.mask = torch::zeros({b, so, so}, torch::kFloat32);
  float* m = out.map.data_ptr<float>();
  int64_t* k = out.cls.data_ptr<int64_t>();
  float* t = out.target.data_ptr<float>();
  float* w = out.mask.data_ptr<float>();
  for (int64_t i = 0; i < b; ++i) {
    const PotentialSample& x0 = samples[idx[static_cast<size_t>(i)]];
    if (x0.map.channels != c.channels() || x0.map.size != c.input_size)
      throw UsageError("potential-net samples of " + std::to_string(x0.map.channels) + "x" +
                       std::to_string(x0.map.size) + "^2 do not fit config " + c.name);
    const int sym = rng != nullptr ? static_cast<int>(rng->below(8)) : 0;
    const PotentialSample a = sym != 0 ? transformed(x0, sym, c.output_size()) : PotentialSample{};
    const PotentialSample& x = sym != 0 ? a : x0;
    x.map.to_dense(m + i * per);
    std::fill(k + i * so * so, k + (i + 1) * so * so,
              std::clamp<int64_t>(x.class_index, 0, static_cast<int64_t>(c.classes.size()) - 1));
    for (size_t j = 0; j < x.cells.size(); ++j) {
      if (x.cells[j] >= static_cast<uint32_t>(so * so))
        throw UsageError("potential-net sample cell out of the output grid");
      t[i * so * so + x.cells[j]] = x.target[j] / 255.f;
      w[i * so * so + x.cells[j]] = 1.f;
    }
  }
  out.map = out.map.contiguous(at::MemoryFormat::ChannelsLast);
  return out;
}

/// The masked squared errors and absolute errors of a batch, summed, and the labelled cells.
struct BatchErrors {
  torch::Tensor se, ae, n;
};

BatchErrors batch_errors(PotentialUNet& net, const PotentialBatch& b) {
  const auto pred = net->forward(b.map).gather(1, b.cls).squeeze(1);
  const auto d = (pred - b.target) * b.mask;
  return {d.pow(2).sum(), d.abs().sum(), b.mask.sum()};
}

}  // namespace

std::pair<double, double> evaluate_potential_net(PotentialNet& pn,
                                                 const std::vector<PotentialSample>& samples) {
  if (samples.empty()) return {0.0, 0.0};
  PotentialNet::Impl& im = pn.impl();
  torch::NoGradGuard no_grad;
  im.net->eval();
  double se = 0.0, ae = 0.0, n = 0.0;
  for (size_t i = 0; i < samples.size(); i += 32) {
    std::vector<size_t> idx;
    for (size_t j = i; j < std::min(samples.size(), i + 32); ++j) idx.push_back(j);
    const BatchErrors e = batch_errors(im.net, potential_batch(samples, idx, im.config, nullptr));
    se += e.se.item<double>();
    ae += e.ae.item<double>();
    n += e.n.item<double>();
  }
  if (n <= 0.0) return {0.0, 0.0};
  return {se / n, ae / n * im.config.cutoff};
}

GoalNetTrainResult train_potential_net(const GoalNetTrainOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  PotentialNetConfig config = PotentialNetConfig::preset(o.config);
  if (o.lr) config.lr = *o.lr;
  if (o.batch) config.batch = *o.batch;
  config.validate("train goal-net");
  if (o.steps < 1) throw UsageError("--steps must be >= 1");
  if (o.rounds != 1)
    throw UsageError("--config " + o.config +
                     " trains on one round of frontier-driven data (interaction-free, as PONI): "
                     "--rounds must be 1");
  if (o.threads < 1) throw UsageError("--threads must be >= 1");
  if (!fs::exists(o.episodes)) throw InputError(o.episodes.string(), "", "no such episode dataset");
  const Checkpoint ck{o.out / "checkpoint"};
  const bool resuming = open_out_dir(o, ck);
  const fs::path log = o.out / "train_log.jsonl";

  at::set_num_threads(o.threads);
  PotentialNet pn(config, o.seed);
  PotentialNet::Impl& im = pn.impl();
  torch::optim::Adam opt(im.net->parameters(), torch::optim::AdamOptions(config.lr));
  int step = 0;
  if (resuming) {
    step = load_checkpoint(ck, im.net.ptr(), opt);
    truncate_log(log, step);
    log_info("resuming potential-net training at step " + std::to_string(step));
  } else {
    fs::remove(log);
  }

  // The data: read back when a previous run wrote it, else rolled now.
  const fs::path rdir = o.out / "rounds" / "0";
  const fs::path tfile = rdir / "samples.bin", vfile = rdir / "val.bin";
  std::vector<PotentialSample> train, val;
  json rinfo{{"round", 0}, {"driver", "frontier"}};
  if (fs::exists(tfile) && fs::exists(vfile)) {
    train = read_potential_samples(tfile);
    val = read_potential_samples(vfile);
    if (fs::exists(rdir / "round.json")) rinfo = read_json(rdir / "round.json");
  } else {
    log_info("potential-net: rolling episodes with the frontier driver");
    PotentialRound pr =
        roll_potential_samples(o, config, rdir / "run", derive_seed(o.seed, "round/0"));
    at::set_num_threads(o.threads);
    train = std::move(pr.train);
    val = std::move(pr.val);
    rinfo["samples"] = train.size();
    rinfo["val_samples"] = val.size();
    rinfo["episodes"] = pr.episodes;
    rinfo["driven_success"] = pr.success;
    write_potential_samples(vfile, val);
    write_json(rdir / "round.json", rinfo);
    write_potential_samples(tfile, train);
  }
  if (train.empty()) throw Error("potential-net: no samples (no frontier cell was labelled)");
  // Validation on at most kMaxVal held-out samples, evenly spread (a forward pass over all of
  // them at every log of the validation would cost as much as the training).
  constexpr size_t kMaxVal = 2000;
  if (val.size() > kMaxVal) {
    std::vector<PotentialSample> kept;
    for (size_t i = 0; i < kMaxVal; ++i) kept.push_back(std::move(val[i * val.size() / kMaxVal]));
    val = std::move(kept);
  }

  Progress progress("train potential-net", static_cast<uint64_t>(o.steps));
  progress.add(static_cast<uint64_t>(step));
  TrainLoop loop{o, ck, log, progress, t0};
  im.net->train();
  const StepFn train_step = [&](Rng& rng) {
    std::vector<size_t> idx(static_cast<size_t>(config.batch));
    for (size_t& i : idx) i = rng.below(train.size());
    const BatchErrors e =
        batch_errors(im.net, potential_batch(train, idx, config, o.augment ? &rng : nullptr));
    return e.se / e.n.clamp_min(1.0);
  };
  const ValFn validate = [&] {
    const auto v = evaluate_potential_net(pn, val);
    im.net->train();
    return v;
  };
  run_steps(loop, step, o.steps, 0, train_step, validate, im.net.ptr(), opt);
  progress.finish();

  const GoalNetTrainResult res =
      finish_training(loop, step, train.size(), val.size(), evaluate_potential_net(pn, val));
  const json card = model_card(
      o, res, json::array({rinfo}),
      {{"labels", "exact geodesic potential of the target class on frontier output cells"}},
      {{"masked_mse", res.val_loss}, {"mean_distance_error_m", res.val_error_m}});
  pn.save(o.out, card);
  plot_log(log, o.out / "loss", "potential-net training", "masked MSE (potential)");
  return res;
}

}  // namespace beyond
