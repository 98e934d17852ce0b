#include <beyond/core/error.hpp>
#include <beyond/core/params.hpp>
#include <beyond/mapping/occupancy_map.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {
constexpr uint8_t kUnknown = static_cast<uint8_t>(CellState::Unknown);
constexpr uint8_t kFree = static_cast<uint8_t>(CellState::Free);
constexpr uint8_t kObstacle = static_cast<uint8_t>(CellState::Obstacle);

// The used points of a cloud: `rows` x `cols` points `pitch` apart between rows, every
// `stride`-th row and column.
struct PointRows {
  const MapPoint* points;
  int rows, cols;
  size_t pitch;
  int stride;
};

// What a point's classification reads, by value so that the loop holds it in registers.
struct PointClassifier {
  float camx, camz, fx, fz, rx, rz;  // camera centre, forward and right directions
  float umax, bin_scale, last_bin;   // bins: see OccupancyMap::update
  float floor_y, h_floor, h_top, h_drop;
};

// One used point: its bin over the horizontal angle, its squared horizontal distance, and its
// kind: 0 = skipped (clipped near), 1 = free up to it (clipped far, or not an obstacle), 2 = an
// obstacle point.
template <bool kTan>
inline void classify_point(const PointClassifier& c, const MapPoint& p, int32_t& bin, float& d2,
                           uint8_t& kind) {
  const float vx = p.x - c.camx, vz = p.z - c.camz;
  const float fwd = vx * c.fx + vz * c.fz, lat = vx * c.rx + vz * c.rz;
  d2 = vx * vx + vz * vz;
  const float u = kTan ? lat / fwd + c.umax : std::atan2(lat, fwd) + static_cast<float>(M_PI);
  // Clamped before the conversion (NaN -> 0: a point with no direction): the same bin as
  // truncating and then clamping, without an out-of-range float-to-int conversion.
  float x = u * c.bin_scale;
  x = x >= 0.f ? x : 0.f;
  x = x < c.last_bin ? x : c.last_bin;
  bin = static_cast<int32_t>(x);
  const float h = p.y - c.floor_y;
  const bool obstacle = (h > c.h_floor && h <= c.h_top) || h < c.h_drop;
  kind = (p.flags & kPointClippedNear) ? 0 : (p.flags & kPointClippedFar) ? 1 : obstacle ? 2 : 1;
}

// classify_point for every used point, in row-major order.
template <bool kTan>
void classify_points(const PointClassifier c, const PointRows& in, int32_t* __restrict bin,
                     float* __restrict d2, uint8_t* __restrict kind) {
  if (in.stride == 1 && in.rows == 1) {
    const MapPoint* pts = in.points;
    const size_t n = static_cast<size_t>(in.cols);
    for (size_t k = 0; k < n; ++k) classify_point<kTan>(c, pts[k], bin[k], d2[k], kind[k]);
    return;
  }
  size_t k = 0;
  for (int r = 0; r < in.rows; r += in.stride) {
    const MapPoint* line = in.points + static_cast<size_t>(r) * in.pitch;
    for (int col = 0; col < in.cols; col += in.stride, ++k)
      classify_point<kTan>(c, line[col], bin[k], d2[k], kind[k]);
  }
}

}  // namespace

const ParamTable<OccupancyConfig>& occupancy_config_params() {
  using C = OccupancyConfig;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const ParamTable<C> t =
      ParamTable<C>()
          .number("agent_radius", &C::agent_radius, 0, kInf, "m",
                  "footprint, collision marking, radius_cells()", false, true)
          .number("agent_height", &C::agent_height, 0, kInf, "m",
                  "points up to this height above the floor are obstacles", true, true)
          .number("floor_height", &C::floor_height, 0, kInf, "m",
                  "points at or below this height are floor", false, true)
          .boolean("mark_drops", &C::mark_drops, "points below -drop_height are obstacles")
          .number("drop_height", &C::drop_height, 0, kInf, "m", "a floor drop", true, true)
          .number("max_range", &C::max_range, 0, kInf, "m", "free space marked up to this range",
                  true, true)
          .integer("min_obstacle_points", &C::min_obstacle_points, 1, 65535, "points",
                   "obstacle points per cell per frame to mark it")
          .integer("pixel_stride", &C::pixel_stride, 1, 64, "pixels", "use every n-th pixel")
          .boolean("frontier_8_connected", &C::frontier_8_connected,
                   "frontier = free next to unknown, 8- (else 4-) neighbours")
          .number("collision_depth", &C::collision_depth, 0, kInf, "m",
                  "collision marking: cells this far ahead of the agent's radius", false, true)
          .number("collision_half_width", &C::collision_half_width, 0, kInf, "m",
                  "collision marking: half width across the heading", false, true);
  return t;
}

void OccupancyConfig::validate(const std::string& source) const {
  grid.validate(source);
  occupancy_config_params().validate(*this, source, "");
  if (!(agent_height > floor_height))
    params_detail::fail(source, "agent_height",
                        params_detail::fmt_number(agent_height) + " is not above floor_height",
                        "a number > floor_height = " + params_detail::fmt_number(floor_height));
}

OccupancyMap::OccupancyMap(OccupancyConfig config) : config_(std::move(config)) {
  config_.validate();
  cells_.assign(config_.grid.num_cells(), kUnknown);
  row_min_ = col_min_ = std::numeric_limits<int>::max();
  row_max_ = col_max_ = std::numeric_limits<int>::min();
}

double OccupancyMap::radius_cells() const {
  return std::ceil(config_.agent_radius / config_.grid.resolution - 1e-9);
}

void OccupancyMap::touch(int row, int col) {
  row_min_ = std::min(row_min_, row);
  row_max_ = std::max(row_max_, row);
  col_min_ = std::min(col_min_, col);
  col_max_ = std::max(col_max_, col);
}

void OccupancyMap::set_free(size_t idx) {
  uint8_t& s = cells_[idx];
  if (s == kUnknown) {
    s = kFree;
    const Cell c = config_.grid.cell_at(idx);
    touch(c.row, c.col);
  }
}

void OccupancyMap::reset() {
  if (row_min_ <= row_max_) {
    const size_t n = static_cast<size_t>(config_.grid.size);
    for (int r = row_min_; r <= row_max_; ++r) {
      uint8_t* row = cells_.data() + static_cast<size_t>(r) * n;
      std::fill(row + col_min_, row + col_max_ + 1, kUnknown);
    }
  }
  row_min_ = col_min_ = std::numeric_limits<int>::max();
  row_max_ = col_max_ = std::numeric_limits<int>::min();
}

void OccupancyMap::set(const Cell& c, CellState s) {
  if (!geometry().inside(c)) return;
  cells_[geometry().index(c)] = static_cast<uint8_t>(s);
  touch(c.row, c.col);
}

void OccupancyMap::mark_footprint(const MapPose& pose) {
  const GridGeometry& g = config_.grid;
  const double r = std::max(config_.agent_radius, 0.5 * g.resolution);
  const Cell lo = g.cell_of(pose.x - r, pose.z - r), hi = g.cell_of(pose.x + r, pose.z + r);
  for (int row = std::max(0, lo.row); row <= std::min(g.size - 1, hi.row); ++row)
    for (int col = std::max(0, lo.col); col <= std::min(g.size - 1, hi.col); ++col) {
      const Vec2d c = g.center_of({row, col});
      if (std::hypot(c.x() - pose.x, c.y() - pose.z) <= r) set_free(g.index({row, col}));
    }
  const Cell self = g.cell_of(pose.x, pose.z);
  if (g.inside(self)) set_free(g.index(self));
}

namespace {

/// The horizontal spread of the used points around the heading (forward (fx, fz), right (rx, rz)
/// from the camera at (camx, camz)): umax = the largest |tan| of their angle when every one is
/// within +-84 degrees of the heading (use_tan), else use_tan = false.
void view_spread(const PointCloud& cloud, int stride, float camx, float camz, float fx, float fz,
                 float rx, float rz, bool& use_tan, float& umax) {
  const int w = cloud.width, hgt = cloud.height;
  use_tan = true;
  umax = 0.f;
  auto scan = [&](const MapPoint& p) {
    const float vx = p.x - camx, vz = p.z - camz;
    const float fwd = vx * fx + vz * fz, lat = vx * rx + vz * rz;
    if (vx * vx + vz * vz < 1e-12f) return true;  // straight up or down: no direction
    if (fwd <= 0.1f * std::fabs(lat) || fwd <= 1e-6f) {
      use_tan = false;
      return false;
    }
    umax = std::max(umax, std::fabs(lat / fwd));
    return true;
  };
  if (w * hgt == static_cast<int>(cloud.points.size()) && w > 0 && hgt > 0) {
    const int last_c = ((w - 1) / stride) * stride, last_r = ((hgt - 1) / stride) * stride;
    auto pt = [&](int r, int c) -> const MapPoint& {
      return cloud.points[static_cast<size_t>(r) * static_cast<size_t>(w) + static_cast<size_t>(c)];
    };
    for (int r = 0; r < hgt && use_tan; r += stride) scan(pt(r, 0)) && scan(pt(r, last_c));
    for (int c = 0; c < w && use_tan; c += stride) scan(pt(0, c)) && scan(pt(last_r, c));
  } else {  // not an image (then every point is used): all of them, in order
    for (const MapPoint& p : cloud.points)
      if (!scan(p)) break;
  }
}

}  // namespace

/// Per bin, the free distance (metres; -1 = no point in the bin): half a cell short of the
/// nearest obstacle point, else the farthest seen point; empty bins between two filled ones take
/// the smaller of their nearest filled neighbours. Written over bin_seen_.
void OccupancyMap::free_distances(int bins) {
  const GridGeometry& g = config_.grid;
  const float step = 0.5f * static_cast<float>(g.resolution);
  for (size_t b = 0; b < static_cast<size_t>(bins); ++b) {
    const float obst = bin_obstacle_[b];
    bin_seen_[b] = std::isfinite(obst)   ? std::max(0.f, std::sqrt(obst) - step)
                   : bin_seen_[b] >= 0.f ? std::sqrt(bin_seen_[b])
                                         : -1.f;
  }
  // Empty bins between two filled ones take the smaller of their nearest filled neighbours.
  {
    int left = -1;
    for (int b = 0; b < bins; ++b) {
      if (bin_seen_[static_cast<size_t>(b)] < 0.f) continue;
      if (left >= 0 && b > left + 1) {
        const float d =
            std::min(bin_seen_[static_cast<size_t>(left)], bin_seen_[static_cast<size_t>(b)]);
        for (int e = left + 1; e < b; ++e) bin_seen_[static_cast<size_t>(e)] = d;
      }
      left = b;
    }
  }
}

/// Marks free the unknown cells along each bin's ray, up to its free distance (max_range at most).
void OccupancyMap::cast_free_rays(const FreeRayFan& fan) {
  const GridGeometry& g = config_.grid;
  const float inv_res = static_cast<float>(1.0 / g.resolution);
  const int half = g.half(), size = g.size;
  const float step = 0.5f * static_cast<float>(g.resolution);
  const float camx = fan.camx, camz = fan.camz, fx = fan.fx, fz = fan.fz, rx = fan.rx, rz = fan.rz;
  const float umax = fan.umax, bin_scale = fan.bin_scale;
  const int bins = fan.bins;
  const bool use_tan = fan.use_tan;
  // Free rays: half-cell steps, so most steps repeat the last cell, which is then skipped (a cell
  // set free stays free). The touched bounds are kept in locals and written back after.
  {
    const float max_range = static_cast<float>(config_.max_range);
    uint8_t* grid = cells_.data();
    int rmin = row_min_, rmax = row_max_, cmin = col_min_, cmax = col_max_;
    for (int b = 0; b < bins; ++b) {
      const float d = std::min(bin_seen_[static_cast<size_t>(b)], max_range);
      if (!(d > 0.f)) continue;
      const float u = (static_cast<float>(b) + 0.5f) / bin_scale;
      float dfx, dlat;
      if (use_tan) {
        const float t = u - umax;
        const float inv = 1.f / std::sqrt(1.f + t * t);
        dfx = inv;
        dlat = t * inv;
      } else {
        const float a = u - static_cast<float>(M_PI);
        dfx = std::cos(a);
        dlat = std::sin(a);
      }
      const float dx = dfx * fx + dlat * rx, dz = dfx * fz + dlat * rz;
      const int n = static_cast<int>(d / step);
      for (int i = 0; i <= n; ++i) {
        const float s = std::min(d, static_cast<float>(i) * step);
        const float x = camx + s * dx, z = camz + s * dz;
        const int col = floor_to_int(x * inv_res + 0.5f) + half;
        const int row = floor_to_int(z * inv_res + 0.5f) + half;
        if (row < 0 || col < 0 || row >= size || col >= size) break;
        const size_t idx =
            static_cast<size_t>(row) * static_cast<size_t>(size) + static_cast<size_t>(col);
        if (grid[idx] != kUnknown) continue;  // also a cell this ray has just set
        grid[idx] = kFree;
        rmin = std::min(rmin, row);
        rmax = std::max(rmax, row);
        cmin = std::min(cmin, col);
        cmax = std::max(cmax, col);
      }
    }
    row_min_ = rmin;
    row_max_ = rmax;
    col_min_ = cmin;
    col_max_ = cmax;
  }
}

/// Cells with at least min_obstacle_points obstacle points this frame become obstacles; the hit
/// counts are cleared.
void OccupancyMap::mark_obstacles() {
  const GridGeometry& g = config_.grid;
  const uint16_t min_pts = static_cast<uint16_t>(config_.min_obstacle_points);
  for (uint32_t idx : hit_list_) {
    if (hits_[idx] >= min_pts) {
      cells_[idx] = kObstacle;
      const Cell c = g.cell_at(idx);
      touch(c.row, c.col);
    }
    hits_[idx] = 0;
  }
  hit_list_.clear();
}

void OccupancyMap::update(const PointCloud& cloud) {
  const GridGeometry& g = config_.grid;
  const size_t cells = g.num_cells();
  if (hits_.size() != cells) hits_.assign(cells, 0);
  if (hit_list_.capacity() < cloud.points.size()) hit_list_.reserve(cloud.points.size());
  hit_list_.clear();
  const MapPose& pose = cloud.pose;
  const double sy = std::sin(pose.yaw), cyaw = std::cos(pose.yaw);
  const float fx = static_cast<float>(-sy), fz = static_cast<float>(-cyaw);  // forward
  const float rx = static_cast<float>(cyaw), rz = static_cast<float>(-sy);   // right
  const float camx = static_cast<float>(cloud.camera.x()),
              camz = static_cast<float>(cloud.camera.z());
  const float floor_y = static_cast<float>(pose.y);
  const float h_floor = static_cast<float>(config_.floor_height);
  const float h_top = static_cast<float>(config_.agent_height);
  const float h_drop = config_.mark_drops ? static_cast<float>(-config_.drop_height)
                                          : -std::numeric_limits<float>::infinity();
  const float inv_res = static_cast<float>(1.0 / g.resolution);
  const int half = g.half(), size = g.size;

  // The points used: every pixel_stride-th column of every pixel_stride-th row.
  const int stride = config_.pixel_stride;
  const int w = cloud.width, hgt = cloud.height;
  const bool all = stride == 1 || w * hgt != static_cast<int>(cloud.points.size());

  // Bins over the horizontal angle a (right of the heading, radians), uniform in tan(a) when the
  // view stays within +-84 degrees (then bins match the used image columns at tilt 0), else
  // uniform in a over (-pi, pi].
  // Every point lies on its pixel's ray (clipped ones too), and for a pinhole camera without roll
  // the extreme directions are on the image border: scanning the used border pixels is enough.
  bool use_tan = true;
  float umax = 0.f;
  view_spread(cloud, stride, camx, camz, fx, fz, rx, rz, use_tan, umax);
  // Enough bins that neighbouring rays are at most ~0.75 cells apart at max_range, and at least
  // one per used image column; bins no used column falls in take their neighbours' distance.
  const double span = use_tan ? 2.0 * std::atan(static_cast<double>(umax)) : 2.0 * M_PI;
  const int bins = static_cast<int>(std::min<double>(
      8192.0, std::max<double>({1.0, std::ceil(static_cast<double>(cloud.width) / stride),
                                std::ceil(span * config_.max_range / (0.75 * g.resolution))})));
  bin_obstacle_.assign(static_cast<size_t>(bins), std::numeric_limits<float>::infinity());
  bin_seen_.assign(static_cast<size_t>(bins), -1.f);
  const float bin_scale = use_tan ? (umax > 0.f ? bins / (2.f * umax * 1.0001f) : 0.f)
                                  : static_cast<float>(bins / (2.0 * M_PI * 1.0001));

  // Two passes over the used points, each a plain loop over locals (the first has no stores but
  // its own outputs, so the compiler keeps everything in registers): the first gives each point
  // its bin, squared horizontal distance and kind, the second scatters them into the bins and the
  // hit counts, in the same order as one pass would.
  const size_t npts = all ? cloud.points.size()
                          : static_cast<size_t>((hgt + stride - 1) / stride) *
                                static_cast<size_t>((w + stride - 1) / stride);
  pt_bin_.resize(npts);
  pt_d2_.resize(npts);
  pt_kind_.resize(npts);
  // The used points as rows of a (rows x cols) image with this pitch and stride ("all": one row).
  const PointRows rows_of =
      all ? PointRows{cloud.points.data(), 1, static_cast<int>(cloud.points.size()),
                      cloud.points.size(), 1}
          : PointRows{cloud.points.data(), hgt, w, static_cast<size_t>(w), stride};
  const PointClassifier classifier{
      camx,    camz,    fx,    fz,    rx, rz, umax, bin_scale, static_cast<float>(bins - 1),
      floor_y, h_floor, h_top, h_drop};
  if (use_tan)
    classify_points<true>(classifier, rows_of, pt_bin_.data(), pt_d2_.data(), pt_kind_.data());
  else
    classify_points<false>(classifier, rows_of, pt_bin_.data(), pt_d2_.data(), pt_kind_.data());
  {
    const int32_t* pb = pt_bin_.data();
    const float* pd = pt_d2_.data();
    const uint8_t* pk = pt_kind_.data();
    float* seen = bin_seen_.data();
    float* obst = bin_obstacle_.data();
    uint16_t* hits = hits_.data();
    size_t k = 0;
    for (int r = 0; r < rows_of.rows; r += rows_of.stride) {
      const MapPoint* line = rows_of.points + static_cast<size_t>(r) * rows_of.pitch;
      for (int c = 0; c < rows_of.cols; c += rows_of.stride) {
        const size_t i = k++;
        const uint8_t kind = pk[i];
        if (kind == 0) continue;
        const size_t b = static_cast<size_t>(pb[i]);
        const float hd2 = pd[i];
        if (kind == 1) {
          seen[b] = std::max(seen[b], hd2);
          continue;
        }
        obst[b] = std::min(obst[b], hd2);
        const MapPoint& p = line[c];
        const int col = floor_to_int(p.x * inv_res + 0.5f) + half;
        const int row = floor_to_int(p.z * inv_res + 0.5f) + half;
        if (row < 0 || col < 0 || row >= size || col >= size) continue;
        const size_t idx =
            static_cast<size_t>(row) * static_cast<size_t>(size) + static_cast<size_t>(col);
        if (hits[idx] == 0) hit_list_.push_back(static_cast<uint32_t>(idx));
        if (hits[idx] < 65535) ++hits[idx];
      }
    }
  }

  free_distances(bins);
  cast_free_rays(FreeRayFan{camx, camz, fx, fz, rx, rz, umax, bin_scale, bins, use_tan});
  mark_obstacles();
  mark_footprint(pose);
}

void OccupancyMap::mark_collision(const MapPose& pose) {
  const GridGeometry& g = config_.grid;
  const double fx = -std::sin(pose.yaw), fz = -std::cos(pose.yaw);
  const double rx = std::cos(pose.yaw), rz = -std::sin(pose.yaw);
  const double a0 = config_.agent_radius, a1 = config_.agent_radius + config_.collision_depth;
  const double w = config_.collision_half_width;
  double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (double a : {a0, a1})
    for (double l : {-w, w}) {
      const double x = pose.x + a * fx + l * rx, z = pose.z + a * fz + l * rz;
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
  const Cell lo = g.cell_of(xmin, zmin), hi = g.cell_of(xmax, zmax);
  const double tol = 1e-9;
  for (int row = std::max(0, lo.row); row <= std::min(g.size - 1, hi.row); ++row)
    for (int col = std::max(0, lo.col); col <= std::min(g.size - 1, hi.col); ++col) {
      const Vec2d c = g.center_of({row, col});
      const double vx = c.x() - pose.x, vz = c.y() - pose.z;
      const double along = vx * fx + vz * fz, lat = vx * rx + vz * rz;
      if (along >= a0 - tol && along <= a1 + tol && std::fabs(lat) <= w + tol)
        set({row, col}, CellState::Obstacle);
    }
  // On a coarse grid no centre may fall in the band: always mark the band's middle cell.
  const double am = 0.5 * (a0 + a1);
  set(g.cell_of(pose.x + am * fx, pose.z + am * fz), CellState::Obstacle);
}

int OccupancyMap::clear_obstacles(double x, double z, double radius, bool inside) {
  if (row_min_ > row_max_) return 0;
  const GridGeometry& g = config_.grid;
  int r0 = row_min_, r1 = row_max_, c0 = col_min_, c1 = col_max_;
  if (inside) {
    const Cell lo = g.cell_of(x - radius, z - radius), hi = g.cell_of(x + radius, z + radius);
    r0 = std::max(r0, lo.row);
    r1 = std::min(r1, hi.row);
    c0 = std::max(c0, lo.col);
    c1 = std::min(c1, hi.col);
  }
  int cleared = 0;
  for (int row = r0; row <= r1; ++row)
    for (int col = c0; col <= c1; ++col) {
      uint8_t& s = cells_[g.index({row, col})];
      if (s != kObstacle) continue;
      const Vec2d c = g.center_of({row, col});
      const double d = std::hypot(c.x() - x, c.y() - z);
      if (inside ? d <= radius : d > radius) {
        s = kUnknown;
        ++cleared;
      }
    }
  return cleared;
}

bool OccupancyMap::is_frontier(const Cell& c) const {
  if (state(c) != CellState::Free) return false;
  static const int d4[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  static const int d8[4][2] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
  const GridGeometry& g = geometry();
  for (const auto& d : d4) {
    const Cell n{c.row + d[0], c.col + d[1]};
    if (g.inside(n) && cells_[g.index(n)] == kUnknown) return true;
  }
  if (config_.frontier_8_connected)
    for (const auto& d : d8) {
      const Cell n{c.row + d[0], c.col + d[1]};
      if (g.inside(n) && cells_[g.index(n)] == kUnknown) return true;
    }
  return false;
}

void OccupancyMap::frontier_cells(std::vector<Cell>& out) const {
  out.clear();
  if (row_min_ > row_max_) return;
  for (int row = row_min_; row <= row_max_; ++row)
    for (int col = col_min_; col <= col_max_; ++col)
      if (is_frontier({row, col})) out.push_back({row, col});
}

std::vector<FrontierCluster> OccupancyMap::frontier_clusters(int min_size) const {
  std::vector<FrontierCluster> result;
  if (row_min_ > row_max_) return result;
  const int h = row_max_ - row_min_ + 1, w = col_max_ - col_min_ + 1;
  // 0 = not frontier, 1 = frontier unvisited, 2 = visited (is_frontier, row by row).
  std::vector<uint8_t>& mark = frontier_mark_;
  mark.assign(static_cast<size_t>(h) * static_cast<size_t>(w), 0);
  auto at = [&](int r, int c) -> uint8_t& {
    return mark[static_cast<size_t>(r - row_min_) * static_cast<size_t>(w) +
                static_cast<size_t>(c - col_min_)];
  };
  const int n = geometry().size;
  const bool eight = config_.frontier_8_connected;
  for (int r = row_min_; r <= row_max_; ++r) {
    const uint8_t* row = cells_.data() + static_cast<size_t>(r) * static_cast<size_t>(n);
    const uint8_t* up = r > 0 ? row - n : nullptr;
    const uint8_t* down = r + 1 < n ? row + n : nullptr;
    auto unknown_in = [&](const uint8_t* line, int c) {
      if (line == nullptr) return false;
      if (line[c] == kUnknown) return true;
      return eight &&
             ((c > 0 && line[c - 1] == kUnknown) || (c + 1 < n && line[c + 1] == kUnknown));
    };
    uint8_t* m = &at(r, col_min_);
    for (int c = col_min_; c <= col_max_; ++c, ++m) {
      if (row[c] != kFree) continue;
      if ((c > 0 && row[c - 1] == kUnknown) || (c + 1 < n && row[c + 1] == kUnknown) ||
          unknown_in(up, c) || unknown_in(down, c))
        *m = 1;
    }
  }
  std::vector<Cell> stack;
  for (int r = row_min_; r <= row_max_; ++r)
    for (int c = col_min_; c <= col_max_; ++c) {
      if (at(r, c) != 1) continue;
      FrontierCluster fc;
      stack.assign(1, Cell{r, c});
      at(r, c) = 2;
      while (!stack.empty()) {
        const Cell cur = stack.back();
        stack.pop_back();
        fc.cells.push_back(cur);
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int nr = cur.row + dr, nc = cur.col + dc;
            if ((dr == 0 && dc == 0) || nr < row_min_ || nr > row_max_ || nc < col_min_ ||
                nc > col_max_)
              continue;
            if (at(nr, nc) == 1) {
              at(nr, nc) = 2;
              stack.push_back({nr, nc});
            }
          }
      }
      fc.size = static_cast<int>(fc.cells.size());
      if (fc.size < min_size) continue;
      std::sort(fc.cells.begin(), fc.cells.end(), [](const Cell& a, const Cell& b) {
        return a.row != b.row ? a.row < b.row : a.col < b.col;
      });
      Vec2d sum = Vec2d::Zero();
      for (const Cell& x : fc.cells) sum += Vec2d(x.row, x.col);
      fc.centroid = sum / fc.size;
      fc.centroid_xz = Vec2d((fc.centroid.y() - geometry().half()) * geometry().resolution,
                             (fc.centroid.x() - geometry().half()) * geometry().resolution);
      double best = 1e300;
      for (const Cell& x : fc.cells) {
        const double d = (Vec2d(x.row, x.col) - fc.centroid).squaredNorm();
        if (d < best) {
          best = d;
          fc.nearest_to_centroid = x;
        }
      }
      result.push_back(std::move(fc));
    }
  std::stable_sort(
      result.begin(), result.end(),
      [](const FrontierCluster& a, const FrontierCluster& b) { return a.size > b.size; });
  return result;
}

void OccupancyMap::blocked_grid(Grid<uint8_t>& out, bool unknown_blocked) const {
  const int n = config_.grid.size;
  out.rows = n;
  out.cols = n;
  out.data.resize(cells_.size());
  for (size_t i = 0; i < cells_.size(); ++i)
    out.data[i] = cells_[i] == kObstacle || (unknown_blocked && cells_[i] == kUnknown) ? 1 : 0;
}

}  // namespace beyond
