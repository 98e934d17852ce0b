#include <beyond/scene/stats.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace beyond {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using HullMesh = CGAL::Surface_mesh<Point3>;

double triangle_area(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  return 0.5 * static_cast<double>((b - a).cross(c - a).norm());
}

/// Volume of the convex hull of the vertices, 0 when they span less than three dimensions.
double convex_hull_volume(const std::vector<Vec3f>& positions) {
  std::vector<std::array<float, 3>> pts;
  pts.reserve(positions.size());
  for (const auto& p : positions) pts.push_back({p.x(), p.y(), p.z()});
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 4) return 0.0;
  std::vector<Point3> cgal_pts;
  cgal_pts.reserve(pts.size());
  for (const auto& p : pts) cgal_pts.emplace_back(p[0], p[1], p[2]);
  HullMesh hull;
  CGAL::convex_hull_3(cgal_pts.begin(), cgal_pts.end(), hull);
  if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull)) return 0.0;
  return std::abs(CGAL::Polygon_mesh_processing::volume(hull));
}

double polygon_area(const std::vector<Vec2f>& poly) {
  double twice = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2f& a = poly[i];
    const Vec2f& b = poly[(i + 1) % poly.size()];
    twice += static_cast<double>(a.x()) * b.y() - static_cast<double>(b.x()) * a.y();
  }
  return std::abs(twice) / 2;
}

}  // namespace

SceneStats compute_stats(const Scene& scene, const CategoryTable& categories) {
  SceneStats s;
  s.id = scene.id;
  s.rooms = static_cast<int>(scene.rooms.size());
  s.floors = std::max<int>(1, static_cast<int>(scene.floors.size()));
  s.triangles = static_cast<int>(scene.triangles.size());
  s.objects = static_cast<int>(scene.objects.size());

  for (const auto& t : scene.triangles)
    s.surface_area_m2 += triangle_area(scene.positions[static_cast<size_t>(t[0])],
                                       scene.positions[static_cast<size_t>(t[1])],
                                       scene.positions[static_cast<size_t>(t[2])]);
  if (!scene.rooms.empty()) {
    for (const auto& r : scene.rooms) s.floor_area_m2 += polygon_area(r.footprint);
  } else {
    // No room footprints (a mesh from elsewhere): the indoor floor from the geometry, which
    // leaves out terrain, roof tops and the floor under walls.
    const IndoorFloor indoor = indoor_floor(scene);
    s.floor_area_m2 = indoor.area_m2;
    for (const StoreyArea& st : indoor.storeys) {
      SceneStats::Storey out{st.y, st.indoor_floor_area_m2, ""};
      double nearest = 0.5;
      for (const Floor& f : scene.floors)
        if (!f.name.empty() && std::abs(f.y - st.y) <= nearest) {
          nearest = std::abs(f.y - st.y);
          out.name = f.name;
        }
      s.storeys.push_back(out);
    }
    if (scene.floors.empty()) s.floors = std::max<int>(1, static_cast<int>(indoor.storeys.size()));
  }
  s.hull_volume_m3 = convex_hull_volume(scene.positions);
  s.ssa = s.hull_volume_m3 > 0 ? s.surface_area_m2 / s.hull_volume_m3 : 0.0;

  for (const auto& g : categories.goals()) s.goal_counts[g.name] = 0;
  for (const auto& o : scene.objects) {
    if (const GoalCategory* g = categories.goal_of_scene_category(o.category)) {
      ++s.goal_counts[g->name];
      ++s.goal_objects;
    }
  }
  return s;
}

json to_json(const SceneStats& s) {
  json counts = json::object();
  for (const auto& [k, v] : s.goal_counts) counts[k] = v;
  json storeys = json::array();
  for (const SceneStats::Storey& st : s.storeys) {
    json j = {{"y", st.y}, {"indoor_floor_area_m2", st.indoor_floor_area_m2}};
    if (!st.name.empty()) j["name"] = st.name;
    storeys.push_back(j);
  }
  return {{"scene", s.id},
          {"rooms", s.rooms},
          {"floors", s.floors},
          {"floor_area_m2", s.floor_area_m2},
          {"surface_area_m2", s.surface_area_m2},
          {"hull_volume_m3", s.hull_volume_m3},
          {"ssa", s.ssa},
          {"goal_counts", counts},
          {"goal_objects", s.goal_objects},
          {"objects", s.objects},
          {"storeys", storeys},
          {"triangles", s.triangles}};
}

}  // namespace beyond
