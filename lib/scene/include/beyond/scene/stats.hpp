#pragma once
/// @file Scene statistics (the thesis' Table 6.5).
#include <beyond/scene/categories.hpp>
#include <beyond/scene/scene.hpp>

#include <map>
#include <string>
#include <vector>

namespace beyond {

struct SceneStats {
  std::string id;
  int rooms = 0;
  int floors = 0;              ///< the scene's floors; without rooms, the storeys found
  double floor_area_m2 = 0;    ///< sum of room footprints; without rooms, indoor_floor()'s area
  double surface_area_m2 = 0;  ///< total triangle area
  double hull_volume_m3 = 0;   ///< volume of the convex hull of all vertices
  double ssa = 0;              ///< surface_area / hull_volume (0 when the hull is flat)
  std::map<std::string, int> goal_counts;  ///< per goal class (CategoryTable names), all present
  int goal_objects = 0;                    ///< objects that count as a goal class
  int objects = 0;                         ///< all annotated objects
  int triangles = 0;
  /// Without rooms: the storeys indoor_floor() found, bottom up (empty for scenes with rooms).
  struct Storey {
    double y = 0;  ///< floor height (m)
    double indoor_floor_area_m2 = 0;
    std::string name;  ///< the scene's floor within 0.5 m of it by name (IfcBuildingStorey)
  };
  std::vector<Storey> storeys;
};

/// A storey found from the geometry: its floor height and its indoor floor area.
struct StoreyArea {
  double y = 0;                     ///< area-weighted floor height (m)
  double indoor_floor_area_m2 = 0;  ///< floor with a ceiling above, not under a wall
};

struct IndoorFloorOptions {
  double cell = 0.05;               ///< grid cell (m)
  double max_cells = 4e7;           ///< a coarser cell above this many
  double max_floor_slope_deg = 25;  ///< a floor faces up within this of +y
  double wall_gap_m = 0.1;          ///< structure nearer above is a wall standing on the floor
  double bin_m = 0.1;               ///< height bins of the storey histogram
  double min_storey_m2 = 4;         ///< a bin holding less is no storey (stair treads, sills)
};

/// The indoor floor of a scene from its geometry alone (for scenes without room footprints):
/// the up-facing structure surfaces (object id 0) sampled on a grid, each cell counted when the
/// next structure surface above it is a ceiling (at least wall_gap_m up), not a wall standing on
/// it (nearer) nor the open sky (none: terrain, roof tops). Objects neither count nor block.
struct IndoorFloor {
  double area_m2 = 0;               ///< the storeys' areas summed
  std::vector<StoreyArea> storeys;  ///< bottom up
  double cell_m = 0;                ///< the grid cell used
};
IndoorFloor indoor_floor(const Scene& scene, const IndoorFloorOptions& options = {});

SceneStats compute_stats(const Scene& scene, const CategoryTable& categories);
json to_json(const SceneStats& s);

}  // namespace beyond
