#pragma once
/// @file The agent's body as the navmesh sees it: a cylinder with a step height and a slope
/// limit, plus the camera height. Habitat rebuilds the navmesh from the agent's own radius and
/// height, so geodesic distances depend on the agent; presets name the bodies this project uses.
#include <beyond/core/io.hpp>
#include <beyond/core/params.hpp>
#include <beyond/nav/navmesh.hpp>

#include <string>
#include <vector>

namespace beyond {

struct AgentSpec {
  std::string name = "default";  ///< preset name or a user label, not empty
  double radius = 0.1;           ///< body cylinder radius (m, [0, 5])
  double height = 1.5;           ///< body cylinder height (m, [0.01, 10])
  double max_climb = 0.2;        ///< max step height (m, [0, 5])
  double max_slope = 45.0;       ///< max walkable slope (degrees, [0, 90))
  double sensor_height = 1.5;    ///< camera height above the floor (m, [0, 10])

  /// Habitat's default NavMeshSettings with the agent's radius, height, climb and slope.
  NavMeshSettings navmesh_settings() const;
  /// Throws InputError(source, field, ...) naming the first out-of-range field, in the format of
  /// ParamTable.
  void validate(const std::string& source = "agent spec") const;
  bool operator==(const AgentSpec& o) const;
  bool operator!=(const AgentSpec& o) const { return !(*this == o); }
};

/// The preset names, sorted: "default" (Habitat's defaults: r 0.1, h 1.5, camera 1.5),
/// "habitat-mp3d-2020" (ObjectNav challenge 2020: r 0.18, h 0.88, camera 0.88),
/// "locobot" (Habitat's LoCoBot-matched body, PointNav challenge 2020: r 0.18, h 0.88,
/// camera 0.88), "vribot" (the thesis robot: r 0.2, h 1.0, Kinect at 0.95).
std::vector<std::string> agent_preset_names();
/// The preset called `name`; throws UsageError listing the valid names.
AgentSpec agent_preset(const std::string& name);

/// The parameter table (keys, units, ranges, docs) of AgentSpec's numeric fields ("name" is read
/// beside it), declared once in agent.cpp.
const ParamTable<AgentSpec>& agent_spec_params();

json to_json(const AgentSpec& a);
/// Reads an object with keys name, radius, height, max_climb, max_slope, sensor_height; missing
/// keys keep the "default" preset's value; unknown keys or bad values throw InputError, e.g.
/// `agent.json: radius: -1 is out of range (expected a number in [0, 5])`.
AgentSpec agent_spec_from_json(const json& j, const std::string& source = "<json>");

}  // namespace beyond
