#include <beyond/agents/modules.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

TimedAgent::~TimedAgent() = default;

Perception::Perception(SemanticNoise semantic, DepthNoise depth)
    : semantic_(semantic), depth_(depth) {}

void Perception::reset(uint64_t seed, int num_labels, const SensorSpec& sensor) {
  num_labels_ = std::max(0, num_labels);
  sensor_ = sensor;
  semantic_rng_ = Rng(derive_seed(seed, "perception.semantic"));
  depth_rng_ = Rng(derive_seed(seed, "perception.depth"));
}

const Frame& Perception::perceive(const Frame& in) {
  if (!noisy()) return in;
  noisy_ = in;  // copies into the kept buffers (capacity reused)
  if (semantic_.enabled() && !noisy_.category.empty()) add_semantic_noise(noisy_);
  if (depth_.enabled && !noisy_.depth.empty()) add_depth_noise(noisy_);
  return noisy_;
}

void Perception::add_semantic_noise(Frame& f) {
  const size_t n = f.category.size();
  const bool have_ids = f.object_id.size() == n;
  // The visible instances, in id order (deterministic).
  ids_.clear();
  if (have_ids)
    for (size_t i = 0; i < n; ++i)
      if (f.category[i] >= 0 && f.object_id[i] > 0) ids_.push_back(f.object_id[i]);
  std::sort(ids_.begin(), ids_.end());
  ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
  // Decide each instance's fate: kKeep, -1 (missed) or a new label (confused).
  constexpr int32_t kKeep = -2;
  std::vector<int32_t> fate(ids_.size(), kKeep);
  std::vector<int32_t> label(ids_.size(), -1);
  for (size_t i = 0; i < n && have_ids; ++i) {
    if (f.category[i] < 0 || f.object_id[i] <= 0) continue;
    const size_t k = static_cast<size_t>(
        std::lower_bound(ids_.begin(), ids_.end(), f.object_id[i]) - ids_.begin());
    if (label[k] < 0) label[k] = f.category[i];
  }
  for (size_t k = 0; k < ids_.size(); ++k) {
    if (semantic_rng_.bernoulli(semantic_.miss_rate)) {
      fate[k] = -1;
    } else if (semantic_rng_.bernoulli(semantic_.confusion_rate) && num_labels_ > 1) {
      int32_t other =
          static_cast<int32_t>(semantic_rng_.below(static_cast<uint64_t>(num_labels_ - 1)));
      if (other >= label[k]) ++other;
      fate[k] = other;
    }
  }
  if (std::any_of(fate.begin(), fate.end(), [](int32_t v) { return v != kKeep; })) {
    for (size_t i = 0; i < n; ++i) {
      if (f.category[i] < 0 || f.object_id[i] <= 0) continue;
      const size_t k = static_cast<size_t>(
          std::lower_bound(ids_.begin(), ids_.end(), f.object_id[i]) - ids_.begin());
      if (fate[k] != kKeep) f.category[i] = fate[k];
    }
  }
  // One phantom detection per frame at most.
  if (num_labels_ > 0 && f.width > 0 && f.height > 0 &&
      semantic_rng_.bernoulli(semantic_.false_positive_rate)) {
    const int w =
        std::max(1, static_cast<int>(std::lround(semantic_rng_.uniform(0.10, 0.25) * f.width)));
    const int h =
        std::max(1, static_cast<int>(std::lround(semantic_rng_.uniform(0.10, 0.25) * f.height)));
    const int x0 = static_cast<int>(semantic_rng_.below(static_cast<uint64_t>(f.width - w + 1)));
    const int y0 = static_cast<int>(semantic_rng_.below(static_cast<uint64_t>(f.height - h + 1)));
    const int32_t lab =
        static_cast<int32_t>(semantic_rng_.below(static_cast<uint64_t>(num_labels_)));
    for (int r = y0; r < y0 + h; ++r)
      for (int c = x0; c < x0 + w; ++c) {
        const size_t i =
            static_cast<size_t>(r) * static_cast<size_t>(f.width) + static_cast<size_t>(c);
        if (f.category[i] < 0 && (!have_ids || f.object_id[i] <= 0)) f.category[i] = lab;
      }
  }
}

void Perception::add_depth_noise(Frame& f) {
  const double lo = sensor_.min_depth, hi = sensor_.max_depth;
  const bool norm = sensor_.normalize_depth;
  const double span = hi - lo;
  const double eps = 1e-6 * std::max(1.0, hi);
  for (float& v : f.depth) {
    if (depth_.dropout > 0.0 && depth_rng_.bernoulli(depth_.dropout)) {
      v = norm ? 0.f : static_cast<float>(lo);
      continue;
    }
    double d = norm ? lo + v * span : v;
    if (d <= lo + eps || d >= hi - eps) continue;  // clipped readings stay as they are
    d += depth_rng_.normal(0.0, depth_.sigma_coeff * d * d);
    d = std::min(hi, std::max(lo, d));
    v = static_cast<float>(norm ? (d - lo) / span : d);
  }
}

Localisation::Localisation(bool odometry, OdometryNoise noise)
    : odometry_(odometry), noise_(noise) {}

void Localisation::reset(uint64_t seed) {
  rng_ = Rng(derive_seed(seed, "localisation.odometry"));
  has_last_ = false;
  last_truth_ = estimate_ = EpisodicPose{};
}

EpisodicPose Localisation::update(const EpisodicPose& truth) {
  if (!odometry_) return truth;
  if (!has_last_) {
    has_last_ = true;
    last_truth_ = truth;
    estimate_ = truth;  // the start: (0, 0, 0, 0) for an evaluator reading
    return estimate_;
  }
  // The true motion in the previous body frame: rotate the start-frame offset by -yaw.
  const double dx = truth.x - last_truth_.x, dz = truth.z - last_truth_.z;
  const double c = std::cos(last_truth_.yaw), s = std::sin(last_truth_.yaw);
  double bx = dx * c - dz * s;
  double bz = dx * s + dz * c;
  double dyaw = wrap_angle(truth.yaw - last_truth_.yaw);
  const double t = std::hypot(bx, bz);
  if (t > 0.0) {
    bx += rng_.normal(0.0, noise_.sigma_per_m * t);
    bz += rng_.normal(0.0, noise_.sigma_per_m * t);
  }
  if (dyaw != 0.0) dyaw += rng_.normal(0.0, noise_.sigma_per_rad * std::abs(dyaw));
  // Back to the start frame with the estimated heading.
  const double ec = std::cos(estimate_.yaw), es = std::sin(estimate_.yaw);
  estimate_.x += bx * ec + bz * es;
  estimate_.z += -bx * es + bz * ec;
  estimate_.yaw = wrap_angle(estimate_.yaw + dyaw);
  estimate_.y = truth.y;
  last_truth_ = truth;
  return estimate_;
}

}  // namespace beyond
