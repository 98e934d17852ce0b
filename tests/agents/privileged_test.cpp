// PrivilegedHandle on a running task: every query against the task's own answer.
#include <beyond/agents/agent.hpp>
#include <beyond/nav/geodesic.hpp>
#include <beyond/task/objectnav_task.hpp>

#include "../task/sim_test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace beyond;
using namespace beyond::test;

namespace {

// A chair whose only view point is at (5, 4), on the large north island.
EpisodeDataset chair_dataset() {
  EpisodeDataset d;
  ObjectGoal g;
  g.object_id = 7;
  g.object_category = "chair";
  g.position = Vec3d(5, 0.45, 3.2);
  ViewPoint v;
  v.position = on_floor(5, 4).cast<double>();
  g.view_points = {v};
  d.goals_by_category[goals_key("walls.glb", "chair")] = {g};
  return d;
}

const GoalFields& fields() {
  static const GoalFields f(wall_navmesh().walkable_mesh(), chair_dataset(), "walls.glb");
  return f;
}

Episode chair_episode(const Vec3f& start, double yaw) {
  Episode e;
  e.episode_id = "0";
  e.scene_id = "walls.glb";
  e.start_position = start.cast<double>();
  e.start_rotation = yaw_to_quat_xyzw(yaw);
  e.object_category = "chair";
  return e;
}

void expect_same(const GeodesicResult& a, const GeodesicResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.distance, b.distance);
}

}  // namespace

TEST(PrivilegedHandle, PoseStartAndDistanceAreTheTasks) {
  ObjectNavTask task(wall_navmesh(), fields());
  const PrivilegedHandle h(task);
  ASSERT_TRUE(task.reset(chair_episode(on_floor(7, 7), 0.4)));
  const AgentState start = task.state();
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(&h.pose(), &task.state());
    EXPECT_EQ(h.start().position, start.position);
    EXPECT_EQ(h.start().yaw, start.yaw);
    expect_same(h.distance_to_goal(), task.distance_to_goal());
    expect_same(h.distance_from(h.pose().position), task.distance_to_goal());
    expect_same(h.distance_from(on_floor(2, 8)), task.distance_from(on_floor(2, 8)));
    task.step(i % 3 == 2 ? Action::TurnLeft : Action::MoveForward, false);
  }
  EXPECT_NE(h.pose().position, start.position);
  EXPECT_EQ(h.success_distance(), 0.1);
  EXPECT_EQ(h.actions(), ActionSpec{});
  // Across the wall (the south island) the goal is unreachable.
  EXPECT_EQ(h.distance_from(on_floor(5, 1)).status, GeodesicResult::Status::Unreachable);
}

TEST(PrivilegedHandle, SimulateMatchesTheRealStep) {
  for (bool sliding : {false, true}) {
    TaskConfig c = TaskConfig::objectnav();
    c.actions.allow_sliding = sliding;
    ObjectNavTask task(wall_navmesh(), fields(), c);
    const PrivilegedHandle h(task);
    // Start near the wall, heading diagonally into it: free steps, then collisions.
    ASSERT_TRUE(task.reset(chair_episode(on_floor(5, 3), kPi / 4)));
    const Action script[] = {Action::MoveForward, Action::MoveForward, Action::MoveForward,
                             Action::TurnRight,   Action::MoveForward, Action::TurnLeft,
                             Action::TurnLeft,    Action::MoveForward, Action::MoveForward};
    int collided = 0;
    for (Action a : script) {
      const AgentState predicted = h.simulate(task.state(), a);
      task.step(a, false);
      EXPECT_EQ(predicted.position, task.state().position) << sliding;
      EXPECT_EQ(predicted.yaw, task.state().yaw) << sliding;
      collided += task.last_step().collided ? 1 : 0;
    }
    EXPECT_GT(collided, 0) << sliding;  // the script did reach the wall
  }
}

TEST(PrivilegedHandle, PathsAndNavigability) {
  ObjectNavTask task(wall_navmesh(), fields());
  const PrivilegedHandle h(task);
  ASSERT_TRUE(task.reset(chair_episode(on_floor(5, 5), 0)));
  const Vec3f a = on_floor(3, 6), b = on_floor(7, 6);
  const std::optional<double> d = h.path_distance(a, b);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 4.0, 1e-3);  // open floor: a straight line
  const std::vector<Vec3f> p = h.path(a, b);
  ASSERT_GE(p.size(), 2u);
  EXPECT_LT((p.front() - a).norm(), 1e-3f);
  EXPECT_LT((p.back() - b).norm(), 1e-3f);
  // Through the wall there is no path.
  EXPECT_FALSE(h.path_distance(a, on_floor(5, 1)));
  EXPECT_TRUE(h.path(a, on_floor(5, 1)).empty());
  EXPECT_TRUE(h.is_navigable(a));
  EXPECT_FALSE(h.is_navigable(Vec3f(5, 0, 2.1f)));  // inside the wall
  EXPECT_FALSE(h.is_navigable(Vec3f(50, 0, 50)));   // off the scene
}

TEST(PrivilegedHandle, BestNextActionReachesTheGoal) {
  ObjectNavTask task(wall_navmesh(), fields());
  const PrivilegedHandle h(task);
  // Facing away from the goal (+Z) 3 m from it: the oracle turns first, then walks.
  ASSERT_TRUE(task.reset(chair_episode(on_floor(6, 7), kPi)));
  const double d0 = h.distance_to_goal().distance;
  EXPECT_NE(h.best_next_action(), Action::MoveForward);
  double best = d0;
  int since_better = 0;
  while (!task.done()) {
    const Action a = h.best_next_action();
    task.step(a, false);
    const double d = h.distance_to_goal().distance;
    if (d < best - 1e-9) {
      best = d;
      since_better = 0;
    } else {
      ASSERT_LE(++since_better, 6) << "no progress";  // at most a half turn without progress
    }
  }
  const EpisodeMeasures m = task.measures();
  EXPECT_TRUE(m.stop_called);
  EXPECT_EQ(m.success, 1.0);
  EXPECT_LT(m.distance_to_goal, 0.1);
  EXPECT_LE(m.path_length, d0 + 0.5);
  // At the goal it stops.
  EXPECT_EQ(h.best_next_action(), Action::Stop);
}

TEST(PrivilegedHandle, WorksOnPointNav) {
  PointNavTask task(wall_navmesh(), wall_navmesh().walkable_mesh());
  const PrivilegedHandle h(task);
  Episode e = chair_episode(on_floor(5, 6), 0);
  e.object_category.clear();
  PointGoal g;
  g.position = Vec3d(6, 0, 4);
  e.goals = {g};
  ASSERT_TRUE(task.reset(e));
  EXPECT_EQ(h.success_distance(), 0.2);
  expect_same(h.distance_to_goal(), task.distance_to_goal());
  while (!task.done()) task.step(h.best_next_action(), false);
  EXPECT_EQ(task.measures().success, 1.0);
  EXPECT_GT(task.measures().spl, 0.8);
}

namespace {

/// Runs `agent` for up to `steps` steps of the chair episode with the handle granted, on
/// open-floor frames (nothing seen), and returns what it asked the handle.
PrivilegedUsage usage_of(Agent& agent, int steps) {
  ObjectNavTask task(wall_navmesh(), fields());
  const PrivilegedHandle h(task);
  EXPECT_TRUE(task.reset(chair_episode(on_floor(7, 7), 0.4)));
  EpisodeInfo info;
  info.target_category = "chair";
  info.sensor = sensor_preset("fast");
  info.success_distance = task.success_distance();
  agent.reset(info, 1);
  Frame frame;
  frame.width = info.sensor.width;
  frame.height = info.sensor.height;
  frame.depth.assign(frame.num_pixels(), static_cast<float>(info.sensor.max_depth));
  frame.object_id.assign(frame.num_pixels(), 0);
  frame.category.assign(frame.num_pixels(), -1);
  for (int t = 0; t < steps && !task.done(); ++t) {
    Observation obs;
    obs.frame = &frame;
    obs.step = task.steps();
    obs.gps_compass = episodic_pose(task.start_state(), task.state());
    obs.privileged = &h;
    task.step(agent.act(obs), false);
  }
  return h.usage();
}

}  // namespace

TEST(PipelinePrivileges, BeyondOracleNeverAsksForTheObjectGoal) {
  // BEyond with Oracle gets the whole handle, as the evaluator grants it; it may use only its
  // navigation queries. The handle counts every call, so a module that read the goal distance
  // or the oracle's action would show here.
  auto agent = make_agent(resolve_pipeline("beyond-oracle"));
  const PrivilegedUsage u = usage_of(*agent, 40);
  EXPECT_EQ(u.goal_queries(), 0) << "distance_to_goal " << u.distance_to_goal << ", distance_from "
                                 << u.distance_from << ", best_next_action " << u.best_next_action
                                 << ", pose " << u.pose;
  EXPECT_GT(u.path_distance, 0);  // it did navigate through the handle
  EXPECT_GT(u.simulate, 0);
  EXPECT_GT(u.is_navigable, 0);
  // The same count on the goal oracle: its every step asks for the goal.
  auto oracle = make_agent(resolve_pipeline("oracle"));
  EXPECT_GT(usage_of(*oracle, 10).best_next_action, 0);
  // And frontier, granted the handle by a user's preset, still asks nothing at all.
  auto frontier = make_agent(pipeline_from_json({{"agent", "frontier"}, {"privileged", true}},
                                                "frontier-privileged.json"));
  const PrivilegedUsage f = usage_of(*frontier, 40);
  EXPECT_EQ(f.goal_queries() + f.path_distance + f.simulate + f.is_navigable + f.start + f.path, 0);
}

// The teacher's label: the goal point nearest by geodesic distance from the agent, checked
// against independent single-source exact fields of each view point.
TEST(PrivilegedHandle, NearestGoalPointIsTheGeodesicallyNearestViewPoint) {
  EpisodeDataset d;
  ObjectGoal g;
  g.object_id = 7;
  g.object_category = "chair";
  g.position = Vec3d(5, 0.45, 3.2);
  const std::vector<Vec3f> points = {on_floor(5, 4), on_floor(2, 8)};
  for (const Vec3f& p : points) {
    ViewPoint v;
    v.position = p.cast<double>();
    g.view_points.push_back(v);
  }
  d.goals_by_category[goals_key("walls.glb", "chair")] = {g};
  const TriMesh& mesh = wall_navmesh().walkable_mesh();
  const GoalFields two(mesh, d, "walls.glb");
  std::vector<std::unique_ptr<GeodesicField>> single;
  for (const Vec3f& p : points)
    single.push_back(std::make_unique<GeodesicField>(mesh, std::vector<Vec3f>{p}));
  ObjectNavTask task(wall_navmesh(), two);
  const PrivilegedHandle h(task);
  int seen[2] = {0, 0};
  for (const Vec3f& start : {on_floor(7, 7), on_floor(3, 7), on_floor(5, 5), on_floor(2.5f, 6)}) {
    ASSERT_TRUE(task.reset(chair_episode(start, 0.0)));
    const auto got = h.nearest_goal_point();
    ASSERT_TRUE(got.has_value());
    const double d0 = single[0]->distance(task.state().position).distance;
    const double d1 = single[1]->distance(task.state().position).distance;
    const int want = d0 <= d1 ? 0 : 1;
    ++seen[want];
    EXPECT_LT((got->cast<float>() - points[static_cast<size_t>(want)]).norm(), 1e-3)
        << "from (" << start.x() << ", " << start.z() << "): d0 " << d0 << ", d1 " << d1;
  }
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_EQ(h.usage().nearest_goal_point, 4);
  EXPECT_EQ(h.usage().goal_queries(), 4);
}
