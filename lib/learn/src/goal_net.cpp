// The goal network (goal_net.hpp) in libtorch: the module, its configs, save/load, prediction.
#include "goal_net_module.hpp"

#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace beyond {

namespace {

torch::nn::AnyModule make_norm(const std::string& kind, int c) {
  if (kind == "batch") return torch::nn::AnyModule(torch::nn::BatchNorm2d(c));
  int groups = std::min(8, c);
  while (c % groups != 0) --groups;
  return torch::nn::AnyModule(torch::nn::GroupNorm(groups, c));
}

}  // namespace

EncoderBlockImpl::EncoderBlockImpl(int in, int out, bool separable, const std::string& norm) {
  pointwise = register_module("pointwise",
                              torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1).bias(false)));
  spatial = register_module("spatial", torch::nn::Conv2d(torch::nn::Conv2dOptions(out, out, 3)
                                                             .stride(2)
                                                             .padding(1)
                                                             .groups(separable ? out : 1)
                                                             .bias(false)));
  normalise = make_norm(norm, out);
  register_module("norm", normalise.ptr());
}

torch::Tensor EncoderBlockImpl::forward(const torch::Tensor& x) {
  return normalise.forward(spatial(pointwise(torch::relu(x))));
}

GoalNetModuleImpl::GoalNetModuleImpl(const GoalNetConfig& c)
    : heatmap(c.heatmap()), classes(static_cast<int64_t>(c.classes.size())), size(c.input_size) {
  if (heatmap) {
    const auto& w = c.unet_widths;
    const int in = c.channels + 1;  // the map + the target class's channel
    int groups = std::min(8, w[0]);
    while (w[0] % groups != 0) --groups;
    stem = register_module(
        "stem", torch::nn::Sequential(
                    torch::nn::Conv2d(
                        torch::nn::Conv2dOptions(in, w[0], 3).stride(2).padding(1).bias(false)),
                    torch::nn::GroupNorm(groups, w[0]), torch::nn::ReLU()));
    down1 = register_module("down1", ConvStack(w[0], w[1], 1));
    down2 = register_module("down2", ConvStack(w[1], w[2], 2));
    down3 = register_module("down3", ConvStack(w[2], w[3], 2));
    down4 = register_module("down4", ConvStack(w[3], w[4], 2));
    up3 = register_module("up3", ConvStack(w[4] + w[3], w[3], 1));
    up2 = register_module("up2", ConvStack(w[3] + w[2], w[2], 1));
    up1 = register_module("up1", ConvStack(w[2] + w[1], w[1], 1));
    up0 = register_module("up0", ConvStack(w[1] + in, 8, 1));
    orientation = register_module("orientation", torch::nn::Linear(1, 8));
    embedding = register_module("embedding", torch::nn::Embedding(classes + 1, 8));
    context = register_module("context", torch::nn::Linear(16, w[4]));
    logits = register_module("logits", torch::nn::Conv2d(torch::nn::Conv2dOptions(8, 1, 1)));
    return;
  }
  for (int i = 0; i < 6; ++i)
    encoder->push_back(EncoderBlock(c.widths[static_cast<size_t>(i)],
                                    c.widths[static_cast<size_t>(i) + 1], c.separable, c.norm));
  register_module("encoder", encoder);
  orientation = register_module("orientation", torch::nn::Linear(1, 8));
  embedding = register_module("embedding",
                              torch::nn::Embedding(static_cast<int64_t>(c.classes.size()) + 1, 8));
  fc1 = register_module("fc1", torch::nn::Linear(c.encoder_features() + 16, c.hidden));
  fc2 = register_module("fc2", torch::nn::Linear(c.hidden, 2));
}

torch::Tensor GoalNetModuleImpl::heatmap_forward(const torch::Tensor& map, const torch::Tensor& yaw,
                                                 const torch::Tensor& cls) {
  namespace F = torch::nn::functional;
  const int64_t b = map.size(0), s = map.size(2);
  // The target class's channel (class i is map channel i; zero for a class the model lacks).
  const auto known = cls.lt(classes);
  const auto ch = cls.clamp_max(classes - 1).view({b, 1, 1, 1}).expand({b, 1, s, s});
  const auto target = map.gather(1, ch) * known.to(torch::kFloat32).view({b, 1, 1, 1});
  const auto x = torch::cat({map, target}, 1).contiguous(at::MemoryFormat::ChannelsLast);
  auto pool = [](const torch::Tensor& t) { return F::max_pool2d(t, F::MaxPool2dFuncOptions(2)); };
  auto up = [](const torch::Tensor& t) {
    return F::interpolate(t, F::InterpolateFuncOptions()
                                 .scale_factor(std::vector<double>{2.0, 2.0})
                                 .mode(torch::kNearest));
  };
  const auto e1 = down1(stem->forward(x));  // S/2
  const auto e2 = down2(pool(e1));          // S/4
  const auto e3 = down3(pool(e2));          // S/8
  auto e4 = down4(pool(e3));                // S/16
  const auto c = context(torch::cat({torch::relu(orientation(yaw)), embedding(cls)}, 1));
  e4 = e4 + c.view({b, -1, 1, 1});
  const auto d3 = up3(torch::cat({up(e4), e3}, 1));
  const auto d2 = up2(torch::cat({up(d3), e2}, 1));
  const auto d1 = up1(torch::cat({up(d2), e1}, 1));
  const auto d0 = up0(torch::cat({up(d1), x}, 1));
  return logits(d0).flatten(1);
}

torch::Tensor GoalNetModuleImpl::uv(const torch::Tensor& map, const torch::Tensor& yaw,
                                    const torch::Tensor& cls) {
  const auto out = forward(map, yaw, cls);
  return heatmap ? cell_uv(out) : out;
}

torch::Tensor GoalNetModuleImpl::cell_uv(const torch::Tensor& logits) const {
  const auto best = logits.argmax(1);
  const auto col = best.remainder(size).to(torch::kFloat32);
  const auto row = best.div(size, "floor").to(torch::kFloat32);
  return torch::stack({(col + 0.5) / size, (row + 0.5) / size}, 1);
}

torch::Tensor GoalNetModuleImpl::forward(const torch::Tensor& map, const torch::Tensor& yaw,
                                         const torch::Tensor& cls) {
  if (heatmap) return heatmap_forward(map, yaw, cls);
  auto h = encoder->forward(map).flatten(1);
  auto o = torch::relu(orientation(yaw));
  auto e = embedding(cls);
  return torch::sigmoid(fc2(torch::relu(fc1(torch::cat({h, o, e}, 1)))));
}

void pin_torch_threads_here() {
  // OpenMP's thread count is per calling thread: check this thread's, not torch's global one.
  if (omp_get_max_threads() != 1) at::set_num_threads(1);
}

GoalNet::GoalNet(const GoalNetConfig& config, uint64_t seed) {
  config.validate("goal-net config");
  impl_ = std::make_unique<Impl>();
  impl_->config = config;
  torch::manual_seed(seed);
  impl_->net = GoalNetModule(config);
  impl_->net->eval();
}

GoalNet::GoalNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GoalNet::~GoalNet() = default;
GoalNet::GoalNet(GoalNet&&) noexcept = default;
GoalNet& GoalNet::operator=(GoalNet&&) noexcept = default;

const GoalNetConfig& GoalNet::config() const {
  return impl_->config;
}

int GoalNet::class_index(const std::string& category) const {
  const auto& cl = impl_->config.classes;
  const auto it = std::find(cl.begin(), cl.end(), category);
  return static_cast<int>(it - cl.begin());
}

Vec2d GoalNet::predict(const MapInput& input, int class_index, double yaw) const {
  const GoalNetConfig& c = impl_->config;
  if (input.channels != c.channels || input.size != c.input_size)
    throw UsageError("goal-net \"" + c.name + "\": input of " + std::to_string(input.channels) +
                     "x" + std::to_string(input.size) + "^2, the model takes " +
                     std::to_string(c.channels) + "x" + std::to_string(c.input_size) + "^2");
  pin_torch_threads_here();
  c10::InferenceMode inference;
  // Channels-last: oneDNN's convolutions run about 3x faster on it than on NCHW here.
  auto x = torch::from_blob(const_cast<float*>(input.values.data()),
                            {1, c.channels, c.input_size, c.input_size}, torch::kFloat32)
               .contiguous(at::MemoryFormat::ChannelsLast);
  auto y = torch::full({1, 1}, static_cast<float>(yaw / kPi), torch::kFloat32);
  auto k = torch::full(
      {1},
      static_cast<int64_t>(std::clamp<int>(class_index, 0, static_cast<int>(c.classes.size()))),
      torch::kInt64);
  auto out = impl_->net->uv(x, y, k);
  auto a = out.accessor<float, 2>();
  return {a[0][0], a[0][1]};
}

Vec2d GoalNet::predict(const SemanticMap& map, const OccupancyMap& occupancy, int class_index,
                       double yaw) const {
  thread_local MapInput input;
  goal_net_input(impl_->config, map, occupancy, input);
  return predict(input, class_index, yaw);
}

std::vector<float> GoalNet::flat_parameters() const {
  std::vector<float> out;
  for (const auto& p : impl_->net->parameters()) {
    auto t = p.detach().contiguous().to(torch::kFloat32);
    out.insert(out.end(), t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  for (const auto& b : impl_->net->buffers()) {
    if (b.scalar_type() != torch::kFloat32) continue;
    auto t = b.detach().contiguous();
    out.insert(out.end(), t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  return out;
}

int64_t GoalNet::parameter_count() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

void GoalNet::save(const fs::path& model_dir, const json& card) const {
  json c = card;
  c["config"] = impl_->config.to_json();
  c["parameters"] = parameter_count();
  save_model_files(model_dir, "goal-net", c,
                   [&](const fs::path& p) { torch::save(impl_->net, p.string()); });
}

GoalNet GoalNet::load(const fs::path& model_dir) {
  const json card = read_model_card(model_dir, "goal-net");
  const fs::path card_path = model_card_path(model_dir);
  auto impl = std::make_unique<Impl>();
  impl->config = GoalNetConfig::from_json(card["config"], card_path.string());
  impl->net = GoalNetModule(impl->config);
  load_model_weights(model_dir, impl->config.name,
                     [&](const fs::path& p) { torch::load(impl->net, p.string()); });
  impl->net->eval();
  return GoalNet(std::move(impl));
}

void save_model_files(const fs::path& model_dir, const std::string& kind, const json& card,
                      const std::function<void(const fs::path&)>& write_weights) {
  fs::create_directories(model_dir);
  const fs::path model = model_dir / "model.pt";
  const fs::path tmp = model_dir / "model.pt.tmp.save";
  try {
    write_weights(tmp);
  } catch (const c10::Error& e) {
    throw Error(model.string() + ": cannot write the model: " + e.what_without_backtrace());
  }
  const std::string sha = sha256_file(tmp);
  fs::rename(tmp, model);
  json c = card;
  c["format"] = "beyond-model/1";
  c["kind"] = kind;
  c["model_file"] = "model.pt";
  c["sha256"] = sha;
  write_json(model_dir / kModelCardName, c);
  std::error_code ec;
  for (const char* old : {"model.json", "card.json"})  // the card's earlier names
    fs::remove(model_dir / old, ec);
}

fs::path model_card_path(const fs::path& model_dir) {
  const fs::path card = model_dir / kModelCardName;
  if (fs::exists(card)) return card;
  for (const char* old : {"model.json", "card.json"})
    if (fs::is_regular_file(model_dir / old)) return model_dir / old;
  return card;
}

json read_model_card(const fs::path& model_dir, const std::string& kind) {
  const fs::path card_path = model_card_path(model_dir);
  const fs::path model = model_dir / "model.pt";
  if (!fs::is_regular_file(card_path))
    throw InputError(card_path.string(), "",
                     "no model card (a model directory holds model.pt.json "
                     "and model.pt)");
  const json card = read_json(card_path);
  const JsonField fields(card, card_path.string());
  if (!card.is_object() || fields.get_or<std::string>("kind", "") != kind)
    throw InputError(card_path.string(), "kind", "not a " + kind + " model card");
  if (!card.contains("config")) throw InputError(card_path.string(), "config", "missing");
  if (!fs::is_regular_file(model)) throw InputError(model.string(), "", "missing model file");
  const std::string want = fields.get_or<std::string>("sha256", "");
  const std::string got = sha256_file(model);
  if (want != got)
    throw InputError(card_path.string(), "sha256",
                     "model.pt has sha256 " + got + ", the card says " + want);
  return card;
}

void load_model_weights(const fs::path& model_dir, const std::string& config_name,
                        const std::function<void(const fs::path&)>& read_weights) {
  const fs::path model = model_dir / "model.pt";
  try {
    read_weights(model);
  } catch (const c10::Error& e) {
    throw InputError(model.string(), "",
                     "cannot read the weights for config \"" + config_name +
                         "\": " + first_line(e.what_without_backtrace()));
  }
}

std::string first_line(const std::string& s) {
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

}  // namespace beyond
