// Unit tests of the modular pipelines: presets and their extension, temporal consistency, noise
// models, odometry, and which privileged data the agents may touch.
#include <beyond/agents/external.hpp>
#include <beyond/agents/modular_agent.hpp>
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "../common/frames.hpp"

using namespace beyond;

namespace {

/// A preset file's content: {"agent": agent, "params": params, "privileged": privileged}.
PipelinePreset preset(const std::string& agent, const json& params, bool privileged = false) {
  return pipeline_from_json({{"agent", agent}, {"params", params}, {"privileged", privileged}},
                            "test.json");
}

std::string field_of(const PipelinePreset& p) {
  try {
    make_agent(p);
  } catch (const InputError& e) {
    return e.field();
  }
  return "<no InputError>";
}

std::unique_ptr<ModularAgent> modular(const PipelinePreset& p) {
  std::unique_ptr<Agent> a = make_agent(p);
  auto* m = dynamic_cast<ModularAgent*>(a.get());
  if (m == nullptr) return nullptr;
  a.release();
  return std::unique_ptr<ModularAgent>(m);
}

}  // namespace

TEST(PipelinePresets, NamedPresetsResolve) {
  const PipelinePreset bo = resolve_pipeline("beyond-oracle");
  EXPECT_TRUE(bo.privileged);
  EXPECT_EQ(bo.agent, "modular");
  auto a = make_agent(bo);
  EXPECT_TRUE(a->needs_privileged());
  const PipelinePreset fr = resolve_pipeline("frontier");
  EXPECT_FALSE(fr.privileged);
  auto f = make_agent(fr);
  EXPECT_FALSE(f->needs_privileged());
  EXPECT_EQ(f->needs().sensors, kSensorDepth | kSensorSemantic);
  EXPECT_EQ(fr.params["navigation"]["type"], "planner");
  EXPECT_EQ(fr.params["goal_selector"]["type"], "nearest-target");
  EXPECT_EQ(bo.params["navigation"]["type"], "oracle-follower");
  EXPECT_EQ(bo.params["temporal_consistency"]["period"], 8);
  // Every built-in preset is a file of lib/agents/presets/ and builds an agent.
  for (const std::string& name : builtin_pipelines()) {
    EXPECT_TRUE(fs::exists(fs::path(BEYOND_SOURCE_DIR) / "lib/agents/presets" / (name + ".json")))
        << name;
    const PipelinePreset p = resolve_pipeline(name);
    EXPECT_NO_THROW(make_agent(p)) << name;
    // The file itself, read as a user's file, gives the same preset.
    const fs::path file = fs::path(BEYOND_SOURCE_DIR) / "lib/agents/presets" / (name + ".json");
    EXPECT_EQ(to_json(resolve_pipeline(file.string())), to_json(p)) << name;
  }
  // A preset extending beyond-oracle must grant the handle itself: it is never inherited.
  EXPECT_THROW(make_agent(preset("beyond-oracle", json::object(), false)), UsageError);
  EXPECT_NO_THROW(make_agent(preset("beyond-oracle", json::object(), true)));
}

TEST(PipelinePresets, ModulesAndParametersAreValidated) {
  EXPECT_EQ(field_of(preset("frontier", {{"perception", "magic"}})), "params.perception");
  EXPECT_EQ(field_of(preset("frontier", {{"colour", 1}})), "params.colour");
  EXPECT_EQ(field_of(preset("frontier", {{"perception", {{"type", "noisy"}, {"miss_rate", 1.5}}}})),
            "params.perception.miss_rate");
  EXPECT_EQ(field_of(preset("frontier", {{"perception", {{"type", "noisy"}, {"bogus", 0.1}}}})),
            "params.perception.bogus");
  EXPECT_EQ(field_of(preset("frontier", {{"depth", {{"type", "kinect"}, {"dropout", -0.1}}}})),
            "params.depth.dropout");
  EXPECT_EQ(
      field_of(preset("frontier", {{"localisation", {{"type", "odometry"}, {"sigma_per_m", 2}}}})),
      "params.localisation.sigma_per_m");
  // A preset of the first format set the STOP distance at the top level: it reaches the goal
  // selector that owns the rule now.
  EXPECT_EQ(field_of(preset("frontier", {{"stop_distance", 0}})),
            "params.goal_selector.stop_distance");
  EXPECT_EQ(preset("frontier", {{"stop_distance", 0.5}}).params["goal_selector"]["stop_distance"],
            0.5);
  EXPECT_EQ(field_of(preset("frontier", {{"temporal_consistency", {{"period", 0}}}})),
            "params.temporal_consistency.period");
  EXPECT_EQ(field_of(preset("frontier", {{"goal_selector", "network"}})), "params.goal_selector");
  // Incompatible modules: goal selection and navigation without a map.
  EXPECT_EQ(field_of(preset("frontier", {{"map", "none"}})), "params.goal_selector");
  EXPECT_EQ(field_of(preset("beyond-oracle", {{"map", "none"}}, true)), "params.goal_selector");
  EXPECT_EQ(field_of(preset("frontier", {{"map", {{"size", 4}}}})), "params.map.size");
  EXPECT_EQ(field_of(preset("modular", {{"navigation", {{"planner", "astar"}}}})),
            "params.navigation.type");  // no base to inherit the type from
  // A valid composition.
  const PipelinePreset ok =
      preset("frontier", {{"perception",
                           {{"type", "noisy"},
                            {"miss_rate", 0.2},
                            {"false_positive_rate", 0.05},
                            {"confusion_rate", 0.1}}},
                          {"depth", {{"type", "kinect"}, {"dropout", 0.01}}},
                          {"localisation", "odometry"},
                          {"goal_selector", {{"type", "nearest-target"}, {"frontier", "largest"}}},
                          {"navigation", {{"type", "planner"}, {"planner", "astar"}}}});
  EXPECT_NO_THROW(make_agent(ok));
  EXPECT_EQ(ok.params["perception"]["miss_rate"], 0.2);
  EXPECT_EQ(ok.params["goal_selector"]["frontier"], "largest");
  EXPECT_EQ(ok.params["goal_selector"]["stop_distance"], 0.7);  // kept from frontier
  EXPECT_EQ(ok.params["navigation"]["inflation"], 0.18);        // likewise
  // A resolved preset written back out reads as the same preset.
  EXPECT_EQ(to_json(pipeline_from_json(to_json(ok), "again.json")), to_json(ok));
}

TEST(PipelinePresets, RegistryListsEveryRoleAndItsParameters) {
  std::map<std::string, std::set<std::string>> by_role;
  for (const ModuleInfo* m : registered_modules()) by_role[m->role].insert(m->name);
  const std::map<std::string, std::set<std::string>> expected = {
      {"agent", {"external", "forward-only", "modular", "oracle", "random"}},
      {"perception", {"gt", "noisy"}},
      {"depth", {"gt", "kinect"}},
      {"localisation", {"gt", "odometry"}},
      {"map", {"none", "occupancy", "semantic-occupancy"}},
      {"goal_selector", {"nearest-target", "point-goal"}},
      {"navigation", {"oracle-follower", "planner", "point-planner"}},
      {"recovery", {"none", "thesis"}}};
  EXPECT_EQ(by_role, expected);
  const ModuleInfo* planner = find_module("navigation", "planner");
  ASSERT_NE(planner, nullptr);
  const auto params = planner->describe(json::object(), "x", "params.navigation.");
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].key, "planner");
  EXPECT_EQ(params[0].default_value, "fmm");
  EXPECT_EQ(params[1].key, "inflation");
  EXPECT_EQ(params[1].range, "[0, 1]");
  EXPECT_EQ(params[1].unit, "m");
}

TEST(TemporalConsistency, ReplacesTheGoalEveryPeriodAndWhenNear) {
  TemporalConsistency tc(8);
  const Vec2d far(100, 100);
  // t = 0: the first prediction is the goal.
  EXPECT_EQ(tc.update(0, {1, 0}, far, 0.1), Vec2d(1, 0));
  EXPECT_TRUE(tc.replaced());
  // t = 1..7: predictions are recorded, the goal stays.
  for (int t = 1; t < 8; ++t) {
    EXPECT_EQ(tc.update(t, {static_cast<double>(t + 1), 0}, far, 0.1), Vec2d(1, 0)) << t;
    EXPECT_FALSE(tc.replaced());
  }
  // t = 8: the mean of the 9 predictions 1..9 = 5.
  EXPECT_EQ(tc.update(8, {9, 0}, far, 0.1), Vec2d(5, 0));
  EXPECT_TRUE(tc.replaced());
  // t = 9: within the success distance of the goal (5, 0): replaced by the mean of 1..10 = 5.5.
  EXPECT_EQ(tc.update(9, {10, 0}, Vec2d(5.05, 0), 0.1), Vec2d(5.5, 0));
  EXPECT_TRUE(tc.replaced());
  // t = 10: not near (0.2 away), not periodic: kept.
  EXPECT_EQ(tc.update(10, {11, 0}, Vec2d(5.7, 0), 0.1), Vec2d(5.5, 0));
  EXPECT_FALSE(tc.replaced());
  EXPECT_EQ(tc.predictions(), 11u);
  // t = 16: mean over all predictions, in both coordinates.
  for (int t = 11; t < 16; ++t) tc.update(t, {0, 0}, far, 0.1);
  const Vec2d g = tc.update(16, {0, 34}, far, 0.1);
  EXPECT_NEAR(g.x(), 66.0 / 17.0, 1e-12);
  EXPECT_NEAR(g.y(), 34.0 / 17.0, 1e-12);
  tc.reset();
  EXPECT_FALSE(tc.goal().has_value());
}

namespace {

/// A frame of `k` objects side by side in its bottom 8 rows (ids 1..k, category = id % labels),
/// background (id 0, category -1) above.
Frame object_frame(int k, int labels, float depth = 3.f) {
  Frame f;
  f.width = 8 * k;
  f.height = 64;
  f.depth.assign(f.num_pixels(), depth);
  f.object_id.assign(f.num_pixels(), 0);
  f.category.assign(f.num_pixels(), -1);
  for (int r = 56; r < 64; ++r)
    for (int c = 0; c < f.width; ++c) {
      const size_t i = static_cast<size_t>(r * f.width + c);
      f.object_id[i] = c / 8 + 1;
      f.category[i] = (c / 8 + 1) % labels;
    }
  return f;
}

}  // namespace

TEST(Perception, SemanticNoiseRatesMatch) {
  SemanticNoise n;
  n.miss_rate = 0.2;
  n.confusion_rate = 0.1;
  n.false_positive_rate = 0.3;
  NoisySemantics p(n);
  const int labels = 10, k = 10;
  p.reset(7, labels);
  const Frame in = object_frame(k, labels);
  Frame out;
  int instances = 0, missed = 0, detected = 0, confused = 0, fp_frames = 0;
  const int frames = 4000;
  for (int it = 0; it < frames; ++it) {
    out = in;
    p.apply(out);
    for (int o = 0; o < k; ++o) {
      // Pixel (60, 8 o + 3) belongs to object o + 1 (rows 56..63 are objects).
      const size_t i = static_cast<size_t>(60 * in.width + 8 * o + 3);
      ++instances;
      // An instance's pixels share one fate.
      for (int c = 8 * o; c < 8 * o + 8; ++c)
        ASSERT_EQ(out.category[static_cast<size_t>(60 * in.width + c)], out.category[i]);
      if (out.category[i] == -1) {
        ++missed;
      } else {
        ++detected;
        if (out.category[i] != in.category[i]) ++confused;
      }
    }
    bool fp = false;
    for (size_t i = 0; i < static_cast<size_t>(56 * in.width); ++i) fp |= out.category[i] >= 0;
    fp_frames += fp;
  }
  // Binomial standard errors are < 0.007 here; 4 sigma tolerances.
  EXPECT_NEAR(static_cast<double>(missed) / instances, 0.2, 0.025);
  EXPECT_NEAR(static_cast<double>(confused) / detected, 0.1, 0.02);
  // A phantom rectangle paints background pixels only; one falling entirely on the object rows
  // (56..63, rare with 6-16 row rectangles) leaves no trace, so the observed rate may be a
  // little lower, never higher.
  const double fp_rate = static_cast<double>(fp_frames) / frames;
  EXPECT_LE(fp_rate, 0.3 + 0.03);
  EXPECT_GE(fp_rate, 0.3 * 0.95 - 0.03);
  // Ground truth is untouched without noise; the same seed gives the same noise.
  EXPECT_FALSE(NoisySemantics(SemanticNoise{}).modifies());
  EXPECT_TRUE(p.modifies());
  NoisySemantics a(n), b(n);
  a.reset(3, labels);
  b.reset(3, labels);
  Frame fa = in, fb = in;
  a.apply(fa);
  b.apply(fb);
  EXPECT_EQ(fa.category, fb.category);
}

TEST(Perception, KinectDepthSigmaAndDropoutMatch) {
  DepthNoise d;
  d.sigma_coeff = 0.004;
  d.dropout = 0.05;
  KinectDepth p(d);
  SensorSpec spec;  // 0.5 - 5.0 m, metres
  p.reset(11, spec);
  for (float depth : {1.5f, 3.f}) {
    const Frame in = object_frame(16, 2, depth);
    double sum = 0, sum2 = 0;
    long n = 0, dropped = 0, total = 0;
    for (int it = 0; it < 20; ++it) {
      Frame out = in;
      p.apply(out);
      for (float v : out.depth) {
        ++total;
        if (v == static_cast<float>(spec.min_depth)) {
          ++dropped;
          continue;
        }
        sum += v - depth;
        sum2 += (v - depth) * (v - depth);
        ++n;
      }
    }
    const double sigma = 0.004 * depth * depth;
    const double mean = sum / n;
    EXPECT_NEAR(mean, 0.0, 4 * sigma / std::sqrt(static_cast<double>(n)));
    EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), sigma, 0.03 * sigma) << depth;
    EXPECT_NEAR(static_cast<double>(dropped) / total, 0.05, 0.005) << depth;
  }
  // Normalised depth: the noise is applied in metres and written back normalised.
  spec.normalize_depth = true;
  DepthNoise only_sigma = d;
  only_sigma.dropout = 0;
  KinectDepth q(only_sigma);
  q.reset(5, spec);
  const float v = static_cast<float>((3.0 - 0.5) / 4.5);
  Frame out = object_frame(16, 2, v);
  double sum2 = 0;
  q.apply(out);
  for (float x : out.depth) sum2 += std::pow((x - v) * 4.5, 2);
  EXPECT_NEAR(std::sqrt(sum2 / out.depth.size()), 0.004 * 9, 0.1 * 0.004 * 9);
}

TEST(Localisation, GroundTruthPassesThrough) {
  TrueLocaliser gt;
  gt.reset(1);
  const EpisodicPose p{1.0, 0.0, -2.0, 0.5};
  const EpisodicPose e = gt.update(p);
  EXPECT_EQ(e.x, 1.0);
  EXPECT_EQ(e.z, -2.0);
  EXPECT_EQ(e.yaw, 0.5);
}

TEST(Localisation, NoiselessOdometryIntegratesTheTruePath) {
  OdometryLocaliser odo(OdometryNoise{0.0, 0.0});
  odo.reset(1);
  EpisodicPose truth;
  odo.update(truth);
  // Forward along the heading, turns in between.
  for (int i = 0; i < 40; ++i) {
    if (i % 5 == 4) {
      truth.yaw = wrap_angle(truth.yaw + 0.5235987755982988);
    } else {
      truth.x += -std::sin(truth.yaw) * 0.25;
      truth.z += -std::cos(truth.yaw) * 0.25;
    }
    const EpisodicPose e = odo.update(truth);
    EXPECT_NEAR(e.x, truth.x, 1e-9);
    EXPECT_NEAR(e.z, truth.z, 1e-9);
    EXPECT_NEAR(e.yaw, truth.yaw, 1e-9);
  }
}

TEST(Localisation, OdometryDriftGrowsLikeARandomWalk) {
  const OdometryNoise noise{0.05, 0.1};
  const int runs = 2000, steps = 40;
  double ex2 = 0, ez2 = 0, eyaw2 = 0, ex = 0;
  double tyaw2 = 0;
  for (int r = 0; r < runs; ++r) {
    // Straight ahead: only translation noise.
    OdometryLocaliser odo(noise);
    odo.reset(derive_seed(99, static_cast<uint64_t>(r)));
    EpisodicPose truth;
    odo.update(truth);
    EpisodicPose e;
    for (int i = 0; i < steps; ++i) {
      truth.z -= 0.25;
      e = odo.update(truth);
    }
    ex += e.x - truth.x;
    ex2 += std::pow(e.x - truth.x, 2);
    ez2 += std::pow(e.z - truth.z, 2);
    eyaw2 += std::pow(e.yaw, 2);
    // Turning in place: only rotation noise.
    OdometryLocaliser turn(noise);
    turn.reset(derive_seed(7, static_cast<uint64_t>(r)));
    EpisodicPose t2;
    turn.update(t2);
    EpisodicPose et;
    for (int i = 0; i < 12; ++i) {
      t2.yaw = wrap_angle(t2.yaw + 0.5235987755982988);
      et = turn.update(t2);
    }
    tyaw2 += std::pow(wrap_angle(et.yaw - t2.yaw), 2);
  }
  // Per step the body-frame error has sigma 0.05 * 0.25 on each axis; independent steps:
  // std after n steps = 0.0125 sqrt(n) (lateral), the same along the path.
  const double expect = 0.05 * 0.25 * std::sqrt(static_cast<double>(steps));
  EXPECT_NEAR(ex / runs, 0.0, 4 * expect / std::sqrt(static_cast<double>(runs)));
  EXPECT_NEAR(std::sqrt(ex2 / runs), expect, 0.06 * expect);
  EXPECT_NEAR(std::sqrt(ez2 / runs), expect, 0.06 * expect);
  EXPECT_EQ(eyaw2, 0.0);  // no rotation commanded, none estimated
  // 12 turns of 30 degrees: sigma 0.1 * 0.5236 each, sqrt(12) of them.
  const double yaw_expect = 0.1 * 0.5235987755982988 * std::sqrt(12.0);
  EXPECT_NEAR(std::sqrt(tyaw2 / runs), yaw_expect, 0.06 * yaw_expect);
}

namespace {

/// A flat, open, obstacle-free world for the navigation oracle, recording every call.
class SpyOracle : public NavigationOracle {
 public:
  mutable std::map<std::string, int> calls;
  AgentState start_state;
  std::optional<double> path_distance(const Vec3f& a, const Vec3f& b) const override {
    ++calls["path_distance"];
    return static_cast<double>((a - b).norm());
  }
  AgentState simulate(const AgentState& s, Action a) const override {
    ++calls["simulate"];
    AgentState o = s;
    if (a == Action::MoveForward) o.position += (0.25 * s.forward()).cast<float>();
    if (a == Action::TurnLeft) o.yaw = wrap_angle(s.yaw + 0.5235987755982988);
    if (a == Action::TurnRight) o.yaw = wrap_angle(s.yaw - 0.5235987755982988);
    return o;
  }
  bool is_navigable(const Vec3f&) const override {
    ++calls["is_navigable"];
    return true;
  }
  const AgentState& start() const override {
    ++calls["start"];
    return start_state;
  }
};

}  // namespace

TEST(PipelinePrivileges, FrontierNeverReadsPrivilegedData) {
  auto agent = modular(resolve_pipeline("frontier"));
  ASSERT_TRUE(agent);
  EXPECT_FALSE(agent->needs_privileged());
  EpisodeInfo info;
  info.target_category = "chair";
  info.sensor = sensor_preset("fast");
  const std::vector<std::string> labels = {"bed", "chair"};
  info.semantic_labels = &labels;
  info.target_labels = {0, 1};
  agent->reset(info, 3);
  const Frame f = test::far_frame(info.sensor);
  SpyOracle spy;
  EpisodicPose pose;
  for (int t = 0; t < 40; ++t) {
    Observation obs;
    obs.frame = &f;
    obs.step = t;
    obs.gps_compass = pose;
    obs.privileged = nullptr;
    const Action a = t % 2 ? agent->act(obs) : agent->act_with(obs, &spy);
    EXPECT_NE(a, Action::Stop);  // nothing seen: it explores
    if (a == Action::MoveForward) {
      pose.x += -std::sin(pose.yaw) * 0.25;
      pose.z += -std::cos(pose.yaw) * 0.25;
    } else if (a == Action::TurnLeft) {
      pose.yaw = wrap_angle(pose.yaw + 0.5235987755982988);
    } else if (a == Action::TurnRight) {
      pose.yaw = wrap_angle(pose.yaw - 0.5235987755982988);
    }
  }
  EXPECT_TRUE(spy.calls.empty());
}

TEST(PipelinePrivileges, BeyondOracleStopsAtANonNavigableGoal) {
  class NowhereOracle : public SpyOracle {
   public:
    bool is_navigable(const Vec3f&) const override { return false; }
  };
  auto agent = modular(resolve_pipeline("beyond-oracle"));
  ASSERT_TRUE(agent);
  EpisodeInfo info;
  info.sensor = sensor_preset("fast");
  agent->reset(info, 3);
  const Frame f = test::far_frame(info.sensor);
  NowhereOracle o;
  Observation obs;
  obs.frame = &f;
  EXPECT_EQ(agent->act_with(obs, &o), Action::Stop);
  EXPECT_EQ(agent->stop_reason(), StopReason::kNonNavigableGoal);
}

TEST(PipelinePrivileges, NearestNavigableFollowerTurnsInsteadOfStoppingWhenNothingIsNavigable) {
  class NowhereOracle : public SpyOracle {
   public:
    bool is_navigable(const Vec3f&) const override {
      ++calls["is_navigable"];
      return false;
    }
  };
  PipelinePreset p =
      pipeline_from_json(json::parse(R"({"agent": "beyond-oracle", "privileged": true,
                      "params": {"navigation": {"type": "oracle-follower",
                                                "non_navigable": "nearest-navigable"}}})"),
                         "test");
  auto agent = modular(p);
  ASSERT_TRUE(agent);
  EpisodeInfo info;
  info.sensor = sensor_preset("fast");
  agent->reset(info, 3);
  const Frame f = test::far_frame(info.sensor);
  NowhereOracle o;
  Observation obs;
  obs.frame = &f;
  // The goal and every point within 1 m of it were tried; none is navigable: a turn, no STOP.
  EXPECT_EQ(agent->act_with(obs, &o), Action::TurnLeft);
  EXPECT_GT(o.calls["is_navigable"], 100);
}

TEST(ExternalAgentCommand, OfOnlyWhiteSpaceIsNoCommandAndStartsNothing) {
  // Found by tests/fuzz/preset: the command " " was run by the shell, which exits 0, and the
  // agent failed at run time (exit 3) instead of saying there is no command (exit 2).
  ExternalAgentConfig c;
  c.command = " \t ";
  const ExternalAgent agent(c);
  EXPECT_EQ(agent.needs().sensors, kSensorNone);  // as for an empty command: nothing started
  const PipelinePreset p = resolve_pipeline(std::string(BEYOND_SOURCE_DIR) +
                                            "/tests/fuzz/corpus/preset/"
                                            "regression-blank-external-command");
  EXPECT_NO_THROW(describe_pipeline(p));
}
