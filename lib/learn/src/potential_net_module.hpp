#pragma once
// Internal: the torch modules of the potential head (potential_net.hpp).
#include <beyond/learn/potential_net.hpp>

#include <torch/torch.h>

namespace beyond {

/// 3x3 conv (no bias) -> GroupNorm -> ReLU, `n` times.
struct ConvStackImpl : torch::nn::Module {
  ConvStackImpl(int in, int out, int n);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Sequential body;
};
TORCH_MODULE(ConvStack);

struct PotentialUNetImpl : torch::nn::Module {
  explicit PotentialUNetImpl(const PotentialNetConfig& c);
  /// map [B, C, S, S] -> potentials [B, classes, S / 2, S / 2] in (0, 1).
  torch::Tensor forward(const torch::Tensor& map);
  ConvStack enc0{nullptr}, enc1{nullptr}, enc2{nullptr}, enc3{nullptr}, dec2{nullptr},
      dec1{nullptr};
  torch::nn::Conv2d head{nullptr};
};
TORCH_MODULE(PotentialUNet);

struct PotentialNet::Impl {
  PotentialNetConfig config;
  PotentialUNet net{nullptr};
};

}  // namespace beyond
