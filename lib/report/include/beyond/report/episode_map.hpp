#pragma once
/// @file Top-down episode maps (the thesis' Figure 6.16), drawn with OpenCV: the navmesh floor,
/// obstacles within the agent's height band, the goal objects and their view points, the start
/// and its heading, the agent's path coloured by time and the shortest path.
#include <beyond/core/io.hpp>
#include <beyond/nav/agent.hpp>
#include <beyond/scene/io.hpp>

#include <string>
#include <vector>

namespace beyond {

/// One map to draw.
struct EpisodeMapRequest {
  fs::path scene_file;         ///< the scene (.glb/.json/...) as load_scene reads it
  fs::path episodes;           ///< the episode dataset file (or folder) that holds the episode
  std::string scene_id;        ///< the episode's scene_id, as in the dataset
  std::string episode_id;      ///< the episode's id
  ordered_json trajectory;     ///< {"positions": [[x,y,z],...], "yaws": [...], "actions": [...]}
  AgentSpec agent;             ///< the body the navmesh is built for
  SceneLoadChoice scene_load;  ///< the run's --doors and --name-patterns
  fs::path cache_dir;          ///< navmesh cache folder; empty = build without a cache
  std::string title;           ///< text drawn at the top (e.g. "oracle set0 ep 12: success")
  fs::path out_png;            ///< where the PNG goes (written atomically)
};

/// An RGB colour of the map (OpenCV stores pixels as B, G, R).
struct MapColor {
  unsigned char r = 0, g = 0, b = 0;
};
/// The fixed colours of the map, for the legend and for tests.
inline constexpr MapColor kMapBackground{255, 255, 255};
inline constexpr MapColor kMapFloor{222, 228, 236};      ///< navmesh floor at the start level
inline constexpr MapColor kMapObstacle{110, 110, 118};   ///< walls and furniture, body height
inline constexpr MapColor kMapGoal{214, 39, 40};         ///< goal object boxes (or point goal)
inline constexpr MapColor kMapViewPoint{255, 152, 0};    ///< the goals' view points
inline constexpr MapColor kMapShortestPath{30, 30, 30};  ///< shortest path, dashed
inline constexpr MapColor kMapStart{0, 170, 60};         ///< start marker and heading arrow
inline constexpr MapColor kMapEnd{148, 0, 211};          ///< the agent's last position

/// Where world points land on a map: X to the right, Z downwards (so -Z, Habitat's forward at
/// yaw 0, points up), a title band above the map area and a legend band below it.
struct EpisodeMapFrame {
  double min_x = 0, min_z = 0;  ///< world (x, z) of the map area's top-left corner (m)
  double px_per_m = 20;         ///< scale (pixels per metre)
  int map_width = 0;            ///< map area width = image width (px)
  int map_height = 0;           ///< map area height (px)
  int top = 0;                  ///< title band height (px)
  int bottom = 0;               ///< legend band height (px)

  int width() const { return map_width; }
  int height() const { return top + map_height + bottom; }
  /// Image column of world x (floor of the scaled coordinate).
  int col(double x) const;
  /// Image row of world z.
  int row(double z) const;
};

/// The frame for content spanning [min_x, max_x] x [min_z, max_z] (m): a 1 m margin on every
/// side, 20 px per metre, scaled down so that the map area is at most 1600 px on its longer
/// side, and widened (centred) to at least 360 px so that the title and legend fit.
EpisodeMapFrame episode_map_frame(double min_x, double min_z, double max_x, double max_z);

/// Draws every request, grouped by scene (each scene and navmesh is loaded once); returns the
/// files written, in request order.
///
/// The map shows the navmesh floor at the start's level (walkable triangles within 1 m of the
/// start's Y), obstacles (scene triangles reaching above the agent's max climb and below its
/// height over that level), the goal objects (their scene boxes; ObjectNav goals from the
/// dataset's goals_by_category, PointNav goals as points with their success radius) and their
/// view points, the shortest path from the start to the nearest view point (or goal), the
/// agent's path coloured by time (viridis, dark = early, yellow = late), its last position and
/// the start with its heading. The map is cropped to the floor, the path and the goals. Throws
/// InputError when a scene, episode file or episode is missing or the trajectory is malformed.
std::vector<fs::path> draw_episode_maps(const std::vector<EpisodeMapRequest>& requests);

}  // namespace beyond
