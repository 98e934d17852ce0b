// Perception "noisy": missed, confused and phantom detections on the ground-truth semantics
// (modules.hpp).
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

const ParamTable<SemanticNoise>& semantic_noise_table() {
  static const ParamTable<SemanticNoise> t =
      ParamTable<SemanticNoise>()
          .number("miss_rate", &SemanticNoise::miss_rate, 0, 1, "",
                  "probability that a visible instance is missed, per frame")
          .number("false_positive_rate", &SemanticNoise::false_positive_rate, 0, 1, "",
                  "probability of a phantom detection, per frame")
          .number("confusion_rate", &SemanticNoise::confusion_rate, 0, 1, "",
                  "probability that a detected instance gets another label, per frame");
  return t;
}

void NoisySemantics::reset(uint64_t seed, int num_labels) {
  num_labels_ = std::max(0, num_labels);
  rng_ = Rng(derive_seed(seed, "perception.semantic"));
}

void NoisySemantics::apply(Frame& f) {
  if (f.category.empty()) return;
  const size_t n = f.category.size();
  const bool have_ids = f.object_id.size() == n;
  // The visible instances, in id order (deterministic).
  ids_.clear();
  if (have_ids)
    for (size_t i = 0; i < n; ++i)
      if (f.category[i] >= 0 && f.object_id[i] > 0) ids_.push_back(f.object_id[i]);
  std::sort(ids_.begin(), ids_.end());
  ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
  auto slot = [&](int32_t id) {
    return static_cast<size_t>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
  };
  // Decide each instance's fate: kKeep, -1 (missed) or a new label (confused).
  constexpr int32_t kKeep = -2;
  std::vector<int32_t> fate(ids_.size(), kKeep);
  std::vector<int32_t> label(ids_.size(), -1);
  for (size_t i = 0; i < n && have_ids; ++i) {
    if (f.category[i] < 0 || f.object_id[i] <= 0) continue;
    const size_t k = slot(f.object_id[i]);
    if (label[k] < 0) label[k] = f.category[i];
  }
  for (size_t k = 0; k < ids_.size(); ++k) {
    if (rng_.bernoulli(noise_.miss_rate)) {
      fate[k] = -1;
    } else if (rng_.bernoulli(noise_.confusion_rate) && num_labels_ > 1) {
      int32_t other = static_cast<int32_t>(rng_.below(static_cast<uint64_t>(num_labels_ - 1)));
      if (other >= label[k]) ++other;
      fate[k] = other;
    }
  }
  if (std::any_of(fate.begin(), fate.end(), [](int32_t v) { return v != kKeep; })) {
    for (size_t i = 0; i < n; ++i) {
      if (f.category[i] < 0 || f.object_id[i] <= 0) continue;
      const size_t k = slot(f.object_id[i]);
      if (fate[k] != kKeep) f.category[i] = fate[k];
    }
  }
  // One phantom detection per frame at most.
  if (num_labels_ > 0 && f.width > 0 && f.height > 0 &&
      rng_.bernoulli(noise_.false_positive_rate)) {
    const int w = std::max(1, static_cast<int>(std::lround(rng_.uniform(0.10, 0.25) * f.width)));
    const int h = std::max(1, static_cast<int>(std::lround(rng_.uniform(0.10, 0.25) * f.height)));
    const int x0 = static_cast<int>(rng_.below(static_cast<uint64_t>(f.width - w + 1)));
    const int y0 = static_cast<int>(rng_.below(static_cast<uint64_t>(f.height - h + 1)));
    const int32_t lab = static_cast<int32_t>(rng_.below(static_cast<uint64_t>(num_labels_)));
    for (int r = y0; r < y0 + h; ++r)
      for (int c = x0; c < x0 + w; ++c) {
        const size_t i =
            static_cast<size_t>(r) * static_cast<size_t>(f.width) + static_cast<size_t>(c);
        if (f.category[i] < 0 && (!have_ids || f.object_id[i] <= 0)) f.category[i] = lab;
      }
  }
}

namespace {
[[maybe_unused]] const bool kRegisteredPerceptionNoisy =
    register_module<SemanticPerception, NoisySemantics>(
        "noisy", "ground-truth semantics with missed, confused and phantom detections",
        semantic_noise_table());
}  // namespace

}  // namespace beyond
