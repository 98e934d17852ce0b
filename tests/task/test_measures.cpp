#include <beyond/core/error.hpp>
#include <beyond/task/habitat_io.hpp>
#include <beyond/task/measures.hpp>
#include <beyond/task/objectnav_task.hpp>

#include "sim_test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

using namespace beyond;
using namespace beyond::test;

namespace {

// The goal view point: 1 m in front (-Z) of the usual start (5, 5).
Vec3f view_point() {
  return on_floor(5, 4);
}

ObjectGoal goal(int64_t id, const std::string& category, const Vec3d& centre,
                const std::vector<Vec3f>& vps) {
  ObjectGoal g;
  g.object_id = id;
  g.object_category = category;
  g.object_name = category + "_" + std::to_string(id);
  g.position = centre;
  for (const Vec3f& p : vps) {
    ViewPoint v;
    v.position = p.cast<double>();
    v.iou = 0.5;
    g.view_points.push_back(v);
  }
  return g;
}

EpisodeDataset dataset() {
  EpisodeDataset d;
  d.task = EpisodeDataset::Task::ObjectNav;
  // A chair in front of the start; its view point at (5, 4).
  d.goals_by_category[goals_key("walls.glb", "chair")] = {
      goal(7, "chair", Vec3d(5, 0.45, 3.2), {view_point()})};
  // A bed whose only view point is beyond the wall, on the south island.
  d.goals_by_category[goals_key("walls.glb", "bed")] = {
      goal(9, "bed", Vec3d(5, 0.3, 0.8), {on_floor(5, 1)})};
  // A toilet with no view point at all.
  d.goals_by_category[goals_key("walls.glb", "toilet")] = {
      goal(11, "toilet", Vec3d(8, 0.3, 8), {})};
  // Another scene's entry (filtered out by scene id).
  d.goals_by_category[goals_key("other.glb", "chair")] = {
      goal(1, "chair", Vec3d(1, 0, 1), {Vec3f(1, 0, 1)})};
  return d;
}

const GoalFields& fields() {
  static const GoalFields f(wall_navmesh().walkable_mesh(), dataset(), "data/walls.glb");
  return f;
}

Episode episode(const Vec3f& start, double yaw = 0.0, const std::string& category = "chair") {
  Episode e;
  e.episode_id = "0";
  e.scene_id = "data/walls.glb";
  e.start_position = start.cast<double>();
  e.start_rotation = yaw_to_quat_xyzw(yaw);
  e.object_category = category;
  return e;
}

// Runs a scripted action list; the task must not end before the last action.
void run(NavTask& task, const std::vector<Action>& actions) {
  for (size_t i = 0; i < actions.size(); ++i) {
    ASSERT_FALSE(task.done()) << "ended early at action " << i;
    task.step(actions[i], false);
  }
}

std::vector<Action> repeat(Action a, int n) {
  return std::vector<Action>(static_cast<size_t>(n), a);
}

std::vector<Action> operator+(std::vector<Action> a, const std::vector<Action>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void expect_all_finite(const ordered_json& j) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_number()) {
      EXPECT_TRUE(std::isfinite(it->get<double>())) << it.key();
    }
  }
}

}  // namespace

TEST(Measures, Formulas) {
  EXPECT_DOUBLE_EQ(spl_value(true, 2.0, 4.0), 0.5);
  EXPECT_DOUBLE_EQ(spl_value(true, 2.0, 1.0), 1.0);  // p shorter than d_init: capped at 1
  EXPECT_DOUBLE_EQ(spl_value(false, 2.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(spl_value(true, 0.0, 0.0), 0.0);  // never 0/0
  EXPECT_DOUBLE_EQ(spl_value(true, INFINITY, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(spl_value(true, NAN, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(softspl_value(1.0, 2.0, 4.0), 0.25);  // (1 - 1/2) · 2/4
  EXPECT_DOUBLE_EQ(softspl_value(3.0, 2.0, 4.0), 0.0);   // moved away: clamped at 0
  EXPECT_DOUBLE_EQ(softspl_value(0.0, 2.0, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(softspl_value(1.0, 0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(softspl_value(NAN, 1.0, 1.0), 0.0);
}

TEST(Measures, BodyToBoxDistance) {
  const Aabb box(Vec3f(1, 0, 1), Vec3f(2, 1, 2));
  EXPECT_NEAR(body_to_box_distance(Vec3f(0, 0, 1.5f), 0.88, box), 1.0, 1e-6);
  EXPECT_NEAR(body_to_box_distance(Vec3f(1.5f, 0, 1.5f), 0.88, box), 0.0, 1e-6);
  EXPECT_NEAR(body_to_box_distance(Vec3f(3, 0, 3), 0.88, box), std::sqrt(2.0), 1e-6);
  // A picture high on the wall: the vertical gap above the body counts.
  const Aabb high(Vec3f(1, 1.5f, 1), Vec3f(2, 2, 2));
  EXPECT_NEAR(body_to_box_distance(Vec3f(1.5f, 0, 0.5f), 1.0, high), std::hypot(0.5, 0.5), 1e-6);
  // An object on the floor below: gap under the feet.
  EXPECT_NEAR(body_to_box_distance(Vec3f(1.5f, 3, 1.5f), 0.88, box), 2.0, 1e-6);
  EXPECT_TRUE(std::isinf(body_to_box_distance(Vec3f(0, 0, 0), 0.88, Aabb())));
}

TEST(Measures, TaskConfigDefaultsAndJsonRoundTrip) {
  const TaskConfig o = TaskConfig::objectnav();
  EXPECT_EQ(o.max_episode_steps, 500);
  EXPECT_DOUBLE_EQ(o.success_distance, 0.1);
  EXPECT_EQ(o.success_criterion, SuccessCriterion::ViewPoints);
  EXPECT_FALSE(o.actions.allow_sliding);
  EXPECT_DOUBLE_EQ(TaskConfig::pointnav().success_distance, 0.2);

  TaskConfig c;
  c.max_episode_steps = 77;
  c.success_distance = 0.2;
  c.success_criterion = SuccessCriterion::ObjectRadius;
  c.object_radius = 1.5;
  c.agent_height = 1.0;
  c.object_radius_requires_visible = true;
  c.use_episode_radius = true;
  c.actions.allow_sliding = true;
  c.actions.turn_angle = 15;
  EXPECT_EQ(task_config_from_json(json::parse(to_json(c).dump())), c);
  EXPECT_EQ(task_config_from_json(json::object()), TaskConfig{});
  EXPECT_EQ(to_json(c)["success_criterion"], "object_radius");
  EXPECT_THROW(task_config_from_json(json{{"max_steps", 5}}), InputError);
  EXPECT_THROW(task_config_from_json(json{{"max_episode_steps", 0}}), InputError);
  EXPECT_THROW(task_config_from_json(json{{"success_criterion", "nearby"}}), InputError);
  EXPECT_THROW(task_config_from_json(json{{"success_distance", -1}}), InputError);
  EXPECT_THROW(task_config_from_json(json{{"actions", {{"turn_angle", 0}}}}), InputError);
  EXPECT_EQ(success_criterion_from_string("view_points"), SuccessCriterion::ViewPoints);
  EXPECT_THROW(success_criterion_from_string("x"), UsageError);
  // One message format (core/params.hpp), naming the file and the field.
  auto message = [](const json& j) {
    try {
      task_config_from_json(j, "task.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(message({{"max_episode_steps", 0}}),
            "task.json: max_episode_steps: 0 is out of range (expected an integer in [1, "
            "1000000000])");
  EXPECT_EQ(message({{"success_criterion", "nearby"}}),
            "task.json: success_criterion: \"nearby\" is not a known value (expected one of: "
            "view_points, object_radius)");
  EXPECT_EQ(message({{"max_steps", 5}}).rfind("task.json: max_steps: unknown parameter", 0), 0u);
  // Actuation noise is range-checked by the same facility.
  EXPECT_EQ(actuation_noise_params().to_json(ActuationNoise{}).size(), 3u);
}

TEST(Measures, GoalFieldsCache) {
  const GoalFields& f = fields();
  // Only this scene's keys are kept.
  EXPECT_EQ(f.keys(),
            (std::vector<std::string>{"walls.glb_bed", "walls.glb_chair", "walls.glb_toilet"}));
  EXPECT_EQ(f.get("other.glb_chair"), nullptr);
  EXPECT_EQ(f.get("walls.glb_sofa"), nullptr);
  // Concurrent first uses build one field that everyone shares.
  std::vector<std::shared_ptr<const GoalField>> got(4);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] { got[i] = f.get("walls.glb_chair"); });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
  ASSERT_NE(got[0], nullptr);
  EXPECT_EQ(f.for_episode(episode(on_floor(5, 5))), got[0]);
  EXPECT_EQ(got[0]->goals.object_ids, (std::vector<int64_t>{7}));
  EXPECT_EQ(got[0]->goals.view_points.size(), 1u);
  EXPECT_EQ(got[0]->field.sources_located(), 1u);

  // Eager builds give the same distances as lazy ones.
  GoalFields eager(wall_navmesh().walkable_mesh(), dataset(), "walls.glb");
  EXPECT_EQ(eager.built(), 0u);
  eager.build();
  EXPECT_EQ(eager.built(), 3u);
  const Vec3f p = on_floor(7, 8);
  const GeodesicResult a = eager.get("walls.glb_chair")->field.distance(p);
  const GeodesicResult b = got[0]->field.distance(p);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_NEAR(a.distance, (p - view_point()).cast<double>().norm(), 1e-4);
}

TEST(ObjectNavTask, StopAtStartOneMetreAway) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  EXPECT_FALSE(task.done());
  EXPECT_TRUE(task.step(Action::Stop, false));
  EXPECT_TRUE(task.done());
  const EpisodeMeasures m = task.measures();
  EXPECT_TRUE(m.valid);
  EXPECT_EQ(m.invalid_reason, InvalidReason::None);
  EXPECT_TRUE(m.stop_called);
  EXPECT_NEAR(m.d_init, 1.0, 1e-4);
  EXPECT_EQ(m.success, 0.0);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_EQ(m.softspl, 0.0);  // d_T = d_init: no progress
  EXPECT_NEAR(m.distance_to_goal, m.d_init, 1e-12);
  EXPECT_EQ(m.path_length, 0.0);
  EXPECT_EQ(m.steps, 1);  // STOP counts as a step
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.fto, -1);
  EXPECT_THROW(task.step(Action::MoveForward, false), Error);
}

TEST(ObjectNavTask, StopAtStartWithinSuccessDistance) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 4.05f))));
  task.step(Action::Stop, false);
  const EpisodeMeasures m = task.measures();
  EXPECT_NEAR(m.d_init, 0.05, 1e-4);
  EXPECT_EQ(m.success, 1.0);
  EXPECT_DOUBLE_EQ(m.spl, 1.0);      // d_init / max(d_init, 0)
  EXPECT_DOUBLE_EQ(m.softspl, 0.0);  // no progress made
}

TEST(ObjectNavTask, WalkStraightToTheViewPointThenStop) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  run(task, repeat(Action::MoveForward, 4));
  EXPECT_LT(task.distance_to_goal().distance, 1e-4);
  EXPECT_TRUE(task.step(Action::Stop, false));
  const EpisodeMeasures m = task.measures();
  EXPECT_EQ(m.success, 1.0);
  EXPECT_NEAR(m.path_length, 1.0, 1e-5);
  EXPECT_NEAR(m.spl, 1.0, 1e-4);  // p = d_init
  EXPECT_NEAR(m.softspl, 1.0, 1e-4);
  EXPECT_LT(m.distance_to_goal, 1e-4);
  EXPECT_EQ(m.distance_to_goal_status, GeodesicResult::Status::Ok);
  EXPECT_EQ(m.steps, 5);
  EXPECT_EQ(m.collisions, 0);
}

TEST(ObjectNavTask, DetourPathGivesSplBelowOne) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  // Facing -Z. Left 90 degrees (facing -X), 0.5 m; right 90 (facing -Z), 1 m; right 90 (facing
  // +X), 0.5 m: ends on the view point after p = 2 m.
  run(task, repeat(Action::TurnLeft, 3) + repeat(Action::MoveForward, 2) +
                repeat(Action::TurnRight, 3) + repeat(Action::MoveForward, 4) +
                repeat(Action::TurnRight, 3) + repeat(Action::MoveForward, 2));
  task.step(Action::Stop, false);
  const EpisodeMeasures m = task.measures();
  EXPECT_EQ(m.success, 1.0);
  EXPECT_NEAR(m.path_length, 2.0, 1e-4);
  EXPECT_NEAR(m.spl, 0.5, 1e-4);
  EXPECT_NEAR(m.softspl, 0.5, 1e-4);
  EXPECT_EQ(m.steps, 18);
}

TEST(ObjectNavTask, SoftSplWithPartialProgress) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  run(task, repeat(Action::MoveForward, 2));
  task.step(Action::Stop, false);
  const EpisodeMeasures m = task.measures();
  EXPECT_EQ(m.success, 0.0);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_NEAR(m.distance_to_goal, 0.5, 1e-4);
  EXPECT_NEAR(m.softspl, 0.5, 1e-4);  // (1 - 0.5/1) · 1 / max(1, 0.5)

  // Walking away: progress clamped at 0.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5), kPi)));  // facing +Z
  run(task, repeat(Action::MoveForward, 2));
  task.step(Action::Stop, false);
  EXPECT_EQ(task.measures().softspl, 0.0);
  EXPECT_NEAR(task.measures().distance_to_goal, 1.5, 1e-4);
}

TEST(ObjectNavTask, CollisionsAreCounted) {
  ObjectNavTask task(wall_navmesh(), fields());
  // Start north of the wall facing it: two free steps, then blocked steps.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 3))));
  run(task, repeat(Action::MoveForward, 5) + repeat(Action::TurnLeft, 2));
  const EpisodeMeasures m = task.measures();
  EXPECT_EQ(m.collisions, 3);
  EXPECT_GT(m.path_length, 0.5);
  EXPECT_LT(m.path_length, 0.7);
  EXPECT_TRUE(task.last_step().collided == false);  // the last action was a turn
}

TEST(ObjectNavTask, UnreachableGoalIsInvalidNeverNaN) {
  ObjectNavTask task(wall_navmesh(), fields());
  EXPECT_FALSE(task.reset(episode(on_floor(5, 5), 0.0, "bed")));
  run(task, repeat(Action::MoveForward, 3));
  task.step(Action::Stop, false);
  const EpisodeMeasures m = task.measures();
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.invalid_reason, InvalidReason::GoalUnreachable);
  EXPECT_EQ(m.distance_to_goal_status, GeodesicResult::Status::Unreachable);
  EXPECT_EQ(m.success, 0.0);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_EQ(m.softspl, 0.0);
  EXPECT_EQ(m.d_init, 0.0);
  EXPECT_EQ(m.distance_to_goal, 0.0);
  EXPECT_EQ(m.steps, 4);
  const ordered_json j = measures_to_json(m);
  expect_all_finite(j);
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["invalid_reason"], "goal_unreachable");
  EXPECT_EQ(j["distance_to_goal_status"], "unreachable");
}

TEST(ObjectNavTask, OtherInvalidEpisodes) {
  ObjectNavTask task(wall_navmesh(), fields());
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::NotReset);
  EXPECT_THROW(task.step(Action::Stop, false), Error);
  EXPECT_THROW(task.observe(true), Error);

  EXPECT_FALSE(task.reset(episode(on_floor(5, 5), 0.0, "sofa")));  // no goals entry
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::NoGoal);
  EXPECT_FALSE(task.reset(episode(on_floor(5, 5), 0.0, "toilet")));  // no view point
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::NoGoal);
  EXPECT_FALSE(task.reset(episode(Vec3f(50, 0, 50))));  // nothing in the snap box
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::StartOffNavmesh);
  // Starting on the view point itself.
  const bool valid = task.reset(episode(view_point()));
  const EpisodeMeasures m = task.measures();
  if (valid) {
    EXPECT_GT(m.d_init, 0.0);  // a round-off distance, still a valid division
  } else {
    EXPECT_EQ(m.invalid_reason, InvalidReason::DInitZero);
    EXPECT_EQ(m.d_init, 0.0);
  }
  task.step(Action::Stop, false);
  expect_all_finite(measures_to_json(task.measures()));
  EXPECT_LE(task.measures().spl, 1.0);
}

TEST(ObjectNavTask, DInitComesFromTheNavmeshNotTheFile) {
  ObjectNavTask task(wall_navmesh(), fields());
  Episode e = episode(on_floor(5, 5));
  e.info = ordered_json::object();
  e.info["geodesic_distance"] = 7.5;
  ASSERT_TRUE(task.reset(e));
  task.step(Action::Stop, false);
  EXPECT_NEAR(task.measures().d_init, 1.0, 1e-4);
}

TEST(ObjectNavTask, StartRotationSetsTheHeading) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5), 0.7)));
  EXPECT_NEAR(task.state().yaw, 0.7, 1e-9);
  EXPECT_EQ(task.state().tilt, 0.0);
}

TEST(ObjectNavTask, FirstTargetObservation) {
  ObjectNavTask task(wall_navmesh(), fields());
  // Visible first in observation 3 (after three actions).
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  const bool seen[] = {false, false, false, true, false, true};
  for (bool s : seen) task.step(Action::TurnLeft, s);
  EXPECT_EQ(task.measures().fto, 3);
  // Never.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  for (int i = 0; i < 6; ++i) task.step(Action::TurnLeft, false);
  task.step(Action::Stop, false);
  EXPECT_EQ(task.measures().fto, -1);
  // Visible at reset: step 0.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  task.step(Action::MoveForward, true);
  task.step(Action::MoveForward, false);
  EXPECT_EQ(task.measures().fto, 0);
  // observe() reports without acting, also after the end.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  task.step(Action::TurnLeft, false);
  task.step(Action::Stop, false);
  EXPECT_EQ(task.measures().fto, -1);
  task.observe(true);
  EXPECT_EQ(task.measures().fto, 2);
  const ordered_json j = measures_to_json(task.measures());
  EXPECT_EQ(j["fto"], 2);
}

TEST(ObjectNavTask, StepLimitEndsWithoutSuccess) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  run(task, repeat(Action::MoveForward, 4));  // on the view point, but no STOP
  int n = 4;
  while (!task.step(Action::TurnLeft, false)) ++n;
  ++n;
  EXPECT_EQ(n, 500);
  const EpisodeMeasures m = task.measures();
  EXPECT_EQ(m.steps, 500);
  EXPECT_FALSE(m.stop_called);
  EXPECT_EQ(m.success, 0.0);
  EXPECT_EQ(m.spl, 0.0);
  EXPECT_NEAR(m.softspl, 1.0, 1e-4);  // SoftSPL needs no STOP
  EXPECT_THROW(task.step(Action::Stop, false), Error);

  // A STOP as the very last allowed action still counts.
  TaskConfig c;
  c.max_episode_steps = 5;
  ObjectNavTask short_task(wall_navmesh(), fields(), c);
  ASSERT_TRUE(short_task.reset(episode(on_floor(5, 5))));
  run(short_task, repeat(Action::MoveForward, 4));
  EXPECT_TRUE(short_task.step(Action::Stop, false));
  EXPECT_EQ(short_task.measures().success, 1.0);
  EXPECT_EQ(short_task.measures().steps, 5);
}

TEST(ObjectNavTask, ObjectRadiusCriterion) {
  TaskConfig c;
  c.success_criterion = SuccessCriterion::ObjectRadius;
  ObjectBoxes boxes;
  boxes[7] = Aabb(Vec3f(4.8f, 0, 3.0f), Vec3f(5.2f, 0.9f, 3.4f));  // the chair, 1.6 m ahead
  ObjectNavTask task(wall_navmesh(), fields(), c, boxes);
  ObjectNavTask by_view_points(wall_navmesh(), fields());

  // 3 steps: 0.85 m from the box (success by radius), 0.25 m from the view point (failure).
  for (NavTask* t : {static_cast<NavTask*>(&task), static_cast<NavTask*>(&by_view_points)}) {
    ASSERT_TRUE(t->reset(episode(on_floor(5, 5))));
    run(*t, repeat(Action::MoveForward, 3));
    t->step(Action::Stop, false);
  }
  EXPECT_EQ(task.measures().success, 1.0);
  EXPECT_EQ(by_view_points.measures().success, 0.0);
  // SPL still divides the view-point geodesic by the path.
  EXPECT_NEAR(task.measures().spl, 1.0, 1e-4);
  EXPECT_NEAR(task.measures().distance_to_goal, 0.25, 1e-4);

  // STOP at the start, 1.6 m away: failure.
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  task.step(Action::Stop, true);
  EXPECT_EQ(task.measures().success, 0.0);

  // Requiring visibility: the STOP step's observation decides.
  c.object_radius_requires_visible = true;
  ObjectNavTask seen(wall_navmesh(), fields(), c, boxes);
  ASSERT_TRUE(seen.reset(episode(on_floor(5, 5))));
  run(seen, repeat(Action::MoveForward, 3));
  seen.step(Action::Stop, false);
  EXPECT_EQ(seen.measures().success, 0.0);
  ASSERT_TRUE(seen.reset(episode(on_floor(5, 5))));
  run(seen, repeat(Action::MoveForward, 3));
  seen.step(Action::Stop, true);
  EXPECT_EQ(seen.measures().success, 1.0);

  // Without boxes the object centre (5, 0.45, 3.2) is used: 1.05 m away after 3 steps, 0.8 m
  // after 4.
  TaskConfig plain;
  plain.success_criterion = SuccessCriterion::ObjectRadius;
  ObjectNavTask centre(wall_navmesh(), fields(), plain);
  ASSERT_TRUE(centre.reset(episode(on_floor(5, 5))));
  run(centre, repeat(Action::MoveForward, 3));
  centre.step(Action::Stop, false);
  EXPECT_EQ(centre.measures().success, 0.0);
  ASSERT_TRUE(centre.reset(episode(on_floor(5, 5))));
  run(centre, repeat(Action::MoveForward, 4));
  centre.step(Action::Stop, false);
  EXPECT_EQ(centre.measures().success, 1.0);
}

TEST(ObjectNavTask, MeasuresJsonHasFixedKeys) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  run(task, repeat(Action::MoveForward, 4));
  task.step(Action::Stop, true);
  const ordered_json j = measures_to_json(task.measures());
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"valid", "invalid_reason", "stop_called", "success", "spl",
                                      "softspl", "distance_to_goal", "distance_to_goal_status",
                                      "path_length", "steps", "collisions", "d_init", "fto"}));
  expect_all_finite(j);
  EXPECT_EQ(j["success"], 1.0);
  EXPECT_EQ(j["steps"], 5);
  EXPECT_EQ(j["fto"], 4);
  EXPECT_EQ(j["distance_to_goal_status"], "ok");
}

TEST(Measures, InvalidReasonsKeepTheirStrings) {
  const std::vector<std::pair<InvalidReason, std::string>> names = {
      {InvalidReason::None, ""},
      {InvalidReason::NotReset, "not_reset"},
      {InvalidReason::NoGoal, "no_goal"},
      {InvalidReason::GoalOffMesh, "goal_off_mesh"},
      {InvalidReason::StartOffNavmesh, "start_off_navmesh"},
      {InvalidReason::StartOffGoalMesh, "start_off_goal_mesh"},
      {InvalidReason::GoalUnreachable, "goal_unreachable"},
      {InvalidReason::DInitZero, "d_init_zero"},
      {InvalidReason::DInitNotFinite, "d_init_not_finite"}};
  for (const auto& [reason, name] : names) {
    EXPECT_EQ(to_string(reason), name);
    EXPECT_EQ(parse_invalid_reason(name), reason) << name;
  }
  EXPECT_FALSE(parse_invalid_reason("no goal"));
  EXPECT_FALSE(parse_invalid_reason("NoGoal"));
  EXPECT_EQ(EpisodeMeasures{}.invalid_reason, InvalidReason::NotReset);
  for (const auto s : {GeodesicResult::Status::Ok, GeodesicResult::Status::Unreachable,
                       GeodesicResult::Status::OffMesh})
    EXPECT_EQ(parse_geodesic_status(to_string(s)), s);
  EXPECT_FALSE(parse_geodesic_status("offmesh"));
}

TEST(Measures, TaskKindKeepsItsStrings) {
  EXPECT_STREQ(to_string(EpisodeDataset::Task::ObjectNav), "objectnav");
  EXPECT_STREQ(to_string(EpisodeDataset::Task::PointNav), "pointnav");
  EXPECT_EQ(parse_task("objectnav"), EpisodeDataset::Task::ObjectNav);
  EXPECT_EQ(parse_task("pointnav"), EpisodeDataset::Task::PointNav);
  EXPECT_FALSE(parse_task("ObjectNav"));  // the display name (task_name) is not the key
  EXPECT_FALSE(parse_task(""));
}

TEST(Measures, JsonRoundTrip) {
  ObjectNavTask task(wall_navmesh(), fields());
  ASSERT_TRUE(task.reset(episode(on_floor(5, 5))));
  run(task, repeat(Action::MoveForward, 3));
  task.step(Action::Stop, true);
  const EpisodeMeasures m = task.measures();
  EpisodeMeasures back;
  EXPECT_EQ(measures_from_json(measures_to_json(m), back), "");
  EXPECT_EQ(back, m);
  EXPECT_EQ(measures_to_json(back).dump(), measures_to_json(m).dump());

  EXPECT_FALSE(task.reset(episode(Vec3f(50, 0, 50))));
  const EpisodeMeasures invalid = task.measures();
  EXPECT_EQ(measures_from_json(measures_to_json(invalid), back), "");
  EXPECT_EQ(back, invalid);

  // Problems are named; optional keys take their defaults.
  ordered_json j = measures_to_json(m);
  j.erase("spl");
  EXPECT_EQ(measures_from_json(j, back), "missing \"spl\"");
  j = measures_to_json(m);
  j["invalid_reason"] = "lost";
  EXPECT_NE(measures_from_json(j, back).find("invalid_reason"), std::string::npos);
  j = measures_to_json(m);
  j["steps"] = 2.5;
  EXPECT_EQ(measures_from_json(j, back), "\"steps\" is not an integer");
  j = measures_to_json(m);
  j["success"] = 0.5;
  EXPECT_EQ(measures_from_json(j, back), "\"success\" is neither 0 nor 1");
  j = measures_to_json(m);
  for (const char* key : {"invalid_reason", "stop_called", "distance_to_goal_status"}) j.erase(key);
  EXPECT_EQ(measures_from_json(j, back), "");
  EXPECT_EQ(back.invalid_reason, InvalidReason::None);
  EXPECT_FALSE(back.stop_called);
  EXPECT_EQ(back.distance_to_goal_status, GeodesicResult::Status::Ok);
}

TEST(ObjectNavTask, SlidingConfigReachesTheSimulator) {
  TaskConfig c;
  c.actions.allow_sliding = true;
  ObjectNavTask task(wall_navmesh(), fields(), c);
  ASSERT_TRUE(task.reset(episode(on_floor(5, 2.5f), kPi / 4)));
  task.step(Action::MoveForward, false);
  task.step(Action::MoveForward, false);
  EXPECT_TRUE(task.last_step().collided);
  EXPECT_GT(task.last_step().moved, 0.15);  // slid
  EXPECT_EQ(task.measures().collisions, 2);
}

TEST(PointNavTask, SuccessWithinTheGoalRadius) {
  const TriMesh walk = wall_navmesh().walkable_mesh();
  PointNavTask task(wall_navmesh(), walk);  // TaskConfig::pointnav(): 0.2 m
  Episode e = episode(on_floor(5, 5));
  e.object_category.clear();
  PointGoal g;
  g.position = Vec3d(5, 0, 3);
  g.radius = 0.5;
  e.goals = {g};

  ASSERT_TRUE(task.reset(e));
  EXPECT_NEAR(task.measures().d_init, 2.0, 1e-4);
  run(task, repeat(Action::MoveForward, 8));
  task.step(Action::Stop, false);
  EXPECT_EQ(task.measures().success, 1.0);
  EXPECT_NEAR(task.measures().spl, 1.0, 1e-4);

  ASSERT_TRUE(task.reset(e));
  run(task, repeat(Action::MoveForward, 7));  // 0.25 m short: outside 0.2 m
  task.step(Action::Stop, false);
  EXPECT_EQ(task.measures().success, 0.0);
  EXPECT_NEAR(task.measures().softspl, (1.0 - 0.25 / 2.0) * 1.0, 1e-4);

  // The episode's own radius only when asked for (Habitat ignores it).
  TaskConfig c = TaskConfig::pointnav();
  c.use_episode_radius = true;
  PointNavTask with_radius(wall_navmesh(), walk, c);
  ASSERT_TRUE(with_radius.reset(e));
  run(with_radius, repeat(Action::MoveForward, 7));
  with_radius.step(Action::Stop, false);
  EXPECT_EQ(with_radius.measures().success, 1.0);

  // No goal; a goal beyond the wall.
  Episode none = e;
  none.goals.clear();
  EXPECT_FALSE(task.reset(none));
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::NoGoal);
  Episode behind = e;
  behind.goals[0].position = Vec3d(5, 0, 1);
  EXPECT_FALSE(task.reset(behind));
  EXPECT_EQ(task.measures().invalid_reason, InvalidReason::GoalUnreachable);
  task.step(Action::Stop, false);
  expect_all_finite(measures_to_json(task.measures()));
}
