#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/nav/navmesh.hpp>

#include <cmath>

namespace beyond {

const ParamTable<NavMeshSettings>& navmesh_settings_params() {
  using S = NavMeshSettings;
  static const ParamTable<S> table = [] {
    ParamTable<S> t;
    t.number("cell_size", &S::cell_size, 1e-4, 1.0, "m", "XZ voxel size")
        .number("cell_height", &S::cell_height, 1e-4, 1.0, "m", "Y voxel size")
        .number("agent_height", &S::agent_height, 1e-3, 10.0, "m",
                "min floor-to-ceiling clearance, rounded up to cells (at least 3)")
        .number("agent_radius", &S::agent_radius, 0.0, 5.0, "m",
                "erosion from obstacles and ledges, rounded up to cells")
        .number("agent_max_climb", &S::agent_max_climb, 0.0, 5.0, "m",
                "max traversable step, rounded down to cells")
        .number("agent_max_slope", &S::agent_max_slope, 0.0, 90.0, "deg", "max walkable slope",
                false, true)
        .number("region_min_size", &S::region_min_size, 0.0, 1000.0, "cells",
                "regions smaller than size² cells are dropped")
        .number("region_merge_size", &S::region_merge_size, 0.0, 1000.0, "cells",
                "regions under size² cells merge into neighbours")
        .number("edge_max_len", &S::edge_max_len, 0.0, 1000.0, "m",
                "max contour edge length; 0 = unlimited")
        .number("edge_max_error", &S::edge_max_error, 0.0, 100.0, "cells",
                "max contour deviation from the raw outline")
        .integer("verts_per_poly", &S::verts_per_poly, 3, 6, "", "max vertices per polygon")
        .number("detail_sample_dist", &S::detail_sample_dist, 0.0, 1000.0, "cells",
                "detail mesh sample spacing; < 0.9 = off")
        .number("detail_sample_max_error", &S::detail_sample_max_error, 0.0, 1000.0, "cell heights",
                "max detail height error")
        .boolean("filter_low_hanging_obstacles", &S::filter_low_hanging_obstacles,
                 "rcFilterLowHangingWalkableObstacles")
        .boolean("filter_ledge_spans", &S::filter_ledge_spans, "rcFilterLedgeSpans")
        .boolean("filter_walkable_low_height_spans", &S::filter_walkable_low_height_spans,
                 "rcFilterWalkableLowHeightSpans");
    return t;
  }();
  return table;
}

void NavMeshSettings::validate(const std::string& source) const {
  navmesh_settings_params().validate(*this, source, "");
  // Recast needs a clearance of at least 3 voxels.
  const float walkable_height =
      std::ceil(static_cast<float>(agent_height) / static_cast<float>(cell_height));
  if (walkable_height < 3.f)
    params_detail::fail(
        source, "agent_height",
        params_detail::fmt_number(agent_height) + " is under 3 cell heights",
        "a number above 2 x cell_height = " + params_detail::fmt_number(2.0 * cell_height) +
            "; Recast needs 3 whole cells");
}

json to_json(const NavMeshSettings& s) {
  return navmesh_settings_params().to_json(s);
}

NavMeshSettings navmesh_settings_from_json(const json& j, const std::string& source) {
  const NavMeshSettings s = navmesh_settings_params().parse(j, source, "");
  s.validate(source);
  return s;
}

uint64_t NavMeshSettings::hash() const {
  return fnv1a64(to_json(*this).dump());
}

bool NavMeshSettings::operator==(const NavMeshSettings& o) const {
  return to_json(*this) == to_json(o);
}

}  // namespace beyond
