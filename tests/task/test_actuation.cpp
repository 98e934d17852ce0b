// The episode start frame (EpisodicPose), actuation noise in the Simulator, and the shared
// PointNav goal fields.
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/task/objectnav_task.hpp>
#include <beyond/task/simulator.hpp>

#include "sim_test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

using namespace beyond;
using namespace beyond::test;

namespace {

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(v.size() - 1));
  return s;
}

// A fixed mixed action list that also runs into the wall at z = 2.2 (collisions).
std::vector<Action> mixed_actions() {
  std::vector<Action> a;
  Rng rng(4);
  for (int i = 0; i < 300; ++i) a.push_back(action_from_int(1 + static_cast<int>(rng.below(5))));
  return a;
}

std::vector<AgentState> run(Simulator& sim, const std::vector<Action>& actions) {
  std::vector<AgentState> out;
  sim.reset(on_floor(5, 3), 0.3);
  out.push_back(sim.state());
  for (Action a : actions) {
    sim.step(a);
    out.push_back(sim.state());
  }
  return out;
}

bool same(const std::vector<AgentState>& a, const std::vector<AgentState>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].yaw != b[i].yaw || a[i].tilt != b[i].tilt)
      return false;
  return true;
}

}  // namespace

TEST(EpisodicPose, StartFrameFollowsTheStartHeading) {
  for (double yaw0 : {0.0, deg(90), deg(-135), deg(170)}) {
    Simulator sim(wall_navmesh());
    sim.reset(on_floor(5, 6), yaw0);
    const AgentState start = sim.state();
    const EpisodicPose p0 = episodic_pose(start, start);
    EXPECT_EQ(p0.x, 0.0);
    EXPECT_EQ(p0.y, 0.0);
    EXPECT_EQ(p0.z, 0.0);
    EXPECT_EQ(p0.yaw, 0.0);
    // Forward 1 m: -z of the start frame, whatever the world heading.
    for (int i = 0; i < 4; ++i) sim.step(Action::MoveForward);
    EpisodicPose p = episodic_pose(start, sim.state());
    EXPECT_NEAR(p.x, 0.0, 1e-5) << yaw0;
    EXPECT_NEAR(p.z, -1.0, 1e-5) << yaw0;
    EXPECT_NEAR(p.y, 0.0, 1e-5) << yaw0;
    // Turn right 90 degrees and walk 1 m: +x, 1 m ahead; the compass reads -90 degrees.
    for (int i = 0; i < 3; ++i) sim.step(Action::TurnRight);
    for (int i = 0; i < 4; ++i) sim.step(Action::MoveForward);
    p = episodic_pose(start, sim.state());
    EXPECT_NEAR(p.x, 1.0, 1e-5) << yaw0;
    EXPECT_NEAR(p.z, -1.0, 1e-5) << yaw0;
    EXPECT_NEAR(p.yaw, deg(-90), 1e-9) << yaw0;
    // Turning left past 180 degrees wraps into [-pi, pi).
    for (int i = 0; i < 8; ++i) sim.step(Action::TurnLeft);
    p = episodic_pose(start, sim.state());
    EXPECT_NEAR(p.yaw, deg(150), 1e-9) << yaw0;
    for (int i = 0; i < 2; ++i) sim.step(Action::TurnLeft);
    p = episodic_pose(start, sim.state());
    EXPECT_NEAR(p.yaw, deg(210 - 360), 1e-9) << yaw0;
    EXPECT_GE(p.yaw, -kPi);
    EXPECT_LT(p.yaw, kPi);
    // from_start_frame inverts to_start_frame.
    const Vec3d w(1.5, 0.2, -7.25);
    EXPECT_NEAR((from_start_frame(start, to_start_frame(start, w)) - w).norm(), 0.0, 1e-12);
  }
}

TEST(EpisodicPose, HeightIsRelativeToTheStart) {
  AgentState start;
  start.position = Vec3f(1, 2, 3);
  start.yaw = deg(30);
  AgentState now = start;
  now.position = Vec3f(1, 2.5f, 3);
  now.yaw = deg(-40);
  const EpisodicPose p = episodic_pose(start, now);
  EXPECT_NEAR(p.y, 0.5, 1e-6);
  EXPECT_NEAR(p.x, 0.0, 1e-6);
  EXPECT_NEAR(p.yaw, deg(-70), 1e-12);
}

TEST(ActuationNoise, ZeroNoiseIsBitForBitTheNoiselessSimulator) {
  const std::vector<Action> actions = mixed_actions();
  Simulator plain(wall_navmesh());
  Simulator zero(wall_navmesh());
  zero.set_actuation_noise(ActuationNoise{}, 123);
  EXPECT_FALSE(zero.actuation_noise().enabled());
  EXPECT_TRUE(same(run(plain, actions), run(zero, actions)));
}

TEST(ActuationNoise, ForwardAndDriftRates) {
  ActuationNoise n;
  n.forward_sigma = 0.1;
  n.drift_sigma_deg = 5.0;
  Simulator sim(wall_navmesh());
  sim.set_actuation_noise(n, 77);
  const Vec3f centre = on_floor(5, 6);  // open floor: 2.5 m to any wall
  std::vector<double> dist, drift;
  for (int i = 0; i < 4000; ++i) {
    const double yaw = deg(static_cast<double>(i % 12) * 30.0);
    sim.reset(centre, yaw);  // reset keeps the noise generator running
    const StepResult r = sim.step(Action::MoveForward);
    EXPECT_FALSE(r.collided);
    const Vec3d d = (sim.state().position - centre).cast<double>();
    dist.push_back(d.norm());
    EXPECT_NEAR(r.moved, d.norm(), 1e-6);
    // The body heading does not drift; the step's direction does.
    EXPECT_EQ(sim.state().yaw, wrap_angle(yaw));
    const double heading = std::atan2(-d.x(), -d.z());
    drift.push_back(wrap_angle(heading - yaw));
  }
  const Stats sd = stats(dist), sa = stats(drift);
  EXPECT_NEAR(sd.mean, 0.25, 0.002);
  EXPECT_NEAR(sd.sd, 0.025, 0.0025);
  EXPECT_NEAR(sa.mean, 0.0, deg(0.5));
  EXPECT_NEAR(sa.sd, deg(5.0), deg(0.5));
}

TEST(ActuationNoise, TurnRate) {
  ActuationNoise n;
  n.turn_sigma_deg = 3.0;
  Simulator sim(wall_navmesh());
  sim.set_actuation_noise(n, 5);
  const Vec3f centre = on_floor(5, 6);
  sim.reset(centre, 0.0);
  std::vector<double> left, right;
  for (int i = 0; i < 2000; ++i) {
    double before = sim.state().yaw;
    sim.step(Action::TurnLeft);
    left.push_back(wrap_angle(sim.state().yaw - before));
    before = sim.state().yaw;
    sim.step(Action::TurnRight);
    right.push_back(wrap_angle(before - sim.state().yaw));
    // Turns (and looks) never move the agent.
    sim.step(Action::LookUp);
    sim.step(Action::LookDown);
    EXPECT_EQ(sim.state().position, centre);
    EXPECT_EQ(sim.state().tilt, 0.0);
  }
  for (const auto& v : {left, right}) {
    const Stats s = stats(v);
    EXPECT_NEAR(s.mean, deg(30), deg(0.3));
    EXPECT_NEAR(s.sd, deg(3), deg(0.3));
  }
}

TEST(ActuationNoise, SeededAndDeterministic) {
  ActuationNoise n;
  n.forward_sigma = 0.2;
  n.drift_sigma_deg = 10;
  n.turn_sigma_deg = 10;
  const std::vector<Action> actions = mixed_actions();
  Simulator a(wall_navmesh()), b(wall_navmesh()), c(wall_navmesh()), plain(wall_navmesh());
  a.set_actuation_noise(n, 1);
  b.set_actuation_noise(n, 1);
  c.set_actuation_noise(n, 2);
  const auto ra = run(a, actions);
  EXPECT_TRUE(same(ra, run(b, actions)));
  EXPECT_FALSE(same(ra, run(c, actions)));
  EXPECT_FALSE(same(ra, run(plain, actions)));
  // Reseeding restarts the sequence.
  a.set_actuation_noise(n, 1);
  EXPECT_TRUE(same(ra, run(a, actions)));
  // Noisy forward steps into the wall still collide and stay on the navmesh.
  Simulator w(wall_navmesh());
  w.set_actuation_noise(n, 3);
  w.reset(on_floor(5, 3), 0.0);
  int collided = 0;
  for (int i = 0; i < 10; ++i) collided += w.step(Action::MoveForward).collided ? 1 : 0;
  EXPECT_GE(collided, 5);
  EXPECT_GT(w.state().position.z(), 2.25f);
  EXPECT_TRUE(wall_navmesh().make_query().is_navigable(w.state().position));
}

TEST(ActuationNoise, BadSigmaIsAnInputError) {
  Simulator sim(wall_navmesh());
  ActuationNoise n;
  n.turn_sigma_deg = -1;
  EXPECT_THROW(sim.set_actuation_noise(n, 1), InputError);
  n.turn_sigma_deg = std::nan("");
  EXPECT_THROW(sim.set_actuation_noise(n, 1), InputError);
}

TEST(PointGoalFields, OneFieldPerPointWhileInUse) {
  const PointGoalFields fields(wall_navmesh().walkable_mesh());
  const Vec3f a = on_floor(5, 4), b = on_floor(7, 7);
  auto fa = fields.get(a);
  ASSERT_TRUE(fa);
  EXPECT_EQ(fields.get(a), fa);  // the same object while held
  EXPECT_EQ(fields.builds(), 1u);
  auto fb = fields.get(b);
  EXPECT_NE(fb, fa);
  EXPECT_EQ(fields.builds(), 2u);
  EXPECT_NEAR(fa->distance(on_floor(5, 6)).distance, 2.0, 1e-4);
  // Let go of a: the next get builds it again (the same distances).
  const double before = fa->distance(on_floor(6, 6)).distance;
  fa.reset();
  auto again = fields.get(a);
  EXPECT_EQ(fields.builds(), 3u);
  EXPECT_EQ(again->distance(on_floor(6, 6)).distance, before);
  // Concurrent first uses build once.
  const Vec3f c = on_floor(3, 8);
  std::vector<std::shared_ptr<const GeodesicField>> got(4);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i) threads.emplace_back([&, i] { got[i] = fields.get(c); });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
  EXPECT_EQ(fields.builds(), 4u);
}

TEST(PointGoalFields, SharedCacheGivesThePrivateTasksMeasures) {
  const PointGoalFields fields(wall_navmesh().walkable_mesh());
  PointNavTask shared1(wall_navmesh(), fields), shared2(wall_navmesh(), fields);
  PointNavTask own(wall_navmesh(), wall_navmesh().walkable_mesh());
  Episode e;
  e.episode_id = "0";
  e.scene_id = "walls.glb";
  e.start_position = on_floor(5, 6).cast<double>();
  PointGoal g;
  g.position = Vec3d(4, 0, 3.5);
  e.goals = {g};
  for (NavTask* t : {static_cast<NavTask*>(&shared1), static_cast<NavTask*>(&shared2),
                     static_cast<NavTask*>(&own)}) {
    ASSERT_TRUE(t->reset(e));
    for (int i = 0; i < 6; ++i) t->step(Action::MoveForward, false);
    t->step(Action::Stop, false);
  }
  EXPECT_EQ(fields.builds(), 1u);  // both shared tasks use one field
  EXPECT_EQ(measures_to_json(shared1.measures()), measures_to_json(own.measures()));
  EXPECT_EQ(measures_to_json(shared2.measures()), measures_to_json(own.measures()));
  // A new episode with the same goal reuses the field the task still holds.
  e.episode_id = "1";
  e.start_position = on_floor(6, 7).cast<double>();
  ASSERT_TRUE(shared1.reset(e));
  EXPECT_EQ(fields.builds(), 1u);
}
