#pragma once
/// @file Grids shared by every map and planner of lib/mapping: the map pose, a cell index, a
/// dense row-major grid, and the cell <-> metre convention.
///
/// The map frame is the agent's episode start frame (the frame of EpisodicPose in
/// beyond/task/simulator.hpp, i.e. Observation::gps_compass; to_map_pose() in projection.hpp
/// converts, adding the camera tilt): origin at the start position, x to the
/// right, y up, -z along the start heading (metres). Yaw is relative to the start heading
/// (radians, > 0 = turned left; yaw 0 looks along -z, +pi/2 along -x), tilt is the camera's
/// pitch (radians, > 0 looks up), as beyond::CameraPose.
///
/// Cell convention (GridGeometry): a square grid of `size` x `size` cells of `resolution`
/// metres. Columns follow +x, rows follow +z; so in a top-down image of the map (row 0 at the
/// top) the start heading (-z) points up and the agent's right (+x) points right. The centre cell
/// (size/2, size/2) is centred on the origin (the agent's start):
///   col = floor(x / resolution + 0.5) + size / 2,   row = floor(z / resolution + 0.5) + size / 2
///   x = (col - size / 2) * resolution,              z = (row - size / 2) * resolution  (centres)
/// A flat index is row * size + col.
///
/// Example:
///   GridGeometry g{512, 0.1};            // 51.2 m square, start at cell (256, 256)
///   Cell c = g.cell_of(1.0, -2.0);       // 1 m right, 2 m ahead of the start: (236, 266)
///   Vec2d xz = g.center_of(c);           // (1.0, -2.0)
#include <beyond/core/math.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

template <class T>
class ParamTable;

/// The agent's pose in the map frame (see the file comment). y is the height of the agent's base
/// (its floor) in the start frame, normally 0; the camera sits at y + SensorSpec::sensor_height.
struct MapPose {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;   ///< radians, relative to the start heading, > 0 = left
  double tilt = 0.0;  ///< radians, camera pitch, > 0 = up
};

/// static_cast<int>(std::floor(v)) for a finite v within int's range, in three instructions:
/// x86-64 without SSE4.1 has no floor instruction, so std::floor is a dozen, and the maps take
/// the cell of every point. Exact: the floor is one less than the truncation where v is below it.
inline int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i) ? 1 : 0);
}

/// A grid cell (row follows +z, col follows +x; see the file comment).
struct Cell {
  int row = 0;
  int col = 0;
  bool operator==(const Cell& o) const { return row == o.row && col == o.col; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

/// Square grid geometry: the cell <-> metre conversions of the file comment.
struct GridGeometry {
  int size = 512;           ///< cells per side, >= 1
  double resolution = 0.1;  ///< cell side (m), > 0

  double extent() const { return size * resolution; }  ///< side length (m)
  int half() const { return size / 2; }                ///< index of the centre row / column
  /// The cell containing map point (x, z) (may lie outside the grid: check inside()).
  Cell cell_of(double x, double z) const {
    return {static_cast<int>(std::floor(z / resolution + 0.5)) + half(),
            static_cast<int>(std::floor(x / resolution + 0.5)) + half()};
  }
  /// Map (x, z) of a cell's centre.
  Vec2d center_of(const Cell& c) const {
    return {(c.col - half()) * resolution, (c.row - half()) * resolution};
  }
  bool inside(const Cell& c) const {
    return c.row >= 0 && c.col >= 0 && c.row < size && c.col < size;
  }
  size_t index(const Cell& c) const {
    return static_cast<size_t>(c.row) * static_cast<size_t>(size) + static_cast<size_t>(c.col);
  }
  Cell cell_at(size_t index) const {
    return {static_cast<int>(index / static_cast<size_t>(size)),
            static_cast<int>(index % static_cast<size_t>(size))};
  }
  size_t num_cells() const { return static_cast<size_t>(size) * static_cast<size_t>(size); }
  /// Throws InputError(source, field, ...) for size < 1 or resolution <= 0 (or not finite).
  /// Throws InputError(source, "grid.<field>", ...) for a field out of range.
  void validate(const std::string& source = "grid") const;
};
/// The parameter table of GridGeometry (core/params.hpp): ranges, units, to_json.
const ParamTable<GridGeometry>& grid_geometry_params();

/// A dense row-major grid of T (rows x cols). The planners take Grid<uint8_t> with nonzero =
/// blocked, and write Grid<float> distance fields.
template <class T>
struct Grid {
  int rows = 0;
  int cols = 0;
  std::vector<T> data;

  Grid() = default;
  Grid(int r, int c, T value = T{}) { assign(r, c, value); }
  /// Resizes (reusing capacity) and fills with `value`.
  void assign(int r, int c, T value = T{}) {
    rows = r;
    cols = c;
    data.assign(static_cast<size_t>(r) * static_cast<size_t>(c), value);
  }
  bool inside(const Cell& c) const {
    return c.row >= 0 && c.col >= 0 && c.row < rows && c.col < cols;
  }
  size_t index(const Cell& c) const {
    return static_cast<size_t>(c.row) * static_cast<size_t>(cols) + static_cast<size_t>(c.col);
  }
  T& operator()(int r, int c) {
    return data[static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c)];
  }
  const T& operator()(int r, int c) const {
    return data[static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c)];
  }
  T& operator[](const Cell& c) { return data[index(c)]; }
  const T& operator[](const Cell& c) const { return data[index(c)]; }
};

}  // namespace beyond
