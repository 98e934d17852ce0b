// The baseline agents of the thesis' tables: "random" (Habitat's RandomAgent), "forward-only",
// and "oracle" (the greedy geodesic follower to the nearest view point, privileged).
#include <beyond/agents/agent.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>

namespace beyond {

namespace {

class RandomAgent : public Agent {
 public:
  explicit RandomAgent(const NoParams&) {}
  void reset(const EpisodeInfo&, uint64_t seed) override { rng_ = Rng(seed); }
  Action act(const Observation&) override {
    return action_from_int(static_cast<int>(rng_.below(4)));
  }
  AgentNeeds needs() const override { return {kSensorNone, false, true}; }

 private:
  Rng rng_{0};
};

class ForwardOnlyAgent : public Agent {
 public:
  explicit ForwardOnlyAgent(const NoParams&) {}
  void reset(const EpisodeInfo&, uint64_t) override {}
  Action act(const Observation&) override { return Action::MoveForward; }
  AgentNeeds needs() const override { return {kSensorNone, false, false}; }
};

struct OracleConfig {
  int depth = 3;
};
const ParamTable<OracleConfig>& oracle_table() {
  static const ParamTable<OracleConfig> t = ParamTable<OracleConfig>().integer(
      "depth", &OracleConfig::depth, 1, 5, "actions", "actions searched ahead");
  return t;
}

class OracleAgent : public Agent {
 public:
  explicit OracleAgent(const OracleConfig& c) : depth_(c.depth) {}
  void reset(const EpisodeInfo&, uint64_t) override {}
  Action act(const Observation& obs) override {
    if (obs.privileged == nullptr) throw UsageError("oracle: no privileged handle was granted");
    return obs.privileged->best_next_action(depth_);
  }
  AgentNeeds needs() const override { return {kSensorNone, true, false}; }

 private:
  int depth_;
};

[[maybe_unused]] const bool kRandom = register_module<Agent, RandomAgent>(
    "random", "Habitat's RandomAgent: uniform over STOP and the three moves", no_params());
[[maybe_unused]] const bool kForward =
    register_module<Agent, ForwardOnlyAgent>("forward-only", "always MOVE_FORWARD", no_params());
[[maybe_unused]] const bool kOracle = register_module<Agent, OracleAgent>(
    "oracle",
    "privileged: the greedy geodesic follower to the nearest view point, STOP within the "
    "success distance",
    oracle_table());

}  // namespace

}  // namespace beyond
