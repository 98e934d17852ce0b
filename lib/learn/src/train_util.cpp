// Training utilities shared by the goal-net and potential-net trainers (train_util.hpp).
#include "train_util.hpp"

#include "goal_net_module.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>
#include <beyond/report/plots.hpp>

#include <cmath>
#include <fstream>

namespace beyond {

void save_checkpoint(const Checkpoint& ck, const std::shared_ptr<torch::nn::Module>& net,
                     torch::optim::Optimizer& opt, int step) {
  fs::create_directories(ck.dir);
  const fs::path w = ck.dir / ("model." + std::to_string(step) + ".pt");
  const fs::path o = ck.dir / ("optim." + std::to_string(step) + ".pt");
  torch::save(net, w.string());
  torch::serialize::OutputArchive archive;
  opt.save(archive);
  archive.save_to(o.string());
  // The state names the files: it is replaced last (atomically), so a kill at any moment leaves
  // a consistent checkpoint.
  json prev;
  if (fs::exists(ck.state())) prev = read_json(ck.state());
  write_json(
      ck.state(),
      json{{"step", step}, {"model", w.filename().string()}, {"optimizer", o.filename().string()}});
  if (prev.is_object() && prev.contains("model")) {
    if (prev["model"] != w.filename().string())
      fs::remove(ck.dir / prev["model"].get<std::string>());
    if (prev["optimizer"] != o.filename().string())
      fs::remove(ck.dir / prev["optimizer"].get<std::string>());
  }
}

int load_checkpoint(const Checkpoint& ck, const std::shared_ptr<torch::nn::Module>& net,
                    torch::optim::Optimizer& opt) {
  const json st = read_json(ck.state());
  try {
    torch::load(net, (ck.dir / st.at("model").get<std::string>()).string());
    torch::serialize::InputArchive archive;
    archive.load_from((ck.dir / st.at("optimizer").get<std::string>()).string());
    opt.load(archive);
    return st.at("step").get<int>();
  } catch (const std::exception& e) {
    throw InputError(ck.state().string(), "",
                     std::string("cannot resume from the checkpoint: ") + first_line(e.what()));
  }
}

bool open_out_dir(const GoalNetTrainOptions& o, const Checkpoint& ck) {
  const bool resuming = o.resume && fs::exists(ck.state());
  if (!o.resume && fs::exists(o.out) && !fs::is_empty(o.out))
    throw UsageError(o.out.string() +
                     " is not empty: pass --resume to continue that training, "
                     "or choose another --out");
  fs::create_directories(o.out);
  return resuming;
}

void append_line(const fs::path& path, const json& j) {
  std::ofstream f(path, std::ios::app);
  f << j.dump() << "\n";
  if (!f) throw Error(path.string() + ": cannot append to the training log");
}

/// The log's lines up to (and including) `step`: a resumed run drops lines written after the
/// checkpoint it resumes from, so the log reads as an uninterrupted run.
void truncate_log(const fs::path& path, int step) {
  if (!fs::exists(path)) return;
  std::ifstream f(path);
  std::string line, kept;
  while (std::getline(f, line)) {
    try {
      const json j = json::parse(line);
      if (j.value("step", 0) <= step) kept += line + "\n";
    } catch (const json::exception&) {
      break;  // a half line from a kill
    }
  }
  write_file_atomic(path, kept);
}

void plot_log(const fs::path& log, const fs::path& stem, const std::string& title,
              const std::string& ylabel) {
  if (!gnuplot_available()) {
    log_warn("gnuplot not found: no loss curve drawn (" + stem.string() + ".png)");
    return;
  }
  LineChart c;
  c.title = title;
  c.xlabel = "step";
  c.ylabel = ylabel;
  LineSeries train{"train loss", {}, {}}, val{"validation loss", {}, {}};
  std::ifstream f(log);
  std::string line;
  while (std::getline(f, line)) {
    const json j = json::parse(line);
    c.x_labels.push_back(std::to_string(j.value("step", 0)));
    train.y.push_back(j.value("loss", std::nan("")));
    val.y.push_back(j.contains("val_loss") ? j["val_loss"].get<double>() : std::nan(""));
  }
  c.series = {train, val};
  if (!c.x_labels.empty()) plot_lines(c, stem);
}

void run_steps(TrainLoop& loop, int& step, int end, int round, const StepFn& train_step,
               const ValFn& validate, const std::shared_ptr<torch::nn::Module>& net,
               torch::optim::Optimizer& opt) {
  const GoalNetTrainOptions& o = loop.o;
  for (; step < end; ++step) {
    Rng rng(derive_seed(o.seed, static_cast<uint64_t>(step)));
    opt.zero_grad();
    auto loss = train_step(rng);
    loss.backward();
    opt.step();
    loop.interval_loss += loss.item<double>();
    ++loop.interval_n;
    const int done = step + 1;
    loop.progress.add(1, "loss " + std::to_string(loop.interval_loss / loop.interval_n));
    if (done % o.log_every == 0 || done == end) {
      const double mean = loop.interval_loss / loop.interval_n;
      json line{
          {"step", done},
          {"round", round},
          {"loss", mean},
          {"seconds",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - loop.t0).count()}};
      loop.last_loss = mean;
      if (done % o.val_every == 0 || done == o.steps) {
        const auto [vl, ve] = validate();
        line["val_loss"] = vl;
        line["val_error_m"] = ve;
      }
      append_line(loop.log, line);
      loop.interval_loss = 0.0;
      loop.interval_n = 0;
    }
    if (done % o.checkpoint_every == 0 || done == end) save_checkpoint(loop.ck, net, opt, done);
  }
}

GoalNetTrainResult finish_training(const TrainLoop& loop, int step, size_t train_samples,
                                   size_t val_samples, std::pair<double, double> validation) {
  GoalNetTrainResult res;
  res.steps = step;
  res.loss = loop.last_loss;
  res.train_samples = train_samples;
  res.val_samples = val_samples;
  res.val_loss = validation.first;
  res.val_error_m = validation.second;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop.t0).count();
  return res;
}

json model_card(const GoalNetTrainOptions& o, const GoalNetTrainResult& res, const json& rounds,
                const json& data_extra, const json& validation) {
  json data{{"episodes", o.episodes.string()},
            {"scenes_dir", o.scenes_dir.string()},
            {"train_samples", res.train_samples},
            {"val_samples", res.val_samples},
            {"record_every", o.record_every},
            {"max_episodes", o.max_episodes},
            {"augment", o.augment ? "the 8 symmetries of the square map" : "none"},
            {"rounds", rounds}};
  data.update(data_extra);
  return json{{"trained_by", "beyond train goal-net " + o.tool_version},
              {"data", data},
              {"steps", res.steps},
              {"seed", o.seed},
              {"threads", o.threads},
              {"wall_seconds_this_run", res.seconds},
              {"validation", validation},
              {"sensor", to_json(o.sensor)},
              {"body", o.agent.name}};
}

}  // namespace beyond
