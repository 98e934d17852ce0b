// An agent of one's own, registered with beyond's registry and evaluated by beyond's
// evaluator, from outside the beyond repository (see CMakeLists.txt beside this file).
//   custom_agent EPISODES SCENES_DIR OUT_DIR
// EPISODES is an ObjectNav set (beyond gen-episodes); the results land in OUT_DIR like any
// `beyond eval` run, so `beyond report` reads them.
#include <beyond/agents/agent.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>
#include <beyond/eval/runner.hpp>

#include <cstdio>
#include <iostream>

namespace {

/// Walks straight and turns left every `period`-th step (a zig-zag explorer); never STOPs.
struct ZigZagConfig {
  int period = 4;  ///< steps
};
const beyond::ParamTable<ZigZagConfig>& zigzag_table() {
  static const beyond::ParamTable<ZigZagConfig> t = beyond::ParamTable<ZigZagConfig>().integer(
      "period", &ZigZagConfig::period, 1, 100, "steps", "turn left every period-th step");
  return t;
}

class ZigZag : public beyond::Agent {
 public:
  explicit ZigZag(const ZigZagConfig& c) : period_(c.period) {}
  void reset(const beyond::EpisodeInfo&, uint64_t) override {}
  beyond::Action act(const beyond::Observation& obs) override {
    return (obs.step + 1) % period_ == 0 ? beyond::Action::TurnLeft : beyond::Action::MoveForward;
  }
  beyond::AgentNeeds needs() const override { return {beyond::kSensorDepth, false, false}; }

 private:
  int period_;
};

[[maybe_unused]] const bool kRegistered = beyond::register_module<beyond::Agent, ZigZag>(
    "zigzag", "forward, a left turn every period-th step", zigzag_table());

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: custom_agent EPISODES SCENES_DIR OUT_DIR\n");
    return 2;
  }
  try {
    beyond::EvalOptions o;
    o.episodes = argv[1];
    o.scenes_dir = argv[2];
    o.out_dir = argv[3];
    o.pipeline = beyond::pipeline_from_json(
        {{"agent", "zigzag"}, {"params", {{"period", 5}}}, {"description", "example"}}, "zigzag");
    o.cache_dir.clear();
    o.progress = false;
    const beyond::EvalSummary s = beyond::run_eval(o);
    std::cout << s.table() << s.ran << " episode(s) -> " << argv[3] << "/results.jsonl\n";
    return s.ran > 0 ? 0 : 3;
  } catch (const beyond::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  }
}
