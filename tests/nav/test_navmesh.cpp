#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/navmesh.hpp>

#include <gtest/gtest.h>

#include "../common/test_scenes.hpp"

#include <unistd.h>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <thread>

using namespace beyond;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() /
               ("beyond_test_navmesh_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using test::add_box;

// A floor slab whose top is at y = 0 over [x0, x1] x [z0, z1].
void add_floor(Scene& s, float x0, float z0, float x1, float z1) {
  add_box(s, Vec3f(x0, -0.1f, z0), Vec3f(x1, 0.f, z1));
}
// A 2.5 m wall over [x0, x1] x [z0, z1].
void add_wall(Scene& s, float x0, float z0, float x1, float z1) {
  add_box(s, Vec3f(x0, 0.f, z0), Vec3f(x1, 2.5f, z1));
}

Scene floor_scene() {
  Scene s;
  s.id = "floor10";
  add_floor(s, 0, 0, 10, 10);
  return s;
}

Scene two_floors_scene() {
  Scene s;
  s.id = "two_floors";
  add_floor(s, 0, 0, 4.3f, 4.3f);    // eroded to about 4 x 4 = 16 m²
  add_floor(s, 6, 0, 10.3f, 12.3f);  // eroded to about 4 x 12 = 48 m²
  return s;
}

// A 10 x 6 room split at x = 5 by a 0.2 m wall with a 1 m door at z in [2.5, 3.5].
Scene door_scene(bool door = true) {
  Scene s;
  s.id = door ? "door" : "wall";
  add_floor(s, 0, 0, 10, 6);
  if (door) {
    add_wall(s, 4.9f, 0, 5.1f, 2.5f);
    add_wall(s, 4.9f, 3.5f, 5.1f, 6);
  } else {
    add_wall(s, 4.9f, 0, 5.1f, 6);
  }
  return s;
}

// One 30 x 30 m storey with ~20 interior walls, each with a door-sized gap.
Scene house_like_scene() {
  Scene s;
  s.id = "house30";
  add_floor(s, 0, 0, 30, 30);
  add_wall(s, 0, 0, 30, 0.12f);
  add_wall(s, 0, 29.88f, 30, 30);
  add_wall(s, 0, 0, 0.12f, 30);
  add_wall(s, 29.88f, 0, 30, 30);
  for (int i = 1; i <= 4; ++i) {
    const float c = 6.f * static_cast<float>(i);
    for (int j = 0; j < 5; j += 2) {
      const float a = 6.f * static_cast<float>(j), b = a + 6.f;
      add_wall(s, c - 0.06f, a, c + 0.06f, a + 2.5f);  // along Z, door at [a+2.5, a+3.5]
      add_wall(s, c - 0.06f, a + 3.5f, c + 0.06f, b);
    }
    add_wall(s, 0, c - 0.06f, 2.5f, c + 0.06f);  // along X, door at [2.5, 3.5]
    add_wall(s, 3.5f, c - 0.06f, 30, c + 0.06f);
  }
  return s;
}

// An upward-facing quad given counter-clockwise seen from +Y.
void add_quad(Scene& s, const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d) {
  const int base = static_cast<int>(s.positions.size());
  for (const Vec3f& p : {a, b, c, d}) s.positions.push_back(p);
  s.triangles.emplace_back(base, base + 1, base + 2);
  s.triangles.emplace_back(base, base + 2, base + 3);
  s.triangle_object.insert(s.triangle_object.end(), {0, 0});
}

// Floor, a 1.2 m ramp, a landing and 0.15 m steps, with pillars: many polygons whose detail
// meshes carry extra height samples.
Scene ramp_scene() {
  Scene s;
  s.id = "ramp";
  add_quad(s, {0, 0, 4}, {3, 0, 4}, {3, 0, 0}, {0, 0, 0});
  add_quad(s, {3, 0, 4}, {6, 1.2f, 4}, {6, 1.2f, 0}, {3, 0, 0});
  add_quad(s, {6, 1.2f, 4}, {9, 1.2f, 4}, {9, 1.2f, 0}, {6, 1.2f, 0});
  for (int i = 0; i < 6; ++i) {
    const float y = 1.2f + 0.15f * static_cast<float>(i + 1), x = 9 + 0.3f * static_cast<float>(i);
    add_quad(s, {x, y, 4}, {x + 0.3f, y, 4}, {x + 0.3f, y, 0}, {x, y, 0});
  }
  add_box(s, Vec3f(4.2f, -1, 1.5f), Vec3f(4.8f, 3, 2.5f));
  add_box(s, Vec3f(1.2f, -1, 0.5f), Vec3f(1.6f, 3, 1.2f));
  add_box(s, Vec3f(7, 0, 2.8f), Vec3f(7.5f, 3, 3.3f));
  add_box(s, Vec3f(10, 0, 1), Vec3f(10.3f, 3, 1.4f));
  return s;
}

const NavMeshSettings kDefaults{};

double triangle_area(const TriMesh& m, const Vec3i& t) {
  const Vec3f a = m.positions[static_cast<size_t>(t[0])];
  const Vec3f b = m.positions[static_cast<size_t>(t[1])];
  const Vec3f c = m.positions[static_cast<size_t>(t[2])];
  return 0.5 * static_cast<double>((b - a).cross(c - a).norm());
}

// Components of the triangle graph where triangles sharing an edge are adjacent.
int edge_components(const TriMesh& m) {
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      edges[{a, b}].push_back(static_cast<int>(t));
    }
  std::vector<int> parent(m.triangles.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::function<int(int)> find = [&](int x) {
    return parent[static_cast<size_t>(x)] == x
               ? x
               : parent[static_cast<size_t>(x)] = find(parent[static_cast<size_t>(x)]);
  };
  for (const auto& [e, ts] : edges)
    for (size_t i = 1; i < ts.size(); ++i) parent[static_cast<size_t>(find(ts[i]))] = find(ts[0]);
  std::set<int> roots;
  for (size_t i = 0; i < parent.size(); ++i) roots.insert(find(static_cast<int>(i)));
  return static_cast<int>(roots.size());
}

// Checks the welded surface is a clean, upward-facing, edge-connected triangle mesh.
void expect_clean_walkable_mesh(const NavMesh& nav) {
  std::vector<int> tri_island;
  const TriMesh m = nav.walkable_mesh(&tri_island);
  ASSERT_FALSE(m.triangles.empty());
  ASSERT_EQ(tri_island.size(), m.triangles.size());
  double area = 0;
  std::map<std::pair<int, int>, int> edge_use;
  std::vector<char> used(m.positions.size(), 0);
  for (const Vec3i& t : m.triangles) {
    const double a = triangle_area(m, t);
    EXPECT_GT(a, 1e-9);
    area += a;
    const Vec3f n =
        (m.positions[static_cast<size_t>(t[1])] - m.positions[static_cast<size_t>(t[0])])
            .cross(m.positions[static_cast<size_t>(t[2])] - m.positions[static_cast<size_t>(t[0])]);
    EXPECT_GT(n.y(), 0.f) << "triangle not wound counter-clockwise seen from above";
    for (int k = 0; k < 3; ++k) {
      used[static_cast<size_t>(t[k])] = 1;
      // Directed edges: consistent orientation means each directed edge is used at most once.
      ++edge_use[{t[k], t[(k + 1) % 3]}];
    }
  }
  for (const auto& [e, n] : edge_use) EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second;
  for (char u : used) EXPECT_TRUE(u);
  EXPECT_NEAR(area, nav.area(), 1e-3 * nav.area());
  EXPECT_EQ(edge_components(m), static_cast<int>(nav.islands().size()));
  // Vertices of different islands are never shared.
  std::vector<int> vertex_island(m.positions.size(), -1);
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int& vi = vertex_island[static_cast<size_t>(m.triangles[t][k])];
      if (vi < 0) vi = tri_island[t];
      EXPECT_EQ(vi, tri_island[t]);
    }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Settings and agents

TEST(NavMeshSettings, DefaultsAreHabitats) {
  NavMeshSettings s;
  s.agent_radius = 0.5;
  s.set_defaults();
  EXPECT_EQ(s.cell_size, 0.05);
  EXPECT_EQ(s.cell_height, 0.2);
  EXPECT_EQ(s.agent_height, 1.5);
  EXPECT_EQ(s.agent_radius, 0.1);
  EXPECT_EQ(s.agent_max_climb, 0.2);
  EXPECT_EQ(s.agent_max_slope, 45.0);
  EXPECT_EQ(s.region_min_size, 20.0);
  EXPECT_EQ(s.region_merge_size, 20.0);
  EXPECT_EQ(s.edge_max_len, 12.0);
  EXPECT_EQ(s.edge_max_error, 1.3);
  EXPECT_EQ(s.verts_per_poly, 6);
  EXPECT_EQ(s.detail_sample_dist, 6.0);
  EXPECT_EQ(s.detail_sample_max_error, 1.0);
  EXPECT_TRUE(s.filter_low_hanging_obstacles);
  EXPECT_TRUE(s.filter_ledge_spans);
  EXPECT_TRUE(s.filter_walkable_low_height_spans);
}

TEST(NavMeshSettings, JsonRoundTripAndStableHash) {
  NavMeshSettings s;
  s.agent_radius = 0.18;
  s.agent_height = 0.88;
  s.verts_per_poly = 5;
  s.filter_ledge_spans = false;
  const json j = to_json(s);
  EXPECT_EQ(j.size(), 16u);
  const NavMeshSettings back = navmesh_settings_from_json(json::parse(j.dump()));
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.hash(), s.hash());
  EXPECT_NE(s.hash(), NavMeshSettings{}.hash());
  // Partial objects keep the defaults for missing keys.
  EXPECT_EQ(navmesh_settings_from_json(json::object()), NavMeshSettings{});
  EXPECT_EQ(navmesh_settings_from_json(json{{"agent_radius", 0.18}}).agent_radius, 0.18);
}

TEST(NavMeshSettings, BadValuesNameTheField) {
  auto field_of = [](const json& j) -> std::string {
    try {
      navmesh_settings_from_json(j, "settings.json");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "settings.json");
      return e.field();
    }
    return "<no error>";
  };
  EXPECT_EQ(field_of({{"agent_radius", -0.1}}), "agent_radius");
  EXPECT_EQ(field_of({{"agent_max_slope", 90.0}}), "agent_max_slope");
  EXPECT_EQ(field_of({{"verts_per_poly", 7}}), "verts_per_poly");
  EXPECT_EQ(field_of({{"cell_size", "0.05"}}), "cell_size");
  EXPECT_EQ(field_of({{"cell_size", nullptr}}), "cell_size");
  EXPECT_EQ(field_of({{"agent_radus", 0.1}}), "agent_radus");
  EXPECT_EQ(field_of({{"agent_height", 0.3}}), "agent_height");  // under 3 cell heights
  EXPECT_EQ(field_of({{"filter_ledge_spans", 1}}), "filter_ledge_spans");
  NavMeshSettings s;
  s.cell_size = std::nan("");
  EXPECT_THROW(s.validate(), InputError);
  EXPECT_THROW(NavMesh::build(floor_scene(), s), InputError);
}

TEST(NavMeshSettings, ErrorsHaveTheParamTableFormat) {
  auto error_of = [](const json& j) -> std::string {
    try {
      navmesh_settings_from_json(j, "settings.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  };
  EXPECT_EQ(error_of({{"agent_radius", -0.1}}),
            "settings.json: agent_radius: -0.1 is out of range (expected a number in [0, 5])");
  EXPECT_EQ(error_of({{"agent_max_slope", 90.0}}),
            "settings.json: agent_max_slope: 90 is out of range (expected a number in [0, 90))");
  EXPECT_EQ(error_of({{"verts_per_poly", 7}}),
            "settings.json: verts_per_poly: 7 is out of range (expected an integer in [3, 6])");
  EXPECT_EQ(error_of({{"cell_size", "0.05"}}),
            "settings.json: cell_size: \"0.05\" is not a number (expected a number in [0.0001, "
            "1])");
  EXPECT_EQ(error_of({{"filter_ledge_spans", 1}}),
            "settings.json: filter_ledge_spans: 1 is not a boolean (expected true or false)");
  EXPECT_EQ(error_of({{"agent_height", 0.3}}),
            "settings.json: agent_height: 0.3 is under 3 cell heights (expected a number above 2 "
            "x cell_height = 0.4; Recast needs 3 whole cells)");
  EXPECT_EQ(error_of({{"agent_radus", 0.1}}).substr(0, 61),
            "settings.json: agent_radus: unknown parameter (expected one o");
  EXPECT_EQ(error_of(json::array()).substr(0, 65),
            "settings.json: [] is not an object (expected an object with keys ");
  // An integral float is an integer, as before.
  EXPECT_EQ(navmesh_settings_from_json(json::parse(R"({"verts_per_poly": 5.0})")).verts_per_poly,
            5);
  NavMeshSettings s;
  s.cell_size = std::nan("");
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "navmesh settings: cell_size: nan is out of range (expected a number in [0.0001, "
              "1])");
  }
}

TEST(NavMeshSettings, ToJsonAndHashAreUnchanged) {
  // The hash keys navmesh caches: the table must keep the canonical JSON byte for byte.
  EXPECT_EQ(to_json(NavMeshSettings{}).dump(),
            R"({"agent_height":1.5,"agent_max_climb":0.2,"agent_max_slope":45.0,)"
            R"("agent_radius":0.1,"cell_height":0.2,"cell_size":0.05,"detail_sample_dist":6.0,)"
            R"("detail_sample_max_error":1.0,"edge_max_error":1.3,"edge_max_len":12.0,)"
            R"("filter_ledge_spans":true,"filter_low_hanging_obstacles":true,)"
            R"("filter_walkable_low_height_spans":true,"region_merge_size":20.0,)"
            R"("region_min_size":20.0,"verts_per_poly":6})");
  EXPECT_EQ(NavMeshSettings{}.hash(), 5116470063147763748ull);
  EXPECT_EQ(agent_preset("habitat-mp3d-2020").navmesh_settings().hash(), 15189613304574305824ull);
  EXPECT_EQ(agent_preset("vribot").navmesh_settings().hash(), 16863880002747686226ull);
  EXPECT_EQ(navmesh_settings_params().describe().size(), 16u);
}

TEST(AgentSpec, PresetsAndDerivedSettings) {
  const std::vector<std::string> names = agent_preset_names();
  EXPECT_EQ(names, (std::vector<std::string>{"default", "habitat-mp3d-2020", "locobot", "vribot"}));
  const AgentSpec mp3d = agent_preset("habitat-mp3d-2020");
  EXPECT_EQ(mp3d.radius, 0.18);
  EXPECT_EQ(mp3d.height, 0.88);
  EXPECT_EQ(mp3d.max_climb, 0.2);
  EXPECT_EQ(mp3d.max_slope, 45.0);
  EXPECT_EQ(mp3d.sensor_height, 0.88);
  const AgentSpec vri = agent_preset("vribot");
  EXPECT_NEAR(vri.radius, 0.2, 1e-9);
  EXPECT_NEAR(vri.height, 1.0, 1e-9);
  EXPECT_NEAR(vri.sensor_height, 0.95, 1e-9);
  const AgentSpec loco = agent_preset("locobot");
  EXPECT_EQ(loco.radius, 0.18);
  const AgentSpec def = agent_preset("default");
  EXPECT_EQ(def.navmesh_settings(), NavMeshSettings{});

  // The navmesh is rebuilt from the agent's own body; everything else stays Habitat's default.
  const NavMeshSettings s = mp3d.navmesh_settings();
  EXPECT_EQ(s.agent_radius, 0.18);
  EXPECT_EQ(s.agent_height, 0.88);
  EXPECT_EQ(s.cell_size, 0.05);
  EXPECT_EQ(s.edge_max_error, 1.3);

  try {
    agent_preset("turtlebot");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    const std::string msg = e.what();
    for (const auto& n : names) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(AgentSpec, JsonRoundTripAndErrors) {
  AgentSpec a = agent_preset("vribot");
  a.name = "my robot";
  EXPECT_EQ(agent_spec_from_json(json::parse(to_json(a).dump())), a);
  EXPECT_THROW(agent_spec_from_json({{"radius", -1.0}}), InputError);
  EXPECT_THROW(agent_spec_from_json({{"radius", nullptr}}), InputError);
  try {
    agent_spec_from_json({{"wheelbase", 0.3}}, "agent.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "wheelbase");
  }
}

TEST(AgentSpec, ErrorsHaveTheParamTableFormatAndToJsonIsUnchanged) {
  auto error_of = [](const json& j) -> std::string {
    try {
      agent_spec_from_json(j, "agent.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "<no error>";
  };
  EXPECT_EQ(error_of({{"radius", -1.0}}),
            "agent.json: radius: -1 is out of range (expected a number in [0, 5])");
  EXPECT_EQ(error_of({{"max_slope", 90}}),
            "agent.json: max_slope: 90 is out of range (expected a number in [0, 90))");
  EXPECT_EQ(error_of({{"height", nullptr}}),
            "agent.json: height: null is not a number (expected a number in [0.01, 10])");
  EXPECT_EQ(error_of({{"wheelbase", 0.3}}),
            "agent.json: wheelbase: unknown parameter (expected one of: radius, height, "
            "max_climb, max_slope, sensor_height, name)");
  EXPECT_EQ(error_of({{"name", ""}}),
            "agent.json: name: \"\" is empty (expected a non-empty string)");
  EXPECT_EQ(error_of({{"name", 3}}),
            "agent.json: name: 3 is not a string (expected a non-empty string)");
  EXPECT_EQ(error_of(json::array()).substr(0, 62),
            "agent.json: [] is not an object (expected an object with keys ");
  // The bytes of to_json feed run fingerprints.
  EXPECT_EQ(to_json(agent_preset("habitat-mp3d-2020")).dump(),
            R"({"height":0.88,"max_climb":0.2,"max_slope":45.0,"name":"habitat-mp3d-2020",)"
            R"("radius":0.18,"sensor_height":0.88})");
  for (const auto& n : agent_preset_names())
    EXPECT_EQ(agent_spec_from_json(to_json(agent_preset(n))), agent_preset(n)) << n;
}

// ---------------------------------------------------------------------------------------------
// Build, islands, snapping

TEST(NavMesh, SingleFloorIsOneErodedIsland) {
  const NavMesh nav = NavMesh::build(floor_scene(), kDefaults);
  ASSERT_EQ(nav.islands().size(), 1u);
  EXPECT_GT(nav.num_polygons(), 0);
  EXPECT_FALSE(nav.build_info().from_cache);
  // Eroded by the agent radius from the floor's edges (which are ledges); Recast also drops
  // the outermost cell as a ledge span, so the band is between r and r + cell.
  const double r = kDefaults.agent_radius, cs = kDefaults.cell_size;
  const double hi = (10 - 2 * r) * (10 - 2 * r), lo = (10 - 2 * (r + cs)) * (10 - 2 * (r + cs));
  EXPECT_GT(nav.area(), lo - 0.5);
  EXPECT_LT(nav.area(), hi + 0.1);
  EXPECT_NEAR(nav.islands()[0].area, nav.area(), 1e-9);
  const Aabb b = nav.bounds();
  EXPECT_NEAR(b.lo.x(), r, cs + 0.02);
  EXPECT_NEAR(b.hi.x(), 10 - r, cs + 0.02);
  EXPECT_NEAR(b.lo.y(), 0.0, 0.25);

  const auto snapped = nav.snap(Vec3f(5, 0.3f, 5));
  ASSERT_TRUE(snapped);
  EXPECT_NEAR(snapped->x(), 5, 1e-4);
  EXPECT_NEAR(snapped->z(), 5, 1e-4);
  EXPECT_NEAR(snapped->y(), 0, 0.21);  // the detail mesh sits within a cell height of the floor
  EXPECT_FALSE(nav.snap(Vec3f(30, 0, 30)));
  EXPECT_FALSE(nav.snap(Vec3f(5, 0, 5), Vec3f(0.5f, -1.f, 0.5f)));  // negative box: nothing

  EXPECT_TRUE(nav.is_navigable(Vec3f(5, 0, 5)));
  EXPECT_TRUE(nav.is_navigable(Vec3f(1, 0.4f, 9)));
  EXPECT_FALSE(nav.is_navigable(Vec3f(5, 3, 5)));      // far above the floor
  EXPECT_FALSE(nav.is_navigable(Vec3f(11, 0, 5)));     // beside the floor
  EXPECT_FALSE(nav.is_navigable(Vec3f(0.02f, 0, 5)));  // inside the erosion band
  EXPECT_FALSE(nav.is_navigable(Vec3f(NAN, 0, 5)));
  EXPECT_EQ(nav.island_of(Vec3f(5, 0, 5)), 0);
  EXPECT_FALSE(nav.island_of(Vec3f(50, 0, 50)));
  expect_clean_walkable_mesh(nav);
}

TEST(NavMesh, TwoFloorsAreTwoIslandsWithAreasAndRadii) {
  const NavMesh nav = NavMesh::build(two_floors_scene(), kDefaults);
  ASSERT_EQ(nav.islands().size(), 2u);
  const int ia = *nav.island_of(Vec3f(2, 0, 2));
  const int ib = *nav.island_of(Vec3f(8, 0, 6));
  EXPECT_NE(ia, ib);
  const NavIsland& a = nav.islands()[static_cast<size_t>(ia)];
  const NavIsland& b = nav.islands()[static_cast<size_t>(ib)];
  EXPECT_NEAR(a.area, 16.0, 1.2);
  EXPECT_NEAR(b.area, 48.0, 2.5);
  EXPECT_NEAR(a.area + b.area, nav.area(), 1e-9);
  // Habitat's island radius: the farthest polygon corner from the corners' mean. For a
  // rectangle that is about half its diagonal.
  EXPECT_NEAR(a.radius, 0.5 * std::hypot(4.0, 4.0), 0.15);
  EXPECT_NEAR(b.radius, 0.5 * std::hypot(4.0, 12.0), 0.3);
  EXPECT_NEAR(a.centroid.x(), 2.15, 0.1);
  EXPECT_NEAR(a.centroid.z(), 2.15, 0.1);
  EXPECT_EQ(nav.path(Vec3f(2, 0, 2), Vec3f(8, 0, 6)).status, PathResult::Status::kNoPath);
  expect_clean_walkable_mesh(nav);
}

TEST(NavMesh, OpenSkyIsLeftOutOnlyWhereTheSceneSaysSo) {
  // Two 4.3 x 4.3 m floors; a 3 m ceiling slab over the first only. The flat top of that slab is
  // walkable by slope and height, like an IFC model's roof: a third island of its own.
  Scene s;
  s.id = "roofed";
  add_floor(s, 0, 0, 4.3f, 4.3f);
  add_floor(s, 6, 0, 10.3f, 4.3f);
  add_box(s, Vec3f(0, 3.f, 0), Vec3f(4.3f, 3.2f, 4.3f));
  const NavMesh all = NavMesh::build(s, kDefaults);
  EXPECT_EQ(all.islands().size(), 3u);
  EXPECT_TRUE(all.island_of(Vec3f(8, 0, 2)));  // Habitat's rule: the open sky is walkable
  EXPECT_TRUE(all.is_navigable(Vec3f(2, 3.2f, 2)));

  s.open_sky_walkable = false;
  const NavMesh indoor = NavMesh::build(s, kDefaults);
  ASSERT_EQ(indoor.islands().size(), 1u);
  EXPECT_TRUE(indoor.island_of(Vec3f(2, 0, 2)));   // under the slab: a floor
  EXPECT_FALSE(indoor.island_of(Vec3f(8, 0, 2)));  // nothing above it
  EXPECT_FALSE(indoor.is_navigable(Vec3f(2, 3.2f, 2)));
  EXPECT_TRUE(indoor.is_navigable(Vec3f(2, 0, 2)));
  EXPECT_NEAR(indoor.area(), 16.0, 1.2);
  // Cached navmeshes of the two readings never stand in for each other.
  Scene open = s;
  open.open_sky_walkable = true;
  EXPECT_NE(scene_geometry_hash(s), scene_geometry_hash(open));
}

TEST(NavMesh, NothingWalkableIsAnInputError) {
  Scene s;
  s.id = "tiny";
  add_floor(s, 0, 0, 0.2f, 0.2f);  // smaller than the agent
  EXPECT_THROW(NavMesh::build(s, kDefaults), InputError);
  Scene empty;
  EXPECT_THROW(NavMesh::build(empty, kDefaults), InputError);
}

TEST(NavMesh, RampAndStepsGiveACleanConnectedSurface) {
  const NavMesh nav = NavMesh::build(ramp_scene(), kDefaults);
  ASSERT_EQ(nav.islands().size(), 1u);
  EXPECT_GT(nav.num_polygons(), 10);
  EXPECT_GT(nav.build_info().detail_triangles, nav.num_polygons());
  const PathResult p = nav.path(Vec3f(0.5f, 0, 2), Vec3f(10.6f, 2.1f, 2.5f));
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  EXPECT_GT(p.points.back().y(), 1.9f);  // climbed the ramp and the steps
  EXPECT_GE(p.length, (p.points.back() - p.points.front()).norm() - 1e-4);
  expect_clean_walkable_mesh(nav);
}

// Two storeys, the upper slab (2.50 to 2.70 m) with an opening over a straight stair of solid
// treads 0.25 m deep and 1.2 m wide. `gap_m` of open floor is left between the top tread and the
// slab (FZK-Haus' spiral stair leaves 0.16 to 0.37 m: docs/real-buildings.md).
Scene stair_scene(float rise, float gap_m) {
  Scene s;
  s.id = "stair";
  add_floor(s, 0, 0, 7, 4);
  const int treads = static_cast<int>(std::ceil(2.7f / rise)) - 1;
  const float end = 1.f + 0.25f * static_cast<float>(treads);
  for (int i = 0; i < treads; ++i) {
    const float x = 1.f + 0.25f * static_cast<float>(i);
    add_box(s, Vec3f(x, 0, 0.2f), Vec3f(x + 0.25f, rise * static_cast<float>(i + 1), 1.4f));
  }
  add_box(s, Vec3f(end + gap_m, 2.5f, 0), Vec3f(7, 2.7f, 4));     // the slab beyond the stair
  add_box(s, Vec3f(0, 2.5f, 1.6f), Vec3f(end + gap_m, 2.7f, 4));  // and beside it
  return s;
}

TEST(NavMesh, AStairTheBodyCanClimbJoinsTwoStoreysAndAGapAtItsTopDoesNot) {
  const NavMeshSettings body = agent_preset("habitat-mp3d-2020").navmesh_settings();  // climb 0.2
  const Vec3f below(3, 0, 3), above(6, 2.7f, 2);
  auto expect_joined = [&](const Scene& s, bool joined) {
    const NavMesh nav = NavMesh::build(s, body);
    ASSERT_TRUE(nav.island_of(below) && nav.island_of(above));
    EXPECT_EQ(*nav.island_of(below) == *nav.island_of(above), joined);
    const PathResult p = nav.path(below, above);
    EXPECT_EQ(p.ok(), joined) << to_string(p.status);
    if (joined) {
      EXPECT_GT(p.points.back().y(), 2.5f);  // on the upper storey (to a cell height, 0.2 m)
      // Up 15 treads of 0.25 m: at least the stair's run and rise.
      EXPECT_GT(p.length, std::hypot(3.75, 2.7));
    }
  };
  expect_joined(stair_scene(0.177f, 0.f), true);    // FZK-Haus' rise, 15 treads
  expect_joined(stair_scene(0.177f, 0.3f), false);  // no floor to step onto at the top
  expect_joined(stair_scene(0.3f, 0.f), false);     // each step above the body's climb
}

TEST(WeldTriangleSoup, WeldsSplitsTJunctionsDropsDegeneratesAndWindsUp) {
  // Left: one triangle whose edge x = 0, z in [0, 2] meets two right triangles at (0, 0, 1).
  const Vec3f a(0, 0, 0), b(0, 0, 2), m(0, 0, 1), l(-1, 0, 1), r(1, 0, 1);
  const Vec3f jitter(5e-5f, 0, 0);                       // under the 1e-4 m weld tolerance
  std::vector<Vec3f> soup = {a,          b, l,           // wound clockwise seen from above
                             a + jitter, r, m,           // right, lower
                             m,          r, b - jitter,  // right, upper
                             a,          m, b};          // collinear: degenerate
  std::vector<int> groups = {0, 0, 0, 0};
  std::vector<int> out_groups;
  const TriMesh w = weld_triangle_soup(soup, &groups, &out_groups);
  EXPECT_EQ(w.positions.size(), 5u);
  EXPECT_EQ(w.triangles.size(), 4u);  // the left triangle split in two, the degenerate dropped
  EXPECT_EQ(out_groups, std::vector<int>(4, 0));
  std::map<std::pair<int, int>, int> directed, undirected;
  for (const Vec3i& t : w.triangles) {
    const Vec3f n =
        (w.positions[static_cast<size_t>(t[1])] - w.positions[static_cast<size_t>(t[0])])
            .cross(w.positions[static_cast<size_t>(t[2])] - w.positions[static_cast<size_t>(t[0])]);
    EXPECT_GT(n.y(), 0.f);
    for (int k = 0; k < 3; ++k) {
      const int u = t[k], v = t[(k + 1) % 3];
      ++directed[{u, v}];
      ++undirected[{std::min(u, v), std::max(u, v)}];
    }
  }
  for (const auto& [e, n] : directed) EXPECT_EQ(n, 1);
  int interior = 0;
  for (const auto& [e, n] : undirected) interior += n == 2;
  // (a,m) and (m,b) across x = 0, (m,r) between the right two, (m,l) between the left halves.
  EXPECT_EQ(interior, 4);
  EXPECT_EQ(edge_components(w), 1);

  // Different groups never share vertices, even at the same place.
  const std::vector<Vec3f> two = {a, l, b, a, b, r};
  const std::vector<int> g2 = {0, 1};
  const TriMesh w2 = weld_triangle_soup(two, &g2);
  EXPECT_EQ(w2.positions.size(), 6u);
  EXPECT_EQ(edge_components(w2), 2);
}

// ---------------------------------------------------------------------------------------------
// Paths

TEST(NavMesh, PathGoesThroughTheDoor) {
  const NavMesh nav = NavMesh::build(door_scene(), kDefaults);
  ASSERT_EQ(nav.islands().size(), 1u);
  const Vec3f a(2.5f, 0, 1), b(7.5f, 0, 1);
  const PathResult p = nav.path(a, b);
  ASSERT_EQ(p.status, PathResult::Status::kOk) << to_string(p.status);
  ASSERT_GE(p.points.size(), 3u);
  EXPECT_NEAR(p.points.front().x(), a.x(), 1e-3);
  EXPECT_NEAR(p.points.back().x(), b.x(), 1e-3);
  // Hand computed: around the door jamb corners at (4.9 - d, 2.5 + d) and (5.1 + d, 2.5 + d)
  // with the erosion d between r = 0.1 and r + cell = 0.15: 6.00 .. 6.08 m.
  EXPECT_GE(p.length, 5.0);
  EXPECT_GT(p.length, 5.95);
  EXPECT_LT(p.length, 6.15);
  double sum = 0;
  bool crossed_in_gap = false;
  for (size_t i = 1; i < p.points.size(); ++i) {
    const Vec3f u = p.points[i - 1], v = p.points[i];
    sum += static_cast<double>((v - u).norm());
    if ((u.x() - 5) * (v.x() - 5) <= 0 && u.x() != v.x()) {
      const float t = (5 - u.x()) / (v.x() - u.x());
      const float z = u.z() + t * (v.z() - u.z());
      crossed_in_gap = crossed_in_gap || (z > 2.5f && z < 3.5f);
    }
  }
  EXPECT_NEAR(sum, p.length, 1e-4);
  EXPECT_TRUE(crossed_in_gap);
  // Symmetric.
  EXPECT_NEAR(nav.path(b, a).length, p.length, 1e-3);
  // Same point: zero length.
  const PathResult zero = nav.path(a, a);
  EXPECT_EQ(zero.status, PathResult::Status::kOk);
  EXPECT_EQ(zero.length, 0.0);
  // Off-mesh ends are reported as such.
  EXPECT_EQ(nav.path(Vec3f(50, 0, 50), b).status, PathResult::Status::kStartOffMesh);
  EXPECT_EQ(nav.path(a, Vec3f(50, 0, 50)).status, PathResult::Status::kGoalOffMesh);
  expect_clean_walkable_mesh(nav);
}

TEST(NavMesh, FullWallMeansNoPath) {
  const NavMesh nav = NavMesh::build(door_scene(false), kDefaults);
  EXPECT_EQ(nav.islands().size(), 2u);
  const PathResult p = nav.path(Vec3f(2.5f, 0, 1), Vec3f(7.5f, 0, 1));
  EXPECT_EQ(p.status, PathResult::Status::kNoPath);
  EXPECT_FALSE(p.ok());
  EXPECT_TRUE(p.points.empty());
  EXPECT_EQ(p.length, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Motion

TEST(NavMesh, TryStepStopsAtTheWallWithoutSliding) {
  // Wall at x = 5 with a passage at z > 8, so both sides are one island.
  Scene s;
  s.id = "step";
  add_floor(s, 0, 0, 10, 10);
  add_wall(s, 4.9f, 0, 5.1f, 8);
  const NavMesh nav = NavMesh::build(s, kDefaults);
  ASSERT_EQ(nav.islands().size(), 1u);
  const Vec3f from(4.5f, 0, 3), to(5.5f, 0, 3.5f);
  const Vec3f start = *nav.snap(from);

  const Vec3f stop = nav.try_step(start, to, false);
  // On the segment, at the mesh boundary in front of the wall (x = 4.9 - erosion).
  EXPECT_GT(stop.x(), 4.9f - 0.2f);
  EXPECT_LT(stop.x(), 4.9f - 0.08f);
  EXPECT_NEAR(stop.z(), 3.f + 0.5f * (stop.x() - 4.5f), 2e-3);
  EXPECT_TRUE(nav.is_navigable(stop));
  const float moved = (stop - start).norm(), commanded = (to - start).norm();
  EXPECT_LT(moved * moved + 1e-5f, commanded * commanded);  // a collision

  const Vec3f slide = nav.try_step(start, to, true);
  EXPECT_NEAR(slide.x(), stop.x(), 0.06);
  EXPECT_GT(slide.z(), stop.z() + 0.1f);  // slid along the wall toward the target's z
  EXPECT_NEAR(slide.z(), 3.5f, 0.02);

  // A free step moves the whole way, with or without sliding.
  const Vec3f free_to(3.5f, 0, 3.25f);
  for (bool sliding : {false, true}) {
    const Vec3f r = nav.try_step(start, free_to, sliding);
    EXPECT_NEAR(r.x(), 3.5f, 1e-3);
    EXPECT_NEAR(r.z(), 3.25f, 1e-3);
  }
  // Off the mesh: no motion.
  const Vec3f off(50, 0, 50);
  EXPECT_EQ(nav.try_step(off, to, false), off);
}

TEST(NavMesh, TryStepDoesNotCrossIslands) {
  const NavMesh nav = NavMesh::build(door_scene(false), kDefaults);
  const Vec3f start = *nav.snap(Vec3f(4.5f, 0, 3));
  // The target snaps to the other island: Habitat returns the start unchanged.
  EXPECT_EQ(nav.try_step(start, Vec3f(5.6f, 0, 3), false), start);
}

// ---------------------------------------------------------------------------------------------
// Sampling

TEST(NavMesh, SamplingIsOnTheMeshDeterministicAndUniformByArea) {
  const NavMesh nav = NavMesh::build(two_floors_scene(), kDefaults);
  const int ia = *nav.island_of(Vec3f(2, 0, 2));
  const int ib = *nav.island_of(Vec3f(8, 0, 6));
  const double area_a = nav.islands()[static_cast<size_t>(ia)].area;
  const double area_b = nav.islands()[static_cast<size_t>(ib)].area;

  Rng r1(123), r2(123), r3(124);
  std::vector<Vec3f> s1, s2, s3;
  for (int i = 0; i < 200; ++i) {
    s1.push_back(*nav.sample_point(r1));
    s2.push_back(*nav.sample_point(r2));
    s3.push_back(*nav.sample_point(r3));
  }
  EXPECT_EQ(s1, s2);
  EXPECT_NE(s1, s3);
  for (const Vec3f& p : s1) EXPECT_TRUE(nav.is_navigable(p, 0.01f)) << p.transpose();

  const int n = 20000;
  Rng rng(7);
  int in_a = 0, in_b = 0, b_low_half = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3f p = *nav.sample_point(rng);
    const int isl = *nav.island_of(p);
    if (isl == ia) ++in_a;
    if (isl == ib) {
      ++in_b;
      if (p.z() < 6.15f) ++b_low_half;
    }
  }
  EXPECT_EQ(in_a + in_b, n);
  const double pa = area_a / (area_a + area_b);  // about 1/4
  const double sigma = std::sqrt(pa * (1 - pa) / n);
  EXPECT_NEAR(static_cast<double>(in_a) / n, pa, 4 * sigma);
  EXPECT_NEAR(static_cast<double>(in_b) / in_a, 3.0, 0.25);
  // Uniform inside an island too: the lower half of floor B gets half its samples.
  EXPECT_NEAR(static_cast<double>(b_low_half) / in_b, 0.5, 4 * std::sqrt(0.25 / in_b));

  // Filters: one island, or only islands large enough.
  SampleFilter only_a;
  only_a.island = ia;
  SampleFilter big;
  big.min_island_radius = 0.5 * (nav.islands()[static_cast<size_t>(ia)].radius +
                                 nav.islands()[static_cast<size_t>(ib)].radius);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(nav.island_of(*nav.sample_point(rng, only_a)), ia);
    EXPECT_EQ(nav.island_of(*nav.sample_point(rng, big)), ib);
  }
  SampleFilter none;
  none.min_island_radius = 100;
  EXPECT_FALSE(nav.sample_point(rng, none));
  SampleFilter missing;
  missing.island = 5;
  EXPECT_FALSE(nav.sample_point(rng, missing));
}

// ---------------------------------------------------------------------------------------------
// Files, cache, threads

TEST(NavMesh, SaveLoadRoundTripGivesIdenticalAnswers) {
  const fs::path dir = temp_dir("roundtrip");
  const NavMesh a = NavMesh::build(door_scene(), kDefaults);
  a.save(dir / "door.navmesh");
  const NavMesh b = NavMesh::load(dir / "door.navmesh");
  EXPECT_EQ(b.settings(), a.settings());
  EXPECT_EQ(b.scene_hash(), a.scene_hash());
  EXPECT_EQ(b.num_polygons(), a.num_polygons());
  EXPECT_EQ(b.area(), a.area());
  ASSERT_EQ(b.islands().size(), a.islands().size());
  EXPECT_EQ(b.islands()[0].radius, a.islands()[0].radius);
  const TriMesh ma = a.walkable_mesh(), mb = b.walkable_mesh();
  EXPECT_EQ(ma.positions, mb.positions);
  EXPECT_EQ(ma.triangles, mb.triangles);
  Rng ra(5), rb(5), rq(9);
  for (int i = 0; i < 50; ++i) {
    const Vec3f pa = *a.sample_point(ra), pb = *b.sample_point(rb);
    EXPECT_EQ(pa, pb);
    const Vec3f q(static_cast<float>(rq.uniform(0, 10)), 0, static_cast<float>(rq.uniform(0, 6)));
    const PathResult x = a.path(pa, q), y = b.path(pb, q);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.length, y.length);
    EXPECT_EQ(x.points, y.points);
    EXPECT_EQ(a.snap(q), b.snap(q));
    EXPECT_EQ(a.try_step(pa, q, false), b.try_step(pb, q, false));
  }
  // Saving is byte-deterministic, for a rebuilt and for a loaded mesh.
  NavMesh::build(door_scene(), kDefaults).save(dir / "again.navmesh");
  b.save(dir / "loaded.navmesh");
  EXPECT_EQ(read_file(dir / "again.navmesh"), read_file(dir / "door.navmesh"));
  EXPECT_EQ(read_file(dir / "loaded.navmesh"), read_file(dir / "door.navmesh"));
  fs::remove_all(dir);
}

TEST(NavMesh, LoadRejectsBadFiles) {
  const fs::path dir = temp_dir("badfiles");
  EXPECT_THROW(NavMesh::load(dir / "missing.navmesh"), InputError);
  write_file_atomic(dir / "junk.navmesh", "definitely not a navmesh");
  EXPECT_THROW(NavMesh::load(dir / "junk.navmesh"), InputError);
  NavMesh::build(floor_scene(), kDefaults).save(dir / "ok.navmesh");
  std::string bytes = read_file(dir / "ok.navmesh");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  write_file_atomic(dir / "flipped.navmesh", bytes);
  try {
    NavMesh::load(dir / "flipped.navmesh");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flipped.navmesh"), std::string::npos);
  }
  write_file_atomic(dir / "cut.navmesh", read_file(dir / "ok.navmesh").substr(0, 100));
  EXPECT_THROW(NavMesh::load(dir / "cut.navmesh"), InputError);
  fs::remove_all(dir);
}

TEST(NavMesh, CacheHitLoadsInsteadOfRebuilding) {
  const fs::path dir = temp_dir("cache");
  const Scene scene = door_scene();
  const NavMesh first = NavMesh::build_cached(scene, kDefaults, dir);
  EXPECT_FALSE(first.build_info().from_cache);
  const fs::path file = NavMesh::cache_path(scene, kDefaults, dir);
  EXPECT_TRUE(fs::exists(file));
  const NavMesh second = NavMesh::build_cached(scene, kDefaults, dir);
  EXPECT_TRUE(second.build_info().from_cache);
  EXPECT_EQ(second.area(), first.area());
  EXPECT_EQ(second.path(Vec3f(2.5f, 0, 1), Vec3f(7.5f, 0, 1)).length,
            first.path(Vec3f(2.5f, 0, 1), Vec3f(7.5f, 0, 1)).length);

  // Other settings or other geometry: another key, so a build.
  NavMeshSettings wide = kDefaults;
  wide.agent_radius = 0.2;
  EXPECT_NE(NavMesh::cache_path(scene, wide, dir), file);
  EXPECT_FALSE(NavMesh::build_cached(scene, wide, dir).build_info().from_cache);
  Scene moved = scene;
  moved.positions[0].x() += 0.01f;
  EXPECT_NE(scene_geometry_hash(moved), scene_geometry_hash(scene));
  EXPECT_FALSE(NavMesh::build_cached(moved, kDefaults, dir).build_info().from_cache);
  // Object ids do not change the geometry hash.
  Scene relabelled = scene;
  relabelled.triangle_object.assign(relabelled.triangles.size(), 3);
  EXPECT_EQ(scene_geometry_hash(relabelled), scene_geometry_hash(scene));

  // A corrupt cache file is rebuilt (and repaired), not an error.
  write_file_atomic(file, "garbage");
  EXPECT_FALSE(NavMesh::build_cached(scene, kDefaults, dir).build_info().from_cache);
  EXPECT_TRUE(NavMesh::build_cached(scene, kDefaults, dir).build_info().from_cache);
  fs::remove_all(dir);
}

TEST(NavMesh, QueriesFromManyThreadsMatchSerialAnswers) {
  const NavMesh nav = NavMesh::build(house_like_scene(), kDefaults);
  Rng rng(11);
  std::vector<std::pair<Vec3f, Vec3f>> pairs;
  for (int i = 0; i < 64; ++i) pairs.emplace_back(*nav.sample_point(rng), *nav.sample_point(rng));
  std::vector<double> serial;
  for (const auto& [a, b] : pairs) serial.push_back(nav.path(a, b).length);

  std::vector<std::vector<double>> shared(4), own(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      const NavQuery q = nav.make_query();
      for (const auto& [a, b] : pairs) {
        shared[static_cast<size_t>(t)].push_back(nav.path(a, b).length);
        own[static_cast<size_t>(t)].push_back(q.path(a, b).length);
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(shared[static_cast<size_t>(t)], serial);
    EXPECT_EQ(own[static_cast<size_t>(t)], serial);
  }
  // All rooms connect through their doors: one island, every sampled pair reachable.
  EXPECT_EQ(nav.islands().size(), 1u);
  for (const auto& [a, b] : pairs) EXPECT_TRUE(nav.path(a, b).ok());
  expect_clean_walkable_mesh(nav);
}

TEST(NavMesh, ExportObjWritesTheWalkableSurface) {
  const fs::path dir = temp_dir("obj");
  const NavMesh nav = NavMesh::build(door_scene(), kDefaults);
  nav.export_obj(dir / "nav.obj");
  const std::string text = read_file(dir / "nav.obj");
  const TriMesh m = nav.walkable_mesh();
  size_t v = 0, f = 0, pos = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    if (line.rfind("v ", 0) == 0) ++v;
    if (line.rfind("f ", 0) == 0) ++f;
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  EXPECT_EQ(v, m.positions.size());
  EXPECT_EQ(f, m.triangles.size());
  fs::remove_all(dir);
}

TEST(NavQuery, RepeatedQueriesAndLengthOnlyPathsGiveTheSameAnswers) {
  // A follower asks one query again and again about the same points (the snap cache), and asks
  // only for lengths: every answer equals a fresh query's with the points.
  const NavMesh nav = NavMesh::build(door_scene(), kDefaults);
  const NavQuery q = nav.make_query();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> x(-0.5f, 10.5f), z(-0.5f, 5.5f);
  std::vector<Vec3f> pts;
  for (int i = 0; i < 12; ++i) pts.emplace_back(x(rng), 0.f, z(rng));
  for (int round = 0; round < 3; ++round)
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = 0; j < pts.size(); j += 3) {
        const NavQuery fresh = nav.make_query();
        const PathResult want = fresh.path(pts[i], pts[j]);
        const PathResult got = q.path(pts[i], pts[j], /*with_points=*/round == 1);
        ASSERT_EQ(got.status, want.status);
        EXPECT_EQ(got.length, want.length);
        EXPECT_EQ(got.points.empty(), round != 1 || want.points.empty());
        EXPECT_EQ(q.snap(pts[i]).has_value(), fresh.snap(pts[i]).has_value());
        EXPECT_EQ(q.is_navigable(pts[j]), fresh.is_navigable(pts[j]));
      }
}
