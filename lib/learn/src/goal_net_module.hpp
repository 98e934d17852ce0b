#pragma once
// Internal: the torch modules of the goal network (only lib/learn/src includes torch).
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/model_card.hpp>

#include "potential_net_module.hpp"

#include <torch/torch.h>

#include <functional>
#include <string>

namespace beyond {

struct EncoderBlockImpl : torch::nn::Module {
  EncoderBlockImpl(int in, int out, bool separable, const std::string& norm);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d pointwise{nullptr}, spatial{nullptr};
  torch::nn::AnyModule normalise;
};
TORCH_MODULE(EncoderBlock);

struct GoalNetModuleImpl : torch::nn::Module {
  explicit GoalNetModuleImpl(const GoalNetConfig& c);
  /// map [B, C, S, S] float, yaw [B, 1] float, cls [B] int64 -> head "regression": [B, 2] in
  /// (0, 1); head "heatmap": [B, S * S] logits, cell row * S + col.
  torch::Tensor forward(const torch::Tensor& map, const torch::Tensor& yaw,
                        const torch::Tensor& cls);
  /// The goal (u, v) [B, 2]: forward() for "regression", the highest logit's cell centre for
  /// "heatmap".
  torch::Tensor uv(const torch::Tensor& map, const torch::Tensor& yaw, const torch::Tensor& cls);
  /// The heatmap head's goal (u, v) [B, 2] from its logits [B, S * S]: the highest one's cell
  /// centre.
  torch::Tensor cell_uv(const torch::Tensor& logits) const;

  bool heatmap = false;
  int64_t classes = 0, size = 0;
  torch::nn::Sequential encoder;
  torch::nn::Linear orientation{nullptr}, fc1{nullptr}, fc2{nullptr};
  torch::nn::Embedding embedding{nullptr};
  // The heatmap head's UNet.
  torch::nn::Sequential stem{nullptr};
  ConvStack down1{nullptr}, down2{nullptr}, down3{nullptr}, down4{nullptr}, up3{nullptr},
      up2{nullptr}, up1{nullptr}, up0{nullptr};
  torch::nn::Linear context{nullptr};
  torch::nn::Conv2d logits{nullptr};

 private:
  torch::Tensor heatmap_forward(const torch::Tensor& map, const torch::Tensor& yaw,
                                const torch::Tensor& cls);
};
TORCH_MODULE(GoalNetModule);

struct GoalNet::Impl {
  GoalNetConfig config;
  GoalNetModule net{nullptr};
};

/// at::set_num_threads(1) once on the calling thread (inference inside evaluation workers).
void pin_torch_threads_here();
/// The first line of a (torch) message.
std::string first_line(const std::string& s);

/// A model directory's files: model.pt written by `write_weights` (to a temporary name, then
/// renamed) and model.pt.json = `card` + format, kind, model_file and the sha256 of model.pt.
void save_model_files(const fs::path& model_dir, const std::string& kind, const json& card,
                      const std::function<void(const fs::path&)>& write_weights);
/// `read_weights`(MODEL_DIR/model.pt); a torch error becomes an InputError naming the file.
void load_model_weights(const fs::path& model_dir, const std::string& config_name,
                        const std::function<void(const fs::path&)>& read_weights);

}  // namespace beyond
