/// Indoor floor area and storeys of a scene without room footprints, from its geometry alone: a
/// floor cell is indoors when the structure above it is a ceiling, not a wall standing on it, nor
/// the open sky (docs/real-buildings.md, step 2).
#include <beyond/scene/stats.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {

/// One surface crossing a grid cell's vertical line.
struct Sample {
  uint32_t cell;
  float y;
  bool floor;      ///< an up-facing structure surface: a floor candidate
  bool structure;  ///< object id 0: what can be a ceiling or a wall above
  bool down;       ///< faces down: at a floor's own height, the bottom of a wall standing on it
};

}  // namespace

IndoorFloor indoor_floor(const Scene& scene, const IndoorFloorOptions& options) {
  IndoorFloor out;
  const Aabb b = scene.bounds();
  if (b.empty() || scene.triangles.empty()) return out;
  // The grid: options.cell, coarser where the plan is so large that it would pass max_cells.
  const double w = static_cast<double>(b.hi.x() - b.lo.x()),
               d = static_cast<double>(b.hi.z() - b.lo.z());
  double cell = options.cell;
  if ((w / cell + 1) * (d / cell + 1) > options.max_cells)
    cell = std::sqrt(w * d / options.max_cells) * 1.01 + 1e-6;
  const auto nx = static_cast<uint32_t>(std::floor(w / cell)) + 1;
  const auto nz = static_cast<uint32_t>(std::floor(d / cell)) + 1;
  out.cell_m = cell;
  const double up_cos = std::cos(options.max_floor_slope_deg * M_PI / 180.0);

  std::vector<Sample> samples;
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const Vec3i& tri = scene.triangles[t];
    const Vec3d p0 = scene.positions[static_cast<size_t>(tri[0])].cast<double>();
    const Vec3d p1 = scene.positions[static_cast<size_t>(tri[1])].cast<double>();
    const Vec3d p2 = scene.positions[static_cast<size_t>(tri[2])].cast<double>();
    const Vec3d n = (p1 - p0).cross(p2 - p0);
    const double len = n.norm();
    if (!(len > 0) || std::abs(n.y()) < 1e-9 * len) continue;  // vertical: no plan area
    const bool structure = scene.triangle_object.empty() || scene.triangle_object[t] == 0;
    const bool floor = structure && n.y() >= up_cos * len;
    // Cell centres inside the triangle's plan (x, z), each with the plane's y there.
    const double xmin = std::min({p0.x(), p1.x(), p2.x()}),
                 xmax = std::max({p0.x(), p1.x(), p2.x()});
    const double zmin = std::min({p0.z(), p1.z(), p2.z()}),
                 zmax = std::max({p0.z(), p1.z(), p2.z()});
    const double ox = static_cast<double>(b.lo.x()), oz = static_cast<double>(b.lo.z());
    const auto i0 = static_cast<int64_t>(std::ceil((xmin - ox) / cell - 0.5));
    const auto i1 = static_cast<int64_t>(std::floor((xmax - ox) / cell - 0.5));
    const auto k0 = static_cast<int64_t>(std::ceil((zmin - oz) / cell - 0.5));
    const auto k1 = static_cast<int64_t>(std::floor((zmax - oz) / cell - 0.5));
    // Barycentric coordinates in the plan: the plan determinant is n.y (up to sign).
    const double det =
        (p1.x() - p0.x()) * (p2.z() - p0.z()) - (p2.x() - p0.x()) * (p1.z() - p0.z());
    for (int64_t k = std::max<int64_t>(0, k0); k <= std::min<int64_t>(nz - 1, k1); ++k)
      for (int64_t i = std::max<int64_t>(0, i0); i <= std::min<int64_t>(nx - 1, i1); ++i) {
        const double x = ox + (static_cast<double>(i) + 0.5) * cell;
        const double z = oz + (static_cast<double>(k) + 0.5) * cell;
        const double u =
            ((x - p0.x()) * (p2.z() - p0.z()) - (p2.x() - p0.x()) * (z - p0.z())) / det;
        const double v =
            ((p1.x() - p0.x()) * (z - p0.z()) - (x - p0.x()) * (p1.z() - p0.z())) / det;
        if (u < 0 || v < 0 || u + v > 1) continue;
        const double y = p0.y() + u * (p1.y() - p0.y()) + v * (p2.y() - p0.y());
        samples.push_back({static_cast<uint32_t>(k * nx + i), static_cast<float>(y), floor,
                           structure, n.y() < 0});
      }
  }
  std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& c) {
    return a.cell != c.cell ? a.cell < c.cell : a.y < c.y;
  });

  // Per cell, bottom up: a floor candidate is indoors when the next structure surface above it is
  // at least wall_gap away (nearer: a wall, a sill's lintel... standing on it) and exists at all.
  std::vector<float> indoor_y;  // one per indoor cell sample
  const float gap = static_cast<float>(options.wall_gap_m), eps = 1e-4f;
  for (size_t s = 0; s < samples.size();) {
    size_t e = s;
    while (e < samples.size() && samples[e].cell == samples[s].cell) ++e;
    for (size_t i = s; i < e; ++i) {
      if (!samples[i].floor) continue;
      // The nearest structure above: a surface higher up, or a down-facing one at this height
      // (the samples of one height may sort either side of i).
      const float y0 = samples[i].y;
      float above = std::numeric_limits<float>::infinity();
      for (size_t j = s; j < e; ++j) {
        const Sample& q = samples[j];
        if (j == i || !q.structure) continue;
        if (q.y > y0 + eps || (q.down && q.y >= y0 - eps)) above = std::min(above, q.y);
      }
      if (std::isfinite(above) && above - y0 >= gap) indoor_y.push_back(y0);
    }
    s = e;
  }

  // Storeys: heights in bins of bin_m; a storey is a run of neighbouring bins each holding at least
  // min_storey_m2 (stair treads and sills hold less). Its area is that of its bins.
  if (indoor_y.empty()) return out;
  const double cell_area = cell * cell;
  std::sort(indoor_y.begin(), indoor_y.end());
  const double bin = options.bin_m;
  std::vector<std::pair<int64_t, double>> bins;  // (bin index, area), ascending
  for (const float y : indoor_y) {
    const auto idx = static_cast<int64_t>(std::floor(static_cast<double>(y) / bin));
    if (bins.empty() || bins.back().first != idx) bins.emplace_back(idx, 0.0);
    bins.back().second += cell_area;
  }
  int64_t last = 0;
  for (const auto& [idx, area] : bins) {
    if (area < options.min_storey_m2) continue;
    if (out.storeys.empty() || idx > last + 1) out.storeys.push_back({0.0, 0.0});
    StoreyArea& st = out.storeys.back();
    st.y = (st.y * st.indoor_floor_area_m2 + (static_cast<double>(idx) + 0.5) * bin * area) /
           (st.indoor_floor_area_m2 + area);
    st.indoor_floor_area_m2 += area;
    out.area_m2 += area;
    last = idx;
  }
  return out;
}

}  // namespace beyond
