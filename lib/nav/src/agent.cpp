#include <beyond/core/error.hpp>
#include <beyond/nav/agent.hpp>

#include <algorithm>

namespace beyond {

namespace {

AgentSpec make(const char* name, double radius, double height, double sensor_height) {
  AgentSpec a;
  a.name = name;
  a.radius = radius;
  a.height = height;
  a.sensor_height = sensor_height;
  return a;  // max_climb 0.2 m and max_slope 45° as Habitat's agent defaults
}

const std::vector<AgentSpec>& presets() {
  // Sorted by name. Sources: habitat-sim NavMeshSettings defaults and default sensor height
  // (1.5 m); habitat-challenge 2020 configs (ObjectNav MP3D and the LoCoBot-matched PointNav
  // body both use radius 0.18, height 0.88, camera at 0.88 m); the thesis' VRIBot (~1 m tall,
  // Kinect v1 at ~0.95 m, ~0.2 m radius).
  static const std::vector<AgentSpec> p = {
      make("default", 0.1, 1.5, 1.5),
      make("habitat-mp3d-2020", 0.18, 0.88, 0.88),
      make("locobot", 0.18, 0.88, 0.88),
      make("vribot", 0.2, 1.0, 0.95),
  };
  return p;
}

}  // namespace

const ParamTable<AgentSpec>& agent_spec_params() {
  using A = AgentSpec;
  static const ParamTable<A> table = [] {
    ParamTable<A> t;
    t.number("radius", &A::radius, 0.0, 5.0, "m", "body cylinder radius")
        .number("height", &A::height, 0.01, 10.0, "m", "body cylinder height")
        .number("max_climb", &A::max_climb, 0.0, 5.0, "m", "max step height")
        .number("max_slope", &A::max_slope, 0.0, 90.0, "deg", "max walkable slope", false, true)
        .number("sensor_height", &A::sensor_height, 0.0, 10.0, "m",
                "camera height above the floor");
    return t;
  }();
  return table;
}

NavMeshSettings AgentSpec::navmesh_settings() const {
  NavMeshSettings s;
  s.agent_radius = radius;
  s.agent_height = height;
  s.agent_max_climb = max_climb;
  s.agent_max_slope = max_slope;
  return s;
}

void AgentSpec::validate(const std::string& source) const {
  if (name.empty()) params_detail::fail(source, "name", "\"\" is empty", "a non-empty string");
  agent_spec_params().validate(*this, source, "");
}

bool AgentSpec::operator==(const AgentSpec& o) const {
  return name == o.name && radius == o.radius && height == o.height && max_climb == o.max_climb &&
         max_slope == o.max_slope && sensor_height == o.sensor_height;
}

std::vector<std::string> agent_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : presets()) names.push_back(p.name);
  return names;
}

AgentSpec agent_preset(const std::string& name) {
  for (const auto& p : presets())
    if (p.name == name) return p;
  std::string valid;
  for (const auto& n : agent_preset_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw UsageError("unknown agent preset '" + name + "' (valid: " + valid + ")");
}

json to_json(const AgentSpec& a) {
  json j = agent_spec_params().to_json(a);
  j["name"] = a.name;
  return j;
}

AgentSpec agent_spec_from_json(const json& j, const std::string& source) {
  const json scalars = agent_spec_params().table_part(j, source, "", {"name"});
  AgentSpec a;
  if (j.contains("name"))
    a.name = params_detail::read_string(j["name"], source, "name", "a non-empty string");
  agent_spec_params().read(scalars, source, "", a);
  a.validate(source);
  return a;
}

}  // namespace beyond
