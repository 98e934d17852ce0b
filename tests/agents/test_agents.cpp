#include <beyond/agents/agent.hpp>
#include <beyond/core/error.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <set>

using namespace beyond;

namespace {

std::vector<Action> run_actions(Agent& agent, uint64_t seed, int n) {
  EpisodeInfo info;
  info.target_category = "chair";
  info.sensor = sensor_preset("fast");
  agent.reset(info, seed);
  std::vector<Action> out;
  Frame frame;
  for (int i = 0; i < n; ++i) {
    Observation obs;
    obs.frame = &frame;
    obs.step = i;
    out.push_back(agent.act(obs));
  }
  return out;
}

fs::path write_preset(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("beyond_agents_" + std::to_string(::getpid()) + "_" + name + ".json");
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(RandomAgent, UsesTheFourActionsAndIsSeeded) {
  auto a = make_agent(resolve_pipeline("random"));
  const auto x = run_actions(*a, 11, 400);
  std::set<Action> seen(x.begin(), x.end());
  EXPECT_EQ(seen, (std::set<Action>{Action::Stop, Action::MoveForward, Action::TurnLeft,
                                    Action::TurnRight}));
  // Each of the 4 actions about a quarter of the time.
  for (Action act : seen) {
    const auto n = std::count(x.begin(), x.end(), act);
    EXPECT_GT(n, 60);
    EXPECT_LT(n, 140);
  }
  EXPECT_EQ(run_actions(*a, 11, 400), x);  // same seed, same actions (after a reset)
  EXPECT_NE(run_actions(*a, 12, 400), x);
}

TEST(ForwardOnlyAgent, AlwaysMovesForward) {
  auto a = make_agent(resolve_pipeline("forward-only"));
  for (Action act : run_actions(*a, 3, 50)) EXPECT_EQ(act, Action::MoveForward);
}

TEST(Pipeline, OracleNeedsThePrivilegedHandle) {
  const PipelinePreset named = resolve_pipeline("oracle");
  EXPECT_TRUE(named.privileged);
  EXPECT_TRUE(make_agent(named)->needs_privileged());
  const fs::path p = write_preset("noprivilege", R"({"agent": "oracle", "privileged": false})");
  const PipelinePreset preset = resolve_pipeline(p.string());
  EXPECT_FALSE(preset.privileged);
  EXPECT_THROW(make_agent(preset), UsageError);
  fs::remove(p);
}

TEST(Pipeline, PresetFileIsCheckedStrictly) {
  const fs::path ok =
      write_preset("ok", R"({"agent": "oracle", "privileged": true, "params": {"depth": 2}})");
  const PipelinePreset p = resolve_pipeline(ok.string());
  EXPECT_EQ(p.agent, "oracle");
  EXPECT_TRUE(p.privileged);
  EXPECT_NO_THROW(make_agent(p));

  const fs::path bad_key = write_preset("badkey", R"({"agent": "random", "colour": 1})");
  try {
    resolve_pipeline(bad_key.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "colour");
  }
  const fs::path bad_param = write_preset("badparam", R"({"agent": "random", "params": {"x": 1}})");
  try {
    make_agent(resolve_pipeline(bad_param.string()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "params.x");
  }
  const fs::path bad_agent = write_preset("badagent", R"({"agent": "nobody"})");
  EXPECT_THROW(resolve_pipeline(bad_agent.string()), InputError);
  EXPECT_THROW(resolve_pipeline("no-such-pipeline"), UsageError);
  for (const auto& f : {ok, bad_key, bad_param, bad_agent}) fs::remove(f);
}
