#pragma once
/// @file A top-down occupancy map from depth (unknown / free / obstacle), frontiers, collision
/// marking and obstacle clearing (for recovery behaviours). Shares the projection of
/// projection.hpp and the cell convention of grid.hpp (rows +z, cols +x, start at the centre).
///
/// update(), per Frame, with h = point height above the agent's floor (point.y - pose.y):
///  - obstacle points: real returns with h in (floor_height, agent_height], and, when mark_drops,
///    h < -drop_height (a floor drop, e.g. a stairwell); a cell with >= min_obstacle_points of
///    them in this frame becomes Obstacle. Obstacle is sticky: free evidence never clears it,
///    only clear_obstacles() does.
///  - free space: the points are binned by their horizontal direction from the camera (at least
///    one bin per used image column, and enough that neighbouring rays are <= 0.75 cells apart at
///    max_range; a bin no point falls in takes the smaller free distance of its nearest filled
///    neighbours on both sides). In each bin the free distance is the horizontal
///    distance of its nearest obstacle point, or, when it has none, of its farthest point (a
///    far-clipped pixel counts at max_depth along its ray: nothing nearer on that ray); capped at
///    max_range. The cells along the bin's ray up to that distance become Free (unless Obstacle).
///    Cost O(pixels + bins * range / resolution), independent of the map size.
///  - the agent's own footprint (a disc of agent_radius) becomes Free.
/// Near-clipped pixels (too near or nothing hit) are ignored.
///
/// Frontier cells: Free cells 4-adjacent (or 8-adjacent, frontier_8_connected) to an Unknown
/// cell. Clusters: 8-connected components of frontier cells.
///
/// Example:
///   OccupancyMap occ;                                 // 512 x 512, 0.1 m
///   occ.reset();
///   occ.update(cloud);                                // each step (projection.hpp)
///   if (forward_blocked) occ.mark_collision(pose);    // a MOVE_FORWARD that did not move
///   Grid<uint8_t> blocked, inflated;
///   occ.blocked_grid(blocked, /*unknown_blocked=*/false);
///   inflate(blocked, occ.radius_cells(), inflated);   // planners.hpp
///   auto fr = occ.frontier_clusters(/*min_size=*/3);
#include <beyond/mapping/grid.hpp>
#include <beyond/mapping/projection.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

template <class T>
class ParamTable;

enum class CellState : uint8_t { Unknown = 0, Free = 1, Obstacle = 2 };

struct OccupancyConfig {
  GridGeometry grid{512, 0.1};  ///< cells and resolution (m)
  double agent_radius = 0.18;   ///< for the footprint, collision marking, radius_cells() (m)
  double agent_height = 0.88;   ///< points up to this height above the floor are obstacles (m)
  double floor_height = 0.15;   ///< points at or below this height count as floor (m), >= 0
  bool mark_drops = true;       ///< points below -drop_height are obstacles (a drop)
  double drop_height = 0.3;     ///< (m), > 0
  double max_range = 5.0;       ///< free space marked up to this horizontal distance (m)
  int min_obstacle_points = 2;  ///< obstacle points per cell per frame to mark it, >= 1
  /// Use every pixel_stride-th pixel of every pixel_stride-th row (>= 1; 1 = all). At 640x480,
  /// 2 or 4 cut the update cost about 4x or 16x; min_obstacle_points counts the used points.
  int pixel_stride = 1;
  bool frontier_8_connected = false;  ///< frontier = free next to unknown, 4- or 8-neighbours
  /// Collision marking: the cells in front of the agent, from agent_radius to agent_radius +
  /// collision_depth ahead, and within +-collision_half_width of the heading line, become
  /// Obstacle (m).
  double collision_depth = 0.15;
  double collision_half_width = 0.18;

  /// Throws InputError(source, field, ...) for the first out-of-range field.
  void validate(const std::string& source = "occupancy map") const;
};
/// The parameter table of OccupancyConfig (core/params.hpp): ranges, units, to_json.
const ParamTable<OccupancyConfig>& occupancy_config_params();

/// A connected set of frontier cells.
struct FrontierCluster {
  std::vector<Cell> cells;
  int size = 0;                       ///< cells.size()
  Vec2d centroid = Vec2d::Zero();     ///< mean (row, col) of the cells
  Vec2d centroid_xz = Vec2d::Zero();  ///< the centroid in map metres (x, z)
  Cell nearest_to_centroid;           ///< the cluster's cell nearest the centroid (a goal cell)
};

class OccupancyMap {
 public:
  explicit OccupancyMap(OccupancyConfig config = {});

  const OccupancyConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return config_.grid; }
  int size() const { return config_.grid.size; }
  /// ceil(agent_radius / resolution): the inflation radius for the planners (cells).
  double radius_cells() const;

  /// Everything Unknown (start of an episode); clears only the region written since reset.
  void reset();
  /// Integrates one projected Frame (see the file comment).
  void update(const PointCloud& cloud);
  /// Marks the agent's footprint (disc of agent_radius) Free; update() does this itself.
  void mark_footprint(const MapPose& pose);
  /// Marks the cells in front of the agent as Obstacle (a forward step that did not move).
  void mark_collision(const MapPose& pose);
  /// Sets Obstacle cells whose centre is within (inside = true) or beyond (inside = false)
  /// `radius` metres of map point (x, z) to Unknown. Returns how many were cleared.
  int clear_obstacles(double x, double z, double radius, bool inside);
  /// Sets one cell's state (tests, hand-made maps).
  void set(const Cell& c, CellState s);

  CellState state(const Cell& c) const {
    return geometry().inside(c) ? static_cast<CellState>(cells_[geometry().index(c)])
                                : CellState::Unknown;
  }
  CellState state(int row, int col) const { return state(Cell{row, col}); }
  /// Row-major states (size * size, CellState values).
  const std::vector<uint8_t>& cells() const { return cells_; }

  bool is_frontier(const Cell& c) const;
  /// Appends the frontier cells to `out` (cleared first), row-major order, scanning only the
  /// region written since reset.
  void frontier_cells(std::vector<Cell>& out) const;
  /// 8-connected clusters of frontier cells with at least min_size cells, largest first (ties:
  /// by first cell in row-major order).
  std::vector<FrontierCluster> frontier_clusters(int min_size = 1) const;
  /// out = 1 where Obstacle (and where Unknown when unknown_blocked), else 0; size x size.
  void blocked_grid(Grid<uint8_t>& out, bool unknown_blocked = false) const;

  /// Bounding box of the cells written since reset (row_min > row_max when none).
  int row_min() const { return row_min_; }
  int row_max() const { return row_max_; }
  int col_min() const { return col_min_; }
  int col_max() const { return col_max_; }

 private:
  /// The free rays of one frame: the camera (x, z), its forward and right directions, the bins
  /// over the horizontal angle (uniform in tan up to umax, else in the angle) and their scale.
  struct FreeRayFan {
    float camx, camz, fx, fz, rx, rz, umax, bin_scale;
    int bins;
    bool use_tan;
  };
  // The stages of update(), in order, after the points are binned.
  void free_distances(int bins);
  void cast_free_rays(const FreeRayFan& fan);
  void mark_obstacles();
  void touch(int row, int col);
  void set_free(size_t idx);
  OccupancyConfig config_;
  std::vector<uint8_t> cells_;
  int row_min_, row_max_, col_min_, col_max_;
  // Per-frame scratch (sized on first use, reused).
  std::vector<uint16_t> hits_;      ///< obstacle points per cell this frame (size * size)
  std::vector<uint32_t> hit_list_;  ///< cells with hits_ > 0
  std::vector<float> bin_obstacle_, bin_seen_;
  std::vector<int32_t> pt_bin_;  ///< per used point: its bin, squared horizontal distance, kind
  std::vector<float> pt_d2_;
  std::vector<uint8_t> pt_kind_;
  mutable std::vector<uint8_t> frontier_mark_;  ///< frontier_clusters' scratch
};

}  // namespace beyond
