// The `exchangeable` preset (the modular agent with the point-goal selector, the point planner
// and the thesis' recovery): recovery order and abort, STOP within the success distance, a goal
// reached in a hand-built box scene (rendered depth, real navmesh), parameter validation.
#include <beyond/agents/modular_agent.hpp>
#include <beyond/agents/modules.hpp>
#include <beyond/core/error.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/render/ray_scene.hpp>
#include <beyond/render/sensors.hpp>
#include <beyond/task/objectnav_task.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "../common/frames.hpp"
#include "../common/test_scenes.hpp"

using namespace beyond;

namespace {

constexpr double kTurn = 0.5235987755982988;  // 30 degrees

PipelinePreset preset(const json& params) {
  return pipeline_from_json({{"agent", "exchangeable"}, {"params", params}}, "test.json");
}

std::string field_of(const json& params) {
  try {
    make_agent(preset(params));
  } catch (const InputError& e) {
    return e.field();
  }
  return "<no InputError>";
}

/// The exchangeable pipeline as the modular agent it is.
std::unique_ptr<ModularAgent> exchangeable(const json& params = json::object()) {
  std::unique_ptr<Agent> a = make_agent(preset(params));
  auto* m = dynamic_cast<ModularAgent*>(a.get());
  if (m == nullptr) return nullptr;
  a.release();
  return std::unique_ptr<ModularAgent>(m);
}

EpisodeInfo pointnav_info() {
  EpisodeInfo info;
  info.task = "pointnav";
  info.success_distance = 0.2;
  info.sensor = sensor_preset("fast");
  return info;
}

/// Ideal discrete motion in the start frame (no obstacles).
void apply(EpisodicPose& p, Action a) {
  if (a == Action::MoveForward) {
    p.x -= std::sin(p.yaw) * 0.25;
    p.z -= std::cos(p.yaw) * 0.25;
  } else if (a == Action::TurnLeft) {
    p.yaw = wrap_angle(p.yaw + kTurn);
  } else if (a == Action::TurnRight) {
    p.yaw = wrap_angle(p.yaw - kTurn);
  }
}

double dist(const EpisodicPose& p, const Vec3d& g) {
  return std::sqrt(std::pow(p.x - g.x(), 2) + std::pow(p.y - g.y(), 2) + std::pow(p.z - g.z(), 2));
}

/// The agent's action on `frame` at step `step`, GPS+compass `pose`, point goal `goal`.
Action act_at(ModularAgent& agent, const Frame& frame, int step, const EpisodicPose& pose,
              const Vec3d& goal) {
  Observation obs;
  obs.frame = &frame;
  obs.step = step;
  obs.gps_compass = pose;
  obs.point_goal = goal;
  return agent.act(obs);
}

/// Runs the agent with ideal motion until STOP or `max_steps`; returns the actions.
std::vector<Action> run_ideal(ModularAgent& agent, EpisodicPose& pose, const Vec3d& goal,
                              const Frame& frame, int max_steps) {
  std::vector<Action> actions;
  for (int t = 0; t < max_steps; ++t) {
    const Action a = act_at(agent, frame, t, pose, goal);
    actions.push_back(a);
    if (a == Action::Stop) break;
    apply(pose, a);
  }
  return actions;
}

}  // namespace

TEST(Exchangeable, RecoverySequenceIsTheThesisOrder) {
  using K = RecoveryBehaviours::Kind;
  const std::vector<K> expected = {K::ClearFar, K::Rotate, K::ClearSurroundings, K::Rotate,
                                   K::Abort};
  EXPECT_EQ(RecoveryBehaviours::sequence(), expected);
  RecoveryBehaviours r;
  for (K k : expected) EXPECT_EQ(r.next(), k);
  EXPECT_EQ(r.next(), K::Abort);  // abort for ever after
  EXPECT_EQ(r.level(), 6);
  r.reset();
  EXPECT_EQ(r.next(), K::ClearFar);
}

TEST(Exchangeable, WalledInItRunsEveryRecoveryInOrderThenAborts) {
  auto made = exchangeable();
  ASSERT_TRUE(made);
  ModularAgent& agent = *made;
  const EpisodeInfo info = pointnav_info();
  agent.reset(info, 1);
  const GridGeometry& g = agent.occupancy_map().geometry();
  // A closed ring of obstacles 1.4-1.7 m around the start (inside clear_far_distance, outside
  // clear_near_radius), a stray obstacle 0.8 m away and one 4 m away.
  for (int r = 0; r < g.size; ++r)
    for (int c = 0; c < g.size; ++c) {
      const Vec2d xz = g.center_of({r, c});
      const double d = xz.norm();
      if (d >= 1.4 && d <= 1.7) agent.map().occupancy().set({r, c}, CellState::Obstacle);
    }
  const Cell near = g.cell_of(0.8, 0.0), far = g.cell_of(0.0, 4.0);
  agent.map().occupancy().set(near, CellState::Obstacle);
  agent.map().occupancy().set(far, CellState::Obstacle);
  const Frame frame = test::far_frame(info.sensor);
  EpisodicPose pose;
  const Vec3d goal(0.0, 0.0, -5.0);  // 5 m ahead, outside the ring
  const std::vector<Action> actions = run_ideal(agent, pose, goal, frame, 100);
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(actions.back(), Action::Stop);
  EXPECT_EQ(agent.stop_reason(), StopReason::kAbort);
  const std::vector<std::string> expected = {"clear-far", "rotate", "clear-surroundings", "rotate",
                                             "abort"};
  EXPECT_EQ(agent.recoveries(), expected);
  // Two full circles in place (12 turns of 30 degrees each), nothing else.
  EXPECT_EQ(actions.size(), 25u);
  for (size_t i = 0; i + 1 < actions.size(); ++i) EXPECT_EQ(actions[i], Action::TurnLeft) << i;
  EXPECT_NEAR(pose.x, 0.0, 1e-12);
  EXPECT_NEAR(pose.z, 0.0, 1e-12);
  // What each clearing removed: the far obstacle (clear-far), the near one (clear-surroundings);
  // the ring survives both. (Obstacles are sticky: only a clearing can remove them.)
  EXPECT_NE(agent.occupancy_map().state(far), CellState::Obstacle);  // cleared (then seen free)
  EXPECT_NE(agent.occupancy_map().state(near), CellState::Obstacle);
  EXPECT_EQ(agent.occupancy_map().state(g.cell_of(0.0, -1.55)), CellState::Obstacle);
}

TEST(Exchangeable, RecoveryRestartsAfterProgress) {
  // A wall across the way, then open floor: collisions trigger a recovery; once the agent has
  // moved on, the next recovery starts from the first behaviour again.
  auto made = exchangeable();
  ASSERT_TRUE(made);
  ModularAgent& agent = *made;
  const EpisodeInfo info = pointnav_info();
  agent.reset(info, 1);
  const Frame frame = test::far_frame(info.sensor);
  EpisodicPose pose;
  const Vec3d goal(0.0, 0.0, -3.0);
  // Forward steps that do not move the agent (a glass wall the depth does not see).
  int forwards = 0;
  for (int t = 0; t < 40 && agent.recoveries().empty(); ++t) {
    const Action a = act_at(agent, frame, t, pose, goal);
    ASSERT_NE(a, Action::Stop);
    if (a == Action::MoveForward)
      ++forwards;  // blocked: the pose stays
    else
      apply(pose, a);
  }
  ASSERT_EQ(agent.recoveries().size(), 1u);
  EXPECT_EQ(agent.recoveries().front(), "clear-far");
  EXPECT_GE(forwards, 3);
  // Now the way is open: it moves on (more than progress_distance), then is blocked again.
  const EpisodicPose anchor = pose;
  int t = 40;
  for (; t < 200 && std::hypot(pose.x - anchor.x, pose.z - anchor.z) < 1.2; ++t) {
    const Action a = act_at(agent, frame, t, pose, goal);
    ASSERT_NE(a, Action::Stop) << to_string(agent.stop_reason());
    apply(pose, a);
  }
  for (int k = 0; k < 40 && agent.recoveries().size() < 2; ++k, ++t) {
    const Action a = act_at(agent, frame, t, pose, goal);
    ASSERT_NE(a, Action::Stop) << to_string(agent.stop_reason());
    if (a != Action::MoveForward) apply(pose, a);
  }
  // The sequence started over: clear-far again, not the second behaviour (rotate).
  const std::vector<std::string> expected = {"clear-far", "clear-far"};
  EXPECT_EQ(agent.recoveries(), expected);
}

TEST(Exchangeable, StopsWithinTheSuccessDistance) {
  auto made = exchangeable();
  ASSERT_TRUE(made);
  ModularAgent& agent = *made;
  const EpisodeInfo info = pointnav_info();
  const Frame frame = test::far_frame(info.sensor);
  // The STOP distance is the success distance minus min(0.05, a quarter of it): 0.15 m for
  // PointNav's 0.2 m.
  auto first_action = [&](const EpisodeInfo& i, const Vec3d& goal) {
    agent.reset(i, 1);
    EpisodicPose pose;
    return act_at(agent, frame, 0, pose, goal);
  };
  EXPECT_EQ(first_action(info, Vec3d(0.0, 0.0, -0.149)), Action::Stop);
  EXPECT_EQ(agent.stop_reason(), StopReason::kArrived);
  EXPECT_NE(first_action(info, Vec3d(0.0, 0.0, -0.151)), Action::Stop);
  // Already there: STOP at once.
  agent.reset(info, 1);
  {
    EpisodicPose pose;
    const auto a = run_ideal(agent, pose, Vec3d(0.05, 0.0, -0.1), frame, 5);
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a[0], Action::Stop);
    EXPECT_EQ(agent.stop_reason(), StopReason::kArrived);
  }
  // Goals around the agent at 0.3-2 m, every direction: it stops within the success distance,
  // quickly, and never STOPs outside it.
  for (int k = 0; k < 12; ++k)
    for (double r : {0.3, 0.55, 1.2, 2.0}) {
      agent.reset(info, 1);
      EpisodicPose pose;
      const double th = k * kTurn + 0.2;
      const Vec3d goal(-std::sin(th) * r, 0.0, -std::cos(th) * r);
      const auto a = run_ideal(agent, pose, goal, frame, 60);
      ASSERT_EQ(a.back(), Action::Stop) << k << " " << r;
      EXPECT_LT(dist(pose, goal), info.success_distance) << k << " " << r;
      EXPECT_LE(a.size(), static_cast<size_t>(std::ceil(r / 0.25)) + 10) << k << " " << r;
    }
  // A tighter success distance (ObjectNav's 0.1) is honoured too.
  EpisodeInfo tight = info;
  tight.success_distance = 0.1;
  EXPECT_EQ(first_action(tight, Vec3d(0.0, 0.0, -0.074)), Action::Stop);
  EXPECT_EQ(agent.stop_reason(), StopReason::kArrived);  // 0.075 m: the STOP rule
  // Just outside it no move gets closer (a step overshoots), but it is within the success
  // distance: the local approach STOPs there ("closest").
  EXPECT_EQ(first_action(tight, Vec3d(0.0, 0.0, -0.076)), Action::Stop);
  EXPECT_EQ(agent.stop_reason(), StopReason::kClosest);
  agent.reset(tight, 1);
  EpisodicPose pose;
  const Vec3d goal(0.7, 0.0, -0.9);
  const auto a = run_ideal(agent, pose, goal, frame, 60);
  EXPECT_EQ(a.back(), Action::Stop);
  EXPECT_LT(dist(pose, goal), 0.1);
}

TEST(Exchangeable, NeedsAPointGoalNeverThePrivilegedHandle) {
  auto agent = make_agent(resolve_pipeline("exchangeable"));
  EXPECT_FALSE(agent->needs_privileged());
  EXPECT_FALSE(resolve_pipeline("exchangeable").privileged);
  const EpisodeInfo info = pointnav_info();
  agent->reset(info, 1);
  const Frame frame = test::far_frame(info.sensor);
  Observation obs;
  obs.frame = &frame;
  EXPECT_THROW(agent->act(obs), UsageError);  // ObjectNav episode: no point goal
  const auto names = builtin_pipelines();
  EXPECT_NE(std::find(names.begin(), names.end(), "exchangeable"), names.end());
  // It renders depth only (PointNav needs no semantic image).
  EXPECT_EQ(agent->needs().sensors, kSensorDepth);
}

TEST(Exchangeable, ParametersAreValidated) {
  EXPECT_EQ(field_of({{"colour", 1}}), "params.colour");
  EXPECT_EQ(field_of({{"map", {{"size", 10}}}}), "params.map.size");
  EXPECT_EQ(field_of({{"map", {{"size", 100.5}}}}), "params.map.size");
  EXPECT_EQ(field_of({{"map", {{"resolution", 0}}}}), "params.map.resolution");
  EXPECT_EQ(field_of({{"navigation", {{"inflation", -0.1}}}}), "params.navigation.inflation");
  EXPECT_EQ(field_of({{"goal_selector", {{"stop_distance", 0}}}}),
            "params.goal_selector.stop_distance");
  EXPECT_EQ(field_of({{"goal_selector", {{"stop_distance", "near"}}}}),
            "params.goal_selector.stop_distance");
  EXPECT_EQ(field_of({{"navigation", {{"approach_depth", 9}}}}),
            "params.navigation.approach_depth");
  EXPECT_EQ(field_of({{"recovery", {{"max_collisions", 0}}}}), "params.recovery.max_collisions");
  EXPECT_EQ(field_of({{"navigation", {{"unknown_free", "yes"}}}}),
            "params.navigation.unknown_free");
  EXPECT_EQ(field_of({{"recovery", {{"clear_far_distance", 1e9}}}}),
            "params.recovery.clear_far_distance");
  EXPECT_EQ(field_of({{"recovery", {{"type", "hope"}}}}), "params.recovery");
  // The error says what was wrong and what was expected.
  try {
    make_agent(preset({{"navigation", {{"approach_depth", 9}}}}));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.json: params.navigation.approach_depth: 9 is out of range (expected an "
              "integer in [1, 7])");
  }
  const PipelinePreset ok =
      preset({{"map", {{"size", 256}, {"resolution", 0.05}}},
              {"navigation", {{"inflation", 0.2}, {"unknown_free", false}, {"approach_depth", 4}}},
              {"goal_selector", {{"stop_distance", 0.1}}}});
  EXPECT_NO_THROW(make_agent(ok));
  // The extension keeps the base preset's other parameters and modules.
  EXPECT_EQ(ok.params["map"]["type"], "occupancy");
  EXPECT_EQ(ok.params["map"]["size"], 256);
  EXPECT_EQ(ok.params["navigation"]["type"], "point-planner");
  EXPECT_EQ(ok.params["navigation"]["waypoint_distance"], 1.0);
  EXPECT_EQ(ok.params["recovery"]["type"], "thesis");
  // --describe shows the effective values.
  const ordered_json d = describe_pipeline(ok);
  bool found = false;
  for (const auto& p : d["params"])
    if (p["key"] == "navigation")
      for (const auto& q : p["default"]["params"])
        if (q["key"] == "approach_depth") {
          EXPECT_EQ(q["default"], 4);
          found = true;
        }
  EXPECT_TRUE(found) << d.dump(2);
}

namespace {

/// A 6 x 6 m room split by a wall from the north side to z = 4.5: start west of the wall, goal
/// east of it, so the way goes round the wall's end (geodesic ~7 m, straight line 3 m).
Scene walled_room() {
  Scene s;
  s.id = "walled_room";
  using test::add_box;
  add_box(s, {-0.1f, -0.1f, -0.1f}, {6.1f, 0.f, 6.1f}, 0);  // floor
  const float h = 2.5f;
  add_box(s, {-0.2f, 0, -0.2f}, {6.2f, h, -0.1f}, 0);
  add_box(s, {-0.2f, 0, 6.1f}, {6.2f, h, 6.2f}, 0);
  add_box(s, {-0.2f, 0, -0.1f}, {-0.1f, h, 6.1f}, 0);
  add_box(s, {6.1f, 0, -0.1f}, {6.2f, h, 6.1f}, 0);
  add_box(s, {2.9f, 0, -0.1f}, {3.1f, h, 4.5f}, 0);  // the dividing wall
  add_box(s, {1.0f, 0, 3.0f}, {1.6f, 0.8f, 3.6f}, 1, "table");
  s.recompute_object_boxes();
  return s;
}

}  // namespace

TEST(Exchangeable, ReachesAPointGoalRoundAWallInABoxScene) {
  const Scene scene = walled_room();
  const AgentSpec body = agent_preset("habitat-mp3d-2020");
  const NavMesh nav = NavMesh::build(scene, body.navmesh_settings());
  const TriMesh walk = nav.walkable_mesh();
  const RayScene rays(scene);
  const SceneAppearance look(scene);
  const EpisodeInfo base = pointnav_info();
  const Camera camera(base.sensor);
  auto agent = make_agent(resolve_pipeline("exchangeable"));
  PointNavTask task(nav, walk);
  int successes = 0;
  double spl = 0;
  const std::vector<std::pair<Vec3f, Vec3f>> cases = {
      {{1.5f, 0.f, 1.5f}, {4.5f, 0.f, 1.5f}},  // round the wall's end
      {{4.5f, 0.f, 1.0f}, {1.0f, 0.f, 1.0f}},  // the other way
      {{0.8f, 0.f, 5.2f}, {5.2f, 0.f, 5.2f}},  // along the south side, past its end
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    Episode e;
    e.episode_id = std::to_string(i);
    e.scene_id = "walled_room.glb";
    e.start_position = cases[i].first.cast<double>();
    e.start_rotation = yaw_to_quat_xyzw(0.3 * static_cast<double>(i));
    PointGoal g;
    g.position = cases[i].second.cast<double>();
    e.goals = {g};
    ASSERT_TRUE(task.reset(e)) << i;
    EpisodeInfo info = base;
    info.success_distance = task.success_distance();
    agent->reset(info, 1);
    const std::optional<Vec3d> goal = to_start_frame(task.start_state(), g.position);
    Frame frame;
    while (!task.done()) {
      const AgentState& s = task.state();
      render(rays, look, camera, camera_pose(s), kSensorDepth | kSensorSemantic, frame);
      Observation obs;
      obs.frame = &frame;
      obs.step = task.steps();
      obs.gps_compass = episodic_pose(task.start_state(), s);
      obs.point_goal = goal;
      task.step(agent->act(obs), false);
    }
    const EpisodeMeasures m = task.measures();
    EXPECT_EQ(m.success, 1.0) << "case " << i << ": dtg " << m.distance_to_goal << ", steps "
                              << m.steps;
    successes += m.success > 0 ? 1 : 0;
    spl += m.spl;
  }
  EXPECT_EQ(successes, 3);
  EXPECT_GT(spl / 3, 0.6);
}
