#pragma once
// Internal to lib/episodes: area-uniform sampling on walkable triangles and small mesh helpers,
// shared by the ObjectNav and PointNav generators.
#include <beyond/core/rng.hpp>
#include <beyond/episodes/generate.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/nav/navmesh.hpp>
#include <beyond/nav/trimesh.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace beyond::episodes_detail {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Walkable triangles with their areas, for area-uniform sampling on a subset of them.
struct WalkSampler {
  const TriMesh* mesh = nullptr;
  std::vector<int> triangles;      ///< candidate triangle indices
  std::vector<double> cumulative;  ///< cumulative areas (m²)

  double total() const { return cumulative.empty() ? 0.0 : cumulative.back(); }
  Vec3f draw(Rng& rng) const {
    const double u = rng.uniform() * total();
    size_t i = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                   cumulative.begin());
    if (i >= triangles.size()) i = triangles.size() - 1;
    const Vec3i& t = mesh->triangles[static_cast<size_t>(triangles[i])];
    const Vec3f& a = mesh->positions[static_cast<size_t>(t[0])];
    const Vec3f& b = mesh->positions[static_cast<size_t>(t[1])];
    const Vec3f& c = mesh->positions[static_cast<size_t>(t[2])];
    // Uniform in the triangle: fold the unit square onto it.
    double r1 = rng.uniform(), r2 = rng.uniform();
    if (r1 + r2 > 1.0) {
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    return a + static_cast<float>(r1) * (b - a) + static_cast<float>(r2) * (c - a);
  }
};

inline double tri_area(const TriMesh& m, const Vec3i& t) {
  const Vec3f& a = m.positions[static_cast<size_t>(t[0])];
  const Vec3f& b = m.positions[static_cast<size_t>(t[1])];
  const Vec3f& c = m.positions[static_cast<size_t>(t[2])];
  return 0.5 * static_cast<double>((b - a).cross(c - a).norm());
}

inline double longest_edge(const TriMesh& m, const Vec3i& t) {
  const Vec3f& a = m.positions[static_cast<size_t>(t[0])];
  const Vec3f& b = m.positions[static_cast<size_t>(t[1])];
  const Vec3f& c = m.positions[static_cast<size_t>(t[2])];
  return static_cast<double>(std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}));
}

/// One scene loaded for generation, with its navmesh and walkable triangle mesh.
struct GenScene {
  Scene scene;
  std::string id;               ///< scene_id written into episodes (opt.scene_prefix applied)
  NavMesh navmesh;              ///< built, or from opt.cache_dir when set
  std::vector<int> tri_island;  ///< island of each walkable triangle
  TriMesh walk;                 ///< navmesh.walkable_mesh()
};

/// Loads the scene at `path` and builds its navmesh for `agent`; records the scene in
/// summary.scenes and the navmesh time in summary.navmesh_seconds.
inline GenScene load_gen_scene(const fs::path& path, const AgentSpec& agent,
                               const GenerateOptions& opt, const NamePatternTable& patterns,
                               GenerationSummary& summary) {
  Scene scene = load_scene(path, opt.scene_load, patterns);
  summary.scenes.push_back(scene.id);
  const std::string name = opt.scene_base.empty()
                               ? path.filename().string()
                               : path.lexically_relative(opt.scene_base).generic_string();
  std::string id = opt.scene_prefix.empty() ? name : opt.scene_prefix + "/" + name;
  const auto t0 = std::chrono::steady_clock::now();
  NavMesh navmesh = opt.cache_dir.empty()
                        ? NavMesh::build(scene, agent.navmesh_settings())
                        : NavMesh::build_cached(scene, agent.navmesh_settings(), opt.cache_dir);
  std::vector<int> tri_island;
  TriMesh walk = navmesh.walkable_mesh(&tri_island);
  summary.navmesh_seconds += seconds_since(t0);
  return GenScene{std::move(scene), std::move(id), std::move(navmesh), std::move(tri_island),
                  std::move(walk)};
}

}  // namespace beyond::episodes_detail
