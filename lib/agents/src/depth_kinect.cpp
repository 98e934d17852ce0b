// Depth "kinect": Kinect-like axial noise growing with d^2, and dropout (modules.hpp).
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

const ParamTable<DepthNoise>& depth_noise_table() {
  static const ParamTable<DepthNoise> t =
      ParamTable<DepthNoise>()
          .number("sigma_coeff", &DepthNoise::sigma_coeff, 0, 0.1, "1/m",
                  "sigma = sigma_coeff * d^2 (Kinect v1 ~ 1.5e-3)")
          .number("dropout", &DepthNoise::dropout, 0, 1, "", "per-pixel probability of no return");
  return t;
}

void KinectDepth::reset(uint64_t seed, const SensorSpec& sensor) {
  sensor_ = sensor;
  rng_ = Rng(derive_seed(seed, "perception.depth"));
}

void KinectDepth::apply(Frame& f) {
  if (f.depth.empty()) return;
  const double lo = sensor_.min_depth, hi = sensor_.max_depth;
  const bool norm = sensor_.normalize_depth;
  const double span = hi - lo;
  const double eps = 1e-6 * std::max(1.0, hi);
  for (float& v : f.depth) {
    if (noise_.dropout > 0.0 && rng_.bernoulli(noise_.dropout)) {
      v = norm ? 0.f : static_cast<float>(lo);
      continue;
    }
    double d = norm ? lo + v * span : v;
    if (d <= lo + eps || d >= hi - eps) continue;  // clipped readings stay as they are
    d += rng_.normal(0.0, noise_.sigma_coeff * d * d);
    d = std::min(hi, std::max(lo, d));
    v = static_cast<float>(norm ? (d - lo) / span : d);
  }
}

namespace {
[[maybe_unused]] const bool kRegisteredDepthKinect = register_module<DepthPerception, KinectDepth>(
    "kinect", "Kinect-like depth noise (sigma ~ d^2) and dropout", depth_noise_table());
}  // namespace

}  // namespace beyond
