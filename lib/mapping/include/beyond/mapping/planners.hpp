#pragma once
/// @file Planners on the agent's own grid maps: obstacle inflation, A* (8-connected), fast
/// marching (a distance field to a goal set) and descent along it, path simplification to a next
/// waypoint, and the local step chooser for the discrete actions.
///
/// Grids: Grid<uint8_t> with nonzero = blocked (OccupancyMap::blocked_grid, then inflate()).
/// Costs are in cells (multiply by the resolution for metres): a straight move costs 1, a
/// diagonal sqrt(2). A diagonal move is allowed only when both cells it passes between are free
/// (no corner cutting). The start cell is always treated as free (the agent stands there even
/// when inflation covers it); a blocked goal is unreachable for A* (use nearest_free()).
///
/// Example:
///   Grid<uint8_t> blocked, inflated;
///   occ.blocked_grid(blocked);
///   inflate(blocked, occ.radius_cells(), inflated);
///   Cell start = occ.geometry().cell_of(pose.x, pose.z);
///   AStar astar;                                           // keep it: reuses its buffers
///   if (auto path = astar.plan(inflated, start, goal)) {
///     Cell wp = next_waypoint(*path, inflated, 10);        // farthest visible, <= 10 cells
///     Vec2d xz = occ.geometry().center_of(wp);
///     Action a = step_toward(pose, xz.x(), xz.y(), actions.turn_angle);
///   }
///   // or a distance field to many goals (e.g. every cell of a seen target):
///   Grid<float> field;
///   fast_marching(inflated, goals, field);                 // field(start) = distance (cells)
///   auto path2 = descend(field, inflated, start);
#include <beyond/mapping/grid.hpp>
#include <beyond/task/simulator.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace beyond {

constexpr float kUnreachable = std::numeric_limits<float>::infinity();

/// out = blocked dilated by a disc: a cell is blocked when some blocked cell's centre lies within
/// `radius_cells` (Euclidean, in cells) of its centre. radius <= 0 copies. Cost O(cells * (disc
/// height + its distinct row widths)), in byte-wide loops (one horizontal dilation per distinct
/// row width of the disc, then an OR over the disc's rows).
void inflate(const Grid<uint8_t>& blocked, double radius_cells, Grid<uint8_t>& out);

/// inflate() with its buffers (the per-row prefix counts and the disc spans) kept between calls,
/// so an agent that inflates its map every step allocates nothing once sized. Same output.
class Inflater {
 public:
  void run(const Grid<uint8_t>& blocked, double radius_cells, Grid<uint8_t>& out);

 private:
  std::vector<int> span_, level_;
  std::vector<int32_t> prefix_;
  std::vector<uint8_t> dilated_;
};

/// An Inflater that remembers its last input and output: run() gives exactly Inflater::run's
/// grid, but when the input has the shape and radius of the last call it recomputes only the
/// cells within the radius of the input cells that changed (none changed: a copy). Inflation is
/// local (a cell reads its disc only), so the changed box grown by 2 x radius, inflated on its
/// own, is exact on the box grown by 1 x radius, and every other cell keeps its value. An agent
/// whose map grows by a few obstacle cells per step pays for those, not for the whole grid.
class IncrementalInflater {
 public:
  void run(const Grid<uint8_t>& blocked, double radius_cells, Grid<uint8_t>& out);
  /// The next run() recomputes the whole grid.
  void forget() { valid_ = false; }
  /// Cells recomputed by the last run() (the whole grid on a full run, 0 when nothing changed).
  size_t last_recomputed() const { return last_recomputed_; }

 private:
  Inflater full_;
  Grid<uint8_t> last_in_, last_out_, sub_in_, sub_out_;
  double radius_ = 0.0;
  bool valid_ = false;
  size_t last_recomputed_ = 0;
};

/// Octile distance (cells) between two cells: the 8-connected shortest path on an empty grid.
double octile_distance(const Cell& a, const Cell& b);

/// A* on an 8-connected grid with the octile heuristic (admissible and consistent, so the path is
/// a shortest one). Keeps its buffers between calls: no allocation once sized to a grid.
class AStar {
 public:
  /// The cells from start to goal inclusive, or nullopt when the goal is blocked, outside the grid
  /// or unreachable (start outside -> nullopt). start == goal -> {start}.
  std::optional<std::vector<Cell>> plan(const Grid<uint8_t>& blocked, const Cell& start,
                                        const Cell& goal);
  /// The length (cells) of the last successful plan().
  double last_cost() const { return last_cost_; }
  /// Cells expanded by the last plan() (for benchmarks).
  size_t last_expanded() const { return expanded_; }

 private:
  std::vector<double> g_;
  std::vector<uint32_t> parent_;
  std::vector<uint32_t> stamp_;
  std::vector<uint8_t> closed_;
  std::vector<std::pair<double, uint32_t>> heap_;
  uint32_t epoch_ = 0;
  double last_cost_ = 0.0;
  size_t expanded_ = 0;
};

/// Convenience: a one-off AStar.
std::optional<std::vector<Cell>> astar(const Grid<uint8_t>& blocked, const Cell& start,
                                       const Cell& goal);

/// Fast marching: out(cell) = the arrival time of a front leaving `goals` at speed 1 cell per
/// unit (the Eikonal |grad T| = 1, first-order upwind with the 4 neighbours), i.e. an
/// approximation of the Euclidean geodesic distance in cells through free cells. On an open grid it
/// is exact along the axes and never below the Euclidean distance; off the axes it is above it,
/// most next to a point goal (its diagonal neighbour reads 1.707 instead of 1.414, +21%) and less
/// farther away (measured along the diagonal: +6% at 10 cells, +1% at 100 cells). Goals seed 0
/// even when blocked (so a goal
/// set may be an object's obstacle cells; the front then leaves them into free cells only);
/// blocked and unreachable cells read kUnreachable. Goals outside the grid are ignored. `out` is
/// resized to the grid (capacity reused).
void fast_marching(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals, Grid<float>& out);

/// fast_marching with its buffers kept between calls (no allocation once sized to a grid), and
/// an optional early stop: with `stop_at`, the front stops once that cell's value is final, so
/// only cells nearer the goals than it get values (the rest read kUnreachable) — enough for
/// descend() from it, and much cheaper than the whole field when the start is near the goals.
class FastMarching {
 public:
  void run(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals, Grid<float>& out,
           const Cell* stop_at = nullptr);
  /// Cells whose value became final in the last run() (for benchmarks).
  size_t last_settled() const { return settled_; }

  /// The resumable form of run(): start() seeds the front (out all kUnreachable); each
  /// settle_next() makes the next cell's value final in `out` — cells settle in increasing
  /// (value, index) order, so stopping anywhere leaves every settled value exact — and returns
  /// its index (-1 once the front is exhausted). `blocked` and `out` must outlive the front.
  void start(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals, Grid<float>& out);
  int64_t settle_next();
  /// The value the next settle_next() will settle (kUnreachable when exhausted).
  float next_value();
  /// Settles every remaining cell.
  void finish() {
    while (settle_next() >= 0) {
    }
  }

 private:
  void push(std::pair<float, uint32_t> x);
  std::pair<float, uint32_t> pop();
  const Grid<uint8_t>* blocked_ = nullptr;
  Grid<float>* out_ = nullptr;
  std::vector<float> t_;
  std::vector<uint8_t> known_;
  std::vector<std::pair<float, uint32_t>> heap_;
  size_t settled_ = 0;
};

/// Steepest descent on a distance field from `start`: each step moves to the 8-neighbour with the
/// smallest value (diagonals without corner cutting through `blocked`), until a cell reads 0 (a
/// goal). nullopt when start is outside or unreachable (or no neighbour decreases, which a
/// fast_marching field never does for a reachable start). Includes start and the goal cell.
std::optional<std::vector<Cell>> descend(const Grid<float>& field, const Grid<uint8_t>& blocked,
                                         const Cell& start);

/// True when the straight segment between the centres of a and b crosses only free cells
/// (every cell the segment touches, corners included: a supercover line).
bool line_of_sight(const Grid<uint8_t>& blocked, const Cell& a, const Cell& b);

/// The farthest cell of `path` (after path[0]) that is in line of sight of path[0] with every
/// cell up to it, at most `max_cells` (Euclidean, cells; <= 0: no limit) from path[0]. path[0]
/// when the path has one cell; path[1] at least otherwise.
Cell next_waypoint(const std::vector<Cell>& path, const Grid<uint8_t>& blocked,
                   double max_cells = 0.0);

/// String pulling: the corners of `path` such that consecutive corners are in line of sight
/// (first and last cell kept).
std::vector<Cell> simplify_path(const std::vector<Cell>& path, const Grid<uint8_t>& blocked);

/// The nearest free cell to `c` within `max_radius` cells (Euclidean; ties: row-major first),
/// or nullopt. `c` itself when free.
std::optional<Cell> nearest_free(const Grid<uint8_t>& blocked, const Cell& c, int max_radius);

/// Signed heading error (radians, [-pi, pi), > 0 = the target is to the left) from the pose's
/// heading to map point (x, z).
double heading_error(const MapPose& pose, double x, double z);

/// The local step chooser for the discrete actions: TurnLeft / TurnRight toward map point
/// (x, z) when |heading_error| exceeds half of turn_angle_deg, else MoveForward. It never
/// returns Stop: arrival is the caller's decision.
Action step_toward(const MapPose& pose, double x, double z, double turn_angle_deg);

}  // namespace beyond
