// The ground-truth modules: perception "gt", depth "gt" and localisation "gt" pass the
// evaluator's readings through unchanged.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

namespace beyond {

SemanticPerception::~SemanticPerception() = default;
DepthPerception::~DepthPerception() = default;
Localiser::~Localiser() = default;

namespace {

class TrueSemantics : public SemanticPerception {
 public:
  explicit TrueSemantics(const NoParams&) {}
  void reset(uint64_t, int) override {}
  bool modifies() const override { return false; }
  void apply(Frame&) override {}
  SensorMask sensors() const override { return kSensorSemantic; }
};

class TrueDepth : public DepthPerception {
 public:
  explicit TrueDepth(const NoParams&) {}
  void reset(uint64_t, const SensorSpec&) override {}
  bool modifies() const override { return false; }
  void apply(Frame&) override {}
};

class TrueLocaliserModule : public TrueLocaliser {
 public:
  explicit TrueLocaliserModule(const NoParams&) {}
};

[[maybe_unused]] const bool kSemantics = register_module<SemanticPerception, TrueSemantics>(
    "gt", "ground-truth semantics: the rendered category image", no_params());
[[maybe_unused]] const bool kDepth = register_module<DepthPerception, TrueDepth>(
    "gt", "ground-truth depth: the rendered depth image", no_params());
[[maybe_unused]] const bool kPose = register_module<Localiser, TrueLocaliserModule>(
    "gt", "ground-truth pose: the GPS+Compass reading", no_params());

}  // namespace

}  // namespace beyond
