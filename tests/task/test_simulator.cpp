#include <beyond/core/error.hpp>
#include <beyond/task/simulator.hpp>

#include "sim_test_scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace beyond;
using namespace beyond::test;

namespace {

// Boundary of the north island along z (the wall's eroded edge), found by walking into it.
float north_boundary_z() {
  Simulator sim(wall_navmesh());
  sim.reset(on_floor(5, 3), 0.0);
  for (int i = 0; i < 8; ++i) sim.step(Action::MoveForward);
  return sim.state().position.z();
}

}  // namespace

TEST(Simulator, ActionIdsAndNames) {
  EXPECT_EQ(static_cast<int>(Action::Stop), 0);
  EXPECT_EQ(static_cast<int>(Action::MoveForward), 1);
  EXPECT_EQ(static_cast<int>(Action::TurnLeft), 2);
  EXPECT_EQ(static_cast<int>(Action::TurnRight), 3);
  EXPECT_EQ(static_cast<int>(Action::LookUp), 4);
  EXPECT_EQ(static_cast<int>(Action::LookDown), 5);
  for (int i = 0; i < kNumActions; ++i) {
    EXPECT_EQ(static_cast<int>(action_from_int(i)), i);
    EXPECT_EQ(action_from_name(action_name(action_from_int(i))), action_from_int(i));
  }
  EXPECT_STREQ(action_name(Action::MoveForward), "MOVE_FORWARD");
  EXPECT_THROW(action_from_int(6), UsageError);
  EXPECT_THROW(action_from_int(-1), UsageError);
  EXPECT_THROW(action_from_name("move_forward"), UsageError);
}

TEST(Simulator, ActionSpecDefaultsAndJsonRoundTrip) {
  const ActionSpec d;
  EXPECT_DOUBLE_EQ(d.forward_step_size, 0.25);
  EXPECT_DOUBLE_EQ(d.turn_angle, 30.0);
  EXPECT_DOUBLE_EQ(d.tilt_angle, 30.0);
  EXPECT_FALSE(d.allow_sliding);

  ActionSpec a;
  a.forward_step_size = 0.1;
  a.turn_angle = 10;
  a.tilt_angle = 15;
  a.max_tilt = 45;
  a.allow_sliding = true;
  EXPECT_EQ(action_spec_from_json(json::parse(to_json(a).dump())), a);
  EXPECT_EQ(action_spec_from_json(json::object()), ActionSpec{});
  EXPECT_EQ(action_spec_from_json(json{{"turn_angle", 10}}).turn_angle, 10.0);

  try {
    action_spec_from_json(json{{"turn_angel", 10}}, "cfg.json");
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "turn_angel");
    EXPECT_EQ(e.file(), "cfg.json");
  }
  EXPECT_THROW(action_spec_from_json(json{{"forward_step_size", 0}}), InputError);
  EXPECT_THROW(action_spec_from_json(json{{"forward_step_size", nullptr}}), InputError);
  EXPECT_THROW(action_spec_from_json(json{{"max_tilt", 91}}), InputError);
  EXPECT_THROW(action_spec_from_json(json{{"allow_sliding", 1}}), InputError);
  EXPECT_THROW(action_spec_from_json(json::array()), InputError);
}

TEST(Simulator, ActionSpecErrorsHaveTheParamTableFormat) {
  auto error_of = [](const json& j) -> std::string {
    try {
      action_spec_from_json(j, "task.json: actions");
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  };
  EXPECT_EQ(error_of({{"forward_step_size", 0}}),
            "task.json: actions: forward_step_size: 0 is out of range (expected a number in (0, "
            "inf))");
  EXPECT_EQ(error_of({{"turn_angle", 190}}),
            "task.json: actions: turn_angle: 190 is out of range (expected a number in (0, 180])");
  EXPECT_EQ(error_of({{"max_tilt", 91}}),
            "task.json: actions: max_tilt: 91 is out of range (expected a number in [0, 90])");
  EXPECT_EQ(error_of({{"allow_sliding", 1}}),
            "task.json: actions: allow_sliding: 1 is not a boolean (expected true or false)");
  EXPECT_EQ(error_of({{"turn_angel", 10}}),
            "task.json: actions: turn_angel: unknown parameter (expected one of: "
            "forward_step_size, turn_angle, tilt_angle, max_tilt, allow_sliding)");
  ActionSpec a;
  a.tilt_angle = 0;
  try {
    a.validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "action spec: tilt_angle: 0 is out of range (expected a number in (0, 180])");
  }
  // The bytes of to_json feed task fingerprints.
  EXPECT_EQ(to_json(ActionSpec{}).dump(),
            R"({"allow_sliding":false,"forward_step_size":0.25,"max_tilt":90.0,)"
            R"("tilt_angle":30.0,"turn_angle":30.0})");
}

TEST(Simulator, YawFromQuaternionInvertsYawToQuat) {
  for (double y : {0.0, 0.3, -1.2, 2.5, -3.0, kPi / 2}) {
    EXPECT_NEAR(yaw_from_quat_xyzw(yaw_to_quat_xyzw(y)), y, 1e-12) << y;
    AgentState s;
    s.yaw = y;
    EXPECT_NEAR((s.rotation_xyzw() - yaw_to_quat_xyzw(y)).norm(), 0.0, 1e-15);
  }
  // Habitat's identity rotation faces -Z.
  EXPECT_EQ(yaw_from_quat_xyzw(Eigen::Vector4d(0, 0, 0, 1)), 0.0);
  EXPECT_EQ(yaw_from_quat_xyzw(Eigen::Vector4d(0, 0, 0, 0)), 0.0);
  // A non-normalised quaternion gives the same heading.
  EXPECT_NEAR(yaw_from_quat_xyzw(3.0 * yaw_to_quat_xyzw(1.0)), 1.0, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 4 * kPi), -kPi / 2, 1e-12);
}

TEST(Simulator, ForwardStepsMoveAlongTheHeading) {
  for (double yaw : {0.0, deg(30), deg(-120), deg(90)}) {
    Simulator sim(wall_navmesh());
    const Vec3f start = on_floor(5, 6);
    const ResetResult r = sim.reset(start, yaw);
    ASSERT_TRUE(r.on_navmesh);
    EXPECT_LT(r.snap_distance, 1e-6);
    EXPECT_TRUE(sim.on_navmesh());
    for (int i = 0; i < 4; ++i) {
      const StepResult s = sim.step(Action::MoveForward);
      EXPECT_FALSE(s.collided);
      EXPECT_NEAR(s.moved, 0.25, 1e-5);
    }
    const Vec3d moved = (sim.state().position - start).cast<double>();
    EXPECT_NEAR(moved.norm(), 1.0, 1e-5) << yaw;
    EXPECT_NEAR((moved - sim.state().forward()).norm(), 0.0, 1e-5) << yaw;
    EXPECT_DOUBLE_EQ(sim.state().yaw, yaw);
  }
  // Yaw 0 faces -Z; yaw +90 degrees faces -X.
  Simulator sim(wall_navmesh());
  sim.reset(on_floor(5, 6), 0.0);
  sim.step(Action::MoveForward);
  EXPECT_NEAR(sim.state().position.z(), on_floor(5, 6).z() - 0.25f, 1e-5);
  sim.reset(on_floor(5, 6), deg(90));
  sim.step(Action::MoveForward);
  EXPECT_NEAR(sim.state().position.x(), 4.75f, 1e-5);
}

TEST(Simulator, TurnsChangeHeadingByExactlyTheTurnAngle) {
  Simulator sim(wall_navmesh());
  const Vec3f start = on_floor(5, 6);
  sim.reset(start, 0.0);
  for (int i = 1; i <= 5; ++i) {
    const StepResult r = sim.step(Action::TurnLeft);
    EXPECT_FALSE(r.collided);
    EXPECT_EQ(r.moved, 0.0);
    EXPECT_NEAR(sim.state().yaw, deg(30.0 * i), 1e-12);
  }
  EXPECT_NEAR(wrap_angle(sim.state().yaw - deg(150)), 0.0, 1e-12);
  sim.step(Action::TurnLeft);  // 180 degrees: wrapped to -pi
  EXPECT_NEAR(std::abs(sim.state().yaw), kPi, 1e-12);
  for (int i = 0; i < 6; ++i) sim.step(Action::TurnRight);
  EXPECT_NEAR(sim.state().yaw, 0.0, 1e-12);
  sim.step(Action::TurnRight);
  EXPECT_NEAR(sim.state().yaw, deg(-30), 1e-12);
  // Twelve turns make a full circle; the position never changed.
  for (int i = 0; i < 12; ++i) sim.step(Action::TurnLeft);
  EXPECT_NEAR(sim.state().yaw, deg(-30), 1e-12);
  EXPECT_EQ(sim.state().position, start);
  EXPECT_EQ(sim.state().tilt, 0.0);
}

TEST(Simulator, LookUpAndDownChangeTiltOnlyAndClamp) {
  Simulator sim(wall_navmesh());
  const Vec3f start = on_floor(5, 6);
  sim.reset(start, deg(45));
  sim.step(Action::LookUp);
  EXPECT_NEAR(sim.state().tilt, deg(30), 1e-12);
  sim.step(Action::LookDown);
  sim.step(Action::LookDown);
  EXPECT_NEAR(sim.state().tilt, deg(-30), 1e-12);
  for (int i = 0; i < 5; ++i) sim.step(Action::LookDown);
  EXPECT_NEAR(sim.state().tilt, deg(-90), 1e-12);  // clamped at max_tilt
  for (int i = 0; i < 7; ++i) sim.step(Action::LookUp);
  EXPECT_NEAR(sim.state().tilt, deg(90), 1e-12);
  EXPECT_EQ(sim.state().position, start);
  EXPECT_DOUBLE_EQ(sim.state().yaw, deg(45));

  ActionSpec narrow;
  narrow.max_tilt = 45;
  Simulator s2(wall_navmesh(), narrow);
  s2.reset(start, 0);
  s2.step(Action::LookUp);
  s2.step(Action::LookUp);
  EXPECT_NEAR(s2.state().tilt, deg(45), 1e-12);
  // Reset clears the tilt.
  s2.reset(start, 0);
  EXPECT_EQ(s2.state().tilt, 0.0);
}

TEST(Simulator, ConfigurableStepSizes) {
  ActionSpec a;
  a.forward_step_size = 0.1;
  a.turn_angle = 10;
  Simulator sim(wall_navmesh(), a);
  const Vec3f start = on_floor(5, 6);
  sim.reset(start, 0);
  sim.step(Action::TurnLeft);
  EXPECT_NEAR(sim.state().yaw, deg(10), 1e-12);
  sim.step(Action::MoveForward);
  EXPECT_NEAR((sim.state().position - start).norm(), 0.1f, 1e-5);
}

TEST(Simulator, CollisionRuleIsHabitats) {
  const double c = 0.25 * 0.25;
  EXPECT_FALSE(habitat_collided(c, c));           // moved the whole step
  EXPECT_FALSE(habitat_collided(c - 0.5e-5, c));  // within the 1e-5 slack
  EXPECT_TRUE(habitat_collided(c - 2e-5, c));     // short of it
  EXPECT_TRUE(habitat_collided(0.0, c));          // fully blocked
  EXPECT_FALSE(habitat_collided(0.0, 0.0));       // nothing commanded
}

TEST(Simulator, SlidingOffStopsAtTheWallAndCollides) {
  Simulator sim(wall_navmesh());  // allow_sliding = false by default
  const Vec3f start = on_floor(5, 3);
  sim.reset(start, 0.0);  // facing -Z, toward the wall at z = 2.2
  // 3.0 -> 2.75 -> 2.5: free steps.
  for (int i = 0; i < 2; ++i) {
    const StepResult r = sim.step(Action::MoveForward);
    EXPECT_FALSE(r.collided);
    EXPECT_NEAR(r.moved, 0.25, 1e-5);
  }
  // The eroded boundary lies about 0.2 m (the agent radius, rounded up to cells) off the wall.
  const StepResult hit = sim.step(Action::MoveForward);
  EXPECT_TRUE(hit.collided);
  EXPECT_GT(hit.moved, 0.0);
  EXPECT_LT(hit.moved, 0.2);
  const Vec3f at_wall = sim.state().position;
  EXPECT_GT(at_wall.z(), 2.3f);
  EXPECT_LT(at_wall.z(), 2.5f);
  EXPECT_NEAR(at_wall.x(), 5.f, 1e-4);
  // Pushing on does not move and still collides.
  const StepResult again = sim.step(Action::MoveForward);
  EXPECT_TRUE(again.collided);
  EXPECT_LT(again.moved, 1e-3);
  EXPECT_NEAR(sim.state().position.z(), at_wall.z(), 1e-3);
  // Turning away never collides and the agent walks off freely.
  sim.step(Action::TurnLeft);
  EXPECT_FALSE(sim.step(Action::TurnLeft).collided);
  for (int i = 0; i < 4; ++i) sim.step(Action::TurnLeft);  // now facing +Z
  EXPECT_FALSE(sim.step(Action::MoveForward).collided);
}

TEST(Simulator, SlidingOffDiagonalStopsWithoutSliding) {
  const float wall_z = north_boundary_z();
  Simulator sim(wall_navmesh());
  sim.reset(on_floor(5, 2.5f), deg(45));  // forward (-0.707, 0, -0.707)
  const Vec3f before = sim.state().position;
  const StepResult r = sim.step(Action::MoveForward);
  EXPECT_TRUE(r.collided);
  const Vec3f after = sim.state().position;
  EXPECT_NEAR(after.z(), wall_z, 2e-3);
  // Stopped on the heading line: dx == dz.
  EXPECT_NEAR(before.x() - after.x(), before.z() - after.z(), 2e-3);
  const StepResult r2 = sim.step(Action::MoveForward);
  EXPECT_TRUE(r2.collided);
  EXPECT_LT(r2.moved, 1e-3);
}

TEST(Simulator, SlidingOnSlidesAlongTheWallAndCollides) {
  const float wall_z = north_boundary_z();
  ActionSpec a;
  a.allow_sliding = true;
  Simulator sim(wall_navmesh(), a);
  sim.reset(on_floor(5, 2.5f), deg(45));  // diagonally into the wall, toward -X
  float x_prev = sim.state().position.x();
  for (int i = 0; i < 3; ++i) {
    const StepResult r = sim.step(Action::MoveForward);
    EXPECT_TRUE(r.collided) << i;  // moved less than commanded
    EXPECT_GT(r.moved, 0.15) << i;
    EXPECT_LT(r.moved, 0.25 - 1e-3) << i;
    const Vec3f p = sim.state().position;
    EXPECT_NEAR(p.z(), wall_z, 2e-3) << i;  // stays on the boundary
    // Slides parallel to the wall by the step's X component (0.25 · sin 45° = 0.177).
    EXPECT_NEAR(x_prev - p.x(), 0.25 * std::sin(deg(45)), 5e-3) << i;
    x_prev = p.x();
  }
  // Straight along the wall (facing -X) nothing collides.
  const Vec3f slid = sim.state().position;
  sim.reset(sim.state().position, deg(90));  // an aliasing argument is fine
  EXPECT_EQ(sim.state().position, slid);
  const StepResult along = sim.step(Action::MoveForward);
  EXPECT_FALSE(along.collided);
  EXPECT_NEAR(along.moved, 0.25, 1e-4);
}

TEST(Simulator, OffMeshStartNeverMoves) {
  Simulator sim(wall_navmesh());
  const Vec3f far(50.f, 0.f, 50.f);
  const ResetResult r = sim.reset(far, 0.0);
  EXPECT_FALSE(r.on_navmesh);
  EXPECT_FALSE(sim.on_navmesh());
  EXPECT_EQ(sim.state().position, far);
  const StepResult s = sim.step(Action::MoveForward);
  EXPECT_TRUE(s.collided);
  EXPECT_EQ(s.moved, 0.0);
  EXPECT_EQ(sim.state().position, far);
}

TEST(Simulator, ResetSnapsOntoTheNavmesh) {
  Simulator sim(wall_navmesh());
  const ResetResult r = sim.reset(Vec3f(5.f, 0.3f, 6.f), 0.0);
  ASSERT_TRUE(r.on_navmesh);
  EXPECT_NEAR(sim.state().position.y(), on_floor(5, 6).y(), 1e-5);
  EXPECT_NEAR(r.snap_distance, 0.3 - on_floor(5, 6).y(), 1e-5);
}
