#pragma once
// Hand-built scenes for the simulator and task tests: floors and walls as boxes, the navmesh of
// the ObjectNav challenge 2020 agent (radius 0.18, height 0.88); angles in radians.
#include <beyond/nav/agent.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/scene/scene.hpp>

#include <utility>

#include "../common/test_scenes.hpp"

namespace beyond::test {

constexpr double kPi = 3.14159265358979323846;

/// `d` degrees in radians.
inline double deg(double d) {
  return d * kPi / 180.0;
}

// A 10 x 10 m floor (top at y = 0) cut by a 0.2 m wall over z in [2, 2.2] along the whole X
// extent: a large north island (z from about 2.4 to 9.8 after the 0.2 m erosion) and a small
// south island (z from about 0.2 to 1.8).
inline Scene wall_scene() {
  Scene s;
  s.id = "walls";
  add_box(s, Vec3f(0, -0.1f, 0), Vec3f(10, 0, 10));
  add_box(s, Vec3f(0, 0, 2), Vec3f(10, 2.5f, 2.2f));
  return s;
}

// The navmesh of wall_scene(), built once.
inline const NavMesh& wall_navmesh() {
  static const NavMesh nav =
      NavMesh::build(wall_scene(), agent_preset("habitat-mp3d-2020").navmesh_settings());
  return nav;
}

// The navmesh point nearest to (x, 0, z).
inline Vec3f on_floor(float x, float z) {
  return *wall_navmesh().snap(Vec3f(x, 0.f, z));
}

}  // namespace beyond::test
